// Sort-last strategies (direct send, binary swap, radix-k) over InProcessHub ranks on threads, no
// mpirun: every strategy, rank count and image shape must give the single-process composite.
#include <gtest/gtest.h>

#include "random_partials.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <numeric>
#include <random>
#include <stdexcept>
#include <thread>

#include <strata/composite/composite.hpp>
#include <strata/composite/counting_communicator.hpp>
#include <strata/core/image_difference.hpp>
#include <strata/composite/in_process_communicator.hpp>
#include <strata/composite/run_length_codec.hpp>
#include <strata/composite/strategies/strategy.hpp>

namespace strata {
namespace {

// Transparent holes in 30% of the pixels, so the run-length code has runs to skip.
PartialImage random_partial(int brick, Rect rect, std::mt19937& rng) {
  return testing::random_partial(brick, rect, rng, 0.3f);
}

Rect random_rect(int width, int height, std::mt19937& rng) {
  auto pick = [&](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); };
  if (pick(0, 3) == 0) return Rect{0, 0, width, height};
  int x = pick(0, width - 1), y = pick(0, height - 1);
  return Rect{x, y, pick(1, width - x), pick(1, height - y)};
}

struct Case {
  int ranks, bricks_per_rank, width, height;
  std::vector<int> ranks_without_data = {};
};

struct RankSetup {
  std::vector<std::vector<PartialImage>> local;  // per rank
  CompositeOrder order;
  Image expected;
};

// Bricks r * K .. r * K + K - 1 on rank r; the order shuffles the rank blocks and the bricks within
// each block (what any kd order of subtrees looks like). Ranks without data have inactive, empty bricks.
RankSetup make_setup(const Case& c, unsigned seed) {
  std::mt19937 rng(seed);
  const int bricks = c.ranks * c.bricks_per_rank;
  RankSetup s;
  s.local.resize(std::size_t(c.ranks));
  s.order.brick_active.assign(std::size_t(bricks), true);
  std::vector<PartialImage> all;
  for (int b = 0; b < bricks; ++b) {
    const int rank = b / c.bricks_per_rank;
    s.order.brick_rank.push_back(rank);
    const bool without = std::count(c.ranks_without_data.begin(), c.ranks_without_data.end(), rank) > 0;
    PartialImage p = without ? PartialImage{b, Rect{}, {}} : random_partial(b, random_rect(c.width, c.height, rng), rng);
    if (without) s.order.brick_active[std::size_t(b)] = false;
    all.push_back(p);
    s.local[std::size_t(rank)].push_back(std::move(p));
  }
  std::vector<int> blocks(std::size_t(c.ranks));
  std::iota(blocks.begin(), blocks.end(), 0);
  std::shuffle(blocks.begin(), blocks.end(), rng);
  for (int r : blocks) {
    std::vector<int> block;
    for (int k = 0; k < c.bricks_per_rank; ++k) block.push_back(r * c.bricks_per_rank + k);
    std::shuffle(block.begin(), block.end(), rng);
    s.order.front_to_back_bricks.insert(s.order.front_to_back_bricks.end(), block.begin(), block.end());
  }
  std::vector<const PartialImage*> ordered;
  for (int b : s.order.front_to_back_bricks) ordered.push_back(&all[std::size_t(b)]);
  s.expected = composite_front_to_back(ordered, c.width, c.height, 1);
  return s;
}

struct Run {
  std::vector<Image> images;    // per rank
  std::vector<uint64_t> bytes;  // sent, per rank
};

// Every rank on its own thread; the first exception is rethrown here.
Run run_ranks(const CompositeStrategy& strategy, const RankSetup& s, int width, int height) {
  const int ranks = int(s.local.size());
  InProcessHub hub(ranks);
  Run run{std::vector<Image>(std::size_t(ranks)), std::vector<uint64_t>(std::size_t(ranks))};
  std::vector<std::exception_ptr> errors(static_cast<std::size_t>(ranks));
  {
    std::vector<std::jthread> threads;
    for (int r = 0; r < ranks; ++r)
      threads.emplace_back([&, r] {
        try {
          CountingCommunicator counted(hub.rank(r));
          run.images[std::size_t(r)] = strategy(counted, s.local[std::size_t(r)], s.order, width, height);
          run.bytes[std::size_t(r)] = counted.bytes_sent();
        } catch (...) {
          errors[std::size_t(r)] = std::current_exception();
        }
      });
  }
  for (auto& e : errors)
    if (e) std::rethrow_exception(e);
  return run;
}

struct Named {
  const char* name;
  CompositeStrategy strategy;
};

std::vector<Named> every_strategy() {
  return {{"direct", make_strategy(StrategyKind::direct)},
          {"binary-swap", make_strategy(StrategyKind::binary_swap)},
          {"radix-k 2", make_strategy(StrategyKind::radix_k, 2)},
          {"radix-k 3", make_strategy(StrategyKind::radix_k, 3)},
          {"radix-k 4", make_strategy(StrategyKind::radix_k, 4)},
          {"radix-k 8", make_strategy(StrategyKind::radix_k, 8)},
          {"tree", make_strategy(StrategyKind::tree)}};
}

void expect_matches(const Case& c, unsigned seed) {
  const RankSetup s = make_setup(c, seed);
  for (const Named& n : every_strategy()) {
    SCOPED_TRACE(std::string(n.name) + ", " + std::to_string(c.ranks) + " ranks, " + std::to_string(c.width) + "x" +
                 std::to_string(c.height));
    Run run = run_ranks(n.strategy, s, c.width, c.height);
    ASSERT_EQ(run.images[0].width, c.width);
    ASSERT_EQ(run.images[0].height, c.height);
    EXPECT_LE(image_difference(run.images[0], s.expected).max_abs, 1e-5);
    for (std::size_t r = 1; r < run.images.size(); ++r) EXPECT_TRUE(run.images[r].pixels.empty());
    for (int r : c.ranks_without_data) EXPECT_EQ(run.bytes[std::size_t(r)], 0u) << "rank " << r << " took part";
  }
}

TEST(Strategies, EveryRankCountEqualsTheSingleProcessComposite) {
  for (int ranks : {1, 2, 3, 4, 5, 8}) expect_matches({ranks, 2, 61, 47}, unsigned(ranks));
}

TEST(Strategies, OneBrickPerRank) {
  for (int ranks : {2, 3, 5, 8}) expect_matches({ranks, 1, 40, 40}, unsigned(100 + ranks));
}

TEST(Strategies, OddImageSizes) {
  for (auto [w, h] : {std::pair{1, 1}, {17, 5}, {1023, 1}, {1, 9}})
    for (int ranks : {2, 3, 5, 8}) expect_matches({ranks, 2, w, h}, unsigned(w * 31 + h + ranks));
}

TEST(Strategies, RanksWithoutData) {
  expect_matches({5, 2, 33, 21, {0, 3}}, 7u);     // rank 0 shows nothing but still gets the image
  expect_matches({8, 1, 33, 21, {1, 2, 6}}, 8u);  // 5 active ranks: binary swap folds
  expect_matches({4, 2, 16, 16, {0, 1, 2, 3}}, 9u);  // nothing at all: a transparent image
}

TEST(Strategies, ARankWhoseBricksAreNotConsecutiveIsRejected) {
  RankSetup s = make_setup({3, 2, 8, 8}, 3u);
  s.order.front_to_back_bricks = {0, 2, 1, 3, 4, 5};  // rank 0's bricks 0 and 1 are split by rank 1's
  for (const Named& n : every_strategy()) EXPECT_THROW(run_ranks(n.strategy, s, 8, 8), std::invalid_argument);
}

TEST(Strategies, PixelsForAnInactiveBrickAreRejected) {
  RankSetup s = make_setup({2, 1, 8, 8}, 4u);
  s.order.brick_active[1] = false;  // rank 1 still holds pixels for it
  EXPECT_THROW(run_ranks(make_strategy(StrategyKind::direct), s, 8, 8), std::invalid_argument);
}

TEST(Strategies, UnknownNamesAndBadRadixAreRejected) {
  EXPECT_EQ(parse_strategy("binary-swap"), StrategyKind::binary_swap);
  EXPECT_EQ(parse_strategy("tree"), StrategyKind::tree);
  EXPECT_THROW(parse_strategy("sequential"), std::invalid_argument);
  EXPECT_THROW(make_strategy(StrategyKind::radix_k, 1), std::invalid_argument);
}

TEST(RunLengthCodec, OnlyActivePixelsTravelAndComeBackExactly) {
  std::mt19937 rng(5);
  PartialImage layer = random_partial(0, Rect{3, 2, 20, 10}, rng);
  for (int i = 0; i < 150; ++i) layer.pixels[std::size_t(i)] = glm::vec4(0.0f);  // a long empty run
  std::size_t active = 0;
  for (const glm::vec4& p : layer.pixels) active += p != glm::vec4(0.0f);
  const Rect piece{5, 0, 10, 12};  // cuts the layer's rect
  std::vector<std::byte> message = encode_runs(layer, piece);
  EXPECT_LT(message.size(), 200 * sizeof(glm::vec4));
  RunView view(message);
  EXPECT_EQ(view.rect(), (Rect{5, 2, 10, 10}));
  Image image(30, 14);
  paste(image, view);
  std::size_t pasted = 0;
  for (int y = 0; y < 14; ++y)
    for (int x = 0; x < 30; ++x) {
      const bool inside = x >= 5 && x < 15 && y >= 2 && y < 12;
      const glm::vec4 want = inside ? layer.at(x, y) : glm::vec4(0.0f);
      ASSERT_EQ(image.at(x, y), want) << x << "," << y;
      pasted += inside && want != glm::vec4(0.0f);
    }
  EXPECT_LT(pasted, active);
}

TEST(RunLengthCodec, MalformedMessagesAreRejected) {
  std::mt19937 rng(6);
  std::vector<std::byte> message = encode_runs(random_partial(0, Rect{0, 0, 4, 4}, rng), Rect{0, 0, 4, 4});
  std::vector<std::byte> cut(message.begin(), message.end() - 4);
  EXPECT_THROW(RunView{cut}, std::runtime_error);
  std::vector<std::byte> wrong = message;
  wrong[0] = std::byte{0};
  EXPECT_THROW(RunView{wrong}, std::runtime_error);
}

TEST(InProcessHub, MessagesBetweenAPairArriveInOrder) {
  InProcessHub hub(3);
  std::jthread sender([&] {
    for (int i = 0; i < 100; ++i) hub.rank(1).send(2, std::vector<std::byte>(std::size_t(i), std::byte(i)));
  });
  hub.rank(0).send(2, {std::byte{42}});
  for (int i = 0; i < 100; ++i) {
    std::vector<std::byte> message = hub.rank(2).receive(1);
    ASSERT_EQ(message.size(), std::size_t(i));
    if (i > 0) {
      EXPECT_EQ(message.front(), std::byte(i));
    }
  }
  EXPECT_EQ(hub.rank(2).receive(0), std::vector<std::byte>{std::byte{42}});
  EXPECT_EQ(hub.rank(2).rank(), 2);
  EXPECT_EQ(hub.rank(2).size(), 3);
  EXPECT_THROW(hub.rank(3), std::out_of_range);
  EXPECT_THROW(InProcessHub(0), std::invalid_argument);
}

}  // namespace
}  // namespace strata

