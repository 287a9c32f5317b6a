// strata bench composite-model: the compositing model's predictions (src/strata/composite/model/)
// for R = 2..4096 ranks and images up to 8192^2 on two example networks, each strategy's time and
// bytes sent per rank and the model's choice; `--calibrate` measures the per-pixel costs here first,
// `--partials DIR` measures a coverage from a render's partial files, and `--check` sets the model
// beside compositing measured on this machine's in-process ranks (bench_composite_model_check.cpp).
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "commands.hpp"
#include <strata/composite/model/active_fractions.hpp>
#include <strata/composite/model/calibration.hpp>
#include <strata/composite/model/parameters.hpp>
#include <strata/core/errors.hpp>
#include <strata/io/partial_files.hpp>
#include <strata/partition/visibility_order.hpp>

namespace strata::app {

// `--check`, in bench_composite_model_check.cpp.
int run_model_check(const std::vector<int>& ranks, const std::vector<int>& sizes, int radix_k, int repetitions,
                    const model::PixelCosts& costs);

namespace {

struct ModelBenchOptions {
  std::vector<int> ranks = {2, 3, 4, 8, 16, 64, 100, 256, 1000, 1024, 4096};
  std::vector<int> sizes = {1024, 2048, 4096, 8192};
  std::string coverage = "ml256";
  int radix_k = 4;
  bool calibrate = false;
  int calibration_size = 1024;
  std::string partials;
  bool check = false;
  std::vector<int> check_ranks = {1, 2, 3, 4, 5, 6, 7, 8};
  std::vector<int> check_sizes = {512, 1024};
  int repetitions = 5;
  // A network of one's own instead of the two examples, when any of these is given.
  std::optional<double> latency_us, link_gb_per_s, injection_gb_per_s;
  std::optional<int> ranks_per_node;
  double cost_scale = 1.0;  // slower (or faster) cores than the development machine's
  bool breakdown = false;   // each strategy's phases for every cell
};

void print_costs(const model::PixelCosts& c, const char* where) {
  std::cout << "per-pixel costs (" << where << "), ns: blend dense " << c.blend_dense * 1e9 << ", blend runs "
            << c.blend_active * 1e9 << ", encode scan " << c.encode_scan * 1e9 << ", encode active "
            << c.encode_active * 1e9 << ", decode " << c.decode_active * 1e9 << ", copy " << c.copy * 1e9 << "\n";
}

model::PixelCosts costs_for(const ModelBenchOptions& o) {
  if (!o.calibrate) {
    model::PixelCosts c = model::development_machine_costs();
    print_costs(c, "development machine, built in");
    return c;
  }
  const std::vector<model::TimedOperation> ops = model::time_operations(o.calibration_size, o.repetitions);
  std::cout << "calibration on a " << o.calibration_size << "^2 layer, one thread, median of " << o.repetitions << ":";
  for (const model::TimedOperation& op : ops) std::cout << " " << op.name << " " << op.seconds * 1e3 << " ms;";
  std::cout << "\n";
  const model::PixelCosts c = model::fit_pixel_costs(ops);
  print_costs(c, "measured now");
  return c;
}

// Every partial file of a folder (one set), ordered front to back by their kd paths.
model::Coverage coverage_from_partials(const std::filesystem::path& folder) {
  if (!std::filesystem::is_directory(folder)) throw InputError("--partials: " + folder.string() + " is not a folder");
  std::vector<PartialFile> files;
  for (const auto& entry : std::filesystem::directory_iterator(folder))
    if (entry.path().extension() == ".exr") files.push_back(read_partial_exr(entry.path()));
  if (files.empty()) throw InputError("--partials: " + folder.string() + " holds no partial files");
  std::vector<KdPath> paths;
  for (const PartialFile& f : files) paths.push_back(f.metadata.kd_path);
  std::vector<const PartialImage*> ordered;
  for (int i : order_by_kd_path(paths, files.front().metadata.camera)) ordered.push_back(&files[std::size_t(i)].partial);
  return model::measure_coverage(ordered, files.front().metadata.image_width, files.front().metadata.image_height,
                                 folder.filename().string());
}

model::Coverage named_coverage(const std::string& name) {
  if (name == "ml256") return model::ml256_coverage();
  if (name == "sparse") return model::sparse_coverage();
  return model::full_coverage();
}

void print_coverage(const model::Coverage& c) {
  std::cout << "coverage '" << c.name << "' (share of ranks: active, rect fractions of the image):";
  for (const model::CoveragePoint& p : c.points)
    std::cout << " " << std::setprecision(4) << p.share << ": " << p.active << ", " << p.rect << ";";
  std::cout << std::setprecision(3);
  std::cout << "\n";
}

std::string short_name(StrategyKind kind) {
  switch (kind) {
    case StrategyKind::direct: return "direct";
    case StrategyKind::binary_swap: return "bswap";
    case StrategyKind::radix_k: return "radix-k";
    case StrategyKind::tree: return "tree";
  }
  return "?";
}

// Each strategy's phases: compute and network ms, and what the typical sender of the phase sends.
void print_breakdown(const model::Scenario& s, const model::PixelCosts& costs, const model::Network& net,
                     const model::Coverage& coverage) {
  for (StrategyKind k : {StrategyKind::direct, StrategyKind::binary_swap, StrategyKind::radix_k, StrategyKind::tree}) {
    const model::Prediction p = model::predict(k, s, costs, net, coverage);
    std::cout << "      " << std::setw(8) << short_name(k) << ":";
    for (const model::Phase& phase : p.phases)
      std::cout << " " << phase.name << " " << phase.compute_s * 1e3 << " + " << phase.network_s * 1e3 << " ms ("
                << phase.messages << " x " << (phase.messages ? phase.bytes_sent / phase.messages / 1e6 : 0.0)
                << " MB);";
    std::cout << "\n";
  }
}

void print_table(const ModelBenchOptions& o, const model::PixelCosts& costs, const model::Network& net,
                 const model::Coverage& coverage) {
  std::cout << "\n" << net.name << ": latency " << net.latency_s * 1e6 << " us, link " << net.link_bytes_per_s / 1e9
            << " GB/s, injection " << net.injection_bytes_per_s / 1e9 << " GB/s per node of " << net.ranks_per_node
            << " ranks; coverage " << coverage.name << "; radix-k k=" << o.radix_k << "\n"
            << "    R   size |  direct ms   bswap ms radix-k ms    tree ms | MB sent per rank: direct bswap radix-k "
               "tree | choice (next, ratio)\n";
  const StrategyKind kinds[] = {StrategyKind::direct, StrategyKind::binary_swap, StrategyKind::radix_k,
                                StrategyKind::tree};
  for (int size : o.sizes)
    for (int ranks : o.ranks) {
      const model::Scenario s{ranks, size, size, o.radix_k, false};
      std::cout << std::setw(5) << ranks << " " << std::setw(6) << size << " |";
      for (StrategyKind k : kinds) std::cout << " " << std::setw(10) << model::predict(k, s, costs, net, coverage).seconds * 1e3;
      std::cout << " |";
      for (StrategyKind k : kinds)
        std::cout << " " << std::setw(7) << model::predict(k, s, costs, net, coverage).bytes_sent_per_rank / 1e6;
      // The next is the best of another exchange: on 2 ranks direct send, binary swap and radix-k are one.
      const std::vector<model::Prediction> ranked = model::rank_strategies(s, costs, net, coverage);
      std::size_t next = 1;
      while (next + 1 < ranked.size() && ranked[next].seconds <= ranked[0].seconds * (1.0 + 1e-9)) ++next;
      std::cout << " | " << short_name(ranked[0].kind) << " (" << short_name(ranked[next].kind) << ", "
                << std::setprecision(2) << ranked[next].seconds / ranked[0].seconds << std::setprecision(3) << ")\n";
      if (o.breakdown) print_breakdown(s, costs, net, coverage);
    }
}

int run_model_bench(const ModelBenchOptions& o) {
  std::cout << std::fixed << std::setprecision(3);
  const model::PixelCosts costs = costs_for(o);
  model::Coverage coverage = o.partials.empty() ? named_coverage(o.coverage) : coverage_from_partials(o.partials);
  print_coverage(coverage);
  if (o.check) return run_model_check(o.check_ranks, o.check_sizes, o.radix_k, o.repetitions, costs);
  model::PixelCosts scaled = costs;
  for (double* c : {&scaled.blend_dense, &scaled.blend_active, &scaled.encode_scan, &scaled.encode_active,
                    &scaled.decode_active, &scaled.copy})
    *c *= o.cost_scale;
  if (o.cost_scale != 1.0) std::cout << "per-pixel costs scaled by " << o.cost_scale << "\n";
  if (o.latency_us || o.link_gb_per_s || o.injection_gb_per_s || o.ranks_per_node) {
    model::Network own = model::infiniband_100g();
    own.name = "given network";
    if (o.latency_us) own.latency_s = *o.latency_us * 1e-6;
    if (o.link_gb_per_s) own.link_bytes_per_s = own.injection_bytes_per_s = *o.link_gb_per_s * 1e9;
    if (o.injection_gb_per_s) own.injection_bytes_per_s = *o.injection_gb_per_s * 1e9;
    if (o.ranks_per_node) own.ranks_per_node = *o.ranks_per_node;
    print_table(o, scaled, own, coverage);
    return 0;
  }
  for (const model::Network& net : {model::infiniband_100g(), model::ethernet_10g()}) print_table(o, scaled, net, coverage);
  return 0;
}

}  // namespace

// Registered by add_bench_command (bench_command.cpp) as `bench composite-model`.
Command add_bench_composite_model(CLI::App& bench) {
  auto o = std::make_shared<ModelBenchOptions>();
  CLI::App* sub = bench.add_subcommand(
      "composite-model", "The compositing model's predicted time and bytes per rank, R = 2..4096, two networks");
  sub->add_option("--ranks", o->ranks, "Rank counts to predict")->check(CLI::Range(2, 65536));
  sub->add_option("--sizes", o->sizes, "Square image sizes to predict")->check(CLI::Range(1, 8192));
  sub->add_option("--coverage", o->coverage, "Built-in coverage: ml256, sparse or full")
      ->check(CLI::IsMember({"ml256", "sparse", "full"}));
  sub->add_option("--radix-k", o->radix_k, "k of radix-k")->check(CLI::Range(2, 1024));
  sub->add_option("--latency-us", o->latency_us, "A network of your own: latency per message, us")
      ->check(CLI::Range(0.0, 1e6));
  sub->add_option("--link-gbs", o->link_gb_per_s, "... bandwidth per link, GB/s (also the injection unless given)")
      ->check(CLI::Range(1e-6, 1e6));
  sub->add_option("--injection-gbs", o->injection_gb_per_s, "... bandwidth per node, GB/s")->check(CLI::Range(1e-6, 1e6));
  sub->add_option("--ranks-per-node", o->ranks_per_node, "... ranks sharing a node's injection")->check(CLI::Range(1, 1024));
  sub->add_option("--cost-scale", o->cost_scale, "Per-pixel costs times this (cores slower than this machine's)")
      ->check(CLI::Range(1e-3, 1e3));
  sub->add_flag("--breakdown", o->breakdown, "Each strategy's phases (compute + network ms, messages) per cell");
  sub->add_flag("--calibrate", o->calibrate, "Measure the per-pixel costs on this machine first");
  sub->add_option("--calibration-size", o->calibration_size, "Layer size the calibration times")
      ->check(CLI::Range(16, 8192));
  sub->add_option("--partials", o->partials, "Measure the coverage from this folder of partial files (one set)");
  sub->add_flag("--check", o->check, "Model beside measured compositing on in-process ranks here");
  sub->add_option("--check-ranks", o->check_ranks, "Rank counts --check measures")->check(CLI::Range(1, 64));
  sub->add_option("--check-sizes", o->check_sizes, "Image sizes --check measures")->check(CLI::Range(16, 4096));
  sub->add_option("--repetitions", o->repetitions, "Timed runs per measurement")->check(CLI::Range(1, 1000));
  return {sub, [o] { return run_model_bench(*o); }};
}

}  // namespace strata::app
