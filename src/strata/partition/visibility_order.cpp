#include "strata/partition/visibility_order.hpp"

#include <algorithm>
#include <charconv>
#include <numeric>
#include <stdexcept>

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

// Written as in BrickPartition::world_bounds, so the plane is the bricks' face to the bit.
double split_plane(const KdNode& node, const Volume& volume) {
  return volume.box_lo()[node.axis] + double(node.split) * volume.spacing[node.axis];
}

// The one visibility rule, for trees and for paths: is the lower side of this split nearer?
// It must agree with how the ray caster gives samples to bricks, not only with the geometry: a sample
// at point p belongs to the upper child when p[axis] >= plane, compared in float (ray_cast.comp's
// owned(), with the plane and the eye as make_ray_cast_params converts them). Along a ray from the
// eye, float(o + t d)[axis] is monotonic in t, so the upper child's samples all come first when the
// eye is at or above the plane: an eye exactly on it owns its first sample (t = 0) to the upper side,
// and so do rays that run inside the plane. Compared in double instead, an eye less than half a float
// ulp below the plane would order the lower child first although both round to the same float.
bool lower_side_first(int axis, double plane, const Camera& camera) {
  if (camera.projection == Projection::orthographic) return (camera.target - camera.eye)[axis] >= 0.0;
  return float(camera.eye[axis]) < float(plane);
}

void collect_paths(const BrickPartition& partition, const Volume& volume, int index, KdPath& path,
                   std::vector<KdPath>& paths) {
  const KdNode& node = partition.nodes()[std::size_t(index)];
  if (node.axis < 0) {
    paths[std::size_t(node.brick)] = path;
    return;
  }
  for (bool lower : {true, false}) {
    path.push_back({node.axis, split_plane(node, volume), lower});
    collect_paths(partition, volume, lower ? node.left : node.right, path, paths);
    path.pop_back();
  }
}

}  // namespace

std::vector<int> front_to_back(const BrickPartition& partition, const Volume& volume, glm::dvec3 eye) {
  Camera camera;
  camera.eye = eye;
  return kd_order(partition, [&](const KdNode& node) {
    return lower_side_first(node.axis, split_plane(node, volume), camera);
  });
}

std::vector<int> front_to_back_orthographic(const BrickPartition& partition, glm::dvec3 view_direction) {
  Camera camera;
  camera.projection = Projection::orthographic;
  camera.eye = glm::dvec3(0.0);
  camera.target = view_direction;
  return kd_order(partition, [&](const KdNode& node) { return lower_side_first(node.axis, 0.0, camera); });
}

std::vector<int> visibility_order(const BrickPartition& partition, const Volume& volume, const Camera& camera) {
  if (camera.projection == Projection::orthographic)
    return front_to_back_orthographic(partition, camera.target - camera.eye);
  return front_to_back(partition, volume, camera.eye);
}

std::vector<KdPath> kd_paths(const BrickPartition& partition, const Volume& volume) {
  std::vector<KdPath> paths(partition.bricks().size());
  KdPath path;
  collect_paths(partition, volume, partition.root(), path, paths);
  return paths;
}

std::string to_string(const KdPath& path) {
  std::string text;
  for (const KdStep& step : path) {
    if (!text.empty()) text += '/';
    text += "xyz"[step.axis];
    text += step.lower ? '<' : '>';
    char number[32];
    auto end = std::to_chars(number, number + sizeof(number), step.plane).ptr;  // shortest round trip
    text.append(number, end);
  }
  return text;
}

KdPath parse_kd_path(const std::string& text) {
  KdPath path;
  std::size_t at = 0;
  while (at < text.size()) {
    std::size_t end = std::min(text.find('/', at), text.size());
    std::string step = text.substr(at, end - at);
    KdStep parsed;
    if (step.size() < 3 || std::string("xyz").find(step[0]) == std::string::npos || (step[1] != '<' && step[1] != '>'))
      throw std::invalid_argument("kd path step '" + step + "' is not like x<0.25");
    parsed.axis = int(std::string("xyz").find(step[0]));
    parsed.lower = step[1] == '<';
    auto result = std::from_chars(step.data() + 2, step.data() + step.size(), parsed.plane);
    if (result.ec != std::errc() || result.ptr != step.data() + step.size())
      throw std::invalid_argument("kd path step '" + step + "' has no number after " + step.substr(0, 2));
    path.push_back(parsed);
    at = end + 1;
  }
  return path;
}

std::vector<int> order_by_kd_path(const std::vector<KdPath>& paths, const Camera& camera) {
  std::vector<int> order(paths.size());
  std::iota(order.begin(), order.end(), 0);
  auto nearer = [&](int a, int b) {
    const KdPath& pa = paths[std::size_t(a)];
    const KdPath& pb = paths[std::size_t(b)];
    for (std::size_t i = 0; i < std::min(pa.size(), pb.size()); ++i) {
      if (pa[i].lower == pb[i].lower) continue;  // same side of this split: look further down
      return pa[i].lower == lower_side_first(pa[i].axis, pa[i].plane, camera);
    }
    return false;  // the same brick (or paths not from one tree)
  };
  std::stable_sort(order.begin(), order.end(), nearer);
  return order;
}

}  // namespace strata
