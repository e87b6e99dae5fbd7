// `vkservo devices`: every Vulkan device with the limits that matter, what vkservo can
// run on it (kernel variants and precisions, and why not), and the one chosen.
#include <cstdlib>
#include <iostream>

#include "commands.hpp"
#include "vkservo/network/device_support.hpp"
#include "vkservo/runtime/device_info.hpp"
#include "vkservo/runtime/device_limits.hpp"

namespace vkservo::apps {
namespace {

void print_support(const char* heading, const std::vector<network::Support>& rows) {
  std::cout << "    " << heading << ":\n";
  for (const network::Support& row : rows)
    std::cout << "      " << (row.runs ? "yes " : "no  ") << row.what
              << std::string(row.what.size() < 18 ? 18 - row.what.size() : 1, ' ') << row.why << "\n";
}

}  // namespace

void add_devices_command(CLI::App& app) {
  CLI::App* command =
      app.add_subcommand("devices", "List Vulkan devices, what vkservo can run on each, and the one chosen");
  command->callback([] {
    auto devices = runtime::list_devices();
    const char* selector = std::getenv("VKSERVO_DEVICE");
    const char* limits_text = std::getenv("VKSERVO_LIMITS");
    const runtime::DeviceLimits limits =
        limits_text ? runtime::DeviceLimits::parse(limits_text) : runtime::DeviceLimits{};
    if (!limits.empty()) std::cout << "VKSERVO_LIMITS: every device as if it reported " << limits.str() << "\n\n";
    const uint32_t chosen =
        runtime::choose_device(devices, selector ? std::optional<std::string>(selector) : std::nullopt);
    for (auto& device : devices) {
      limits.apply(device);
      std::cout << (device.index == chosen ? "* " : "  ") << runtime::describe(device);
      print_support("kernel variants", network::kernel_support(device));
      print_support("precisions", network::precision_support(device));
    }
    std::cout << "\n* chosen"
              << (selector ? std::string(" (VKSERVO_DEVICE=") + selector + ")"
                           : std::string(" (discrete > integrated > virtual > CPU; set VKSERVO_DEVICE to override)"))
              << ": " << devices[chosen].name << "\n";
  });
}

}  // namespace vkservo::apps
