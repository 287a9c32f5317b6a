// Visibility order of bricks from the kd-tree, checked by brute force: along every ray, the bricks it
// passes through (sorted by entry) must appear in the same relative order.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <numeric>
#include <random>
#include <sstream>
#include <string>

#include <strata/partition/brick_partition.hpp>
#include <strata/shaders/rays.h>
#include <strata/partition/visibility_order.hpp>

namespace strata {
namespace {

struct Box {
  glm::dvec3 lo, hi;
};

struct TestRay {
  glm::dvec3 origin, direction;
};

Volume blob_volume(glm::ivec3 dims, unsigned seed, glm::dvec3 spacing) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<glm::dvec4> spheres;
  for (int i = 0; i < 6; ++i) spheres.push_back({u(rng) * dims.x, u(rng) * dims.y, u(rng) * dims.z, 1.0 + 3.0 * u(rng)});
  Volume volume;
  volume.dims = dims;
  volume.spacing = spacing;
  volume.data.resize(volume.voxel_count(), std::byte(0));
  for (int z = 0; z < dims.z; ++z)
    for (int y = 0; y < dims.y; ++y)
      for (int x = 0; x < dims.x; ++x)
        for (const auto& s : spheres)
          if (glm::length(glm::dvec3(x, y, z) - glm::dvec3(s)) < s.w)
            volume.data[(std::size_t(z) * dims.y + y) * dims.x + x] = std::byte(255);
  return volume;
}

Volume uniform_volume(glm::ivec3 dims) {
  Volume volume;
  volume.dims = dims;
  volume.data.assign(volume.voxel_count(), std::byte(255));
  return volume;
}

TransferFunction zero_below_half() {
  return TransferFunction({{0.0, glm::dvec3(1.0), 0.0}, {0.5, glm::dvec3(1.0), 0.0}, {1.0, glm::dvec3(1.0), 4.0}});
}

std::vector<Box> brick_boxes(const BrickPartition& p, const Volume& v) {
  std::vector<Box> boxes;
  for (const Brick& b : p.bricks()) {
    auto [lo, hi] = p.world_bounds(b.id, v);
    boxes.push_back({lo, hi});
  }
  return boxes;
}

glm::dvec3 random_point(const Box& box, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  return box.lo + glm::dvec3(u(rng), u(rng), u(rng)) * (box.hi - box.lo);
}

// Rays from `eye` through `per_brick` random points of every brick.
std::vector<TestRay> rays_from(glm::dvec3 eye, const std::vector<Box>& boxes, int per_brick, std::mt19937& rng) {
  std::vector<TestRay> rays;
  for (const Box& box : boxes)
    for (int i = 0; i < per_brick; ++i) {
      glm::dvec3 d = random_point(box, rng) - eye;
      if (glm::length(d) > 0.0) rays.push_back({eye, glm::normalize(d)});
    }
  return rays;
}

// Parallel rays along `direction` through random points of every brick, starting outside the volume.
std::vector<TestRay> parallel_rays(glm::dvec3 direction, const std::vector<Box>& boxes, double far, int per_brick,
                                   std::mt19937& rng) {
  std::vector<TestRay> rays;
  const glm::dvec3 d = glm::normalize(direction);
  for (const Box& box : boxes)
    for (int i = 0; i < per_brick; ++i) rays.push_back({random_point(box, rng) - far * d, d});
  return rays;
}

// "" if every ray meets the bricks (those it spends some length in) in an order consistent with
// `order`, else a description of the first ray that does not.
std::string first_violation(const std::vector<Box>& boxes, const std::vector<int>& order, const std::vector<TestRay>& rays) {
  std::vector<int> position(boxes.size());
  for (std::size_t i = 0; i < order.size(); ++i) position[std::size_t(order[i])] = int(i);
  for (const TestRay& ray : rays) {
    std::vector<std::pair<double, int>> hits;
    for (std::size_t b = 0; b < boxes.size(); ++b) {
      double t_enter, t_exit;
      if (shared::intersect_box(ray.origin, ray.direction, boxes[b].lo, boxes[b].hi, t_enter, t_exit))
        hits.push_back({t_enter, int(b)});
    }
    std::sort(hits.begin(), hits.end());
    for (std::size_t i = 1; i < hits.size(); ++i) {
      if (position[std::size_t(hits[i - 1].second)] > position[std::size_t(hits[i].second)]) {
        std::ostringstream out;
        out.precision(17);
        out << "ray from (" << ray.origin.x << ", " << ray.origin.y << ", " << ray.origin.z << ") along ("
            << ray.direction.x << ", " << ray.direction.y << ", " << ray.direction.z << ") meets brick "
            << hits[i - 1].second << " before brick " << hits[i].second;
        return out.str();
      }
    }
  }
  return "";
}

bool is_permutation_of_bricks(const std::vector<int>& order, std::size_t count) {
  std::vector<int> sorted = order;
  std::sort(sorted.begin(), sorted.end());
  std::vector<int> expected(count);
  std::iota(expected.begin(), expected.end(), 0);
  return sorted == expected;
}

// Eyes of three kinds: outside the volume, inside it, and exactly on split planes (one or several).
std::vector<glm::dvec3> test_eyes(const BrickPartition& p, const Volume& v, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const Box around{v.box_lo() - 1.5 * v.extent(), v.box_hi() + 1.5 * v.extent()};
  const Box inside{v.box_lo(), v.box_hi()};
  std::vector<glm::dvec3> eyes;
  while (eyes.size() < 12) {
    glm::dvec3 e = random_point(around, rng);
    if (glm::any(glm::lessThan(e, inside.lo)) || glm::any(glm::greaterThan(e, inside.hi))) eyes.push_back(e);
  }
  for (int i = 0; i < 12; ++i) eyes.push_back(random_point(inside, rng));
  std::vector<int> splits;
  for (std::size_t n = 0; n < p.nodes().size(); ++n)
    if (p.nodes()[n].axis >= 0) splits.push_back(int(n));
  for (int i = 0; i < 12 && !splits.empty(); ++i) {
    const KdNode& node = p.nodes()[std::size_t(splits[std::size_t(i) % splits.size()])];
    glm::dvec3 e = random_point(i % 2 ? around : inside, rng);
    e[node.axis] = v.box_lo()[node.axis] + double(node.split) * v.spacing[node.axis];
    eyes.push_back(e);
  }
  for (int i = 0; i < 6; ++i) {  // brick corners lie on two or three planes at once
    const Brick& b = p.bricks()[std::size_t(i) % p.bricks().size()];
    auto [lo, hi] = p.world_bounds(b.id, v);
    eyes.push_back(i % 2 ? lo : hi);
  }
  return eyes;
}

TEST(VisibilityOrder, IsAPermutationOfTheBricks) {
  const Volume v = blob_volume({37, 20, 11}, 11, {1.0, 1.5, 0.7});
  std::mt19937 rng(12);
  for (int count : {1, 2, 3, 4, 5, 6, 7, 8, 9, 16}) {
    const BrickPartition p = BrickPartition::build(v, zero_below_half(), count);
    for (const glm::dvec3& eye : test_eyes(p, v, rng))
      EXPECT_TRUE(is_permutation_of_bricks(front_to_back(p, v, eye), p.bricks().size())) << count;
    for (glm::dvec3 d : {glm::dvec3(1, 0, 0), glm::dvec3(-1, 2, -3), glm::dvec3(0, 0, -1)})
      EXPECT_TRUE(is_permutation_of_bricks(front_to_back_orthographic(p, d), p.bricks().size())) << count;
  }
}

TEST(VisibilityOrder, PerspectiveOrderHoldsAlongEveryRay) {
  std::mt19937 rng(13);
  for (unsigned seed : {21u, 22u}) {
    const Volume v = blob_volume({37, 20, 11}, seed, {1.0, 1.5, 0.7});
    for (int count : {5, 9, 16}) {
      const BrickPartition p = BrickPartition::build(v, zero_below_half(), count);
      const std::vector<Box> boxes = brick_boxes(p, v);
      for (const glm::dvec3& eye : test_eyes(p, v, rng)) {
        const std::string violation = first_violation(boxes, front_to_back(p, v, eye), rays_from(eye, boxes, 150, rng));
        EXPECT_EQ(violation, "") << count << " bricks, eye (" << eye.x << ", " << eye.y << ", " << eye.z << ")";
      }
    }
  }
}

TEST(VisibilityOrder, OrthographicOrderHoldsAlongEveryRay) {
  std::mt19937 rng(14);
  std::normal_distribution<double> n(0.0, 1.0);
  const Volume v = blob_volume({37, 20, 11}, 23, {1.0, 1.5, 0.7});
  const double far = 4.0 * glm::length(v.extent());
  for (int count : {5, 9, 16}) {
    const BrickPartition p = BrickPartition::build(v, zero_below_half(), count);
    const std::vector<Box> boxes = brick_boxes(p, v);
    std::vector<glm::dvec3> directions = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1},
                                          {1, -1, 0}, {0, 2, -1}, {-3, 0, 1}};
    for (int i = 0; i < 20; ++i) directions.push_back({n(rng), n(rng), n(rng)});
    for (const glm::dvec3& d : directions) {
      const std::string violation =
          first_violation(boxes, front_to_back_orthographic(p, d), parallel_rays(d, boxes, far, 150, rng));
      EXPECT_EQ(violation, "") << count << " bricks, direction (" << d.x << ", " << d.y << ", " << d.z << ")";
    }
  }
}

