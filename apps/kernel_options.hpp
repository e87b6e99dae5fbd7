#pragma once
// The kernel policy the CLI's commands run with: the environment's (VKSERVO_CONV_KERNEL,
// VKSERVO_DENSE_KERNEL, VKSERVO_TUNE), except that a layer shape without a tuning record
// is measured and recorded on first use (VKSERVO_TUNE=records or off to skip that), with
// a progress bar on stderr.
#include "vkservo/network/kernel_policy.hpp"

namespace vkservo::apps {

network::KernelPolicy cli_kernel_policy();

}  // namespace vkservo::apps
