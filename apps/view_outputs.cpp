#include "view_outputs.hpp"

#include <filesystem>

#include "render_report.hpp"
#include <strata/core/scene.hpp>
#include <strata/io/stereo_images.hpp>

namespace strata::app {
namespace {

std::string with_suffix(const std::string& path, const std::string& suffix) {
  std::filesystem::path p(path);
  return (p.parent_path() / (p.stem().string() + suffix + p.extension().string())).string();
}

// The files a mode writes for `outputs`: separate writes two per output.
std::vector<std::string> files_of(StereoMode mode, const std::vector<std::string>& outputs) {
  if (mode != StereoMode::separate) return outputs;
  std::vector<std::string> files;
  for (const std::string& out : outputs) {
    files.push_back(with_suffix(out, "_left"));
    files.push_back(with_suffix(out, "_right"));
  }
  return files;
}

}  // namespace

void check_output_paths(const std::vector<std::string>& outputs, StereoMode mode) {
  check_output_paths(files_of(mode, outputs));
  if (mode != StereoMode::multiview) return;
  for (const std::string& out : outputs)
    if (std::filesystem::path(out).extension() != ".exr")
      throw InputError("--out " + out + ": --stereo multiview writes one multi-view EXR; use a .exr name");
}

std::vector<std::string> write_views(OutputSet& set, const RenderedViews& views, StereoMode mode,
                                     glm::dvec4 background, const std::vector<std::string>& outputs) {
  const std::vector<Image>& eyes = views.eyes;
  if (mode == StereoMode::mono || eyes.size() < 2) {
    write_outputs(set, eyes.front(), background, outputs);
    return outputs;
  }
  const std::vector<std::string> written = files_of(mode, outputs);
  switch (mode) {
    case StereoMode::separate:
      for (std::size_t i = 0; i < written.size(); ++i) write_outputs(set, eyes[i % 2], background, {written[i]});
      break;
    case StereoMode::side_by_side: write_outputs(set, side_by_side(eyes[0], eyes[1]), background, outputs); break;
    case StereoMode::top_bottom: write_outputs(set, top_bottom(eyes[0], eyes[1]), background, outputs); break;
    case StereoMode::anaglyph: write_outputs(set, anaglyph_dubois(eyes[0], eyes[1]), background, outputs); break;
    case StereoMode::multiview:
      for (const std::string& out : outputs)
        set.write(out, [&](const std::filesystem::path& file) { write_multiview_exr(eyes[0], eyes[1], file); });
      break;
    case StereoMode::mono: break;
  }
  return written;
}

}  // namespace strata::app
