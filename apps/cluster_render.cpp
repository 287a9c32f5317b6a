#include "cluster_render.hpp"

#include <chrono>
#include <iostream>
#include <optional>

#include "cluster_agreement.hpp"
#include "cluster_exchange.hpp"
#include "cluster_start.hpp"
#include "cluster_time_render.hpp"
#include "cluster_volume.hpp"
#include "commands.hpp"
#include "frame_plan.hpp"
#include "output_files.hpp"
#include <strata/mpi/mpi_communicator.hpp>
#include <strata/render/multi_device_renderer.hpp>
#include "render_report.hpp"
#include <strata/composite/strategy_selector.hpp>
#include "view_outputs.hpp"
#include <strata/io/volume_sequence.hpp>
#include <strata/vk/instance.hpp>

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
          double(input.volume.voxels().size() / voxel_size(input.volume.type))};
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
  report.empty_bricks = renderer.empty_bricks();
  report.volume_bytes = double(input.volume_bytes);
  report.volume_voxels = double(input.volume.voxel_count());
  return report;
}

// A static volume: every frame is rendered in a step (whose agreement is also the barrier that
// keeps a slower rank's render out of composite_ms), then composited; rank 0 writes at the end.
int render_static(const ClusterRenderRequest& request, const ClusterStart& start, RankAgreement& agreement,
                  MpiCommunicator& mpi) {
  const Scene& scene = start.scene;
  const int frames = int(start.plan.steps.size());
  const bool talk = !request.quiet && mpi.rank() == 0;
  auto startup = std::chrono::steady_clock::now();
  ClusterVolume input = load_cluster_volume(scene, start.options, agreement);
  if (talk)
    for (const std::string& warning : input.warnings) std::cerr << "strata: warning: " << warning << "\n";

  RendererOptions options = cluster_renderer_options(request, start, mpi);
  options.residency = Residency::automatic;  // one step: nothing to stream
  options.partition = Partition::bricks;
  std::optional<vk::Instance> instance;
  std::optional<Renderer> renderer;
  RenderReport report;
  agreement.step([&] {
    instance.emplace();
    if (input.partition)
      renderer.emplace(*instance, input.volume, scene.transfer_function, std::move(*input.partition), options);
    else
      renderer.emplace(*instance, input.volume, scene.transfer_function, options);
    report = start_report(renderer->devices(), scene, input, request.devices * mpi.size());
  });
  report.startup_ms = ms_since(startup);

  const View view = view_of(scene);
  RankFrames mine;
  std::vector<std::string> events;
  Frame frame;  // reused frame after frame: a fresh image would fault its pages in again
  for (int i = 0; i < frames; ++i) {
    MultiDeviceFrame partials = agreement.step([&] { return renderer->render_partials(view); });
    renderer->composite(partials, view, frame);
    mine.composite_ms.push_back(frame.stats.composite_ms);
    mine.render_ms.push_back(frame.stats.render_ms);
    mine.bytes.push_back(double(frame.stats.bytes_sent));
    report.frames.push_back({frame.stats.render_ms, frame.stats.readback_ms, frame.stats.composite_ms,
                             frame.stats.samples});
    for (const std::string& event : frame.stats.events) {
      events.push_back(event);
      if (!request.quiet) std::cerr << "strata: rank " << mpi.rank() << ": " << event << "\n";
    }
    if (i == 0 && talk && !renderer->strategy()->decision().empty())
      std::cerr << "strata: " << renderer->strategy()->decision() << "\n";
  }
  report.composite_strategy = to_string(*renderer->strategy()->kind());
  report.composite_decision = renderer->strategy()->decision();
  report.uploads = renderer->devices().uploads();
  gather_rank_shares(mpi, {summary_of(mpi.rank(), mine, input), renderer->devices().devices_lost(), events}, report);
  agreement.step([&] {  // rank 0 writes, all or nothing; a failure there is every rank's exit code
    if (mpi.rank() != 0) return;
    OutputSet outputs;
    std::vector<std::string> written = write_views(outputs, RenderedViews{frame.eyes}, scene.stereo.mode,
                                                   scene.render.background,
                                                   frame_outputs(request.outputs, first_step_number(scene)));
    if (!request.stats.empty()) write_stats_json(outputs, report, request.stats);
    outputs.commit();
    if (talk) {
      std::cout << summary_line(report) << " on " << mpi.size() << " ranks, " << report.composite_strategy << "\n";
      for (const std::string& out : written) std::cout << "wrote " << out << "\n";
    }
  });
  return validation_exit_code(*instance);
}

}  // namespace

int run_cluster_render(const ClusterRenderRequest& given) {
  MpiSession session(nullptr, nullptr);
  MpiCommunicator mpi;
  // Rank 0 writes every output; the others never look at the paths, which their nodes may lack.
  ClusterRenderRequest request = given;
  if (mpi.rank() != 0) request.outputs.clear(), request.stats.clear();
  RankAgreement agreement(mpi);
  try {
    ClusterStart start = start_cluster_render(request, agreement);
    if (start.time_steps > 1) return render_time_varying_on_rank(request, start, agreement, mpi);
    return render_static(request, start, agreement, mpi);
  } catch (const AgreedFailure& e) {
    if (!e.line().empty()) std::cerr << "strata: " << e.line() << "\n";
    return e.exit_code();
  } catch (...) {
    // Outside a step, in a collective: the other ranks cannot learn of it and would wait forever.
    std::cerr << "strata: rank " << mpi.rank() << ": " << failure_of(std::current_exception()).message << "\n";
    MpiSession::abort(kExitFailure);
  }
}

}  // namespace strata::app
