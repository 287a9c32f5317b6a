// Sort-last across logical devices: N bricks on N devices, composited in visibility order, equal the
// single-device image. Early termination is off in the equality tests: a brick cannot know how much
// opacity lies in front of it, so with termination on it stops later than one device would (the
// difference is bounded by the termination threshold; ERT below checks that bound).
#include <gtest/gtest.h>

#include <strata/composite/composite.hpp>
#include <strata/render/multi_device_renderer.hpp>
#include "test_scenes.hpp"
#include <strata/partition/visibility_order.hpp>
#include <strata/render/ray_caster.hpp>
#include <strata/io/scene_file.hpp>
#include "vulkan_test_support.hpp"

namespace strata {
namespace {

using testing::compare;
using testing::composited;

Image single_device(const Scene& scene, const Volume& volume) {
  RayCaster caster(testing::test_device(), volume, scene.transfer_function);
  return caster.render(camera_rays(scene.camera, scene.width, scene.height), scene.width, scene.height, scene.render);
}

// The cameras every partition must get right.
std::vector<Camera> hard_cameras(const Volume& volume) {
  std::vector<Camera> cameras;
  Camera oblique;
  oblique.eye = {2.6, -3.3, 1.7};
  cameras.push_back(oblique);
  for (int axis = 0; axis < 3; ++axis) {  // along each axis: direction components exactly 0
    Camera along;
    along.eye = glm::dvec3(0.0);
    along.eye[axis] = -4.0;
    along.up = axis == 2 ? glm::dvec3(0, 1, 0) : glm::dvec3(0, 0, 1);
    cameras.push_back(along);
  }
  Camera inside;
  inside.eye = {0.31, -0.22, 0.13};
  inside.target = {0.9, 1.0, 0.2};
  inside.fov_y_deg = 100.0;
  cameras.push_back(inside);
  Camera on_plane = oblique;  // the eye on the volume's central planes, where the first splits are
  on_plane.eye = {volume.box_lo().x + 0.5 * volume.extent().x, -3.1, 0.0};
  cameras.push_back(on_plane);
  Camera ortho;
  ortho.projection = Projection::orthographic;
  ortho.eye = {3.0, -2.0, 2.5};
  ortho.ortho_height = 3.0;
  cameras.push_back(ortho);
  return cameras;
}

// Eyes exactly where this partition's order must break ties as the ray caster gives out samples:
// inside the volume on the first split plane, on a brick's corner (two or three planes, or the
// volume's outer faces), on the outer face itself, and orthographic rays inside the first split
// plane (an odd width puts the centre column's rays exactly on it).
std::vector<Camera> degenerate_cameras(const BrickPartition& partition, const Volume& volume) {
  const KdNode& root = partition.nodes()[std::size_t(partition.root())];
  const double plane = volume.box_lo()[root.axis] + double(root.split) * volume.spacing[root.axis];
  const glm::dvec3 inside = volume.box_lo() + glm::dvec3(0.37, 0.29, 0.61) * volume.extent();
  std::vector<Camera> cameras;
  Camera on_plane;
  on_plane.eye = inside;
  on_plane.eye[root.axis] = plane;
  on_plane.target = on_plane.eye + glm::dvec3(-0.8, 1.0, 0.3);
  on_plane.fov_y_deg = 110.0;
  cameras.push_back(on_plane);
  Camera corner = on_plane;
  corner.eye = partition.world_bounds(int(partition.bricks().size()) - 1, volume).first;
  corner.target = corner.eye + glm::dvec3(-1.0, 0.7, -0.4);
  cameras.push_back(corner);
  Camera face = on_plane;
  face.eye.y = volume.box_lo().y;
  face.target = face.eye + glm::dvec3(0.2, 1.0, 0.1);
  cameras.push_back(face);
  Camera ortho;
  ortho.projection = Projection::orthographic;
  ortho.eye = on_plane.eye;
  ortho.target = ortho.eye;
  ortho.target[(root.axis + 1) % 3] += 1.0;
  ortho.up = glm::dvec3(0.0);
  ortho.up[(root.axis + 2) % 3] = 1.0;
  ortho.ortho_height = 1.5 * glm::length(volume.extent());
  cameras.push_back(ortho);
  return cameras;
}

void expect_bricks_equal_one_device(Scene scene) {
  scene.render.ert_transmittance = 0.0;
  scene.width = scene.height = 47;  // odd: the centre column's rays start exactly on the camera's axis
  Volume volume = make_volume(scene);
  for (int devices = 2; devices <= 8; ++devices) {
    MultiDeviceRenderer renderer(testing::test_instance(), volume, scene.transfer_function, {devices, 1, {}});
    std::vector<Camera> cameras = hard_cameras(volume);
    for (const Camera& camera : degenerate_cameras(renderer.partition(), volume)) cameras.push_back(camera);
    for (const Camera& camera : cameras) {
      scene.camera = camera;
      double error = compare(composited(renderer, scene, volume), single_device(scene, volume)).max_abs;
      EXPECT_LE(error, 1e-5) << devices << " devices, eye " << camera.eye.x << " " << camera.eye.y << " "
                             << camera.eye.z;
    }
  }
}

using MultiDevice = testing::VulkanTest;

TEST_F(MultiDevice, BricksEqualOneDeviceOnMarschnerLobb) {
  expect_bricks_equal_one_device(testing::marschner_lobb_scene(40, 48));
}

TEST_F(MultiDevice, BricksEqualOneDeviceOnASparseScene) {
  Scene scene = testing::marschner_lobb_scene(40, 48);
  scene.volume.generator = Generator::sphere;  // a small dense ball in empty space
  scene.volume.radius = 0.45;
  scene.volume.value_inside = 0.9;
  scene.volume.value_outside = 0.1;
  expect_bricks_equal_one_device(scene);
}

TEST_F(MultiDevice, AnalyticBoxHoldsWithFourDevices) {
  Scene scene = testing::constant_box_scene({0.9, 0.6, 0.3}, 1.3);
  scene.camera.eye = {2.7, -3.1, 1.9};
  Volume volume = make_volume(scene);
  MultiDeviceRenderer renderer(testing::test_instance(), volume, scene.transfer_function, {4, 1, {}});
  glm::dvec4 tf = scene.transfer_function.evaluate(0.5);
  CameraRays rays = camera_rays(scene.camera, scene.width, scene.height);
  for (double step : {0.01, 0.3, 5.0}) {
    scene.render.step = step;
    Image image = composited(renderer, scene, volume);
    double worst = testing::max_abs_error(image, [&](int x, int y) {
      Ray ray = pixel_ray(rays, x, y, scene.width, scene.height);
      double alpha = -std::expm1(-tf.w * testing::chord_length(ray.origin, ray.direction, volume.box_lo(),
                                                                volume.box_hi()));
      return glm::dvec4(glm::dvec3(tf) * alpha, alpha);
    });
    EXPECT_LE(worst, 1e-4) << "step " << step;
  }
}

TEST_F(MultiDevice, EmptyBricksAreNeitherUploadedNorDispatched) {
  Scene scene = testing::marschner_lobb_scene(40, 48);
  scene.render.ert_transmittance = 0.0;
  Volume volume = make_volume(scene);
  // Keep only a corner block of the signal: sigma is 0 below v = 0.3, so the rest is empty space,
  // and balanced bricks there cover nothing but empty voxels.
  for (int z = 0; z < volume.dims.z; ++z)
    for (int y = 0; y < volume.dims.y; ++y)
      for (int x = 0; x < volume.dims.x; ++x)
        if (x >= 12 || y >= 12 || z >= 12)
          volume.data[(std::size_t(z) * volume.dims.y + y) * volume.dims.x + x] = std::byte{0};
  MultiDeviceRenderer renderer(testing::test_instance(), volume, scene.transfer_function, {2, 8, {}});
  int empty = 0;
  for (const Brick& b : renderer.partition().bricks()) empty += b.empty;
  ASSERT_GT(empty, 0);
  EXPECT_EQ(renderer.uploads(), 16 - empty);
  Image image = composited(renderer, scene, volume);
  EXPECT_EQ(renderer.dispatches(), 16 - empty);
  EXPECT_LE(compare(image, single_device(scene, volume)).max_abs, 1e-5);
}

TEST_F(MultiDevice, WithEarlyTerminationTheDifferenceIsWithinTheThreshold) {
  Scene scene = testing::marschner_lobb_scene(40, 48);
  scene.render.ert_transmittance = 1e-3;
  Volume volume = make_volume(scene);
  MultiDeviceRenderer renderer(testing::test_instance(), volume, scene.transfer_function, {4, 1, {}});
  // Emission is at most 1 in this transfer function: the bound is the threshold itself.
  EXPECT_LE(compare(composited(renderer, scene, volume), single_device(scene, volume)).max_abs, 1e-3);
}

TEST_F(MultiDevice, ALostDeviceIsDroppedAndTheImageIsTheSame) {
  Scene scene = testing::marschner_lobb_scene(40, 48);
  scene.render.ert_transmittance = 0.0;
  Volume volume = make_volume(scene);
  CameraRays rays = camera_rays(scene.camera, scene.width, scene.height);
  // At the first frame, and at a later one, when the survivors' outputs already exist.
  for (auto [kind, at_frame] : {std::pair{FaultKind::device_lost, 0}, std::pair{FaultKind::out_of_memory, 1}}) {
    MultiDeviceRenderer renderer(testing::test_instance(), volume, scene.transfer_function,
                                 {4, 1, FaultInjection{kind, {2}, at_frame}});
    MultiDeviceFrame frame;
    for (int f = 0; f <= at_frame; ++f) frame = renderer.render(rays, scene.width, scene.height, scene.render);
    EXPECT_EQ(renderer.devices_lost(), 1);
    ASSERT_FALSE(frame.events.empty());
    EXPECT_NE(frame.events.front().find("device 2 dropped"), std::string::npos) << frame.events.front();
    std::vector<const PartialImage*> ordered;
    for (int brick : visibility_order(renderer.partition(), volume, scene.camera))
      ordered.push_back(&frame.partials[std::size_t(brick)]);
    Image image = composite_front_to_back(ordered, scene.width, scene.height);
    EXPECT_LE(compare(image, single_device(scene, volume)).max_abs, 1e-5);
  }
}

// A slab of dense voxels at x = 5, 6 of a 32x8x8 volume, zero elsewhere: in 3 bricks the partition
// cuts at x = 8, and the brick [8, 32) is empty for trilinear samples (they read voxels from x = 7
// on). A cubic sample there reads x = 6 too, and a pre-integrated segment's end reaches back further:
// regression, both skipped the brick and lost its samples.
TEST_F(MultiDevice, BricksThatAWiderFilterReachesIntoAreRendered) {
  Scene scene;
  scene.volume.dims = {32, 8, 8};
  scene.transfer_function = TransferFunction(
      {{0.0, glm::dvec3(1.0), 0.0}, {0.5, glm::dvec3(1.0), 0.0}, {1.0, glm::dvec3(1.0, 0.5, 0.2), 20.0}});
  scene.camera.eye = {30.0, -14.0, 9.0};
  scene.camera.target = {4.0, 0.0, 0.0};
  scene.width = scene.height = 32;
  scene.render.ert_transmittance = 0.0;
  Volume volume;
  volume.dims = scene.volume.dims;
  volume.data.assign(volume.voxel_count(), std::byte{0});
  for (int z = 0; z < 8; ++z)
    for (int y = 0; y < 8; ++y)
      for (int x : {5, 6}) volume.data[(std::size_t(z) * 8 + y) * 32 + x] = std::byte{255};
  RenderSettings cubic = scene.render, preintegrated = scene.render;
  cubic.filter = Filter::cubic;
  preintegrated.preintegration = true;
  preintegrated.step = 3.0;
  for (const RenderSettings& settings : {cubic, preintegrated}) {
    scene.render = settings;
    MultiDeviceOptions options{1, 3, {}};
    options.reach = sample_reach(settings, volume.spacing);
    MultiDeviceRenderer renderer(testing::test_instance(), volume, scene.transfer_function, options);
    ASSERT_EQ(renderer.partition().bricks()[2].lo.x, 8);
    ASSERT_TRUE(renderer.partition().bricks()[2].empty) << "empty for trilinear samples";
    EXPECT_FALSE(renderer.brick_empty(2));
    EXPECT_LE(compare(composited(renderer, scene, volume), single_device(scene, volume)).max_abs, 1e-5);
  }
}

// Regression: a brick's emptiness allowed one point-table texel of margin (1/4095), the macro cells two
// of the coarser pre-integrated table (1/1023). A brick of values just below a transfer function's
// edge was skipped on 8 devices while one device sampled the same values through the pre-integrated
// table's texels beyond the edge: 5e-4 apart. Now one rule (Transparency) judges both.
TEST_F(MultiDevice, PreintegratedBricksBesideATransferFunctionEdgeEqualOneDevice) {
  Scene scene;
  scene.volume.dims = {16, 16, 16};
  scene.transfer_function = TransferFunction({{0.0, glm::dvec3(1.0), 0.0},
                                              {0.5023, glm::dvec3(1.0), 0.0},
                                              {0.5024, glm::dvec3(1.0), 100.0},
                                              {0.6, glm::dvec3(1.0), 100.0},
                                              {0.61, glm::dvec3(0.0), 0.0},
                                              {1.0, glm::dvec3(0.0), 0.0}});
  scene.camera.eye = {2.0, -3.0, 1.5};
  scene.width = scene.height = 32;
  scene.render.ert_transmittance = 0.0;
  scene.render.preintegration = true;
  Volume volume;  // 128 / 255 = 0.50196 everywhere, 1 in one corner: a brick far from it holds one value
  volume.dims = scene.volume.dims;
  volume.data.assign(volume.voxel_count(), std::byte{128});
  for (int z = 13; z < 16; ++z)
    for (int y = 13; y < 16; ++y)
      for (int x = 13; x < 16; ++x) volume.data[volume.index(x, y, z)] = std::byte{255};
  MultiDeviceOptions options{1, 8, {}};
  options.reach = sample_reach(scene.render, volume.spacing);
  MultiDeviceRenderer renderer(testing::test_instance(), volume, scene.transfer_function, options);
  EXPECT_EQ(renderer.empty_bricks(), 0) << "the pre-integrated table reads past the edge in every brick";
  EXPECT_LE(compare(composited(renderer, scene, volume), single_device(scene, volume)).max_abs, 1e-5);
}

// Regression: a brick moved to a surviving device after that device had rendered a frame found its
// descriptor set without the output image, and rendered nothing.
TEST_F(MultiDevice, ABrickAddedAfterAFrameRendersLikeOneAddedBefore) {
  Scene scene = testing::marschner_lobb_scene(24, 32);
  scene.render.ert_transmittance = 0.0;
  Volume volume = make_volume(scene);
  CameraRays rays = camera_rays(scene.camera, scene.width, scene.height);
  Rect whole{0, 0, scene.width, scene.height};
  BrickRegion upper = brick_region(volume, {12, 0, 0}, volume.dims);
  RayCaster fresh(testing::test_device(), scene.transfer_function);
  PartialImage expected = fresh.render_partial(fresh.add_brick(volume, upper), rays, scene.width, scene.height, whole,
                                               scene.render);
  RayCaster late(testing::test_device(), scene.transfer_function);
  int first = late.add_brick(volume, brick_region(volume, {0, 0, 0}, {12, 24, 24}));
  late.render_partial(first, rays, scene.width, scene.height, whole, scene.render);
  PartialImage got = late.render_partial(late.add_brick(volume, upper), rays, scene.width, scene.height, whole,
                                         scene.render);
  ASSERT_EQ(got.pixels.size(), expected.pixels.size());
  EXPECT_EQ(got.pixels, expected.pixels);
}

// Regression: a static volume under --partition time failed on its emptiness table, never filled
// for that partition; the device whose range holds the one step renders the whole volume.
TEST_F(MultiDevice, AStaticVolumeUnderTheTimePartitionEqualsOneDevice) {
  Scene scene = testing::marschner_lobb_scene(24, 32);
  Volume volume = make_volume(scene);
  MultiDeviceOptions options{2, 1, {}};
  options.partition = Partition::time;
  MultiDeviceRenderer renderer(testing::test_instance(), volume, scene.transfer_function, options);
  MultiDeviceFrame frame =
      renderer.render(camera_rays(scene.camera, scene.width, scene.height), scene.width, scene.height, scene.render);
  EXPECT_GE(frame.device, 0);
  const PartialImage* whole = &frame.partials.at(0);
  Image image = composite_front_to_back(std::span(&whole, 1), scene.width, scene.height);
  EXPECT_EQ(image.pixels, single_device(scene, volume).pixels);
}

}  // namespace
}  // namespace strata
