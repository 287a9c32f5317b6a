#include "cluster_time_render.hpp"

#include <chrono>
#include <iostream>
#include <optional>

#include "cluster_exchange.hpp"
#include "cluster_settings.hpp"
#include "commands.hpp"
#include <strata/composite/composite.hpp>
#include <strata/composite/counting_communicator.hpp>
#include "frame_plan.hpp"
#include "output_files.hpp"
#include <strata/composite/strategy_selector.hpp>
#include "view_outputs.hpp"
#include <strata/io/volume_sequence.hpp>
#include <strata/vk/instance.hpp>

namespace strata::app {
namespace {

double ms_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

struct TimeRun {
  const ClusterRenderRequest& request;
  const Scene& scene;
  MpiCommunicator& mpi;
  RankAgreement& agreement;
  const VolumeSequence& sequence;
  const FramePlan& plan;
  RendererOptions options;
  View view;
  RenderReport report;
  std::vector<double> render_ms, composite_ms, bytes;
  std::vector<std::string> events;
  RenderedViews last;  // without frame patterns, rank 0 writes the last frame only
  OutputSet outputs;   // rank 0's files, renamed together once the last is written

  void write(const FrameImages& frame) {
    RenderedViews v{frame.eyes};
    if (plan.per_frame_outputs)
      write_views(outputs, v, scene.stereo.mode, scene.render.background,
                  frame_outputs(request.outputs, sequence.step_number(frame.step)));
    if (frame.frame + 1 == int(plan.steps.size()) || !plan.per_frame_outputs) last = std::move(v);
  }
  void record(const Frame& frame, double composite) {
    const FrameStats& stats = frame.stats;
    render_ms.push_back(stats.render_ms);
    report.frames.push_back({stats.render_ms, stats.readback_ms, composite, stats.samples, stats.upload_wait_ms,
                             double(stats.uploaded_bytes), frame.step});
    for (const std::string& event : stats.events) {
      events.push_back(event);
      if (!request.quiet) std::cerr << "strata: rank " << mpi.rank() << ": " << event << "\n";
    }
  }
};

// --partition bricks: each step composited across ranks like a static volume. Rank 0's writes are
// deferred to the next frame's step, so the others do not wait for them.
void play_bricks(TimeRun& run, Renderer& renderer) {
  Frame frame;  // reused step after step: a fresh image would fault its pages in again
  for (std::size_t i = 0; i < run.plan.steps.size(); ++i) {
    View view = run.view;
    view.step = run.plan.steps[i];
    MultiDeviceFrame partials = run.agreement.step([&] { return renderer.render_partials(view); });
    renderer.composite(partials, view, frame);
    frame.index = int(i);
    run.composite_ms.push_back(frame.stats.composite_ms);
    run.bytes.push_back(double(frame.stats.bytes_sent));
    run.record(frame, frame.stats.composite_ms);
    if (run.mpi.rank() == 0) run.agreement.defer([&] { run.write(FrameImages{frame.index, frame.step, frame.eyes}); });
  }
}

// --partition time: round j renders the j-th own frame of every device of every rank; each rank sends
// its frames of the round to rank 0 in one message. The frame lists follow from the plan and the step
// ranges alone, so every rank knows how many rounds there are. A round's render is a step: a bad
// time step in one rank's range stops every rank before any waits for that rank's frames.
void play_time(TimeRun& run, Renderer& renderer) {
  const int steps = run.sequence.steps(), ranks = run.mpi.size(), devices = run.options.devices;
  auto owner = [&](int step) {  // rank * devices + device, by the renderer's own division
    for (int r = 0; r < ranks; ++r)
      for (int d = 0; d < devices; ++d) {
        auto [first, last] = time_partition_range(steps, r, ranks, d, devices);
        if (step >= first && step < last) return r * devices + d;
      }
    return 0;
  };
  std::vector<std::vector<int>> frames_of(std::size_t(ranks * devices));
  for (std::size_t i = 0; i < run.plan.steps.size(); ++i) frames_of[std::size_t(owner(run.plan.steps[i]))].push_back(int(i));
  std::size_t rounds = 0;
  for (const auto& list : frames_of) rounds = std::max(rounds, list.size());
  for (std::size_t j = 0; j < rounds; ++j) {
    std::vector<int> batch, steps_of_batch;
    for (int d = 0; d < devices; ++d) {
      const auto& list = frames_of[std::size_t(run.mpi.rank() * devices + d)];
      if (j < list.size()) batch.push_back(list[j]), steps_of_batch.push_back(run.plan.steps[std::size_t(list[j])]);
    }
    std::vector<FrameImages> mine;
    run.agreement.step([&] {
      renderer.render_steps(steps_of_batch, run.view, [&](Frame& frame) {
        run.record(frame, 0.0);
        mine.push_back(FrameImages{batch[std::size_t(frame.index)], frame.step, frame.eyes});
      });
    });
    if (run.mpi.rank() != 0) {
      std::vector<std::byte> message = encode_frames(mine);
      run.bytes.push_back(double(message.size()));
      run.mpi.send(0, std::move(message));
      continue;
    }
    std::vector<std::vector<std::byte>> theirs;
    for (int r = 1; r < ranks; ++r) theirs.push_back(run.mpi.receive(r));
    run.agreement.defer([&] {
      for (const FrameImages& f : mine) run.write(f);
      for (const std::vector<std::byte>& message : theirs)
        for (const FrameImages& f : decode_frames(message)) run.write(f);
    });
  }
}

}  // namespace

int render_time_varying_on_rank(const ClusterRenderRequest& request, const ClusterStart& start,
                                RankAgreement& agreement, MpiCommunicator& mpi) {
  const Scene& scene = start.scene;
  auto startup = std::chrono::steady_clock::now();
  std::optional<VolumeSequence> sequence;
  Settings shape = agreement.step([&] {
    sequence.emplace(scene);
    Settings s;
    add_volume_settings(s, sequence->description());
    return s;
  });
  agree_on_settings(agreement, shape);
  const FramePlan& plan = start.plan;
  RendererOptions options = cluster_renderer_options(request, start, mpi);
  std::optional<vk::Instance> instance;
  std::optional<Renderer> built;
  agreement.step([&] {
    instance.emplace();
    built.emplace(*instance, *sequence, scene.transfer_function, options);
  });
  Renderer& renderer = *built;
  const MultiDeviceRenderer& devices = renderer.devices();
  TimeRun run{request, scene, mpi, agreement, *sequence, plan, options, view_of(scene), {}, {}, {}, {}, {}, {}, {}};
  RenderReport& report = run.report;
  report.renderer = "gpu";
  report.device = devices.device_name();
  report.devices = request.devices * mpi.size();
  report.width = scene.width;
  report.height = scene.height;
  report.step = scene.render.step;
  report.bricks = int(devices.partition().bricks().size());
  report.time_steps = sequence->steps();
  report.residency = to_string(devices.residency().mode);
  report.slots_per_brick = devices.residency().slots;
  report.partition = to_string(options.partition);
  report.transfer_queues = devices.transfer_queue_descriptions();
  report.startup_ms = ms_since(startup);

  if (options.partition == Partition::time) {
    play_time(run, renderer);
    report.composite_strategy = "gather on rank 0";
  } else {
    play_bricks(run, renderer);
    report.composite_strategy = to_string(*renderer.strategy()->kind());
    report.composite_decision = renderer.strategy()->decision();
  }
  agreement.step([] {});  // the last frame's writes on rank 0, before the others take part in more
  RankRecord mine{mpi.rank(), median(run.render_ms), median(run.composite_ms), median(run.bytes), 0.0,
                  double(sequence->description().voxel_count())};
  report.uploads = devices.uploads();
  report.volume_voxels = double(sequence->description().voxel_count());
  gather_rank_shares(mpi, {mine, devices.devices_lost(), run.events}, report);
  agreement.step([&] {
    if (mpi.rank() != 0) return;
    if (!plan.per_frame_outputs)
      write_views(run.outputs, run.last, scene.stereo.mode, scene.render.background,
                  frame_outputs(request.outputs, sequence->step_number(plan.steps.back())));
    if (!request.stats.empty()) write_stats_json(run.outputs, report, request.stats);
    run.outputs.commit();
    if (!request.quiet)
      std::cout << summary_line(report) << " on " << mpi.size() << " ranks, " << report.composite_strategy << ", "
                << plan.steps.size() << " frames of " << sequence->steps() << " time steps, "
                << run.outputs.targets().size() << " files written\n";
  });
  return validation_exit_code(*instance);
}

}  // namespace strata::app