// Three bricks of a uniform 30x30x4 volume: L = x [0, 10), R1 = x [10, 30) y [0, 15) and
// R2 = x [10, 30) y [15, 30). The eye sits just on R's side of the plane x = 10 and far out in +y.
// Along a ray that grazes down past that plane, R2, R1 and L follow each other, so R1 is in front of
// L; but L's centre is nearer the eye than R1's (45.3 against 53.4), so sorting by centre distance
// puts L first.
TEST(VisibilityOrder, CentreDistanceFailsWhereTheKdOrderHolds) {
  const Volume v = uniform_volume({30, 30, 4});
  const TransferFunction everywhere({{0.0, glm::dvec3(1.0), 1.0}, {1.0, glm::dvec3(1.0), 1.0}});
  const BrickPartition p = BrickPartition::build(v, everywhere, 3);
  ASSERT_EQ(p.bricks()[0].lo, glm::ivec3(0, 0, 0));
  ASSERT_EQ(p.bricks()[0].hi, glm::ivec3(10, 30, 4));
  ASSERT_EQ(p.bricks()[1].lo, glm::ivec3(10, 0, 0));
  ASSERT_EQ(p.bricks()[1].hi, glm::ivec3(30, 15, 4));
  ASSERT_EQ(p.bricks()[2].lo, glm::ivec3(10, 15, 0));
  ASSERT_EQ(p.bricks()[2].hi, glm::ivec3(30, 30, 4));
  const int big = 0, r1 = 1, r2 = 2;

  const glm::dvec3 eye(-4.5, 45.0, 0.0);  // box_lo is (-15, -15, -2): the plane x = 10 is at world x = -5
  const std::vector<Box> boxes = brick_boxes(p, v);
  std::vector<int> by_centre = {0, 1, 2};
  auto centre_distance = [&](int b) { return glm::length(0.5 * (boxes[std::size_t(b)].lo + boxes[std::size_t(b)].hi) - eye); };
  std::sort(by_centre.begin(), by_centre.end(), [&](int a, int b) { return centre_distance(a) < centre_distance(b); });
  ASSERT_EQ(by_centre, (std::vector<int>{r2, big, r1}));
  EXPECT_LT(centre_distance(big), centre_distance(r1));

  // The witness: through world (-5, -8, 0), on the plane x = 10 inside R1's y range.
  const TestRay witness{eye, glm::normalize(glm::dvec3(-5.0, -8.0, 0.0) - eye)};
  std::mt19937 rng(15);
  std::vector<TestRay> rays = rays_from(eye, boxes, 4000, rng);
  EXPECT_NE(first_violation(boxes, by_centre, {witness}), "");
  EXPECT_NE(first_violation(boxes, by_centre, rays), "") << "random rays find it too";

  const std::vector<int> kd = front_to_back(p, v, eye);
  EXPECT_EQ(kd, (std::vector<int>{r2, r1, big}));
  EXPECT_EQ(first_violation(boxes, kd, {witness}), "");
  EXPECT_EQ(first_violation(boxes, kd, rays), "");
}

