#include "visibility_order.hpp"

namespace strata {
namespace {

// Depth-first over the tree, near child first; `lower_first(node)` says which child is near.
template <class LowerFirst>
void append_in_order(const BrickPartition& partition, int index, const LowerFirst& lower_first,
                     std::vector<int>& order) {
  const KdNode& node = partition.nodes()[std::size_t(index)];
  if (node.axis < 0) {
    order.push_back(node.brick);
    return;
  }
  const bool lower = lower_first(node);
  append_in_order(partition, lower ? node.left : node.right, lower_first, order);
  append_in_order(partition, lower ? node.right : node.left, lower_first, order);
}

template <class LowerFirst>
std::vector<int> kd_order(const BrickPartition& partition, const LowerFirst& lower_first) {
  std::vector<int> order;
  order.reserve(partition.bricks().size());
  append_in_order(partition, partition.root(), lower_first, order);
  return order;
}

}  // namespace

std::vector<int> front_to_back(const BrickPartition& partition, const Volume& volume, glm::dvec3 eye) {
  const glm::dvec3 box_lo = volume.box_lo();
  return kd_order(partition, [&](const KdNode& node) {
    // Written as in BrickPartition::world_bounds, so the plane is the bricks' face to the bit.
    const double plane = box_lo[node.axis] + double(node.split) * volume.spacing[node.axis];
    return eye[node.axis] <= plane;
  });
}

std::vector<int> front_to_back_orthographic(const BrickPartition& partition, glm::dvec3 view_direction) {
  return kd_order(partition, [&](const KdNode& node) { return view_direction[node.axis] >= 0.0; });
}

std::vector<int> visibility_order(const BrickPartition& partition, const Volume& volume, const Camera& camera) {
  if (camera.projection == Projection::orthographic)
    return front_to_back_orthographic(partition, camera.target - camera.eye);
  return front_to_back(partition, volume, camera.eye);
}

}  // namespace strata
