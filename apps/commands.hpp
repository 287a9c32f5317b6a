#pragma once
// The subcommands of `strata`. Each registers its options on the CLI11 app and returns the function
// that runs it; main() owns error reporting and exit codes.
#include <functional>

#include <CLI/CLI.hpp>

namespace strata::vk {
class Instance;
}

namespace strata::app {

struct Command {
  CLI::App* subcommand;
  std::function<int()> run;  // returns the exit code
};

Command add_render_command(CLI::App& app);
Command add_info_command(CLI::App& app);
Command add_bench_command(CLI::App& app);
Command add_composite_command(CLI::App& app);
Command add_compare_command(CLI::App& app);
Command add_view_command(CLI::App& app);  // apps/viewer/

// Exit codes: 0 ok, 1 internal or Vulkan failure, 2 bad input (scene, volume, flags), 3 the validation
// layer reported messages (only with STRATA_VALIDATION=1).
inline constexpr int kExitFailure = 1;
inline constexpr int kExitBadInput = 2;
inline constexpr int kExitValidation = 3;

// 0, or kExitValidation after saying how many validation messages the instance saw.
int validation_exit_code(const vk::Instance& instance);

}  // namespace strata::app
