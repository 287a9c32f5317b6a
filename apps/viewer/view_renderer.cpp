#include "viewer/view_renderer.hpp"

#include <algorithm>

#include <strata/composite/composite.hpp>
#include <strata/core/ray_cast_setup.hpp>
#include <strata/io/stereo_images.hpp>
#include <strata/partition/visibility_order.hpp>

namespace strata::viewer {
namespace {

glm::ivec2 eye_size(const ViewRequest& request) {
  const int columns = request.mode == StereoMode::side_by_side ? 2 : 1;
  return {std::max(1, request.width / columns / request.divisor), std::max(1, request.height / request.divisor)};
}

// One eye's rays for mono, the pair's for side by side and anaglyph.
std::vector<CameraRays> eye_rays(const ViewRequest& request, const StereoSettings& stereo, glm::ivec2 size) {
  if (request.mode == StereoMode::mono) return {camera_rays(request.camera, size.x, size.y)};
  StereoPair pair = stereo_pair(request.camera, size.x, size.y, stereo);
  return {pair.left, pair.right};
}

// Per eye: a split plane between the eyes gives them different orders.
std::vector<int> eye_order(const ViewRequest& request, const BrickPartition& partition, const Volume& volume,
                           const CameraRays& rays) {
  if (request.mode == StereoMode::mono) return visibility_order(partition, volume, request.camera);
  return front_to_back(partition, volume, rays.origin);  // a stereo eye's rays start at the eye
}

double smallest_step_of(const Volume& volume, const std::vector<CameraRays>& eyes) {
  double smallest = 0.0;
  for (const CameraRays& rays : eyes) smallest = std::max(smallest, strata::smallest_step(volume, rays));
  return smallest;
}

}  // namespace

ViewRenderer::ViewRenderer(const vk::Instance& instance, const Scene& scene, const VolumeSequence& sequence,
                           MultiDeviceOptions options)
    : instance_(instance),
      scene_(scene),
      sequence_(sequence),
      volume_(sequence.description()),
      options_(options),
      presets_(transfer_presets(scene.transfer_function, *sequence.load(0))) {
  options_.reach = sample_reach(scene.render, volume_.spacing);
  rebuild();
}

void ViewRenderer::rebuild() {
  renderer_.reset();  // its devices go before the new ones are made: half the memory at the peak
  renderer_ = std::make_unique<MultiDeviceRenderer>(instance_, sequence_, presets_[preset_].function, options_);
}

void ViewRenderer::next_transfer_function() {
  preset_ = (preset_ + 1) % presets_.size();
  rebuild();
}

double ViewRenderer::smallest_step(const ViewRequest& request) const {
  return smallest_step_of(volume_, eye_rays(request, scene_.stereo, eye_size(request)));
}

const Image& ViewRenderer::render(const ViewRequest& request) {
  const glm::ivec2 size = eye_size(request);
  const std::vector<CameraRays> rays = eye_rays(request, scene_.stereo, size);
  const double smallest = smallest_step_of(volume_, rays);
  RenderSettings settings = request.settings;
  if (request.clamp_step) settings.step = std::max(settings.step, smallest);
  // A longer pre-integrated step reads further past each brick: hold more ghost layers, then render.
  const SampleReach needed = sample_reach(settings, volume_.spacing);
  if (needed.values > options_.reach.values || needed.ghosts > options_.reach.ghosts) {
    options_.reach = {std::max(needed.values, options_.reach.values), std::max(needed.ghosts, options_.reach.ghosts)};
    rebuild();
  }
  MultiDeviceFrame frame = renderer_->render_step(request.step % sequence_.steps(), rays, size.x, size.y, settings);
  step_shown_ = settings.step;
  step_shown_is_smallest_ = settings.step <= smallest;
  eyes_.resize(rays.size());
  for (std::size_t e = 0; e < rays.size(); ++e) {
    const std::vector<PartialImage>& partials = e == 0 ? frame.partials : frame.second_eye_partials;
    std::vector<const PartialImage*> ordered;
    for (int brick : eye_order(request, renderer_->partition(), volume_, rays[e]))
      ordered.push_back(&partials[std::size_t(brick)]);
    composite_front_to_back(ordered, eyes_[e], size.x, size.y);
  }
  if (request.mode == StereoMode::side_by_side) shown_ = side_by_side(eyes_[0], eyes_[1]);
  if (request.mode == StereoMode::anaglyph) shown_ = anaglyph_dubois(eyes_[0], eyes_[1]);
  return request.mode == StereoMode::mono ? eyes_[0] : shown_;
}

}  // namespace strata::viewer
