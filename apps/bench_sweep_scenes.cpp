// strata bench sweep: which scenes run, at what size, and their converged references (cached): the
// exact reference where it models the settings (exact_reference.hpp), else the point-sampled one.
#include <cmath>
#include <iomanip>
#include <map>
#include <sstream>

#include "bench_sweep.hpp"
#include <strata/io/image_files.hpp>
#include <strata/io/input_file.hpp>
#include "output_files.hpp"
#include <strata/reference/converged_reference.hpp>
#include <strata/reference/exact_reference.hpp>
#include <strata/reference/reference_renderer.hpp>
#include <strata/io/scene_file.hpp>

namespace strata::app::sweep {
namespace {

namespace fs = std::filesystem;

// The standard set (docs/accuracy.md): ml256 is the peers' benchmark (../shared/scenes), sparse a
// small sphere in empty space, tf-bands narrow transfer-function peaks, ct-head a real CT scan.
const std::vector<std::string> kStandardScenes = {"ml256", "sparse", "tf-bands", "ct-head"};

fs::path scene_path(const std::string& name_or_file) {
  if (fs::exists(name_or_file)) return name_or_file;
  fs::path standard = fs::path(STRATA_SCENES_DIR) / (name_or_file + ".json");
  if (fs::exists(standard)) return standard;
  throw InputError("--scenes: " + name_or_file + ": no such file, nor a standard scene (ml256, sparse, tf-bands, ct-head)");
}

// --size, or 128 with --quick: the width; the height keeps the scene's aspect.
void resize(Scene& scene, const SweepOptions& options) {
  int width = options.size > 0 ? options.size : (options.quick ? 128 : 0);
  if (width == 0) return;
  scene.height = std::max(1, int(std::lround(double(width) * scene.height / scene.width)));
  scene.width = width;
}

std::string file_text(const fs::path& path) { return read_input_file(path, path.string(), "scene file"); }

// Same scene file, image size and kind of reference: same reference. Changing the reference renderer
// itself means deleting out/cache (docs/accuracy.md).
fs::path cache_path(const SweepScene& s, const fs::path& out, const std::string& kind) {
  std::string key = file_text(s.file) + "|" + std::to_string(s.scene.width) + "x" + std::to_string(s.scene.height);
  key += "|" + kind;
  if (s.scene.render.shading) key += "|shading";
  if (s.scene.render.filter == Filter::cubic) key += "|cubic";
  std::ostringstream name;
  name << s.name << "-" << s.scene.width << "x" << s.scene.height << "-" << std::hex << std::setw(16)
       << std::setfill('0') << std::hash<std::string>{}(key) << ".exr";
  return out / "cache" / name.str();
}

}  // namespace

std::vector<SweepScene> resolve_scenes(const SweepOptions& options,
                                       std::vector<std::pair<std::string, std::string>>& skipped) {
  std::vector<SweepScene> scenes;
  for (const std::string& entry : options.scenes.empty() ? kStandardScenes : options.scenes) {
    fs::path file = scene_path(entry);
    SweepScene s{file.stem().string(), file, load_scene_file(file)};
    if (!s.scene.volume.file.empty() && !fs::exists(s.scene.volume.file)) {
      skipped.push_back({s.name, s.scene.volume.file.string() + " is missing (scripts/fetch-data fetches it)"});
      continue;
    }
    resize(s.scene, options);
    scenes.push_back(std::move(s));
  }
  return scenes;
}

namespace {

// The result's record of the references its settings used: every kind once, the worst bound.
void note_reference(SceneResult& result, const std::string& kind, double max_bound, double rms_bound) {
  if (result.reference_kind.find(kind) == std::string::npos)
    result.reference_kind += (result.reference_kind.empty() ? "" : ", ") + kind;
  result.reference_max_bound = std::max(result.reference_max_bound, max_bound);
  result.reference_rms_bound = std::max(result.reference_rms_bound, rms_bound);
}

// All 17 digits: a bound read back from the cache is the one that was written.
std::string round_trip_text(double x) {
  std::ostringstream text;
  text << std::setprecision(17) << x;
  return text.str();
}

double attribute(const ExrImage& exr, const std::string& name) {
  auto found = exr.attributes.find(name);
  return found == exr.attributes.end() ? 0.0 : std::stod(found->second);
}

}  // namespace

Image cached_reference(const SweepScene& s, const Volume& volume, const fs::path& out, SceneResult& result) {
  const bool exact = exact_reference_supports(s.scene.render);
  const std::string kind = exact ? "exact" : "lattice";
  RenderSettings settings = converged_settings(volume, s.scene.render);
  result.reference_step = exact ? 0.0 : settings.step;
  fs::path cached = cache_path(s, out, kind);
  if (fs::exists(cached)) {
    ExrImage exr = read_exr(cached);
    note_reference(result, kind, attribute(exr, "strata_reference_max_bound"),
                   attribute(exr, "strata_reference_rms_bound"));
    return std::move(exr.image);
  }
  CameraRays rays = camera_rays(s.scene.camera, s.scene.width, s.scene.height);
  ConvergedReference rendered =
      render_converged_reference(volume, s.scene.transfer_function, rays, s.scene.width, s.scene.height, s.scene.render);
  Image reference = std::move(rendered.image);
  note_reference(result, kind, rendered.max_bound, rendered.rms_bound);
  std::map<std::string, std::string> attributes = {{"strata_scene", s.file.string()}, {"strata_reference_kind", kind}};
  if (exact) {
    attributes["strata_reference_max_bound"] = round_trip_text(rendered.max_bound);
    attributes["strata_reference_rms_bound"] = round_trip_text(rendered.rms_bound);
  } else {
    attributes["strata_reference_step"] = std::to_string(settings.step);
  }
  result.reference_ms = rendered.render_ms;
  // Renamed into place whole: a cut-off cache file would be read back by every later run.
  write_output_file(cached, [&](const fs::path& file) { write_exr(reference, file, attributes); });
  return reference;
}

}  // namespace strata::app::sweep
