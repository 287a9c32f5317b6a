// The compositing model (src/strata/composite/model/): closed forms it must reproduce, the bytes the
// real strategies send, monotony in the network, its calibration points, and `--composite auto`
// taking its choice when the choice is clear.
#include <gtest/gtest.h>

#include <cmath>
#include <exception>
#include <thread>

#include <strata/composite/composite.hpp>
#include <strata/composite/counting_communicator.hpp>
#include <strata/composite/in_process_communicator.hpp>
#include <strata/composite/model/active_fractions.hpp>
#include <strata/composite/model/calibration.hpp>
#include <strata/composite/model/composite_model.hpp>
#include <strata/composite/model/parameters.hpp>
#include <strata/composite/strategy_selector.hpp>
#include <strata/composite/synthetic_layer.hpp>
#include <strata/core/image_difference.hpp>

namespace strata {
namespace {

const StrategyKind kKinds[] = {StrategyKind::direct, StrategyKind::binary_swap, StrategyKind::radix_k,
                               StrategyKind::tree};

double round_bytes(const model::Prediction& p) {
  double bytes = 0.0;
  for (const model::Phase& phase : p.phases)
    if (phase.name.rfind("round", 0) == 0) bytes += phase.bytes_sent;
  return bytes;
}

TEST(CompositeModel, BinarySwapSendsTheImageTimesOneMinusOneOverR) {
  // Every pixel active, so nothing compresses: each message is its piece's pixels, a 24-byte header
  // and one pair of runs. 2^n ranks fold nothing.
  const double pixels = 1024.0 * 1024.0;
  for (int ranks = 2; ranks <= 1024; ranks *= 2) {
    const model::Scenario s{ranks, 1024, 1024, 4, false};
    const model::Prediction p = model::predict(StrategyKind::binary_swap, s, model::development_machine_costs(),
                                               model::infiniband_100g(), model::full_coverage());
    const double expected = 16.0 * pixels * (1.0 - 1.0 / ranks) + 32.0 * std::log2(ranks);
    EXPECT_NEAR(round_bytes(p), expected, 1e-9 * expected) << ranks << " ranks";
  }
}

TEST(CompositeModel, DirectSendPostsRMinusOneMessagesPerRankThenTheGather) {
  for (int ranks : {2, 3, 7, 64, 1000, 4096}) {
    const model::Scenario s{ranks, 2048, 2048, 4, false};
    const model::Prediction p = model::predict(StrategyKind::direct, s, model::development_machine_costs(),
                                               model::ethernet_10g(), model::ml256_coverage());
    ASSERT_EQ(p.phases.size(), 2u);
    EXPECT_EQ(p.phases[0].messages, ranks - 1);
    // R (R - 1) in the round, R - 1 pieces to rank 0.
    EXPECT_NEAR(p.messages_per_rank, double(ranks) * (ranks - 1) / ranks + double(ranks - 1) / ranks, 1e-9);
  }
}

TEST(CompositeModel, TimeGrowsWithLatencyAndFallsWithBandwidth) {
  const model::PixelCosts costs = model::development_machine_costs();
  for (StrategyKind kind : kKinds)
    for (int ranks : {3, 64, 1000, 4096}) {
      const model::Scenario s{ranks, 4096, 4096, 4, false};
      model::Network slow = model::infiniband_100g(), base = slow;
      const double t = model::predict(kind, s, costs, base, model::ml256_coverage()).seconds;
      slow.latency_s *= 2.0;
      EXPECT_GT(model::predict(kind, s, costs, slow, model::ml256_coverage()).seconds, t) << to_string(kind) << ranks;
      slow = base;
      slow.link_bytes_per_s /= 2.0;
      slow.injection_bytes_per_s /= 2.0;
      EXPECT_GT(model::predict(kind, s, costs, slow, model::ml256_coverage()).seconds, t) << to_string(kind) << ranks;
    }
}

// Every pixel active, alpha in (0, 1): the codec sends every pixel of every piece.
PartialImage full_layer(int rank, int size) {
  PartialImage p{rank, Rect{0, 0, size, size}, std::vector<glm::vec4>(std::size_t(size) * std::size_t(size))};
  for (std::size_t i = 0; i < p.pixels.size(); ++i) {
    const float a = 0.1f + 0.8f * float((i * 7 + std::size_t(rank) * 13) % 101) / 101.0f;
    p.pixels[i] = {0.5f * a, 0.25f * a, 0.75f * a, a};
  }
  return p;
}

// A small footprint, as a brick's at many ranks: a rank-dependent 24x24 square, an active disc in it.
PartialImage small_footprint(int rank, int size) {
  const int side = 24, x = (rank * 37) % (size - side), y = (rank * 61) % (size - side);
  PartialImage p{rank, Rect{x, y, side, side}, std::vector<glm::vec4>(std::size_t(side * side), glm::vec4(0.0f))};
  for (int j = 0; j < side; ++j)
    for (int i = 0; i < side; ++i)
      if ((i - 11.5) * (i - 11.5) + (j - 11.5) * (j - 11.5) <= 144.0)
        p.pixels[std::size_t(j * side + i)] = {0.2f, 0.1f, 0.3f, 0.5f};
  return p;
}

// The bytes every rank sent, summed, for one strategy on in-process ranks.
uint64_t measured_bytes(StrategyKind kind, int ranks, int size, PartialImage (*layer)(int, int)) {
  InProcessHub hub(ranks);
  const CompositeOrder order = identity_order(ranks);
  const CompositeStrategy strategy = make_strategy(kind, 4);
  std::vector<uint64_t> bytes(static_cast<std::size_t>(ranks), 0);
  std::vector<std::exception_ptr> errors(static_cast<std::size_t>(ranks));
  {
    std::vector<std::jthread> threads;
    for (int r = 0; r < ranks; ++r)
      threads.emplace_back([&, r] {
        try {
          CountingCommunicator counted(hub.rank(r));
          strategy(counted, {layer(r, size)}, order, size, size);
          bytes[std::size_t(r)] = counted.bytes_sent();
        } catch (...) {
          errors[std::size_t(r)] = std::current_exception();
        }
      });
  }
  for (auto& e : errors)
    if (e) std::rethrow_exception(e);
  uint64_t total = 0;
  for (uint64_t b : bytes) total += b;
  return total;
}

TEST(CompositeModel, BytesAreWhatTheStrategiesSendOnFullLayers) {
  for (int ranks : {2, 3, 4, 5, 8})
    for (StrategyKind kind : kKinds) {
      const model::Scenario s{ranks, 64, 64, 4, true};
      const model::Prediction p = model::predict(kind, s, model::development_machine_costs(), model::infiniband_100g(),
                                                 model::full_coverage());
      // The model splits pieces evenly; split() cuts whole columns, so with 3 or 5 ranks rank 0 keeps
      // a piece a column narrower than 64 / R and the gather carries that column more.
      const double tolerance = (ranks & (ranks - 1)) == 0 ? 1e-6 : 16.0 * 64.0;
      EXPECT_NEAR(p.bytes_sent_per_rank * ranks, double(measured_bytes(kind, ranks, 64, full_layer)), tolerance)
          << to_string(kind) << ", " << ranks << " ranks";
    }
}

TEST(CompositeModel, DirectSendToManyRanksCarriesRunsOnlyWhereAPieceMeetsTheFootprint) {
  // 64 ranks, 256^2: most of a rank's 63 pieces (4 columns wide) miss its 24-pixel footprint and
  // carry a 24-byte header alone; the model's bytes must see that (it once charged every piece runs).
  constexpr int ranks = 64, size = 256;
  std::vector<PartialImage> layers;
  std::vector<const PartialImage*> order;
  for (int r = 0; r < ranks; ++r) layers.push_back(small_footprint(r, size));
  for (const PartialImage& p : layers) order.push_back(&p);
  const model::Coverage coverage = model::measure_coverage(order, size, size, "footprints", true);
  const model::Scenario s{ranks, size, size, 4, true};
  const model::Prediction p = model::predict(StrategyKind::direct, s, model::development_machine_costs(),
                                             model::infiniband_100g(), coverage);
  const double measured = double(measured_bytes(StrategyKind::direct, ranks, size, small_footprint)) / ranks;
  // The even spread still puts a fifth too many bytes here (16.1 against 13.0 kB); charging every
  // piece runs, as the model once did, put twice as many (27.3 kB).
  EXPECT_NEAR(p.bytes_sent_per_rank, measured, 0.3 * measured);
}

TEST(CompositeModel, ReproducesTheCalibrationPointsItWasFittedTo) {
  const std::vector<model::TimedOperation> points = {{"scan", 1e6, 7e-3}, {"encode", 1e6, 9e-3},
                                                     {"decode", 1e6, 1e-6}, {"blend runs", 1e6, 3e-3},
                                                     {"blend dense", 1e6, 2.5e-3}, {"paste", 1e6, 2e-3}};
  const model::PixelCosts costs = model::fit_pixel_costs(points);
  for (const model::TimedOperation& op : points)
    EXPECT_NEAR(model::predicted_seconds(costs, op), op.seconds, 1e-12) << op.name;
  // One rank only pastes its layer into the image: the "paste" point, a 1000x1000 image.
  const model::Scenario one{1, 1000, 1000, 4, true};
  EXPECT_NEAR(model::predict(StrategyKind::direct, one, costs, model::infiniband_100g(), model::full_coverage()).seconds,
              2e-3, 1e-12);
  // The timing itself gives a cost for each operation.
  const model::PixelCosts here = model::fit_pixel_costs(model::time_operations(64, 3));
  EXPECT_GT(here.blend_dense, 0.0);
  EXPECT_GT(here.encode_scan, 0.0);
  EXPECT_GT(here.copy, 0.0);
}

struct AutoRun {
  std::vector<std::optional<StrategyKind>> kinds;
  std::string decision;  // rank 0's
  Image image;
};

AutoRun run_auto(int ranks, int size, const AutoModel& m) {
  InProcessHub hub(ranks);
  const CompositeOrder order = identity_order(ranks);
  AutoRun run{std::vector<std::optional<StrategyKind>>(static_cast<std::size_t>(ranks)), {}, {}};
  std::vector<std::exception_ptr> errors(static_cast<std::size_t>(ranks));
  {
    std::vector<std::jthread> threads;
    for (int r = 0; r < ranks; ++r)
      threads.emplace_back([&, r] {
        try {
          StrategySelector selector(StrategyChoice{std::nullopt, 4, m});
          Image image = selector.composite(hub.rank(r), {synthetic_layer(r, ranks, size)}, order, size, size);
          run.kinds[std::size_t(r)] = selector.kind();
          if (r == 0) run.decision = selector.decision(), run.image = std::move(image);
        } catch (...) {
          errors[std::size_t(r)] = std::current_exception();
        }
      });
  }
  for (auto& e : errors)
    if (e) std::rethrow_exception(e);
  return run;
}

Image expected_image(int ranks, int size) {
  std::vector<PartialImage> layers;
  std::vector<const PartialImage*> order;
  for (int r = 0; r < ranks; ++r) layers.push_back(synthetic_layer(r, ranks, size));
  for (const PartialImage& p : layers) order.push_back(&p);
  return composite_front_to_back(order, size, size, 1);
}

TEST(CompositeModel, AutoTakesTheModelsChoiceWhenItIsClear) {
  // A 10 ms network: every message costs more than any blend, and tree sends the fewest in a row.
  AutoModel m = default_auto_model();
  m.network.latency_s = 10e-3;
  const model::Scenario s{8, 48, 48, 4, false};
  const std::vector<model::Prediction> ranked = model::rank_strategies(s, m.costs, m.network, m.coverage);
  ASSERT_EQ(ranked[0].kind, StrategyKind::tree);
  ASSERT_GT(ranked[1].seconds, ranked[0].seconds * (1.0 + m.margin));
  const AutoRun run = run_auto(8, 48, m);
  for (const auto& kind : run.kinds) EXPECT_EQ(kind, StrategyKind::tree);
  EXPECT_NE(run.decision.find("tree by the model"), std::string::npos) << run.decision;
  EXPECT_LE(image_difference(run.image, expected_image(8, 48)).max_abs, 1e-5);
}

TEST(CompositeModel, AutoMeasuresTheTwoBestWhenTheModelIsUnsure) {
  AutoModel m = default_auto_model();
  m.margin = 100.0;  // no lead is clear
  const model::Scenario s{5, 48, 48, 4, false};
  const std::vector<model::Prediction> ranked = model::rank_strategies(s, m.costs, m.network, m.coverage);
  const AutoRun run = run_auto(5, 48, m);
  ASSERT_TRUE(run.kinds[0].has_value());
  for (const auto& kind : run.kinds) EXPECT_EQ(kind, run.kinds[0]);
  EXPECT_NE(run.decision.find("auto compositing: " + to_string(*run.kinds[0]) + " by measurement: the model is unsure"),
            std::string::npos)
      << run.decision;
  EXPECT_NE(run.decision.find("measured " + to_string(ranked[0].kind)), std::string::npos) << run.decision;
  EXPECT_LE(image_difference(run.image, expected_image(5, 48)).max_abs, 1e-5);
}

}  // namespace
}  // namespace strata
