#include "strata/composite/strategy_selector.hpp"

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
  Image out;
  composite(communicator, std::move(local), order, width, height, out);
  return out;
}

void StrategySelector::composite(Communicator& communicator, std::vector<PartialImage> local,
                                 const CompositeOrder& order, int width, int height, Image& out) {
  if (!kind_) return trial(communicator, local, order, width, height, out);
  make_reusing_strategy(*kind_, radix_k_)(communicator, std::move(local), order, width, height, buffers_, out);
}

void StrategySelector::trial(Communicator& communicator, const std::vector<PartialImage>& local,
                             const CompositeOrder& order, int width, int height, Image& out) {
  const StrategyKind kinds[] = {StrategyKind::direct, StrategyKind::binary_swap, StrategyKind::radix_k,
                                StrategyKind::tree};
  std::vector<Image> images;
  std::vector<double> ms;
  for (StrategyKind kind : kinds) {
    // The first run warms the transport (MPI connects lazily), the caches and the buffers, as
    // later frames find them; the second is timed.
    const ReusingStrategy strategy = make_reusing_strategy(kind, radix_k_);
    images.emplace_back();
    strategy(communicator, local, order, width, height, buffers_, images.back());
    auto start = std::chrono::steady_clock::now();
    strategy(communicator, local, order, width, height, buffers_, images.back());
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
  }
  // Rank 0 finishes last (it gathers the image), so its clock sees the whole exchange; it decides.
  std::size_t best = 0;
  if (communicator.rank() == 0) {
    for (std::size_t i = 1; i < ms.size(); ++i)
      if (ms[i] < ms[best]) best = i;
    for (int r = 1; r < communicator.size(); ++r) communicator.send(r, {std::byte(best)});
    char text[200];
    std::snprintf(text, sizeof(text),
                  "auto compositing: direct %.3f ms, binary-swap %.3f ms, radix-k (k=%d) %.3f ms, tree %.3f ms; keeping %s",
                  ms[0], ms[1], radix_k_, ms[2], ms[3], to_string(kinds[best]).c_str());
    decision_ = text;
  } else {
    std::vector<std::byte> message = communicator.receive(0);
    if (message.size() != 1 || std::size_t(message[0]) >= ms.size())
      throw std::runtime_error("auto compositing: a malformed choice from rank 0");
    best = std::size_t(message[0]);
  }
  kind_ = kinds[best];
  out = std::move(images[best]);
}

}  // namespace strata
