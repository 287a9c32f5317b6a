#pragma once
// The model's parameters as chosen for this project (docs/compositing-model.md says where each
// figure comes from): per-pixel costs measured on the development machine, two example networks,
// this machine's own ranks, and coverage curves measured from rendered partial images.
#include "strata/composite/model/composite_model.hpp"

namespace strata::model {

// `strata bench composite-model --calibrate` on the 2-core development machine (one thread).
PixelCosts development_machine_costs();

// 100 Gb/s InfiniBand (EDR / HDR100): 1 us, 12.5 GB/s per link and per node (one HCA), 4 ranks per
// node (one per GPU).
Network infiniband_100g();
// 10 Gigabit Ethernet with MPI over TCP: 20 us, 1.25 GB/s per link and per node, 4 ranks per node.
Network ethernet_10g();
// R ranks on this machine's 2 cores (Open MPI shared memory, or in-process threads with
// `in_process`: messages moved, not copied): every rank on one node, copies at memory speed.
Network this_machine(int ranks, bool in_process);

// Coverage measured from the partials of 64 bricks (`strata render --devices 8 --bricks-per-device 8
// --partials`): the ml256 benchmark scene (dense: most of the image) and scenes/sparse.json (a small
// sphere).
Coverage ml256_coverage();
Coverage sparse_coverage();
// Every pixel of every layer active: no compression, the classic analyses' case.
Coverage full_coverage();

}  // namespace strata::model
