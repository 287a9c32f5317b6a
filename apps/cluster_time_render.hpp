#pragma once
// Time-varying volumes under `strata render --mpi`. With --partition bricks every step is split over
// all ranks' devices and composited across ranks as a static volume is (cluster_render.cpp); with
// --partition time each rank owns a contiguous range of the steps (its devices split it further),
// renders those frames whole and sends them to rank 0, which writes every frame. Ranks read whole
// steps here, not only their bricks (reading by offset is for single-step volumes, cluster_volume.hpp).
// Every step a rank can fail on alone (the sequence's first step, the renderer, each frame or round,
// rank 0's writes) is a step of `agreement` (cluster_agreement.hpp).
#include "cluster_agreement.hpp"
#include "cluster_render.hpp"
#include "cluster_start.hpp"
#include <strata/mpi/mpi_communicator.hpp>

namespace strata::app {

int render_time_varying_on_rank(const ClusterRenderRequest& request, const ClusterStart& start,
                                RankAgreement& agreement, MpiCommunicator& mpi);

}  // namespace strata::app
