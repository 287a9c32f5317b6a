#include "strategy_selector.hpp"

#include <chrono>
#include <cstdio>
#include <limits>
#include <stdexcept>

namespace strata {

StrategyChoice parse_strategy_choice(const std::string& name, int radix_k) {
  if (radix_k < 2) throw std::invalid_argument("--radix-k must be at least 2, not " + std::to_string(radix_k));
  if (name == "auto") return {std::nullopt, radix_k};
  return {parse_strategy(name), radix_k};
}

StrategySelector::StrategySelector(StrategyChoice choice) : radix_k_(choice.radix_k), kind_(choice.fixed) {}

Image StrategySelector::composite(Communicator& communicator, std::vector<PartialImage> local,
                                  const CompositeOrder& order, int width, int height) {
  if (!kind_) return trial(communicator, local, order, width, height);
  return make_strategy(*kind_, radix_k_)(communicator, std::move(local), order, width, height);
}

Image StrategySelector::trial(Communicator& communicator, const std::vector<PartialImage>& local,
                              const CompositeOrder& order, int width, int height) {
  const StrategyKind kinds[] = {StrategyKind::direct, StrategyKind::binary_swap, StrategyKind::radix_k};
  std::vector<Image> images;
  std::vector<double> ms;
  for (StrategyKind kind : kinds) {
    // The first run warms the transport (MPI connects lazily) and the caches; the second is timed.
    make_strategy(kind, radix_k_)(communicator, local, order, width, height);
    auto start = std::chrono::steady_clock::now();
    images.push_back(make_strategy(kind, radix_k_)(communicator, local, order, width, height));
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
  }
  // Rank 0 finishes last (it gathers the image), so its clock sees the whole exchange; it decides.
  std::size_t best = 0;
  if (communicator.rank() == 0) {
    for (std::size_t i = 1; i < ms.size(); ++i)
      if (ms[i] < ms[best]) best = i;
    for (int r = 1; r < communicator.size(); ++r) communicator.send(r, {std::byte(best)});
    char text[160];
    std::snprintf(text, sizeof(text), "auto compositing: direct %.3f ms, binary-swap %.3f ms, radix-k (k=%d) %.3f ms; keeping %s",
                  ms[0], ms[1], radix_k_, ms[2], to_string(kinds[best]).c_str());
    decision_ = text;
  } else {
    std::vector<std::byte> message = communicator.receive(0);
    if (message.size() != 1 || std::size_t(message[0]) >= ms.size())
      throw std::runtime_error("auto compositing: a malformed choice from rank 0");
    best = std::size_t(message[0]);
  }
  kind_ = kinds[best];
  return std::move(images[best]);
}

}  // namespace strata
