#pragma once
// Runs one OpCase on the device with fresh random inputs and weights and compares the
// result with the CPU reference.
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "cpu_ops.hpp"
#include "vkservo/network/kernel_policy.hpp"
#include "vkservo/network/op_case.hpp"

namespace vkservo::runtime {
class Context;
}

namespace vkservo::reference {

struct OpData {
  std::vector<float> input, weight, bias;
};

// Inputs uniform in [-1, 1]; weights uniform in +-1/sqrt(fan-in) (values of the size a
// trained network has); bias uniform in [-0.1, 0.1].
OpData random_op_data(const network::OpCase& op, uint32_t seed);

Result reference_output(const network::OpCase& op, const OpData& data);

struct OpCheck {
  std::vector<float> output;
  Comparison comparison;
  double device_milliseconds = 0;  // 0 where the device has no timestamps
  double flops = 0;
  uint64_t weight_bytes = 0;
  uint64_t stored_weight_bytes = 0;  // what the chain's weight arena holds (packing and precision included)
  std::string variant;               // the kernel variant the layer ran
  size_t dispatches = 0;
};

// Builds the op as a one-layer LayerChain, runs it `runs` times (the last one is kept),
// and compares it with the reference.
OpCheck check_op(runtime::Context& context, const network::OpCase& op, const OpData& data, int runs = 1,
                 const network::KernelPolicy& policy = network::KernelPolicy::from_environment());

}  // namespace vkservo::reference
