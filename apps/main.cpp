// strata: render, inspect devices, benchmark. Only this folder prints and chooses exit codes.
#include <iostream>
#include <new>
#include <stdexcept>
#include <string>
#include <vector>

#include "commands.hpp"
#include <strata/core/scene.hpp>
#include <strata/vk/instance.hpp>
#include <strata/vk/vk_check.hpp>

namespace strata::app {

int validation_exit_code(const vk::Instance& instance) {
  if (instance.validation_messages() == 0) return 0;
  std::cerr << "strata: the validation layer reported " << instance.validation_messages() << " message(s)\n";
  return kExitValidation;
}

namespace {

// CLI11 says "A subcommand is required" for `strata frobnicate` (and `strata bench frobnicate`): name
// the word it did not know, and the commands it could have been. Empty when that was not the error.
std::string unknown_command_message(const CLI::App& app) {
  const CLI::App* at = &app;
  while (!at->get_subcommands().empty()) at = at->get_subcommands().front();
  std::vector<std::string> extra = at->remaining();
  if (at->get_require_subcommand_min() == 0 || extra.empty() || extra.front().starts_with("-")) return {};
  std::string known;
  for (const CLI::App* sub : at->get_subcommands([](const CLI::App*) { return true; }))
    known += (known.empty() ? "" : ", ") + sub->get_name();
  std::string command = at == &app ? "strata" : "strata " + at->get_name();
  return "'" + extra.front() + "' is not a command of " + command + "; the commands are " + known;
}

}  // namespace

}  // namespace strata::app

int main(int argc, char** argv) {
  using namespace strata::app;
  CLI::App app{"Strata: Vulkan compute volume rendering with a sort-last compositor"};
  app.require_subcommand(1);
  Command commands[] = {add_render_command(app), add_composite_command(app), add_compare_command(app),
                        add_info_command(app), add_bench_command(app),
                        add_view_command(app)};
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help
    std::string unknown = unknown_command_message(app);
    std::cerr << "strata: " << (unknown.empty() ? std::string(e.what()) : unknown) << " (see strata --help)\n";
    return kExitBadInput;
  }
  try {
    for (const Command& command : commands)
      if (command.subcommand->parsed()) return command.run();
  } catch (const strata::InputError& e) {
    std::cerr << "strata: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const strata::vk::VulkanError& e) {
    std::cerr << "strata: Vulkan: " << e.what() << "\n";
    return kExitFailure;
  } catch (const std::bad_alloc&) {
    // Volumes are checked against host memory before they are read (host_memory.hpp); what is left is
    // the output side: images, partials and buffers for the size and brick count asked for.
    std::cerr << "strata: out of host memory: an allocation failed (a smaller image, or fewer devices or "
                 "bricks, needs less)\n";
    return kExitBadInput;
  } catch (const std::length_error& e) {
    std::cerr << "strata: out of host memory: a size beyond what can be allocated (" << e.what() << ")\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "strata: " << e.what() << "\n";
    return kExitFailure;
  }
  return 0;
}
