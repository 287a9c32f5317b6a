#pragma once
// What the ranks of a cluster render agree on and send each other besides the compositing itself:
// the per-rank records gathered on rank 0, and whole frames sent to rank 0 (time partition).
#include <string>
#include <vector>

#include <strata/composite/communicator.hpp>
#include <strata/core/image.hpp>
#include <strata/render/multi_device_renderer.hpp>
#include "render_report.hpp"
#include <strata/core/scene.hpp>
#include <strata/composite/strategies/strategy.hpp>

namespace strata::app {

// What a rank adds to rank 0's --stats: its medians, the devices it lost and what happened to them.
struct RankShare {
  RankRecord record;
  int devices_lost = 0;
  std::vector<std::string> events;  // as its renderer said them
};
// Every rank's share to rank 0, which puts them in `report`: ranks (its own first), devices_lost
// summed, and the events prefixed with their rank ("rank 1: device 0 lost ..."). Called by every
// rank; the others' reports are left as they are.
void gather_rank_shares(Communicator& communicator, const RankShare& mine, RenderReport& report);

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
