#include "view_outputs.hpp"

#include <filesystem>

#include "render_report.hpp"
#include "scene.hpp"
#include "stereo_images.hpp"

namespace strata::app {
namespace {

std::string with_suffix(const std::string& path, const std::string& suffix) {
  std::filesystem::path p(path);
  return (p.parent_path() / (p.stem().string() + suffix + p.extension().string())).string();
}

}  // namespace

void check_output_paths(const std::vector<std::string>& outputs, StereoMode mode) {
  check_output_paths(outputs);
  if (mode != StereoMode::multiview) return;
  for (const std::string& out : outputs)
    if (std::filesystem::path(out).extension() != ".exr")
      throw InputError("--out " + out + ": --stereo multiview writes one multi-view EXR; use a .exr name");
}

std::vector<std::string> write_views(const RenderedViews& views, StereoMode mode, glm::dvec4 background,
                                     const std::vector<std::string>& outputs) {
  const std::vector<Image>& eyes = views.eyes;
  if (mode == StereoMode::mono || eyes.size() < 2) {
    write_outputs(eyes.front(), background, outputs);
    return outputs;
  }
  std::vector<std::string> written;
  switch (mode) {
    case StereoMode::separate:
      for (const std::string& out : outputs) {
        written.push_back(with_suffix(out, "_left"));
        written.push_back(with_suffix(out, "_right"));
      }
      for (std::size_t i = 0; i < written.size(); ++i) write_outputs(eyes[i % 2], background, {written[i]});
      return written;
    case StereoMode::side_by_side: write_outputs(side_by_side(eyes[0], eyes[1]), background, outputs); break;
    case StereoMode::top_bottom: write_outputs(top_bottom(eyes[0], eyes[1]), background, outputs); break;
    case StereoMode::anaglyph: write_outputs(anaglyph_dubois(eyes[0], eyes[1]), background, outputs); break;
    case StereoMode::multiview:
      for (const std::string& out : outputs) write_multiview_exr(eyes[0], eyes[1], out);
      break;
    case StereoMode::mono: break;
  }
  return outputs;
}

}  // namespace strata::app