namespace strata {
namespace {

// The counting wrapper hands collectives to the transport it wraps (MPI's own, under mpirun), and
// counts only the point-to-point bytes of the compositing exchange.
TEST(CountingCommunicator, ForwardsCollectivesUncounted) {
  constexpr int ranks = 3;
  InProcessHub hub(ranks);
  std::vector<std::vector<int>> minima(ranks);
  std::vector<std::vector<std::byte>> broadcasts(ranks);
  std::vector<uint64_t> bytes(ranks);
  {
    std::vector<std::jthread> threads;
    for (int r = 0; r < ranks; ++r)
      threads.emplace_back([&, r] {
        CountingCommunicator counted(hub.rank(r));
        std::vector<int> values{10 - r, r};
        counted.all_reduce_min(values);
        minima[std::size_t(r)] = values;
        broadcasts[std::size_t(r)] = counted.broadcast(std::vector<std::byte>(std::size_t(r + 1), std::byte(r)));
        bytes[std::size_t(r)] = counted.bytes_sent();
      });
  }
  for (int r = 0; r < ranks; ++r) {
    EXPECT_EQ(minima[std::size_t(r)], (std::vector<int>{8, 0})) << "rank " << r;
    EXPECT_EQ(broadcasts[std::size_t(r)], std::vector<std::byte>(1, std::byte(0))) << "rank " << r;
    EXPECT_EQ(bytes[std::size_t(r)], 0u) << "rank " << r;
  }
}

}  // namespace
}  // namespace strata
