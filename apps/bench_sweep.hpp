#pragma once
// `strata bench sweep`: speed against error. For each standard scene a converged CPU reference is
// rendered once (cached in the output folder), then the GPU ray caster runs every combination of the
// sweep axes; each is timed (median of frames, pipeline compilation excluded) and compared with the
// reference. docs/accuracy.md describes the method and shows the results.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include <strata/core/image.hpp>
#include <strata/core/scene.hpp>
#include <strata/core/volume.hpp>

namespace strata::app::sweep {

struct SweepOptions {
  std::vector<std::string> scenes;  // scene files or standard names; empty: the standard set
  std::filesystem::path out = "out/bench-sweep";
  bool quick = false;
  int frames = 5;            // timed frames per setting
  int size = 0;              // image width (height keeps the scene's aspect); 0: the scene's, or 128 with --quick
  std::vector<double> steps;  // in units of the smallest voxel spacing; empty: the default list
  std::vector<double> ert;    // early-termination transmittances; empty: the default list
  // Accelerations and models, 0 off and 1 on; empty: the defaults of sweep_axes().
  std::vector<double> skipping, shading, preintegration, filter;  // filter: 0 linear, 1 cubic
  // The `tolerance` series: each rendered with what render/tolerance.hpp chooses for it; empty: the
  // default list; {0}: none.
  std::vector<double> tolerances;
  bool quiet = false;
};

// One axis of the sweep: its values and how one sets the render settings. An acceleration with a
// setting (skipping, pre-integration, filter) is one more axis in sweep_axes().
struct SweepAxis {
  std::string name;  // a column of results.csv
  std::vector<double> values;
  std::function<void(RenderSettings&, const Volume&, double)> apply;
  // The axis changes the model rendered (shading), not only how well it is integrated: each of its
  // values is compared with a reference rendered with that value.
  bool changes_reference = false;
};
std::vector<SweepAxis> sweep_axes(const SweepOptions& options);

struct ErrorStats {
  double rmse = 0.0, max_abs = 0.0, psnr_db = 0.0;  // PSNR with a peak of 1
};
// Over every pixel and channel of premultiplied linear RGBA.
ErrorStats linear_error(const Image& image, const Image& reference);
// Over the 8-bit sRGB bytes write_png would store (scaled to [0, 1]): the error people see.
ErrorStats srgb8_error(const Image& image, const Image& reference, glm::dvec4 background);

struct Measurement {
  std::vector<double> axis_values;  // one per axis, in sweep_axes() order
  double step = 0.0;                // world units
  double ert = 0.0;
  double frame_ms = 0.0, frame_ms_min = 0.0, frame_ms_max = 0.0;
  uint64_t samples = 0;
  ErrorStats linear, srgb8;
  double opaque_rgb_rmse = 0.0;  // RGB RMSE over the reference's opaque pixels (image_difference.hpp)
};

// One point of the `tolerance` series: the settings chosen for `tolerance`, measured like the fixed
// ones. `chosen` is false when no candidate met it (`why` says what was reached).
struct ToleranceMeasurement {
  double tolerance = 0.0;
  bool chosen = false;
  std::string why;
  double estimated_rmse = 0.0;
  double choose_ms = 0.0;  // the pilot, outside the frame time
  bool preintegration = false;
  int max_level = 0;  // adaptive sampling's, 0 off
  Measurement measurement;
};

struct SceneResult {
  std::string name;
  std::string file;
  int width = 0, height = 0;
  double voxel = 0.0;  // the smallest spacing: the unit of the step axis
  double reference_step = 0.0;  // the lattice reference's; 0 for the exact one
  double reference_ms = 0.0;  // 0 when it came from the cache
  std::string reference_kind;  // "exact", "lattice", or both ("exact, lattice") when axes need both
  double reference_max_bound = 0.0, reference_rms_bound = 0.0;  // the exact reference's stated bound
  std::vector<Measurement> measurements;
  std::vector<ToleranceMeasurement> tolerance_series;
};

struct SweepResults {
  std::string device;
  bool quick = false;
  int frames = 0;
  std::vector<std::string> axes;
  std::vector<SceneResult> scenes;
  std::vector<std::pair<std::string, std::string>> skipped;  // scene, why
};

// A scene to sweep: its name (file stem or standard name), its file, and the scene with the image
// size of the run.
struct SweepScene {
  std::string name;
  std::filesystem::path file;
  Scene scene;
};
// The scenes of --scenes (files, or standard names looked up in the repository's scenes/), or the
// standard set. A scene whose volume file is missing is left out and listed in `skipped`.
std::vector<SweepScene> resolve_scenes(const SweepOptions& options,
                                       std::vector<std::pair<std::string, std::string>>& skipped);
// The converged reference of the scene: the exact one (exact_reference.hpp) where it supports the
// settings, else the point-sampled one at reference_renderer's converged_settings; read from
// out/cache when an earlier run rendered the same scene file at the same size, rendered otherwise.
Image cached_reference(const SweepScene& scene, const Volume& volume, const std::filesystem::path& out,
                       SceneResult& result);

// Indices of the measurements on the Pareto front of (frame_ms, linear rmse), fastest first: no
// other measurement is both faster and more accurate.
std::vector<std::size_t> pareto_front(const std::vector<Measurement>& measurements);

// Each writes `path` whole, every write checked (checked_file.hpp): throws std::system_error
// "<path>: <reason>" when a write fails.
void write_results_csv(const SweepResults& results, const std::filesystem::path& path);
void write_results_json(const SweepResults& results, const std::filesystem::path& path);
void write_summary(const SweepResults& results, const std::filesystem::path& path);
// Frame time against RMSE, log-log, a colour per scene, its Pareto front as a line.
void write_plot_svg(const SweepResults& results, const std::filesystem::path& path);

}  // namespace strata::app::sweep
