#include "viewer/cut_plane.hpp"

#include <cstdio>

#include <glm/glm.hpp>

namespace strata::viewer {

bool CutPlane::toggle(const Camera& camera, Clipping& clip) {
  if (index_) {
    clip.planes.erase(clip.planes.begin() + std::ptrdiff_t(*index_));
    index_.reset();
    return true;
  }
  if (int(clip.planes.size()) >= kMaxClipPlanes) return false;
  const glm::dvec3 normal = glm::normalize(camera.target - camera.eye);
  clip.planes.push_back({normal, glm::dot(normal, camera.target)});
  index_ = clip.planes.size() - 1;
  depth_ = 0.0;
  return true;
}

void CutPlane::push(double distance, Clipping& clip) {
  if (!index_) return;
  // The normal has unit length, so the offset moves the plane by exactly `distance`.
  clip.planes[*index_].offset += distance;
  depth_ += distance;
}

std::string CutPlane::describe() const {
  if (!index_) return "";
  char text[48];
  std::snprintf(text, sizeof text, "cut %+.3g", depth_);
  return text;
}

}  // namespace strata::viewer
