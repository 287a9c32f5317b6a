// strata bench composite-ranks: sort-last compositing across ranks, per strategy, on synthetic rank
// layers: time per frame (rank 0's wall time, which ends with the gather) and bytes sent (all ranks).
// In-process ranks on threads by default; with --mpi, one rank per MPI process (mpirun -np R).
#include <chrono>
#include <cstring>
#include <iomanip>
#include <iostream>
#include <thread>

#include "commands.hpp"
#include <strata/composite/counting_communicator.hpp>
#include <strata/composite/in_process_communicator.hpp>
#include <strata/mpi/mpi_communicator.hpp>
#include "render_report.hpp"
#include <strata/composite/strategies/strategy.hpp>
#include <strata/composite/synthetic_layer.hpp>

namespace strata::app {
namespace {

struct RanksBenchOptions {
  std::vector<int> sizes = {1024, 2048};
  std::vector<int> ranks = {2, 4, 8};
  int repetitions = 5;
  int radix_k = 4;
  bool mpi = false;
};

struct Measured {
  double ms = 0.0;     // median over repetitions, rank 0
  double bytes = 0.0;  // per frame, summed over ranks
};

double run_once(const CompositeStrategy& strategy, CountingCommunicator& counted, const PartialImage& layer,
                const CompositeOrder& order, int size) {
  auto start = std::chrono::steady_clock::now();
  strategy(counted, {layer}, order, size, size);
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

Measured in_process(const CompositeStrategy& strategy, int ranks, int size, int repetitions) {
  std::vector<PartialImage> layers;
  for (int r = 0; r < ranks; ++r) layers.push_back(synthetic_layer(r, ranks, size));
  const CompositeOrder order = identity_order(ranks);
  InProcessHub hub(ranks);
  std::vector<double> ms;
  std::vector<uint64_t> bytes(static_cast<std::size_t>(ranks));
  for (int i = 0; i <= repetitions; ++i) {  // the first run warms the caches and is not counted
    std::vector<std::jthread> threads;
    double rank0 = 0.0;
    for (int r = 0; r < ranks; ++r)
      threads.emplace_back([&, r] {
        CountingCommunicator counted(hub.rank(r));
        double t = run_once(strategy, counted, layers[std::size_t(r)], order, size);
        if (r == 0) rank0 = t;
        bytes[std::size_t(r)] = counted.bytes_sent();
      });
    threads.clear();
    if (i > 0) ms.push_back(rank0);
  }
  double total = 0.0;
  for (uint64_t b : bytes) total += double(b);
  return {median(ms), total};
}

Measured over_mpi(const CompositeStrategy& strategy, MpiCommunicator& mpi, int size, int repetitions) {
  const PartialImage layer = synthetic_layer(mpi.rank(), mpi.size(), size);
  const CompositeOrder order = identity_order(mpi.size());
  CountingCommunicator counted(mpi);
  std::vector<double> ms;
  for (int i = 0; i <= repetitions; ++i) {
    mpi.barrier();
    counted.reset();
    double t = run_once(strategy, counted, layer, order, size);
    if (i > 0) ms.push_back(t);
  }
  double total = double(counted.bytes_sent());
  if (mpi.rank() != 0) {
    std::vector<std::byte> message(sizeof(double));
    std::memcpy(message.data(), &total, sizeof(double));
    mpi.send(0, std::move(message));
  } else {
    for (int r = 1; r < mpi.size(); ++r) {
      double b = 0.0;
      std::vector<std::byte> message = mpi.receive(r);
      std::memcpy(&b, message.data(), std::min(message.size(), sizeof(double)));
      total += b;
    }
  }
  return {median(ms), total};
}

void print_row(int ranks, int size, StrategyKind kind, int k, const Measured& m) {
  std::cout << "R=" << ranks << " " << size << "x" << size << " " << std::setw(11) << to_string(kind)
            << (kind == StrategyKind::radix_k ? " (k=" + std::to_string(k) + ")" : std::string(6, ' ')) << ": "
            << std::setw(8) << m.ms << " ms/frame, " << std::setw(8) << m.bytes / 1e6 << " MB sent\n";
}

const StrategyKind kKinds[] = {StrategyKind::direct, StrategyKind::binary_swap, StrategyKind::radix_k,
                               StrategyKind::tree};

int run_threads(const RanksBenchOptions& o) {
  std::cout << std::fixed << std::setprecision(3) << "in-process ranks on threads, " << std::thread::hardware_concurrency()
            << " cores; synthetic layers (60% rects, elliptic active region), median of " << o.repetitions << "\n";
  for (int size : o.sizes)
    for (int ranks : o.ranks)
      for (StrategyKind kind : kKinds)
        print_row(ranks, size, kind, o.radix_k, in_process(make_strategy(kind, o.radix_k), ranks, size, o.repetitions));
  return 0;
}

int run_mpi(const RanksBenchOptions& o) {
  MpiSession session(nullptr, nullptr);
  MpiCommunicator mpi;
  if (mpi.rank() == 0)
    std::cout << std::fixed << std::setprecision(3) << "MPI ranks: " << mpi.size() << ", median of " << o.repetitions
              << "\n";
  for (int size : o.sizes)
    for (StrategyKind kind : kKinds) {
      Measured m = over_mpi(make_strategy(kind, o.radix_k), mpi, size, o.repetitions);
      if (mpi.rank() == 0) print_row(mpi.size(), size, kind, o.radix_k, m);
    }
  return 0;
}

}  // namespace

// Registered by add_bench_command (bench_command.cpp) as `bench composite-ranks`.
Command add_bench_composite_ranks(CLI::App& bench) {
  auto options = std::make_shared<RanksBenchOptions>();
  CLI::App* sub = bench.add_subcommand(
      "composite-ranks", "Sort-last strategies across ranks (threads, or MPI with --mpi): ms per frame, bytes sent");
  sub->add_option("--sizes", options->sizes, "Square image sizes")->check(CLI::Range(1, 8192));
  sub->add_option("--ranks", options->ranks, "In-process rank counts (with --mpi: mpirun's -np)")
      ->check(CLI::Range(1, 256));
  sub->add_option("--repetitions", options->repetitions, "Timed runs per case")->check(CLI::Range(1, 1000));
  sub->add_option("--radix-k", options->radix_k, "k of radix-k")->check(CLI::Range(2, 1024));
  sub->add_flag("--mpi", options->mpi, "One rank per MPI process (run under mpirun)");
  return {sub, [options] { return options->mpi ? run_mpi(*options) : run_threads(*options); }};
}

}  // namespace strata::app
