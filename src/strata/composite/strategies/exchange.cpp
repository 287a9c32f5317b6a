#include "strata/composite/strategies/exchange.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "strata/composite/run_length_codec.hpp"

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

// Spare layer pixels, area() long; cleared, since each blend assumes a transparent start.
std::vector<glm::vec4> take_layer_pixels(CompositeBuffers& buffers, std::size_t area) {
  std::vector<glm::vec4> pixels;
  if (!buffers.layers.empty()) {
    pixels = std::move(buffers.layers.back());
    buffers.layers.pop_back();
  }
  pixels.assign(area, glm::vec4(0.0f));
  return pixels;
}

// Two spares cover a round's result and the layer it replaces; more would only hold memory.
void keep_layer_pixels(CompositeBuffers& buffers, std::vector<glm::vec4> pixels) {
  if (buffers.layers.size() < 2 && pixels.capacity() > 0) buffers.layers.push_back(std::move(pixels));
}

// state.layer = own (dense, inside piece) with the views blended in order; `own_at` is own's place.
void blend_in_order(State& state, std::size_t own_at, const std::vector<RunView>& views, Rect piece,
                    CompositeBuffers& buffers) {
  Rect rect = intersect(state.layer.rect, piece);
  for (const RunView& v : views) rect = bounding_union(rect, v.rect());
  PartialImage acc{-1, rect, take_layer_pixels(buffers, rect.area())};
  for (std::size_t i = 0; i <= views.size(); ++i) {
    if (i == own_at) blend_behind(acc, state.layer, piece);
    if (i < views.size()) blend_behind(acc, views[i]);
  }
  keep_layer_pixels(buffers, std::move(state.layer.pixels));
  state.layer = std::move(acc);
}

void send_runs(Communicator& communicator, int to, const PartialImage& layer, Rect piece) {
  std::vector<std::byte> message = communicator.spare_buffer();
  encode_runs(layer, piece, message);
  communicator.send(to, std::move(message));
}

std::vector<std::byte>& received(CompositeBuffers& buffers, std::size_t i) {
  if (buffers.received.size() <= i) buffers.received.resize(i + 1);
  return buffers.received[i];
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
  state.region = state.whole = Rect{0, 0, width, height};
  state.layer = flatten(std::move(local), positions);
  return state;
}

void fold(Communicator& communicator, State& state, int count, CompositeBuffers& buffers) {
  const int size = int(state.ranks.size()), extra = size - count;
  if (extra <= 0) return;
  std::vector<int> kept;
  for (int i = 0; i < size; ++i)
    if (i >= 2 * extra || i % 2 == 0) kept.push_back(state.ranks[std::size_t(i)]);
  const int p = state.position;
  if (p >= 0 && p < 2 * extra) {
    if (p % 2 == 1) {
      send_runs(communicator, state.ranks[std::size_t(p - 1)], state.layer, state.region);
    } else {
      const int from = state.ranks[std::size_t(p + 1)];
      const std::span<const std::byte> message = communicator.receive_into(from, received(buffers, 0));
      blend_in_order(state, 0, {checked_view(message, state.region, from)}, state.region, buffers);
    }
  }
  const int me = p >= 0 ? state.ranks[std::size_t(p)] : -1;
  state.ranks = std::move(kept);
  const auto found = std::find(state.ranks.begin(), state.ranks.end(), me);
  state.position = found == state.ranks.end() ? -1 : int(found - state.ranks.begin());
}

void rounds(Communicator& communicator, State& state, std::span<const int> factors, CompositeBuffers& buffers) {
  int stride = 1;
  for (int k : factors) {
    if (k > 1 && state.position >= 0) {
      const int digit = (state.position / stride) % k, base = state.position - digit * stride;
      const std::vector<Rect> pieces = split(state.region, k);
      auto member = [&](int s) { return state.ranks[std::size_t(base + s * stride)]; };
      for (int s = 0; s < k; ++s)  // all sends first: transports buffer, so pairs cannot deadlock
        if (s != digit) send_runs(communicator, member(s), state.layer, pieces[std::size_t(s)]);
      std::vector<RunView> views;
      for (int s = 0; s < k; ++s) {
        if (s == digit) continue;
        const std::span<const std::byte> message = communicator.receive_into(member(s), received(buffers, views.size()));
        views.push_back(checked_view(message, pieces[std::size_t(digit)], member(s)));
      }
      blend_in_order(state, std::size_t(digit), views, pieces[std::size_t(digit)], buffers);
      state.region = pieces[std::size_t(digit)];
    }
    stride *= k;
  }
}

// Pieces cover the image, so each is written whole (empty pixels zeroed) and the image is never
// cleared first: one write per pixel, as IceT's collect does.
void gather_on_root(Communicator& communicator, State& state, CompositeBuffers& buffers, Image& out) {
  const int root = 0;
  if (communicator.rank() != root) {
    if (state.position >= 0) {
      std::vector<std::byte> message = communicator.spare_buffer();
      encode_runs_covering(state.layer, state.region, message);
      communicator.send(root, std::move(message));
    }
  } else {
    const Rect whole = state.whole;
    if (out.width != whole.width || out.height != whole.height || out.pixels.size() != whole.area())
      out = Image(whole.width, whole.height);
    else if (state.ranks.empty())
      std::fill(out.pixels.begin(), out.pixels.end(), glm::vec4(0.0f));
    std::size_t covered = 0;
    for (int from : state.ranks) {
      if (from == root) {
        paste_covering(out, state.layer, state.region);
        covered += state.region.area();
        continue;
      }
      const RunView view = checked_view(communicator.receive_into(from, received(buffers, 0)), whole, from);
      paste_covering(out, view);
      covered += view.rect().area();
    }
    if (!state.ranks.empty() && covered != whole.area())
      throw std::runtime_error("composite: the gathered pieces cover " + std::to_string(covered) + " of " +
                               std::to_string(whole.area()) + " pixels");
  }
  keep_layer_pixels(buffers, std::move(state.layer.pixels));
}

}  // namespace strata::exchange