// The ray caster gives a sample on a plane to the upper child, and a ray from an eye on the plane
// starts there (test_degenerate_eyes.cpp checks this sample by sample).
TEST(VisibilityOrder, EyeOnASplitPlaneTakesTheUpperChildFirst) {
  const Volume v = uniform_volume({16, 8, 8});
  const TransferFunction everywhere({{0.0, glm::dvec3(1.0), 1.0}, {1.0, glm::dvec3(1.0), 1.0}});
  const BrickPartition p = BrickPartition::build(v, everywhere, 2);
  ASSERT_EQ(p.nodes()[std::size_t(p.root())].split, 8);  // world x = 0
  EXPECT_EQ(front_to_back(p, v, {0.0, 3.0, -20.0}), (std::vector<int>{1, 0}));
  EXPECT_EQ(front_to_back(p, v, {-1e-60, 3.0, -20.0}), (std::vector<int>{1, 0})) << "the same float as the plane";
  EXPECT_EQ(front_to_back(p, v, {1e-12, 3.0, -20.0}), (std::vector<int>{1, 0}));
  EXPECT_EQ(front_to_back(p, v, {-1e-12, 3.0, -20.0}), (std::vector<int>{0, 1}));
  EXPECT_EQ(front_to_back_orthographic(p, {0.0, 1.0, 0.0}), (std::vector<int>{0, 1}));
  EXPECT_EQ(front_to_back_orthographic(p, {-1e-9, 1.0, 0.0}), (std::vector<int>{1, 0}));
}

