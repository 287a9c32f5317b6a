// The selector: strategy names and kinds, and the one function type they all fit.
#include <stdexcept>

#include "strata/composite/strategies/strategy.hpp"

namespace strata {

std::string to_string(StrategyKind kind) {
  switch (kind) {
    case StrategyKind::direct: return "direct";
    case StrategyKind::binary_swap: return "binary-swap";
    case StrategyKind::radix_k: return "radix-k";
    case StrategyKind::tree: return "tree";
  }
  return "?";
}

StrategyKind parse_strategy(const std::string& name) {
  for (StrategyKind kind : {StrategyKind::direct, StrategyKind::binary_swap, StrategyKind::radix_k, StrategyKind::tree})
    if (to_string(kind) == name) return kind;
  throw std::invalid_argument("unknown compositing strategy '" + name + "' (direct, binary-swap, radix-k, tree)");
}

ReusingStrategy make_reusing_strategy(StrategyKind kind, int radix_k) {
  switch (kind) {
    case StrategyKind::direct: return direct_send_strategy;
    case StrategyKind::binary_swap: return binary_swap_strategy;
    case StrategyKind::tree: return tree_strategy;
    case StrategyKind::radix_k:
      if (radix_k < 2) throw std::invalid_argument("radix-k: k must be at least 2, not " + std::to_string(radix_k));
      return [radix_k](Communicator& c, std::vector<PartialImage> local, const CompositeOrder& order, int w, int h,
                       CompositeBuffers& buffers, Image& out) {
        radix_k_strategy(c, std::move(local), order, w, h, radix_k, buffers, out);
      };
  }
  throw std::invalid_argument("make_strategy: bad kind");
}

CompositeStrategy make_strategy(StrategyKind kind, int radix_k) {
  return [strategy = make_reusing_strategy(kind, radix_k)](Communicator& c, std::vector<PartialImage> local,
                                                           const CompositeOrder& order, int w, int h) {
    CompositeBuffers buffers;
    Image out;
    strategy(c, std::move(local), order, w, h, buffers, out);
    return out;
  };
}

}  // namespace strata
