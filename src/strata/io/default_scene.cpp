// The demo scene of `strata render` without --scene; scenes/default.json holds the same text.
#include <nlohmann/json.hpp>

#include "strata/core/scene.hpp"
#include "strata/io/scene_file.hpp"

namespace strata {

namespace {

// Marschner-Lobb at 128^3 over [-1, 1]^3: small enough to render quickly on a CPU Vulkan device, with
// rings that show the sampling and the semi-transparent compositing. Values rise downwards (the
// signal falls with z), so the transfer function fades from a faint blue haze through teal rings to a
// dense orange and white base. Parsed, not built in code, so the default passes the same validation
// as any scene file.
constexpr const char* default_scene_json = R"({
  "volume": {"generator": "marschner-lobb", "dims": [128, 128, 128], "type": "uint8"},
  "spacing": [0.015625, 0.015625, 0.015625],
  "transfer_function": {"points": [
    [0.00, 0.00, 0.00, 0.00, 0.0],
    [0.25, 0.02, 0.05, 0.20, 0.0],
    [0.35, 0.10, 0.30, 1.00, 3.0],
    [0.42, 0.05, 0.20, 0.60, 0.5],
    [0.50, 0.10, 0.90, 0.80, 20.0],
    [0.58, 0.30, 0.30, 0.20, 0.5],
    [0.66, 1.00, 0.50, 0.10, 25.0],
    [0.75, 0.80, 0.30, 0.05, 2.0],
    [1.00, 1.00, 0.95, 0.85, 40.0]
  ]},
  "camera": {"projection": "perspective", "eye": [2.6, -4.4, 2.9], "target": [0, 0, 0], "up": [0, 0, 1],
             "fov_y_deg": 40},
  "image": {"width": 512, "height": 512},
  "render": {"step": 0.0078125, "ert_transmittance": 0.001, "background": [0, 0, 0, 1]}
})";

}  // namespace

Scene default_scene() { return parse_scene(nlohmann::json::parse(default_scene_json), "<built-in>"); }

}  // namespace strata
