#include "strata/render/brick_assignment.hpp"

namespace strata {

std::vector<std::vector<int>> assign_bricks(std::pair<int, int> rank_bricks, int devices) {
  auto [first, last] = rank_bricks;
  std::vector<std::vector<int>> by_device(static_cast<std::size_t>(devices));
  for (int id = first; id < last; ++id) by_device[std::size_t((id - first) * devices / (last - first))].push_back(id);
  return by_device;
}

std::vector<std::pair<int, int>> spread_bricks(std::span<const int> bricks, std::span<const int> survivors) {
  std::vector<std::pair<int, int>> moves;
  std::size_t next = 0;
  for (int brick : bricks) moves.emplace_back(brick, survivors[next++ % survivors.size()]);
  return moves;
}

}  // namespace strata
