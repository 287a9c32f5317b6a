// strata bench composite-model --check: the model beside compositing measured here, on the
// synthetic layers of `bench composite-ranks` (synthetic_layer.hpp), R ranks on threads sharing this
// machine's cores. The model is given this machine's network (messages moved between threads) and the
// synthetic layers' own coverage, measured per R, so what differs is the model's reading of the work.
// The last column is the model for the same ranks as Open MPI processes, to set beside
// `mpirun -np R strata bench composite-ranks --mpi`.
#include <chrono>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <string>
#include <thread>
#include <vector>

#include "commands.hpp"
#include "render_report.hpp"
#include <strata/composite/counting_communicator.hpp>
#include <strata/composite/in_process_communicator.hpp>
#include <strata/composite/model/active_fractions.hpp>
#include <strata/composite/model/parameters.hpp>
#include <strata/composite/synthetic_layer.hpp>

namespace strata::app {

namespace {

struct Measured {
  double ms = 0.0;
  double bytes_per_rank = 0.0;
};

// As bench_composite_ranks.cpp: rank 0's wall time, median over repetitions after one warm run, each
// strategy keeping its buffers across runs (make_reusing_strategy), as the renderer does.
Measured measure(StrategyKind kind, int radix_k, const std::vector<PartialImage>& layers, int size, int repetitions) {
  const int ranks = int(layers.size());
  const CompositeOrder order = identity_order(ranks);
  InProcessHub hub(ranks);
  std::vector<CompositeBuffers> buffers(layers.size());
  std::vector<Image> out(layers.size());
  const ReusingStrategy strategy = make_reusing_strategy(kind, radix_k);
  std::vector<double> ms;
  uint64_t bytes = 0;
  for (int i = 0; i <= repetitions; ++i) {
    double rank0 = 0.0;
    std::vector<uint64_t> sent(layers.size());
    {
      std::vector<std::jthread> threads;
      for (int r = 0; r < ranks; ++r)
        threads.emplace_back([&, r] {
          CountingCommunicator counted(hub.rank(r));
          std::vector<PartialImage> local{layers[std::size_t(r)]};  // a renderer moves its partials in
          const auto start = std::chrono::steady_clock::now();
          strategy(counted, std::move(local), order, size, size, buffers[std::size_t(r)], out[std::size_t(r)]);
          if (r == 0) rank0 = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
          sent[std::size_t(r)] = counted.bytes_sent();
        });
    }
    if (i > 0) ms.push_back(rank0);
    bytes = 0;
    for (uint64_t b : sent) bytes += b;
  }
  return {median(ms), double(bytes) / ranks};
}

}  // namespace

int run_model_check(const std::vector<int>& check_ranks, const std::vector<int>& check_sizes, int radix_k,
                         int repetitions, const model::PixelCosts& costs) {
  std::cout << "model against in-process ranks on " << std::thread::hardware_concurrency()
            << " cores, synthetic layers (each 60% rect, elliptic), median of " << repetitions
            << "; model network: in-process threads (cores shared)\n"
            << "   R   size     strategy | measured ms  model ms  model/measured | measured MB/rank  model MB/rank | "
               "model ms, Open MPI shared memory\n";
  const StrategyKind kinds[] = {StrategyKind::direct, StrategyKind::binary_swap, StrategyKind::radix_k,
                                StrategyKind::tree};
  for (int size : check_sizes)
    for (int ranks : check_ranks) {
      std::vector<PartialImage> layers;
      std::vector<const PartialImage*> order;
      for (int r = 0; r < ranks; ++r) layers.push_back(synthetic_layer(r, ranks, size));
      for (const PartialImage& p : layers) order.push_back(&p);
      const model::Coverage coverage =
          model::measure_coverage(order, size, size, "synthetic R=" + std::to_string(ranks), true);
      const model::Network net = model::this_machine(ranks, true);
      const model::Scenario s{ranks, size, size, radix_k, true};
      for (StrategyKind kind : kinds) {
        const Measured m = measure(kind, radix_k, layers, size, repetitions);
        const model::Prediction p = model::predict(kind, s, costs, net, coverage);
        const model::Prediction shm = model::predict(kind, s, costs, model::this_machine(ranks, false), coverage);
        std::cout << std::setw(4) << ranks << " " << std::setw(6) << size << " " << std::setw(12) << to_string(kind)
                  << " | " << std::setw(11) << m.ms << " " << std::setw(9) << p.seconds * 1e3 << " " << std::setw(15)
                  << p.seconds * 1e3 / m.ms << " | " << std::setw(16) << m.bytes_per_rank / 1e6 << " " << std::setw(14)
                  << p.bytes_sent_per_rank / 1e6 << " | " << std::setw(9) << shm.seconds * 1e3 << "\n";
      }
    }
  return 0;
}

}  // namespace strata::app
