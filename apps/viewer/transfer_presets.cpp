#include "viewer/transfer_presets.hpp"

#include <algorithm>

namespace strata::viewer {

std::vector<TransferPreset> transfer_presets(const TransferFunction& scene_function, const Volume& volume) {
  // Optical depth along the volume's diagonal at full density: 8 leaves the ramp see-through where
  // values are middling; the band is opaque within a few voxels.
  const double diagonal = std::max(1e-12, glm::length(volume.extent()));
  const double ramp_sigma = 8.0 / diagonal, band_sigma = 400.0 / diagonal;
  const glm::dvec3 black(0.0), white(1.0), warm(1.0, 0.85, 0.6);
  return {
      {"scene", scene_function},
      {"grey ramp", TransferFunction({{0.0, black, 0.0}, {1.0, white, ramp_sigma}})},
      {"high contrast", TransferFunction({{0.0, black, 0.0},
                                          {0.45, black, 0.0},
                                          {0.5, warm, band_sigma},
                                          {0.55, white, band_sigma},
                                          {1.0, white, band_sigma}})},
  };
}

}  // namespace strata::viewer
