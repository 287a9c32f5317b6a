#include "cluster_start.hpp"

#include "cluster_settings.hpp"
#include "fault_injection.hpp"
#include "output_files.hpp"
#include "view_outputs.hpp"
#include <strata/io/volume_sequence.hpp>

namespace strata::app {
namespace {

// The flags that change the partition, the exchange or the frames; not --residency, --prefetch or
// --device-memory, which only change how a rank holds its steps.
void add_flag_settings(Settings& s, const ClusterRenderRequest& request, int time_steps) {
  s.add("--devices", request.devices);
  s.add("--bricks-per-device", request.bricks_per_device);
  s.add("--composite", request.composite);
  s.add("--radix-k", request.radix_k);
  s.add("--partition", to_string(request.partition));
  s.add("--frames", request.frames);
  s.add("volume time steps", time_steps);
}

}  // namespace

ClusterStart start_cluster_render(const ClusterRenderRequest& request, RankAgreement& agreement) {
  const Communicator& communicator = agreement.communicator();
  Settings settings;
  ClusterStart start = agreement.step([&] {
    ClusterStart s;
    try {
      s.choice = parse_strategy_choice(request.composite, request.radix_k);
    } catch (const std::invalid_argument& e) {
      throw InputError(std::string("--composite: ") + e.what());
    }
    s.scene = request.prepare_scene();
    check_output_paths(request.outputs, s.scene.stereo.mode);  // rank 0 only: the others have none
    if (!request.stats.empty()) OutputSet::check_target("--stats", request.stats);
    s.time_steps = count_time_steps(s.scene);
    s.plan = plan_frames(request.frames, s.time_steps, request.outputs);
    s.options = MultiDeviceOptions{request.devices, request.bricks_per_device, fault_from_environment(),
                                   communicator.rank(), communicator.size()};
    settings = scene_settings(s.scene);
    add_flag_settings(settings, request, s.time_steps);
    return s;
  });
  agree_on_settings(agreement, settings);
  return start;
}

RendererOptions cluster_renderer_options(const ClusterRenderRequest& request, const ClusterStart& start,
                                         Communicator& communicator) {
  RendererOptions options;
  options.devices = start.options.devices;
  options.bricks_per_device = start.options.bricks_per_device;
  options.fault = start.options.fault;
  options.residency = request.residency;
  options.prefetch = request.prefetch;
  options.partition = request.partition;
  options.device_memory = request.device_memory;
  options.settings = start.scene.render;
  options.communicator = &communicator;
  options.strategy = start.choice;
  return options;
}

}  // namespace strata::app
