#include "cluster_render.hpp"

#include <chrono>
#include <cstring>
#include <iostream>
#include <optional>

#include "cluster_volume.hpp"
#include "commands.hpp"
#include "counting_communicator.hpp"
#include "eye_views.hpp"
#include "mpi_communicator.hpp"
#include "multi_device_renderer.hpp"
#include "render_report.hpp"
#include "screen_footprint.hpp"
#include "strategy_selector.hpp"
#include "view_outputs.hpp"
#include "visibility_order.hpp"
#include "vulkan/instance.hpp"

namespace strata::app {
namespace {

double ms_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

// The same on every rank: computed from the partition and the camera, never from pixels, so every
// rank agrees on who takes part without a message. Per eye: a split plane between the eyes orders
// the bricks differently for each.
CompositeOrder composite_order(const MultiDeviceRenderer& renderer, const MultiDeviceOptions& options,
                               const Volume& volume, const Scene& scene, const EyeView& view) {
  const BrickPartition& partition = renderer.partition();
  CompositeOrder order;
  order.front_to_back_bricks = visibility_order(partition, volume, view.camera);
  const int per_rank = rank_bricks(options, 0).second;
  for (const Brick& brick : partition.bricks()) {
    order.brick_rank.push_back(brick.id / per_rank);
    auto [lo, hi] = partition.world_bounds(brick.id, volume);
    order.brick_active.push_back(!brick.empty &&
                                 !screen_footprint(view.rays, scene.width, scene.height, lo, hi).empty());
  }
  return order;
}

std::vector<PartialImage> own_partials(std::vector<PartialImage>& partials, const MultiDeviceOptions& options) {
  auto [first, last] = rank_bricks(options, options.rank);
  std::vector<PartialImage> local;
  for (int id = first; id < last; ++id) local.push_back(std::move(partials[std::size_t(id)]));
  return local;
}

// Every rank's medians to rank 0, as doubles; rank 0 returns all of them.
std::vector<RankRecord> gather_rank_records(Communicator& communicator, const RankRecord& mine) {
  constexpr std::size_t fields = 5;
  if (communicator.rank() != 0) {
    const double values[fields] = {mine.render_ms, mine.composite_ms, mine.bytes_sent, mine.bytes_read,
                                   mine.voxels_held};
    std::vector<std::byte> message(sizeof(values));
    std::memcpy(message.data(), values, sizeof(values));
    communicator.send(0, std::move(message));
    return {};
  }
  std::vector<RankRecord> records{mine};
  for (int r = 1; r < communicator.size(); ++r) {
    std::vector<std::byte> message = communicator.receive(r);
    double values[fields];
    if (message.size() != sizeof(values)) throw std::runtime_error("rank records: a malformed message");
    std::memcpy(values, message.data(), sizeof(values));
    records.push_back({r, values[0], values[1], values[2], values[3], values[4]});
  }
  return records;
}

struct RankFrames {
  std::vector<double> render_ms, composite_ms, bytes;
};

RankRecord summary_of(int rank, const RankFrames& frames, const ClusterVolume& input) {
  return {rank,
          median(frames.render_ms),
          median(frames.composite_ms),
          median(frames.bytes),
          double(input.bytes_read),
          double(input.volume.data.size() / voxel_size(input.volume.type))};
}

RenderReport start_report(const MultiDeviceRenderer& renderer, const Scene& scene, const ClusterVolume& input,
                          int devices) {
  RenderReport report;
  report.renderer = "gpu";
  report.device = renderer.device_name();
  report.devices = devices;
  report.width = scene.width;
  report.height = scene.height;
  report.step = scene.render.step;
  report.bricks = int(renderer.partition().bricks().size());
  for (const Brick& brick : renderer.partition().bricks()) report.empty_bricks += brick.empty;
  report.volume_bytes = double(input.volume_bytes);
  report.volume_voxels = double(input.volume.voxel_count());
  return report;
}

int render_on_rank(const ClusterRenderRequest& request, MpiCommunicator& mpi) {
  StrategyChoice choice;
  try {
    choice = parse_strategy_choice(request.composite, request.radix_k);
  } catch (const std::invalid_argument& e) {
    throw InputError(std::string("--composite: ") + e.what());
  }
  Scene scene = request.prepare_scene();
  check_output_paths(request.outputs, scene.stereo.mode);
  const bool talk = !request.quiet && mpi.rank() == 0;
  MultiDeviceOptions options{request.devices, request.bricks_per_device, fault_from_environment(), mpi.rank(),
                             mpi.size()};
  auto start = std::chrono::steady_clock::now();
  ClusterVolume input = load_cluster_volume(scene, options, mpi);
  const Volume& volume = input.volume;
  if (talk)
    for (const std::string& warning : input.warnings) std::cerr << "strata: warning: " << warning << "\n";

  vk::Instance instance;
  std::optional<MultiDeviceRenderer> renderer;
  if (input.partition)
    renderer.emplace(instance, volume, scene.transfer_function, std::move(*input.partition), options);
  else
    renderer.emplace(instance, volume, scene.transfer_function, options);
  RenderReport report = start_report(*renderer, scene, input, request.devices * mpi.size());
  report.startup_ms = ms_since(start);

  const std::vector<EyeView> views = eye_views(scene);
  std::vector<CameraRays> rays;
  std::vector<CompositeOrder> orders;
  for (const EyeView& view : views) {
    rays.push_back(view.rays);
    orders.push_back(composite_order(*renderer, options, volume, scene, view));
  }
  StrategySelector selector(choice);
  CountingCommunicator counted(mpi);
  RankFrames mine;
  RenderedViews images;
  images.eyes.resize(views.size());
  for (int i = 0; i < request.frames; ++i) {
    MultiDeviceFrame frame = renderer->render(rays, scene.width, scene.height, scene.render);
    mpi.barrier();  // waiting for the slowest rank's render is not compositing time
    counted.reset();
    auto composite_start = std::chrono::steady_clock::now();
    for (std::size_t eye = 0; eye < views.size(); ++eye) {
      std::vector<PartialImage>& partials = eye == 0 ? frame.partials : frame.second_eye_partials;
      images.eyes[eye] =
          selector.composite(counted, own_partials(partials, options), orders[eye], scene.width, scene.height);
    }
    mine.composite_ms.push_back(ms_since(composite_start));
    mine.render_ms.push_back(frame.render_ms);
    mine.bytes.push_back(double(counted.bytes_sent()));
    report.frames.push_back({frame.render_ms, frame.readback_ms, mine.composite_ms.back(), frame.samples});
    for (const std::string& event : frame.events)
      if (!request.quiet) std::cerr << "strata: rank " << mpi.rank() << ": " << event << "\n";
    if (i == 0 && talk && !selector.decision().empty()) std::cerr << "strata: " << selector.decision() << "\n";
  }
  report.composite_strategy = to_string(*selector.kind());
  report.ranks = gather_rank_records(mpi, summary_of(mpi.rank(), mine, input));
  report.devices_lost = renderer->devices_lost();
  report.uploads = renderer->uploads();
  if (mpi.rank() == 0) {
    std::vector<std::string> written = write_views(images, scene.stereo.mode, scene.render.background, request.outputs);
    if (!request.stats.empty()) write_stats_json(report, request.stats);
    if (talk) {
      std::cout << summary_line(report) << " on " << mpi.size() << " ranks, " << report.composite_strategy << "\n";
      for (const std::string& out : written) std::cout << "wrote " << out << "\n";
    }
  }
  return validation_exit_code(instance);
}

}  // namespace

int run_cluster_render(const ClusterRenderRequest& request) {
  MpiSession session(nullptr, nullptr);
  MpiCommunicator mpi;
  try {
    return render_on_rank(request, mpi);
  } catch (const InputError& e) {
    // Every rank reads the same input and fails the same way: one line, from rank 0.
    if (mpi.rank() == 0) std::cerr << "strata: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "strata: rank " << mpi.rank() << ": " << e.what() << "\n";
    MpiSession::abort(kExitFailure);
  }
}

}  // namespace strata::app
