// The visibility order against the ray caster's own sample ownership, at the eyes where the two can
// disagree: on a split plane, on two (a kd edge), on three (a kd corner), on the volume's outer face,
// a hair's breadth off a plane, and orthographic rays that lie inside a split plane. The checker walks
// each pixel's ray in float exactly as ray_cast.comp does (shared rays.h and optics.h, the bounds that
// make_ray_cast_params gives each brick) and asks which brick owns each sample; the bricks must follow
// one another along the ray in the order's sequence. A geometric check (which box the ray enters
// first) cannot see this class of bug: with the eye on a plane every geometric order is right, but
// the sample at the eye belongs to one side only.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <sstream>
#include <string>

#include <strata/partition/brick_partition.hpp>
#include <strata/shaders/optics.h>
#include <strata/core/ray_cast_setup.hpp>
#include <strata/shaders/rays.h>
#include <strata/core/stereo.hpp>
#include <strata/partition/visibility_order.hpp>

namespace strata {
namespace {

constexpr int kImage = 16;

Volume marschner_lobb_like(glm::ivec3 dims, glm::dvec3 spacing) {
  Volume volume;
  volume.dims = dims;
  volume.spacing = spacing;
  volume.data.resize(volume.voxel_count());
  for (int z = 0; z < dims.z; ++z)
    for (int y = 0; y < dims.y; ++y)
      for (int x = 0; x < dims.x; ++x) {
        double r = std::sin(0.7 * x) * std::cos(0.4 * y) + std::sin(0.9 * z + 0.3 * x);
        volume.data[(std::size_t(z) * dims.y + y) * dims.x + x] = std::byte(int(127.5 + 63.0 * r));
      }
  return volume;
}

TransferFunction everywhere() { return TransferFunction({{0.0, glm::dvec3(1.0), 1.0}, {1.0, glm::dvec3(1.0), 2.0}}); }

struct OwnedBox {
  glm::vec3 lo, hi;
};

// The float bounds each brick's dispatch gets, from the same function the renderer uses.
std::vector<OwnedBox> owned_boxes(const BrickPartition& p, const Volume& v, const CameraRays& rays,
                                  const RenderSettings& settings) {
  std::vector<OwnedBox> boxes;
  for (const Brick& b : p.bricks()) {
    shared::RayCastParams params = make_ray_cast_params(v, brick_region(v, b.lo, b.hi), rays, kImage, kImage,
                                                        Rect{0, 0, kImage, kImage}, settings);
    boxes.push_back({glm::vec3(params.owned_lo), glm::vec3(params.owned_hi)});
  }
  return boxes;
}

// "" when, along the ray of every pixel, the bricks that own samples of nonzero length appear in the
// sequence of `order`, else the first pixel and sample where they do not. Also fails a sample with
// no owner or two.
std::string first_violation(const BrickPartition& p, const Volume& v, const CameraRays& rays,
                            const std::vector<int>& order, const RenderSettings& settings) {
  const std::vector<OwnedBox> boxes = owned_boxes(p, v, rays, settings);
  const shared::RayCastParams whole = make_ray_cast_params(v, whole_volume_region(v), rays, kImage, kImage,
                                                           Rect{0, 0, kImage, kImage}, settings);
  std::vector<int> position(order.size());
  for (std::size_t i = 0; i < order.size(); ++i) position[std::size_t(order[i])] = int(i);
  const glm::vec3 lo(whole.volume_lo), hi(whole.volume_hi);
  const float step = whole.lattice.x;
  for (int y = 0; y < kImage; ++y)
    for (int x = 0; x < kImage; ++x) {
      glm::vec2 uv = shared::pixel_to_image_plane(glm::vec2(x, y) + 0.5f, glm::vec2(kImage));
      const shared::EyeRays& e = whole.eye[0];
      glm::vec3 o = shared::ray_origin(glm::vec3(e.origin), glm::vec3(e.origin_du), glm::vec3(e.origin_dv), uv);
      glm::vec3 d = shared::ray_direction(glm::vec3(e.direction), glm::vec3(e.direction_du),
                                          glm::vec3(e.direction_dv), uv);
      float t_enter, t_exit;
      if (!shared::intersect_box(o, d, lo, hi, t_enter, t_exit)) continue;
      const float k_first = shared::lattice_index_of(t_enter, step);
      int latest = -1;  // position in `order` of the last owner met
      for (float k = k_first; k <= shared::lattice_index_of(t_exit, step); k += 1.0f) {
        glm::vec2 segment = shared::lattice_segment(k, k_first, step, t_enter, t_exit);
        glm::vec3 point = o + shared::lattice_sample_t(k, step, t_enter, t_exit) * d;
        int owner = -1, owners = 0;
        for (std::size_t b = 0; b < boxes.size(); ++b)
          if (glm::all(glm::greaterThanEqual(point, boxes[b].lo)) && glm::all(glm::lessThan(point, boxes[b].hi)))
            owner = int(b), ++owners;
        auto where = [&] {
          std::ostringstream out;
          out << "pixel (" << x << ", " << y << ") sample " << k << " at (" << point.x << ", " << point.y << ", "
              << point.z << ")";
          return out.str();
        };
        if (owners != 1) return where() + ": " + std::to_string(owners) + " owners";
        if (segment.y <= segment.x) continue;  // weighs nothing, wherever it is blended
        int at = position[std::size_t(owner)];
        if (at < latest) return where() + ": brick " + std::to_string(owner) + " after a later brick";
        latest = at;
      }
    }
  return "";
}

double plane_of(const Volume& v, const KdNode& node) {
  return v.box_lo()[node.axis] + double(node.split) * v.spacing[node.axis];
}

// Eyes on one split plane, on the planes of a kd edge and corner (a brick's corners), on the
// volume's outer faces, inside and outside, and a double ulp below and above planes (the same float).
std::vector<glm::dvec3> degenerate_eyes(const BrickPartition& p, const Volume& v) {
  std::vector<glm::dvec3> eyes;
  const glm::dvec3 centre = 0.5 * (v.box_lo() + v.box_hi());
  const glm::dvec3 off = 0.173 * v.extent();  // inside the box, on no plane
  for (const KdNode& node : p.nodes()) {
    if (node.axis < 0) continue;
    for (glm::dvec3 eye : {centre + off, centre - off, centre + glm::dvec3(0.0, -3.0, 0.7) * v.extent()}) {
      eye[node.axis] = plane_of(v, node);
      eyes.push_back(eye);
      eye[node.axis] = std::nextafter(eye[node.axis], -1e300);
      eyes.push_back(eye);
      eye[node.axis] = std::nextafter(std::nextafter(eye[node.axis], 1e300), 1e300);
      eyes.push_back(eye);
    }
  }
  for (const Brick& b : p.bricks()) {
    auto [lo, hi] = p.world_bounds(b.id, v);
    eyes.push_back(lo);                      // two or three planes, or outer faces
    eyes.push_back(hi);
    eyes.push_back({lo.x, hi.y, 0.5 * (lo.z + hi.z)});
  }
  for (int axis = 0; axis < 3; ++axis) {
    glm::dvec3 eye = centre + off;
    eye[axis] = v.box_lo()[axis];
    eyes.push_back(eye);
    eye[axis] = v.box_hi()[axis];
    eyes.push_back(eye);
  }
  return eyes;
}

std::string describe(glm::dvec3 eye) {
  std::ostringstream out;
  out.precision(17);
  out << "eye (" << eye.x << ", " << eye.y << ", " << eye.z << ")";
  return out.str();
}

// Cameras from `eye` looking along each axis both ways and at an oblique target, 120 degrees wide:
// together their rays leave the eye in nearly every direction.
std::vector<Camera> cameras_at(glm::dvec3 eye) {
  std::vector<Camera> cameras;
  const glm::dvec3 looks[] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}, {0.3, 0.8, -0.5}};
  for (glm::dvec3 look : looks) {
    Camera camera;
    camera.eye = eye;
    camera.target = eye + look;
    camera.up = std::abs(look.z) > 0.9 ? glm::dvec3(0, 1, 0) : glm::dvec3(0, 0, 1);
    camera.fov_y_deg = 120.0;
    cameras.push_back(camera);
  }
  return cameras;
}

