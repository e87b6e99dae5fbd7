#pragma once
// The whole Siamese network on the CPU with the reference ops: each image through the
// arm on its own (batch 1), the features concatenated, then the head. The oracle for
// SiameseProgram and for imported models.
#include <span>
#include <vector>

#include "vkservo/network/network_desc.hpp"

namespace vkservo::reference {

// The head's 7 raw outputs, in double.
std::vector<double> run_network(const network::NetworkDesc& desc, std::span<const float> image_a,
                                std::span<const float> image_b);

// max_i |got_i - expected_i| / max_i |expected_i|: the error relative to the output's size.
double relative_error(std::span<const float> got, std::span<const double> expected);

}  // namespace vkservo::reference
