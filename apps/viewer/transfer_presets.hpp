#pragma once
// The transfer functions the T key cycles through: the scene's own, a grey ramp, and a high-contrast
// band that looks like a soft isosurface. The presets' extinction is scaled by the volume's size, so
// they look alike on a volume one unit or one metre across.
#include <string>
#include <vector>

#include <strata/core/transfer_function.hpp>
#include <strata/core/volume.hpp>

namespace strata::viewer {

struct TransferPreset {
  std::string name;
  TransferFunction function;
};

std::vector<TransferPreset> transfer_presets(const TransferFunction& scene_function, const Volume& volume);

}  // namespace strata::viewer