RenderSettings half_voxel_step(const Volume& v) {
  RenderSettings settings;
  settings.step = 0.5 * std::min({v.spacing.x, v.spacing.y, v.spacing.z});
  return settings;
}

// The case first: the default eye (0, -3, 0) inside a 16-voxel box, on the central x split.
TEST(DegenerateEyes, EyeOnTheCentralSplitTakesTheUpperChildFirst) {
  Volume v = marschner_lobb_like({16, 16, 16}, glm::dvec3(1.0));
  const BrickPartition p = BrickPartition::build(v, everywhere(), 2);
  const KdNode& root = p.nodes()[std::size_t(p.root())];
  ASSERT_EQ(root.axis, 0);
  ASSERT_EQ(plane_of(v, root), 0.0);
  Camera camera;  // eye (0, -3, 0), looking at the origin
  EXPECT_EQ(visibility_order(p, v, camera), (std::vector<int>{1, 0}));
  EXPECT_EQ(first_violation(p, v, camera_rays(camera, kImage, kImage), visibility_order(p, v, camera),
                            half_voxel_step(v)),
            "");
  EXPECT_NE(first_violation(p, v, camera_rays(camera, kImage, kImage), {0, 1}, half_voxel_step(v)), "")
      << "the lower child first must break some ray, or the checker cannot see the bug";
}

