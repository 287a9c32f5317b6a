#include "cluster_render.hpp"

#include <chrono>
#include <cstring>
#include <iostream>
#include <optional>

#include "cluster_exchange.hpp"
#include "cluster_time_render.hpp"
#include "cluster_volume.hpp"
#include "commands.hpp"
#include "counting_communicator.hpp"
#include "eye_views.hpp"
#include "frame_plan.hpp"
#include "mpi_communicator.hpp"
#include "multi_device_renderer.hpp"
#include "render_report.hpp"
#include "screen_footprint.hpp"
#include "strategy_selector.hpp"
#include "view_outputs.hpp"
#include "visibility_order.hpp"
#include "volume_sequence.hpp"
#include "vulkan/instance.hpp"

namespace strata::app {
namespace {

double ms_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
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
  if (count_time_steps(scene) > 1) return render_time_varying_on_rank(request, scene, mpi);
  const int frames = int(plan_frames(request.frames, 1, request.outputs).steps.size());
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
  for (int i = 0; i < frames; ++i) {
    MultiDeviceFrame frame = renderer->render(rays, scene.width, scene.height, scene.render);
    mpi.barrier();  // waiting for the slowest rank's render is not compositing time
    counted.reset();
    auto composite_start = std::chrono::steady_clock::now();
    for (std::size_t eye = 0; eye < views.size(); ++eye) {
      std::vector<PartialImage>& partials = eye == 0 ? frame.partials : frame.second_eye_partials;
      // Into last frame's image: a fresh one would fault its pages in again.
      selector.composite(counted, own_partials(partials, options), orders[eye], scene.width, scene.height,
                         images.eyes[eye]);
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