TEST(KdPath, OrderingByPathsEqualsTheTreeOrder) {
  const Volume v = blob_volume({37, 20, 11}, 31, {1.0, 1.5, 0.7});
  std::mt19937 rng(32);
  for (int count : {1, 2, 5, 9, 16}) {
    const BrickPartition p = BrickPartition::build(v, zero_below_half(), count);
    const std::vector<KdPath> paths = kd_paths(p, v);
    for (const glm::dvec3& eye : test_eyes(p, v, rng)) {
      Camera camera;
      camera.eye = eye;
      camera.target = eye + glm::dvec3(1.0, 0.3, 0.2);
      EXPECT_EQ(order_by_kd_path(paths, camera), front_to_back(p, v, eye)) << count;
      camera.projection = Projection::orthographic;
      EXPECT_EQ(order_by_kd_path(paths, camera), front_to_back_orthographic(p, camera.target - camera.eye)) << count;
    }
  }
}

TEST(KdPath, TextRoundTripsExactlyAndRejectsGarbage) {
  const Volume v = blob_volume({37, 20, 11}, 33, {0.1, 1.0 / 3.0, 0.7});
  const BrickPartition p = BrickPartition::build(v, zero_below_half(), 7);
  for (const KdPath& path : kd_paths(p, v)) EXPECT_EQ(parse_kd_path(to_string(path)), path) << to_string(path);
  EXPECT_TRUE(parse_kd_path("").empty());
  EXPECT_THROW(parse_kd_path("w<1"), std::invalid_argument);
  EXPECT_THROW(parse_kd_path("x=1"), std::invalid_argument);
  EXPECT_THROW(parse_kd_path("x<1/y>"), std::invalid_argument);
  EXPECT_THROW(parse_kd_path("x<1.5abc"), std::invalid_argument);
}

}  // namespace
}  // namespace strata
