#pragma once
// What MultiDeviceRenderer gives back for one frame (multi_device_renderer.hpp).
#include <cstdint>
#include <string>
#include <vector>

#include "strata/core/partial_image.hpp"

namespace strata {

struct MultiDeviceFrame {
  int step = 0;                        // the time step rendered
  int device = -1;                     // --partition time: the device that rendered it
  std::vector<PartialImage> partials;  // indexed by brick id; empty bricks and other ranks' have an empty rect
  std::vector<PartialImage> second_eye_partials;  // stereo: the right eye's, indexed likewise
  double render_ms = 0.0;              // wall time until every device finished its bricks
  double readback_ms = 0.0;            // summed over devices
  double upload_wait_ms = 0.0;         // the longest any device waited for this step's uploads
  uint64_t uploaded_bytes = 0;         // texels uploaded since the previous frame, all devices
  uint64_t samples = 0;
  std::vector<std::string> events;     // what happened (devices dropped, bricks moved)
};

}  // namespace strata
