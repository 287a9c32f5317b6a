#include "exchange.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "run_length_codec.hpp"

namespace strata::exchange {
namespace {

bool is_active(const CompositeOrder& order, int brick) {
  return order.brick_active.empty() || order.brick_active.at(std::size_t(brick));
}

int rank_of(const CompositeOrder& order, int brick, int ranks) {
  if (brick < 0 || std::size_t(brick) >= order.brick_rank.size())
    throw std::invalid_argument("composite: brick " + std::to_string(brick) + " has no rank");
  const int rank = order.brick_rank[std::size_t(brick)];
  if (rank < 0 || rank >= ranks)
    throw std::invalid_argument("composite: brick " + std::to_string(brick) + " on rank " + std::to_string(rank) +
                                " of " + std::to_string(ranks));
  return rank;
}

// The ranks with active bricks, nearest first. Each rank's active bricks must be consecutive in the
// order: otherwise a layer per rank could not be blended in visibility order.
std::vector<int> active_ranks(const CompositeOrder& order, int ranks) {
  std::vector<int> result;
  std::vector<bool> seen(std::size_t(ranks), false);
  for (int brick : order.front_to_back_bricks) {
    if (!is_active(order, brick)) continue;
    const int rank = rank_of(order, brick, ranks);
    if (!result.empty() && result.back() == rank) continue;
    if (seen[std::size_t(rank)])
      throw std::invalid_argument("composite: rank " + std::to_string(rank) +
                                  "'s bricks are not consecutive in the visibility order (brick " +
                                  std::to_string(brick) + ")");
    seen[std::size_t(rank)] = true;
    result.push_back(rank);
  }
  return result;
}

std::vector<std::size_t> positions_of(const CompositeOrder& order) {
  std::vector<std::size_t> positions(order.brick_rank.size(), SIZE_MAX);
  for (std::size_t i = 0; i < order.front_to_back_bricks.size(); ++i) {
    const int brick = order.front_to_back_bricks[i];
    if (brick < 0 || std::size_t(brick) >= positions.size() || positions[std::size_t(brick)] != SIZE_MAX)
      throw std::invalid_argument("composite: brick " + std::to_string(brick) +
                                  " is repeated in the order or has no rank");
    positions[std::size_t(brick)] = i;
  }
  return positions;
}

void check_local(const PartialImage& p, const CompositeOrder& order, int rank, int ranks, int width, int height) {
  const Rect& r = p.rect;
  if (r.empty()) return;
  if (rank_of(order, p.brick, ranks) != rank)
    throw std::invalid_argument("composite: rank " + std::to_string(rank) + " holds brick " +
                                std::to_string(p.brick) + " of another rank");
  if (!is_active(order, p.brick))
    throw std::invalid_argument("composite: brick " + std::to_string(p.brick) + " has pixels but is marked inactive");
  if (r.x < 0 || r.y < 0 || r.width > width - r.x || r.height > height - r.y || p.pixels.size() != r.area())
    throw std::invalid_argument("composite: brick " + std::to_string(p.brick) + "'s rect leaves the image");
}

// Front to back over the union of the rects; a single partial is moved, not copied.
PartialImage flatten(std::vector<PartialImage> partials, const std::vector<std::size_t>& positions) {
  std::erase_if(partials, [](const PartialImage& p) { return p.rect.empty(); });
  if (partials.size() == 1) return std::move(partials.front());
  std::sort(partials.begin(), partials.end(), [&](const PartialImage& a, const PartialImage& b) {
    return positions.at(std::size_t(a.brick)) < positions.at(std::size_t(b.brick));
  });
  Rect rect;
  for (const PartialImage& p : partials) rect = bounding_union(rect, p.rect);
  PartialImage layer{-1, rect, std::vector<glm::vec4>(rect.area(), glm::vec4(0.0f))};
  for (const PartialImage& p : partials) blend_behind(layer, p, p.rect);
  return layer;
}

// A message's rect must lie inside the piece it is for: the blend and paste do not check.
RunView checked_view(std::span<const std::byte> message, Rect piece, int from) {
  RunView view(message);
  if (!view.rect().empty() && intersect(view.rect(), piece) != view.rect())
    throw std::runtime_error("composite: rank " + std::to_string(from) + " sent pixels outside its piece");
  return view;
}

// acc = own (dense, inside piece) with the views blended in order; `own_at` is own's place among them.
PartialImage blend_in_order(const PartialImage& own, std::size_t own_at, const std::vector<RunView>& views, Rect piece) {
  Rect rect = intersect(own.rect, piece);
  for (const RunView& v : views) rect = bounding_union(rect, v.rect());
  PartialImage acc{-1, rect, std::vector<glm::vec4>(rect.area(), glm::vec4(0.0f))};
  for (std::size_t i = 0; i <= views.size(); ++i) {
    if (i == own_at) blend_behind(acc, own, piece);
    if (i < views.size()) blend_behind(acc, views[i]);
  }
  return acc;
}

}  // namespace

std::vector<Rect> split(Rect region, int k) {
  std::vector<Rect> pieces;
  const bool along_x = region.width >= region.height;
  const int length = along_x ? region.width : region.height;
  for (int i = 0; i < k; ++i) {
    const int a = int(int64_t(length) * i / k), b = int(int64_t(length) * (i + 1) / k);
    pieces.push_back(along_x ? Rect{region.x + a, region.y, b - a, region.height}
                             : Rect{region.x, region.y + a, region.width, b - a});
  }
  return pieces;
}

State begin(const Communicator& communicator, std::vector<PartialImage> local, const CompositeOrder& order, int width,
            int height) {
  if (width < 1 || height < 1) throw std::invalid_argument("composite: image size must be at least 1x1");
  const int rank = communicator.rank(), ranks = communicator.size();
  const std::vector<std::size_t> positions = positions_of(order);
  for (const PartialImage& p : local) check_local(p, order, rank, ranks, width, height);
  State state;
  state.ranks = active_ranks(order, ranks);
  const auto me = std::find(state.ranks.begin(), state.ranks.end(), rank);
  state.position = me == state.ranks.end() ? -1 : int(me - state.ranks.begin());
  state.region = Rect{0, 0, width, height};
  state.layer = flatten(std::move(local), positions);
  return state;
}

void fold(Communicator& communicator, State& state, int count) {
  const int size = int(state.ranks.size()), extra = size - count;
  if (extra <= 0) return;
  std::vector<int> kept;
  for (int i = 0; i < size; ++i)
    if (i >= 2 * extra || i % 2 == 0) kept.push_back(state.ranks[std::size_t(i)]);
  const int p = state.position;
  if (p >= 0 && p < 2 * extra) {
    if (p % 2 == 1) {
      communicator.send(state.ranks[std::size_t(p - 1)], encode_runs(state.layer, state.region));
    } else {
      const int from = state.ranks[std::size_t(p + 1)];
      std::vector<std::byte> message = communicator.receive(from);
      state.layer = blend_in_order(state.layer, 0, {checked_view(message, state.region, from)}, state.region);
    }
  }
  const int me = p >= 0 ? state.ranks[std::size_t(p)] : -1;
  state.ranks = std::move(kept);
  const auto found = std::find(state.ranks.begin(), state.ranks.end(), me);
  state.position = found == state.ranks.end() ? -1 : int(found - state.ranks.begin());
}

void rounds(Communicator& communicator, State& state, std::span<const int> factors) {
  int stride = 1;
  for (int k : factors) {
    if (k > 1 && state.position >= 0) {
      const int digit = (state.position / stride) % k, base = state.position - digit * stride;
      const std::vector<Rect> pieces = split(state.region, k);
      auto member = [&](int s) { return state.ranks[std::size_t(base + s * stride)]; };
      for (int s = 0; s < k; ++s)  // all sends first: transports buffer, so pairs cannot deadlock
        if (s != digit) communicator.send(member(s), encode_runs(state.layer, pieces[std::size_t(s)]));
      std::vector<std::vector<std::byte>> messages;
      std::vector<RunView> views;
      messages.reserve(std::size_t(k));
      for (int s = 0; s < k; ++s) {
        if (s == digit) continue;
        messages.push_back(communicator.receive(member(s)));
        views.push_back(checked_view(messages.back(), pieces[std::size_t(digit)], member(s)));
      }
      state.layer = blend_in_order(state.layer, std::size_t(digit), views, pieces[std::size_t(digit)]);
      state.region = pieces[std::size_t(digit)];
    }
    stride *= k;
  }
}

Image gather_on_root(Communicator& communicator, const State& state, int width, int height) {
  const int root = 0;
  if (communicator.rank() != root) {
    if (state.position >= 0) communicator.send(root, encode_runs(state.layer, state.region));
    return Image{};
  }
  Image image(width, height);
  const Rect whole{0, 0, width, height};
  for (int from : state.ranks) {
    if (from == root) {
      paste(image, state.layer);
      continue;
    }
    std::vector<std::byte> message = communicator.receive(from);
    paste(image, checked_view(message, whole, from));
  }
  return image;
}

}  // namespace strata::exchange
