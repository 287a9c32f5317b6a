#pragma once
// `--composite direct|binary-swap|radix-k|tree|auto`: one strategy throughout, or, for auto, the
// compositing model's choice for the rank count and image size (model/composite_model.hpp), made on
// the first frame. Every rank evaluates the model on the same inputs, so all choose alike without a
// message. Only when the model's two best strategies are within `margin` of each other are those two
// timed on the first frame's partials (the same input, so the same image up to rounding), the faster
// on rank 0 kept for the rest of the run and announced to every rank (a rank's own timing may differ:
// the choice must not). Called by every rank, from the thread that owns the Communicator.
#include <optional>
#include <string>
#include <vector>

#include "strata/composite/model/composite_model.hpp"
#include "strata/composite/strategies/strategy.hpp"

namespace strata {

// What auto gives the model, and how close its two best may be before it measures. The margin is
// the model's error between strategies here (docs/compositing-model.md, "Choosing"): a predicted lead
// smaller than that is as likely to be the model's error as a real one.
struct AutoModel {
  model::PixelCosts costs;
  model::Network network;
  model::Coverage coverage;
  double margin = 0.3;
};
// The development machine's costs, 100 Gb/s InfiniBand and ml256's coverage (model/parameters.hpp).
AutoModel default_auto_model();

struct StrategyChoice {
  std::optional<StrategyKind> fixed;  // nothing: auto
  int radix_k = 4;
  AutoModel model = default_auto_model();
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
  // For auto, after the first call: the one kept and why, as "model: ..." (the model's times for
  // the two best) or "measured: ..." (the model's two, then their times on rank 0).
  const std::string& decision() const { return decision_; }

 private:
  // The model's candidates, best first: one when its lead is beyond the margin, else the two best.
  std::vector<model::Prediction> candidates(int ranks, int width, int height);
  void trial(Communicator& communicator, const std::vector<PartialImage>& local, const CompositeOrder& order,
             int width, int height, const std::vector<model::Prediction>& candidates, Image& out);

  int radix_k_;
  AutoModel model_;
  std::optional<StrategyKind> kind_;
  std::string decision_;
  CompositeBuffers buffers_;  // kept between frames: see CompositeBuffers
};

}  // namespace strata
