#include "strata/composite/strategy_selector.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "strata/composite/model/parameters.hpp"

namespace strata {

namespace {

// Strategies that run the same exchange (radix-k with k >= R is direct send; on 2 ranks direct send,
// binary swap and radix-k are one swap) predict the same: one candidate, not a close call.
bool same_exchange(const model::Prediction& a, const model::Prediction& b) {
  return std::abs(a.seconds - b.seconds) <= 1e-9 * std::max(a.seconds, b.seconds) &&
         a.bytes_sent_per_rank == b.bytes_sent_per_rank;
}

std::string model_text(const AutoModel& m, const std::vector<model::Prediction>& ranked) {
  char text[256];
  if (ranked.size() < 2) {
    std::snprintf(text, sizeof(text), "%s predicted %.3f ms (%s, %s coverage), no other exchange differs",
                  to_string(ranked[0].kind).c_str(), ranked[0].seconds * 1e3, m.network.name.c_str(),
                  m.coverage.name.c_str());
  } else {
    std::snprintf(text, sizeof(text), "%s predicted %.3f ms, %s %.3f ms (%s, %s coverage)",
                  to_string(ranked[0].kind).c_str(), ranked[0].seconds * 1e3, to_string(ranked[1].kind).c_str(),
                  ranked[1].seconds * 1e3, m.network.name.c_str(), m.coverage.name.c_str());
  }
  return text;
}

}  // namespace

AutoModel default_auto_model() {
  return {model::development_machine_costs(), model::infiniband_100g(), model::ml256_coverage(), 0.3};
}

StrategyChoice parse_strategy_choice(const std::string& name, int radix_k) {
  if (radix_k < 2) throw std::invalid_argument("--radix-k must be at least 2, not " + std::to_string(radix_k));
  if (name == "auto") return {std::nullopt, radix_k};
  return {parse_strategy(name), radix_k};
}

StrategySelector::StrategySelector(StrategyChoice choice)
    : radix_k_(choice.radix_k), model_(std::move(choice.model)), kind_(choice.fixed) {}

Image StrategySelector::composite(Communicator& communicator, std::vector<PartialImage> local,
                                  const CompositeOrder& order, int width, int height) {
  Image out;
  composite(communicator, std::move(local), order, width, height, out);
  return out;
}

void StrategySelector::composite(Communicator& communicator, std::vector<PartialImage> local,
                                 const CompositeOrder& order, int width, int height, Image& out) {
  if (!kind_) {
    const std::vector<model::Prediction> chosen = candidates(communicator.size(), width, height);
    if (chosen.size() > 1) return trial(communicator, local, order, width, height, chosen, out);
    kind_ = chosen[0].kind;
  }
  make_reusing_strategy(*kind_, radix_k_)(communicator, std::move(local), order, width, height, buffers_, out);
}

std::vector<model::Prediction> StrategySelector::candidates(int ranks, int width, int height) {
  const model::Scenario scenario{ranks, width, height, radix_k_, false};
  std::vector<model::Prediction> ranked;
  for (const model::Prediction& p : model::rank_strategies(scenario, model_.costs, model_.network, model_.coverage))
    if (ranked.empty() || !same_exchange(ranked.back(), p)) ranked.push_back(p);
  ranked.resize(std::min<std::size_t>(ranked.size(), 2));
  const std::string text = model_text(model_, ranked);
  if (ranked.size() < 2 || ranked[1].seconds > ranked[0].seconds * (1.0 + model_.margin)) {
    decision_ = "auto compositing: " + to_string(ranked[0].kind) + " by the model: " + text;
    if (ranked.size() > 1) {
      char lead[96];
      std::snprintf(lead, sizeof(lead), ", a lead of %.0f%% beyond the %.0f%% margin",
                    (ranked[1].seconds / ranked[0].seconds - 1.0) * 100.0, model_.margin * 100.0);
      decision_ += lead;
    }
    ranked.resize(1);
  } else {
    char margin[48];
    std::snprintf(margin, sizeof(margin), ", within its %.0f%% margin", model_.margin * 100.0);
    decision_ = "the model is unsure (" + text + margin + ")";
  }
  return ranked;
}

void StrategySelector::trial(Communicator& communicator, const std::vector<PartialImage>& local,
                             const CompositeOrder& order, int width, int height,
                             const std::vector<model::Prediction>& candidates, Image& out) {
  std::vector<Image> images;
  std::vector<double> ms;
  for (const model::Prediction& candidate : candidates) {
    // The first run warms the transport (MPI connects lazily), the caches and the buffers, as
    // later frames find them; the second is timed.
    const ReusingStrategy strategy = make_reusing_strategy(candidate.kind, radix_k_);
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
    std::string measured = "; measured";
    for (std::size_t i = 0; i < ms.size(); ++i) {
      char text[80];
      std::snprintf(text, sizeof(text), "%s %s %.3f ms", i ? "," : "", to_string(candidates[i].kind).c_str(), ms[i]);
      measured += text;
    }
    decision_ = "auto compositing: " + to_string(candidates[best].kind) + " by measurement: " + decision_ + measured;
  } else {
    std::vector<std::byte> message = communicator.receive(0);
    if (message.size() != 1 || std::size_t(message[0]) >= ms.size())
      throw std::runtime_error("auto compositing: a malformed choice from rank 0");
    best = std::size_t(message[0]);
    decision_ = "auto compositing: " + to_string(candidates[best].kind) + " by rank 0's measurement: " + decision_;
  }
  kind_ = candidates[best].kind;
  out = std::move(images[best]);
}

}  // namespace strata