TEST(DegenerateEyes, PerspectiveOrderMatchesSampleOwnershipForTwoToEightBricks) {
  for (glm::dvec3 spacing : {glm::dvec3(1.0), glm::dvec3(0.1, 1.0 / 3.0, 0.7)}) {
    const Volume v = marschner_lobb_like({17, 12, 10}, spacing);
    const RenderSettings settings = half_voxel_step(v);
    for (int count = 2; count <= 8; ++count) {
      const BrickPartition p = BrickPartition::build(v, everywhere(), count);
      for (const glm::dvec3& eye : degenerate_eyes(p, v))
        for (const Camera& camera : cameras_at(eye)) {
          const std::string violation = first_violation(p, v, camera_rays(camera, kImage, kImage),
                                                        visibility_order(p, v, camera), settings);
          ASSERT_EQ(violation, "") << count << " bricks, " << describe(eye) << " looking at " << describe(camera.target);
        }
    }
  }
}

// Each eye of an off-axis pair has its own order. Looking along x with up z moves the eyes along y
// only, so with the centre eye on an x plane both eyes stay on it.
TEST(DegenerateEyes, StereoEyesEachMatchTheirOwnOrder) {
  const Volume v = marschner_lobb_like({16, 14, 12}, glm::dvec3(1.0));
  const RenderSettings settings = half_voxel_step(v);
  for (int count = 2; count <= 8; ++count) {
    const BrickPartition p = BrickPartition::build(v, everywhere(), count);
    for (const glm::dvec3& eye : degenerate_eyes(p, v))
      for (Camera camera : cameras_at(eye)) {
        if (std::abs(glm::normalize(camera.target - camera.eye).z) > 0.9) continue;  // keep up = z
        camera.fov_y_deg = 60.0;
        StereoSettings stereo;
        stereo.mode = StereoMode::separate;
        stereo.eye_separation = 0.4;
        stereo.convergence = 5.0;
        StereoPair pair = stereo_pair(camera, kImage, kImage, stereo);
        for (auto [rays, at] : {std::pair{pair.left, pair.left_eye}, std::pair{pair.right, pair.right_eye}}) {
          const std::string violation = first_violation(p, v, rays, front_to_back(p, v, at), settings);
          ASSERT_EQ(violation, "") << count << " bricks, stereo " << describe(at);
        }
      }
  }
}

// Rays inside a split plane, along it and across the others, and oblique ones; eyes inside the box.
TEST(DegenerateEyes, OrthographicRaysInASplitPlaneMatchTheOrder) {
  const Volume v = marschner_lobb_like({16, 16, 16}, glm::dvec3(1.0));
  const RenderSettings settings = half_voxel_step(v);
  int reversed_fails = 0;  // the checker must see a wrong order where rays cross planes
  for (int count = 2; count <= 8; ++count) {
    const BrickPartition p = BrickPartition::build(v, everywhere(), count);
    for (const glm::dvec3& eye : degenerate_eyes(p, v))
      for (Camera camera : cameras_at(eye)) {
        camera.projection = Projection::orthographic;
        camera.ortho_height = 20.0;
        const CameraRays rays = camera_rays(camera, kImage, kImage);
        std::vector<int> order = visibility_order(p, v, camera);
        const std::string violation = first_violation(p, v, rays, order, settings);
        ASSERT_EQ(violation, "") << count << " bricks, orthographic " << describe(eye) << " looking at "
                                 << describe(camera.target);
        std::reverse(order.begin(), order.end());
        reversed_fails += first_violation(p, v, rays, order, settings) != "";
      }
  }
  EXPECT_GT(reversed_fails, 0);
}

// The kd-path order (MPI ranks and `strata composite`) applies the same rule to planes read back
// from text: an eye on a plane gives the same order as the tree.
TEST(DegenerateEyes, KdPathOrderBreaksTiesAsTheTreeDoes) {
  const Volume v = marschner_lobb_like({17, 12, 10}, glm::dvec3(0.1, 1.0 / 3.0, 0.7));
  for (int count = 2; count <= 8; ++count) {
    const BrickPartition p = BrickPartition::build(v, everywhere(), count);
    std::vector<KdPath> paths;
    for (const KdPath& path : kd_paths(p, v)) paths.push_back(parse_kd_path(to_string(path)));
    for (const glm::dvec3& eye : degenerate_eyes(p, v)) {
      Camera camera;
      camera.eye = eye;
      camera.target = eye + glm::dvec3(0.2, 1.0, 0.1);
      EXPECT_EQ(order_by_kd_path(paths, camera), front_to_back(p, v, eye)) << count << " bricks, " << describe(eye);
    }
  }
}

}  // namespace
}  // namespace strata
