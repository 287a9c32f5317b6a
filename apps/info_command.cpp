// strata info: the Vulkan devices this machine offers, their queue families, and the queues Strata
// renders and uploads on.
#include <iostream>

#include "commands.hpp"
#include <strata/vk/instance.hpp>
#include <strata/vk/queue_selection.hpp>

namespace strata::app {

Command add_info_command(CLI::App& app) {
  CLI::App* sub = app.add_subcommand("info", "List the Vulkan devices and their queue families");
  return {sub, [] {
            vk::Instance instance;
            const auto& devices = instance.physical_devices();
            if (devices.empty()) {
              std::cerr << "strata: no Vulkan device found (on Debian, install mesa-vulkan-drivers for lavapipe)\n";
              return kExitFailure;
            }
            for (std::size_t i = 0; i < devices.size(); ++i) {
              const vk::PhysicalDeviceInfo& d = devices[i];
              std::cout << "device " << i << ": " << d.name << " (" << d.type << ", Vulkan " << d.api_version
                        << ", " << d.driver << ")\n";
              for (std::size_t f = 0; f < d.queue_families.size(); ++f)
                std::cout << "  queue family " << f << ": " << d.queue_families[f].queueCount << " x "
                          << vk::queue_flags_to_string(d.queue_families[f].queueFlags) << "\n";
              vk::QueueChoice q = vk::choose_queues(d.queue_families);
              std::cout << "  renders on family " << q.compute_family << " queue 0; uploads on "
                        << vk::to_string(q.kind) << " (family " << q.transfer_family << ", queue "
                        << q.transfer_index << ")\n";
            }
            return validation_exit_code(instance);
          }};
}

}  // namespace strata::app
