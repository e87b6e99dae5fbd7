// `vkservo devices`: every Vulkan device with the limits that matter, and the one chosen.
#include <cstdlib>
#include <iostream>

#include "commands.hpp"
#include "vkservo/runtime/device_info.hpp"

namespace vkservo::apps {

void add_devices_command(CLI::App& app) {
  CLI::App* command = app.add_subcommand("devices", "List Vulkan devices and the one vkservo would choose");
  command->callback([] {
    const auto devices = runtime::list_devices();
    const char* selector = std::getenv("VKSERVO_DEVICE");
    const uint32_t chosen =
        runtime::choose_device(devices, selector ? std::optional<std::string>(selector) : std::nullopt);
    for (const auto& device : devices) {
      std::cout << (device.index == chosen ? "* " : "  ") << runtime::describe(device);
    }
    std::cout << "\n* chosen" << (selector ? std::string(" (VKSERVO_DEVICE=") + selector + ")" : std::string(
                                                 " (discrete > integrated > virtual > CPU; set VKSERVO_DEVICE to override)"))
              << ": " << devices[chosen].name << "\n";
  });
}

}  // namespace vkservo::apps
