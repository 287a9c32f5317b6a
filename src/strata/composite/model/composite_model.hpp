#pragma once
// A cost model of Strata's compositing strategies, to predict what a strategy costs at rank counts
// and image sizes this machine cannot run (R up to 4096, images up to 8192^2), and to let
// `--composite auto` choose without timing every strategy. It replays the rounds the strategies in
// strategies/ run (the same folds, the same radix-k factors, the same pieces and the gather on rank
// 0) on one typical rank, with three assumptions: the ranks are in step (a round ends when its
// slowest member does, and members are alike), a layer's active pixels are spread evenly over its
// bounding rectangle's share of each piece, and sending, receiving and blending do not overlap (each
// round encodes every send, then receives, then blends, as exchange.cpp does). docs/compositing-model.md
// gives the derivation, the parameters and how far it is from measurement. Pure functions, no state.
#include <string>
#include <vector>

#include "strata/composite/strategies/strategy.hpp"

namespace strata::model {

// Seconds per pixel of the codec and blend in src/strata/composite/ (RGBA32F, one thread), measured
// by calibrate_pixel_costs (calibration.hpp).
struct PixelCosts {
  double blend_dense = 0.0;    // a pixel of a rank's own dense layer blended (blend_behind, dense)
  double blend_active = 0.0;   // a received active pixel blended (blend_behind of a RunView)
  double encode_scan = 0.0;    // a pixel of the layer's rectangle tested for the runs (encode_runs)
  double encode_active = 0.0;  // an active pixel copied into the message, beyond its scan
  double decode_active = 0.0;  // an active pixel of a received message (RunView: runs checked, read in place)
  double copy = 0.0;           // a pixel written whole: a blend's result cleared, rank 0's image pasted
};

// Latency plus bandwidth per link, with an injection limit per node shared by its ranks (LogGP's
// terms without the gap). A message from a rank costs `latency` of its time (the messages of a round
// are posted one after another) and then moves at the link rate; the node's NIC moves at most
// `injection_bytes_per_s` in each direction for all its ranks together.
struct Network {
  std::string name;
  double latency_s = 1e-6;
  double link_bytes_per_s = 12.5e9;
  double injection_bytes_per_s = 12.5e9;
  int ranks_per_node = 1;
  // Cores that the ranks of a node share for blending and coding; 0: a core per rank. Fewer cores
  // than ranks stretch every rank's compute by ranks_per_node / cores (this machine: 2 cores).
  int cores_per_node = 0;
};

// The active pixels of a layer that merges a share s = m / R of the ranks (m consecutive ranks in the
// visibility order, a kd subtree: a volume's bricks), as fractions of the image: `active` pixels that
// are not transparent, `rect` the layer's bounding rectangle. Measured from real partial images at a
// few shares (active_fractions.hpp) and interpolated in log-log; below the smallest share the first
// segment's slope carries on (2/3 for a brick's footprint of a cube), above s = 1 they hold.
struct CoveragePoint {
  double share = 1.0;
  double active = 1.0;
  double rect = 1.0;
};
struct Coverage {
  std::string name;
  std::vector<CoveragePoint> points;  // ascending shares; at least one
  // When true, shares are m (a count of layers), not m / R: layers that do not shrink as R grows,
  // as the synthetic layers of `strata bench composite-ranks` (each 60% of the image whatever R is).
  bool per_layer = false;
  // Fractions at m merged layers of `ranks`.
  double active_at(double m, int ranks) const;
  double rect_at(double m, int ranks) const;
};

struct Scenario {
  int ranks = 2;
  int width = 1024, height = 1024;
  int radix_k = 4;
  // Whether the nearest layer is on rank 0, so that tree ends there with nothing to gather (true of
  // the benchmarks' identity order; in a renderer's order the nearest rank is any rank).
  bool root_is_nearest = false;
};

struct Phase {
  std::string name;      // "fold", "round k=4", "gather"
  double compute_s = 0.0;
  double network_s = 0.0;
  double bytes_sent = 0.0;  // by the typical sending rank of this phase
  int messages = 0;         // sent by that rank
};

struct Prediction {
  StrategyKind kind = StrategyKind::direct;
  double seconds = 0.0;             // rank 0's wall time, from the start to the finished image
  double bytes_sent_per_rank = 0.0;      // mean over ranks
  double bytes_received_per_rank = 0.0;  // mean over ranks (equal to sent: every byte sent arrives)
  double root_bytes_received = 0.0;      // what rank 0 alone takes in (the gather)
  double messages_per_rank = 0.0;        // mean over ranks
  std::vector<Phase> phases;
};

Prediction predict(StrategyKind kind, const Scenario& scenario, const PixelCosts& costs, const Network& network,
                   const Coverage& coverage);

// Every strategy, fastest first (ties in StrategyKind's order).
std::vector<Prediction> rank_strategies(const Scenario& scenario, const PixelCosts& costs, const Network& network,
                                        const Coverage& coverage);

}  // namespace strata::model
