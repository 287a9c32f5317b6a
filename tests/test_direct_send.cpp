// Direct-send compositing over InProcessHub ranks on threads, and the partial-image wire format.
#include <gtest/gtest.h>

#include "image_difference.hpp"
#include "random_partials.hpp"

#include <cstring>
#include <random>
#include <stdexcept>
#include <thread>

#include "composite.hpp"
#include "direct_send.hpp"
#include "in_process_communicator.hpp"
#include "partial_codec.hpp"

namespace strata {
namespace {

using testing::random_partial;

// A rect inside the image, sometimes empty, sometimes the whole image.
Rect random_rect(int width, int height, std::mt19937& rng) {
  auto pick = [&](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); };
  switch (pick(0, 4)) {
    case 0: return Rect{pick(0, width - 1), pick(0, height - 1), 0, pick(0, 3)};
    case 1: return Rect{0, 0, width, height};
    default: {
      int x = pick(0, width - 1), y = pick(0, height - 1);
      return Rect{x, y, pick(1, width - x), pick(1, height - y)};
    }
  }
}

void expect_bitwise_equal(const Image& a, const Image& b) {
  ASSERT_EQ(a.width, b.width);
  ASSERT_EQ(a.height, b.height);
  ASSERT_EQ(a.pixels.size(), b.pixels.size());
  EXPECT_TRUE(bit_identical(a, b));
}

struct Scenario {
  int ranks, bricks, width, height;
};

// Bricks are dealt to ranks at random (some ranks get none); the visibility order is a shuffle.
void run_scenario(const Scenario& s, unsigned seed) {
  std::mt19937 rng(seed);
  std::vector<PartialImage> all;
  for (int b = 0; b < s.bricks; ++b) all.push_back(random_partial(b * 3 + 1, random_rect(s.width, s.height, rng), rng));
  std::vector<int> order;
  for (const PartialImage& p : all) order.push_back(p.brick);
  std::shuffle(order.begin(), order.end(), rng);
  std::vector<std::vector<PartialImage>> local(std::size_t(s.ranks));
  for (const PartialImage& p : all) local[std::uniform_int_distribution<std::size_t>(0, local.size() - 1)(rng)].push_back(p);

  std::vector<const PartialImage*> expected_order;
  for (int brick : order)
    for (const PartialImage& p : all)
      if (p.brick == brick) expected_order.push_back(&p);
  Image expected = composite_front_to_back(expected_order, s.width, s.height);

  int root = std::uniform_int_distribution<int>(0, s.ranks - 1)(rng);
  InProcessHub hub(s.ranks);
  std::vector<Image> results(std::size_t(s.ranks));
  {
    std::vector<std::jthread> threads;
    for (int r = 0; r < s.ranks; ++r)
      threads.emplace_back([&, r] {
        results[std::size_t(r)] =
            direct_send_composite(hub.rank(r), std::move(local[std::size_t(r)]), order, s.width, s.height, root);
      });
  }
  for (int r = 0; r < s.ranks; ++r) {
    SCOPED_TRACE("rank " + std::to_string(r) + " of " + std::to_string(s.ranks) + ", root " + std::to_string(root));
    if (r == root) {
      expect_bitwise_equal(results[std::size_t(r)], expected);
    } else {
      EXPECT_EQ(results[std::size_t(r)].width, 0);
      EXPECT_TRUE(results[std::size_t(r)].pixels.empty());
    }
  }
}

TEST(DirectSend, EqualsCompositeOfAllPartialsBitwise) {
  const Scenario scenarios[] = {{1, 3, 1, 1}, {2, 1, 1, 1}, {3, 5, 17, 5}, {4, 2, 17, 5},
                                {5, 7, 1023, 1}, {5, 9, 64, 48}, {2, 6, 1023, 1}, {4, 0, 17, 5}};
  unsigned seed = 1;
  for (const Scenario& s : scenarios)
    for (int trial = 0; trial < 3; ++trial) {
      SCOPED_TRACE(std::to_string(s.ranks) + " ranks, " + std::to_string(s.bricks) + " bricks, " +
                   std::to_string(s.width) + "x" + std::to_string(s.height) + ", seed " + std::to_string(seed));
      run_scenario(s, seed++);
    }
}

TEST(DirectSend, RejectsBrickMissingFromOrder) {
  InProcessHub hub(1);
  std::mt19937 rng(3);
  std::vector<PartialImage> local{random_partial(7, Rect{0, 0, 2, 2}, rng)};
  std::vector<int> order{1, 2};
  EXPECT_THROW(direct_send_composite(hub.rank(0), local, order, 4, 4), std::runtime_error);
}

TEST(DirectSend, RejectsRectOutsideImage) {
  InProcessHub hub(1);
  std::mt19937 rng(4);
  std::vector<PartialImage> local{random_partial(1, Rect{3, 0, 2, 2}, rng)};
  std::vector<int> order{1};
  EXPECT_THROW(direct_send_composite(hub.rank(0), local, order, 4, 4), std::runtime_error);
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

TEST(PartialCodec, RoundTripsBrickRectAndPixels) {
  std::mt19937 rng(5);
  std::vector<PartialImage> partials{random_partial(4, Rect{3, 2, 17, 5}, rng), random_partial(-1, Rect{}, rng),
                                     random_partial(9, Rect{0, 0, 1, 1}, rng)};
  std::vector<PartialImage> decoded = decode_partials(encode_partials(partials));
  ASSERT_EQ(decoded.size(), partials.size());
  for (std::size_t i = 0; i < partials.size(); ++i) {
    EXPECT_EQ(decoded[i].brick, partials[i].brick);
    EXPECT_EQ(decoded[i].rect, partials[i].rect);
    ASSERT_EQ(decoded[i].pixels.size(), partials[i].pixels.size());
    EXPECT_EQ(decoded[i].pixels, partials[i].pixels);  // bit for bit: no NaN in random_partial
  }
  EXPECT_TRUE(decode_partials(encode_partials({})).empty());
}

TEST(PartialCodec, OnlyActivePixelsTravel) {
  std::mt19937 rng(6);
  std::vector<PartialImage> partials{random_partial(1, Rect{100, 100, 3, 2}, rng)};
  EXPECT_LT(encode_partials(partials).size(), 6 * sizeof(glm::vec4) + 64);
}

TEST(PartialCodec, RejectsEveryTruncationAndTrailingBytes) {
  std::mt19937 rng(7);
  std::vector<PartialImage> partials{random_partial(4, Rect{0, 0, 3, 2}, rng), random_partial(5, Rect{1, 1, 1, 1}, rng)};
  std::vector<std::byte> message = encode_partials(partials);
  for (std::size_t size = 0; size < message.size(); ++size)
    EXPECT_THROW(decode_partials(std::span(message).first(size)), std::runtime_error) << size << " bytes";
  message.push_back(std::byte{0});
  EXPECT_THROW(decode_partials(message), std::runtime_error);
}

TEST(PartialCodec, RejectsCorruptHeaders) {
  std::mt19937 rng(8);
  std::vector<std::byte> message = encode_partials(std::vector<PartialImage>{random_partial(4, Rect{0, 0, 2, 2}, rng)});
  std::vector<std::byte> bad_magic = message;
  bad_magic[0] ^= std::byte{0xff};
  EXPECT_THROW(decode_partials(bad_magic), std::runtime_error);
  std::vector<std::byte> huge_count = message;
  uint32_t count = 0x7fffffff;
  std::memcpy(huge_count.data() + 4, &count, 4);
  EXPECT_THROW(decode_partials(huge_count), std::runtime_error);
  std::vector<std::byte> negative = message;
  int32_t width = -2;
  std::memcpy(negative.data() + 8 + 12, &width, 4);  // after magic, count, brick, x, y
  EXPECT_THROW(decode_partials(negative), std::runtime_error);
  std::vector<std::byte> huge_rect = message;
  int32_t side = 1 << 30;
  std::memcpy(huge_rect.data() + 8 + 12, &side, 4);
  std::memcpy(huge_rect.data() + 8 + 16, &side, 4);
  EXPECT_THROW(decode_partials(huge_rect), std::runtime_error);
}

TEST(PartialCodec, EncodeRejectsPixelCountMismatch) {
  PartialImage p{1, Rect{0, 0, 2, 2}, std::vector<glm::vec4>(3)};
  EXPECT_THROW(encode_partials(std::span(&p, 1)), std::invalid_argument);
}

}  // namespace
}  // namespace strata
