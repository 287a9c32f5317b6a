#pragma once
// Which device renders which brick. At start-up, consecutive bricks of the kd-tree (depth-first
// order) go to the same device: spatial neighbours share a device, so its partials could be
// composited locally before the global exchange. When a device is dropped, its bricks go to the
// survivors in turn.
#include <span>
#include <utility>
#include <vector>

namespace strata {

// The bricks [first, last) of this rank by device: devices lists of consecutive bricks, as even as
// the division allows (every brick listed, empty or not: the memory plan counts them all).
std::vector<std::vector<int>> assign_bricks(std::pair<int, int> rank_bricks, int devices);

// A dropped device's bricks, (brick, device) to the survivors round-robin.
std::vector<std::pair<int, int>> spread_bricks(std::span<const int> bricks, std::span<const int> survivors);

}  // namespace strata
