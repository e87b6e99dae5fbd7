#include "kernel_options.hpp"

#include <cstdlib>
#include <iostream>
#include <string>

namespace vkservo::apps {

network::KernelPolicy cli_kernel_policy() {
  network::KernelPolicy policy = network::KernelPolicy::from_environment();
  if (!std::getenv("VKSERVO_TUNE")) policy.tuning = network::Tuning::measure;
  policy.on_tuning_progress = [](size_t done, size_t total, const std::string& layer) {
    constexpr size_t kWidth = 30;
    const size_t filled = total ? done * kWidth / total : kWidth;
    std::cerr << "\rtuning kernels for this device (once; recorded in the cache directory) ["
              << std::string(filled, '#') << std::string(kWidth - filled, '.') << "] " << done << "/" << total << " "
              << layer << std::string(8, ' ') << (done == total ? "\n" : "") << std::flush;
  };
  return policy;
}

}  // namespace vkservo::apps
