#include "strata/composite/model/composite_model.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace strata::model {
namespace {

constexpr double kPixelBytes = 16.0;   // RGBA32F
constexpr double kHeaderBytes = 24.0;  // run_length_codec.cpp: six ints
constexpr double kRunBytes = 4.0;

// log-log interpolation of one field between the points; below the first share the first segment's
// slope carries on, beyond the last share the last value holds.
double interpolate(const std::vector<CoveragePoint>& points, double share, double CoveragePoint::*field) {
  if (points.empty()) throw std::invalid_argument("coverage: no points");
  if (points.size() == 1 || share >= points.back().share) return std::min(1.0, points.back().*field);
  std::size_t i = 1;
  while (i + 1 < points.size() && points[i].share < share) ++i;
  const CoveragePoint &a = points[i - 1], &b = points[i];
  const double slope = std::log(b.*field / a.*field) / std::log(b.share / a.share);
  return std::min(1.0, a.*field * std::pow(share / a.share, slope));
}

// The part of a layer inside one piece, under the even-spread assumption.
struct Crop {
  double rect_pixels = 0.0;    // the layer's bounding rectangle inside the piece
  double active_pixels = 0.0;  // its active pixels there
  double rows = 0.0;           // rows of that rectangle, in a piece it meets
  double meets = 1.0;          // the chance that the rectangle meets the piece at all
  double message_bytes() const {
    if (rect_pixels <= 0.0) return kHeaderBytes;
    // A fully active rectangle is one run pair; otherwise about one active run per row (a footprint
    // is convex), so two counts per row. A piece the rectangle misses carries the header alone.
    const double runs = active_pixels >= rect_pixels ? 2.0 : 2.0 + 2.0 * rows;
    return kHeaderBytes + meets * kRunBytes * runs + kPixelBytes * active_pixels;
  }
};

// One typical rank's progress through a strategy: `merged` layers blended into its layer, which
// covers a piece of `piece_w` x `piece_h` pixels (the region of exchange.hpp).
class Replay {
 public:
  Replay(const Scenario& s, const PixelCosts& c, const Network& n, const Coverage& v)
      : s_(s), c_(c), n_(n), v_(v), piece_w_(s.width), piece_h_(s.height) {
    ranks_per_node_ = std::max(1, std::min(n.ranks_per_node, s.ranks));
    nodes_ = (s.ranks + ranks_per_node_ - 1) / ranks_per_node_;
  }

  // A fold: `senders` ranks hand their whole layer (this piece) to a neighbour, which blends it.
  void fold(int senders, double merged_after, const std::string& name) {
    const Crop sent = crop(merged_, 1.0);
    Phase phase{name};
    phase.compute_s = stretch(2 * senders) * (encode(sent) + decode_blend(sent, 1) + clear(merged_after, 1.0));
    phase.network_s = transfer(senders, 1, sent.message_bytes());
    add(phase, senders, 1, sent.message_bytes());
    merged_ = merged_after;
  }

  // A radix-k round: every one of `members` ranks sends k - 1 pieces of its region and blends k layers
  // over its own piece, which becomes its region.
  void round(int members, int k) {
    const Crop sent = crop(merged_, 1.0 / k);
    Phase phase{"round k=" + std::to_string(k)};
    phase.compute_s = stretch(members) * ((k - 1) * encode(sent) + decode_blend(sent, k - 1) + clear(merged_ * k, 1.0 / k));
    phase.network_s = transfer(members, k - 1, sent.message_bytes());
    add(phase, members, k - 1, sent.message_bytes());
    if (piece_w_ >= piece_h_) piece_w_ /= k;
    else piece_h_ /= k;
    merged_ *= k;
  }

  // Each of `holders` ranks sends its piece to rank 0, which writes every pixel of the image once;
  // `root_holds` when rank 0 is one of them.
  void gather(int holders, bool root_holds) {
    const Crop sent = crop(merged_, 1.0);
    const int senders = holders - (root_holds ? 1 : 0);
    Phase phase{"gather"};
    const double pixels = double(s_.width) * double(s_.height);
    phase.compute_s = (senders > 0 ? stretch(senders) * encode(sent) : 0.0) +
                      stretch(1) * (senders * sent.active_pixels * c_.decode_active + pixels * c_.copy);
    if (senders > 0) {
      // Rank 0 takes every message in through its own node's NIC, one after another.
      const double in = senders * sent.message_bytes();
      phase.network_s = senders * n_.latency_s + std::max(sent.message_bytes() / n_.link_bytes_per_s,
                                                          in / n_.injection_bytes_per_s);
    }
    add(phase, senders, 1, sent.message_bytes());
    root_bytes_ = senders * sent.message_bytes();
  }

  Prediction finish(StrategyKind kind) const {
    Prediction p;
    p.kind = kind;
    p.phases = phases_;
    for (const Phase& phase : phases_) p.seconds += phase.compute_s + phase.network_s;
    p.bytes_sent_per_rank = p.bytes_received_per_rank = bytes_ / s_.ranks;
    p.messages_per_rank = messages_ / s_.ranks;
    p.root_bytes_received = root_bytes_;
    return p;
  }

  double merged() const { return merged_; }

