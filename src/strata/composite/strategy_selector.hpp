#pragma once
// `--composite direct|binary-swap|radix-k|tree|auto`: one strategy throughout, or, for auto, every
// strategy timed on the first frame's partials (the same input, so the same image up to rounding),
// the fastest on rank 0 kept for the rest of the run and announced to every rank (a rank's own
// timing may differ: the choice must not). Called by every rank, from the thread that owns the
// Communicator.
#include <optional>
#include <string>
#include <vector>

#include "strata/composite/strategies/strategy.hpp"

namespace strata {

struct StrategyChoice {
  std::optional<StrategyKind> fixed;  // nothing: auto
  int radix_k = 4;
};

// "auto" or a strategy name; throws std::invalid_argument.
StrategyChoice parse_strategy_choice(const std::string& name, int radix_k);

class StrategySelector {
 public:
  explicit StrategySelector(StrategyChoice choice);
  Image composite(Communicator& communicator, std::vector<PartialImage> local, const CompositeOrder& order, int width,
                  int height);
  // The same into `out` (rank 0; resized if its size differs): an image reused frame after frame
  // costs no page faults, which for 2048^2 were a large part of the compositing time.
  void composite(Communicator& communicator, std::vector<PartialImage> local, const CompositeOrder& order, int width,
                 int height, Image& out);
  // The strategy in use once chosen (after the first call for auto).
  std::optional<StrategyKind> kind() const { return kind_; }
  // For auto, after the first call: each strategy's time on rank 0 and the one kept.
  const std::string& decision() const { return decision_; }

 private:
  void trial(Communicator& communicator, const std::vector<PartialImage>& local, const CompositeOrder& order,
             int width, int height, Image& out);

  int radix_k_;
  std::optional<StrategyKind> kind_;
  std::string decision_;
  CompositeBuffers buffers_;  // kept between frames: see CompositeBuffers
};

}  // namespace strata
