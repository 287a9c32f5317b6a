#pragma once
// The first steps of every rank of a cluster render: the scene prepared from the request, the flags
// checked, and both compared with rank 0's (cluster_settings.hpp), so that everything after starts
// from the same scene and settings on every rank. Rank 0 alone checks the outputs: it writes them.
#include "cluster_agreement.hpp"
#include "cluster_render.hpp"
#include "frame_plan.hpp"
#include <strata/render/multi_device_renderer.hpp>
#include <strata/render/renderer.hpp>
#include <strata/core/scene.hpp>
#include <strata/composite/strategy_selector.hpp>

namespace strata::app {

struct ClusterStart {
  Scene scene;
  StrategyChoice choice;
  int time_steps = 1;          // count_time_steps: more than 1 plays the sequence
  FramePlan plan;              // from rank 0's outputs on rank 0; the others have none
  MultiDeviceOptions options;  // devices, bricks, fault, rank and ranks
};

// Called by every rank; throws AgreedFailure on every rank when any rank's input is bad or differs.
ClusterStart start_cluster_render(const ClusterRenderRequest& request, RankAgreement& agreement);

// The renderer's options on this rank: the request's devices and residency, the scene's settings,
// and sort-last across `communicator` with the chosen strategy.
RendererOptions cluster_renderer_options(const ClusterRenderRequest& request, const ClusterStart& start,
                                         Communicator& communicator);

}  // namespace strata::app
