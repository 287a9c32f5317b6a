// strata composite: blends partial images written by `strata render --partials` in visibility order,
// the compositor as a tool that works across processes.
#include <iostream>

#include "commands.hpp"
#include <strata/io/partial_files.hpp>
#include "render_report.hpp"

namespace strata::app {
namespace {

struct CompositeOptions {
  std::vector<std::string> inputs;
  std::vector<std::string> outputs;
  bool quiet = false;
};

int run_composite(const CompositeOptions& options) {
  check_output_paths(options.outputs);
  std::vector<PartialFile> files;
  for (const std::string& input : options.inputs) files.push_back(read_partial_exr(input));
  Image image = composite_partial_files(files);
  OutputSet outputs;
  write_outputs(outputs, image, files.front().metadata.background, options.outputs);
  outputs.commit();
  if (!options.quiet)
    for (const std::string& out : options.outputs) std::cout << "wrote " << out << "\n";
  return 0;
}

}  // namespace

Command add_composite_command(CLI::App& app) {
  auto options = std::make_shared<CompositeOptions>();
  CLI::App* sub = app.add_subcommand("composite", "Blend partial images (strata render --partials) in visibility order");
  sub->add_option("partials", options->inputs, "Partial EXR files, in any order")->required()->check(CLI::ExistingFile);
  sub->add_option("--out", options->outputs, "Output image, .exr or .png; repeatable")->required();
  sub->add_flag("--quiet", options->quiet, "Print nothing but errors");
  return {sub, [options] { return run_composite(*options); }};
}

}  // namespace strata::app
