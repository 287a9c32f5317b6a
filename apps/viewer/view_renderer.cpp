#include "viewer/view_renderer.hpp"

#include <algorithm>

#include "composite.hpp"
#include "stereo_images.hpp"
#include "visibility_order.hpp"

namespace strata::viewer {
namespace {

struct Eye {
  CameraRays rays;
  std::vector<int> order;  // per eye: a split plane between the eyes gives them different orders
};

std::vector<Eye> eyes_for(const ViewRequest& request, const StereoSettings& stereo, const BrickPartition& partition,
                          const Volume& volume, int width, int height) {
  if (request.mode == StereoMode::mono)
    return {{camera_rays(request.camera, width, height), visibility_order(partition, volume, request.camera)}};
  StereoPair pair = stereo_pair(request.camera, width, height, stereo);
  return {{pair.left, front_to_back(partition, volume, pair.left_eye)},
          {pair.right, front_to_back(partition, volume, pair.right_eye)}};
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
  renderer_ = std::make_unique<MultiDeviceRenderer>(instance_, sequence_, presets_[preset_].function, options_);
}

void ViewRenderer::next_transfer_function() {
  preset_ = (preset_ + 1) % presets_.size();
  renderer_.reset();  // its devices go before the new ones are made: half the memory at the peak
  renderer_ = std::make_unique<MultiDeviceRenderer>(instance_, sequence_, presets_[preset_].function, options_);
}

const Image& ViewRenderer::render(const ViewRequest& request) {
  const int columns = request.mode == StereoMode::side_by_side ? 2 : 1;
  const int width = std::max(1, request.width / columns / request.divisor);
  const int height = std::max(1, request.height / request.divisor);
  std::vector<Eye> eyes = eyes_for(request, scene_.stereo, renderer_->partition(), volume_, width, height);
  std::vector<CameraRays> rays;
  for (const Eye& eye : eyes) rays.push_back(eye.rays);
  MultiDeviceFrame frame = renderer_->render_step(request.step % sequence_.steps(), rays, width, height,
                                                  request.settings);
  eyes_.resize(eyes.size());
  for (std::size_t e = 0; e < eyes.size(); ++e) {
    const std::vector<PartialImage>& partials = e == 0 ? frame.partials : frame.second_eye_partials;
    std::vector<const PartialImage*> ordered;
    for (int brick : eyes[e].order) ordered.push_back(&partials[std::size_t(brick)]);
    composite_front_to_back(ordered, eyes_[e], width, height);
  }
  if (request.mode == StereoMode::side_by_side) shown_ = side_by_side(eyes_[0], eyes_[1]);
  if (request.mode == StereoMode::anaglyph) shown_ = anaglyph_dubois(eyes_[0], eyes_[1]);
  return request.mode == StereoMode::mono ? eyes_[0] : shown_;
}

}  // namespace strata::viewer
