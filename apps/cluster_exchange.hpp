#pragma once
// What the ranks of a cluster render agree on and send each other besides the compositing itself:
// the composite order (from the partition and camera alone, so no message is needed), each rank's own
// partials, the per-rank records gathered on rank 0, and whole frames sent to rank 0 (time partition).
#include <vector>

#include "communicator.hpp"
#include "eye_views.hpp"
#include "image.hpp"
#include "multi_device_renderer.hpp"
#include "render_report.hpp"
#include "scene.hpp"
#include "strategy.hpp"

namespace strata::app {

// The same on every rank: computed from the partition and the camera, never from pixels, so every
// rank agrees on who takes part without a message. Per eye: a split plane between the eyes orders
// the bricks differently for each.
CompositeOrder composite_order(const MultiDeviceRenderer& renderer, const MultiDeviceOptions& options,
                               const Volume& volume, const Scene& scene, const EyeView& view);
// This rank's partials, moved out of a frame's (indexed by brick id).
std::vector<PartialImage> own_partials(std::vector<PartialImage>& partials, const MultiDeviceOptions& options);
// Every rank's medians to rank 0; rank 0 returns all of them (its own first), the others nothing.
std::vector<RankRecord> gather_rank_records(Communicator& communicator, const RankRecord& mine);

// A finished frame of a time partition: the frame's index in the plan, its step and its eyes.
struct FrameImages {
  int frame = 0;
  int step = 0;
  std::vector<Image> eyes;
};
// One message of any number of frames (a rank's share of a round), and back. Throws
// std::runtime_error for a malformed message.
std::vector<std::byte> encode_frames(const std::vector<FrameImages>& frames);
std::vector<FrameImages> decode_frames(const std::vector<std::byte>& message);

}  // namespace strata::app
