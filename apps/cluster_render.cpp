#include "cluster_render.hpp"

#include <chrono>
#include <cstring>
#include <iostream>

#include "commands.hpp"
#include "counting_communicator.hpp"
#include "mpi_communicator.hpp"
#include "multi_device_renderer.hpp"
#include "render_report.hpp"
#include "screen_footprint.hpp"
#include "strategy_selector.hpp"
#include "visibility_order.hpp"
#include "vulkan/instance.hpp"

namespace strata::app {
namespace {

double ms_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

// The same on every rank: computed from the partition and the camera, never from pixels, so every
// rank agrees on who takes part without a message.
CompositeOrder composite_order(const MultiDeviceRenderer& renderer, const MultiDeviceOptions& options,
                               const Volume& volume, const Scene& scene, const CameraRays& rays) {
  const BrickPartition& partition = renderer.partition();
  CompositeOrder order;
  order.front_to_back_bricks = visibility_order(partition, volume, scene.camera);
  const int per_rank = rank_bricks(options, 0).second;
  for (const Brick& brick : partition.bricks()) {
    order.brick_rank.push_back(brick.id / per_rank);
    auto [lo, hi] = partition.world_bounds(brick.id, volume);
    order.brick_active.push_back(!brick.empty && !screen_footprint(rays, scene.width, scene.height, lo, hi).empty());
  }
  return order;
}

std::vector<PartialImage> own_partials(MultiDeviceFrame& frame, const MultiDeviceOptions& options) {
  auto [first, last] = rank_bricks(options, options.rank);
  std::vector<PartialImage> local;
  for (int id = first; id < last; ++id) local.push_back(std::move(frame.partials[std::size_t(id)]));
  return local;
}

// Every rank's medians to rank 0, as three doubles; rank 0 returns all of them.
std::vector<RankRecord> gather_rank_records(Communicator& communicator, const RankRecord& mine) {
  if (communicator.rank() != 0) {
    const double values[3] = {mine.render_ms, mine.composite_ms, mine.bytes_sent};
    std::vector<std::byte> message(sizeof(values));
    std::memcpy(message.data(), values, sizeof(values));
    communicator.send(0, std::move(message));
    return {};
  }
  std::vector<RankRecord> records{mine};
  for (int r = 1; r < communicator.size(); ++r) {
    std::vector<std::byte> message = communicator.receive(r);
    double values[3];
    if (message.size() != sizeof(values)) throw std::runtime_error("rank records: a malformed message");
    std::memcpy(values, message.data(), sizeof(values));
    records.push_back({r, values[0], values[1], values[2]});
  }
  return records;
}

struct RankFrames {
  std::vector<double> render_ms, composite_ms, bytes;
};

RankRecord summary_of(int rank, const RankFrames& frames) {
  return {rank, median(frames.render_ms), median(frames.composite_ms), median(frames.bytes)};
}

int render_on_rank(const ClusterRenderRequest& request, MpiCommunicator& mpi) {
  StrategyChoice choice;
  try {
    choice = parse_strategy_choice(request.composite, request.radix_k);
  } catch (const std::invalid_argument& e) {
    throw InputError(std::string("--composite: ") + e.what());
  }
  check_output_paths(request.outputs);
  Scene scene = request.prepare_scene();
  // Hook: stereo would composite each eye's partials (frame.second_eye_partials) the same way.
  if (scene.stereo.mode != StereoMode::mono) throw InputError("--stereo: not supported with --mpi yet");
  const bool talk = !request.quiet && mpi.rank() == 0;
  Volume volume = make_volume(scene);
  if (talk)
    for (const std::string& warning : volume.warnings) std::cerr << "strata: warning: " << warning << "\n";

  auto start = std::chrono::steady_clock::now();
  vk::Instance instance;
  MultiDeviceOptions options{request.devices, request.bricks_per_device, fault_from_environment(), mpi.rank(),
                             mpi.size()};
  MultiDeviceRenderer renderer(instance, volume, scene.transfer_function, options);
  RenderReport report;
  report.renderer = "gpu";
  report.device = renderer.device_name();
  report.devices = request.devices * mpi.size();
  report.width = scene.width;
  report.height = scene.height;
  report.step = scene.render.step;
  report.bricks = int(renderer.partition().bricks().size());
  for (const Brick& brick : renderer.partition().bricks()) report.empty_bricks += brick.empty;
  report.startup_ms = ms_since(start);

  CameraRays rays = camera_rays(scene.camera, scene.width, scene.height);
  const CompositeOrder order = composite_order(renderer, options, volume, scene, rays);
  StrategySelector selector(choice);
  CountingCommunicator counted(mpi);
  RankFrames mine;
  Image image;
  for (int i = 0; i < request.frames; ++i) {
    MultiDeviceFrame frame = renderer.render(rays, scene.width, scene.height, scene.render);
    mpi.barrier();  // waiting for the slowest rank's render is not compositing time
    counted.reset();
    auto composite_start = std::chrono::steady_clock::now();
    image = selector.composite(counted, own_partials(frame, options), order, scene.width, scene.height);
    mine.composite_ms.push_back(ms_since(composite_start));
    mine.render_ms.push_back(frame.render_ms);
    mine.bytes.push_back(double(counted.bytes_sent()));
    report.frames.push_back({frame.render_ms, frame.readback_ms, mine.composite_ms.back(), frame.samples});
    for (const std::string& event : frame.events)
      if (!request.quiet) std::cerr << "strata: rank " << mpi.rank() << ": " << event << "\n";
    if (i == 0 && talk && !selector.decision().empty()) std::cerr << "strata: " << selector.decision() << "\n";
  }
  report.composite_strategy = to_string(*selector.kind());
  report.ranks = gather_rank_records(mpi, summary_of(mpi.rank(), mine));
  report.devices_lost = renderer.devices_lost();
  report.uploads = renderer.uploads();
  if (mpi.rank() == 0) {
    write_outputs(image, scene.render.background, request.outputs);
    if (!request.stats.empty()) write_stats_json(report, request.stats);
    if (talk) {
      std::cout << summary_line(report) << " on " << mpi.size() << " ranks, " << report.composite_strategy << "\n";
      for (const std::string& out : request.outputs) std::cout << "wrote " << out << "\n";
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