 private:
  // The layer of `merged` ranks inside a fraction `part` of the current piece.
  Crop crop(double merged, double part) const {
    const double piece = piece_w_ * piece_h_ * part;
    Crop c;
    c.rect_pixels = v_.rect_at(merged, s_.ranks) * piece;
    c.active_pixels = std::min(c.rect_pixels, v_.active_at(merged, s_.ranks) * piece);
    // The piece is cut along its longer side, so a part of it keeps the shorter side's rows or less.
    const double piece_rows = piece_w_ >= piece_h_ ? piece_h_ : piece_h_ * part;
    const double side = std::sqrt(c.rect_pixels / piece);  // the rectangle's share of either side
    c.rows = c.rect_pixels > 0.0 ? std::max(1.0, piece_rows * side) : 0.0;
    // Along the cut, a rectangle `side` of the region long meets a part (of whole pixels: with more
    // parts than pixels, most are empty) when it overlaps it: (extent + part) / region.
    const double length = piece_w_ >= piece_h_ ? piece_w_ : piece_h_, parts = 1.0 / part;
    const double part_length = std::max(1.0, length * part);
    c.meets = std::min(1.0, (side * length + part_length) / (parts * part_length));
    return c;
  }
  double encode(const Crop& c) const {
    return c.rect_pixels * c_.encode_scan + c.active_pixels * c_.encode_active;
  }
  // `messages` received pieces decoded and blended, behind or in front of the own layer's dense part.
  double decode_blend(const Crop& c, int messages) const {
    return c.rect_pixels * c_.blend_dense + messages * c.active_pixels * (c_.decode_active + c_.blend_active);
  }
  // The blend's result cleared over the union of the merged layers' rectangles in the piece.
  double clear(double merged_after, double part) const { return crop(merged_after, part).rect_pixels * c_.copy; }
  // Compute stretched when the busy ranks of a node outnumber its cores.
  double stretch(int busy) const {
    if (n_.cores_per_node <= 0) return 1.0;
    const int per_node = std::min(ranks_per_node_, (busy + nodes_ - 1) / nodes_);
    return std::max(1.0, double(per_node) / n_.cores_per_node);
  }
  // `senders` ranks each post `messages` messages of `bytes`; each message moves at the link rate, a
  // node's messages together at its injection rate.
  double transfer(int senders, int messages, double bytes) const {
    if (senders <= 0 || messages <= 0) return 0.0;
    const int per_node = std::min(ranks_per_node_, (senders + nodes_ - 1) / nodes_);
    return messages * n_.latency_s + std::max(bytes / n_.link_bytes_per_s,
                                              per_node * messages * bytes / n_.injection_bytes_per_s);
  }
  void add(Phase& phase, int senders, int messages, double bytes) {
    phase.messages = senders > 0 ? messages : 0;
    phase.bytes_sent = senders > 0 ? messages * bytes : 0.0;
    bytes_ += double(senders) * messages * bytes;
    messages_ += double(senders) * messages;
    phases_.push_back(phase);
  }

  const Scenario& s_;
  const PixelCosts& c_;
  const Network& n_;
  const Coverage& v_;
  double piece_w_, piece_h_;
  int ranks_per_node_ = 1, nodes_ = 1;
  double merged_ = 1.0;
  double bytes_ = 0.0, messages_ = 0.0, root_bytes_ = 0.0;
  std::vector<Phase> phases_;
};

Prediction predict_rounds(StrategyKind kind, const Scenario& s, Replay replay, const std::vector<int>& factors) {
  int holders = s.ranks;
  for (int k : factors) replay.round(holders, k);
  replay.gather(holders, true);
  return replay.finish(kind);
}

}  // namespace

double Coverage::active_at(double m, int ranks) const {
  return interpolate(points, per_layer ? m : m / ranks, &CoveragePoint::active);
}

double Coverage::rect_at(double m, int ranks) const {
  return std::max(active_at(m, ranks), interpolate(points, per_layer ? m : m / ranks, &CoveragePoint::rect));
}

Prediction predict(StrategyKind kind, const Scenario& s, const PixelCosts& costs, const Network& network,
                   const Coverage& coverage) {
  if (s.ranks < 1 || s.width < 1 || s.height < 1) throw std::invalid_argument("model: ranks and image must be >= 1");
  Replay replay(s, costs, network, coverage);
  if (s.ranks == 1) {  // nothing to exchange: rank 0 pastes its own layer
    replay.gather(1, true);
    return replay.finish(kind);
  }
  switch (kind) {
    case StrategyKind::direct: return predict_rounds(kind, s, replay, {s.ranks});
    case StrategyKind::radix_k: return predict_rounds(kind, s, replay, radix_k_factors(s.ranks, s.radix_k));
    case StrategyKind::binary_swap: {
      int power = 1;
      while (power * 2 <= s.ranks) power *= 2;
      if (power < s.ranks) replay.fold(s.ranks - power, double(s.ranks) / power, "fold");
      std::vector<int> halves;
      for (int p = power; p > 1; p /= 2) halves.push_back(2);
      for (int k : halves) replay.round(power, k);
      replay.gather(power, true);
      return replay.finish(kind);
    }
    case StrategyKind::tree: {
      for (int size = s.ranks; size > 1; size = (size + 1) / 2)
        replay.fold(size / 2, replay.merged() * double(size) / ((size + 1) / 2), "fold of " + std::to_string(size));
      replay.gather(1, s.root_is_nearest);
      return replay.finish(kind);
    }
  }
  throw std::invalid_argument("model: bad strategy kind");
}

std::vector<Prediction> rank_strategies(const Scenario& scenario, const PixelCosts& costs, const Network& network,
                                        const Coverage& coverage) {
  std::vector<Prediction> all;
  for (StrategyKind kind : {StrategyKind::direct, StrategyKind::binary_swap, StrategyKind::radix_k, StrategyKind::tree})
    all.push_back(predict(kind, scenario, costs, network, coverage));
  std::stable_sort(all.begin(), all.end(), [](const Prediction& a, const Prediction& b) { return a.seconds < b.seconds; });
  return all;
}

}  // namespace strata::model
