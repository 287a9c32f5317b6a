#pragma once
// What `strata render` reports: per-frame timings summarized (median, min, max), the --stats JSON,
// progress on a terminal, and the image files (written through an OutputSet, output_files.hpp).
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include <strata/core/image.hpp>
#include "output_files.hpp"
#include <strata/core/render_error.hpp>
#include <strata/render/tolerance.hpp>
#include <strata/vk/device_memory.hpp>

namespace strata::app {

struct FrameRecord {
  double render_ms = 0.0;     // wall time until every device has its partials in host memory
  double readback_ms = 0.0;   // of which host copies out of mapped memory (summed over bricks)
  double composite_ms = 0.0;
  uint64_t samples = 0;
  double upload_wait_ms = 0.0;  // the render waited for its step's uploads (time-varying volumes)
  double uploaded_bytes = 0.0;  // texels uploaded since the previous frame
  int step = 0;                 // the time step shown
  double frame_ms() const { return render_ms + composite_ms; }
};

// One MPI rank's share of a cluster render (medians over frames), gathered on rank 0.
struct RankRecord {
  int rank = 0;
  double render_ms = 0.0;
  double composite_ms = 0.0;  // its own devices' layer and the exchange across ranks
  double bytes_sent = 0.0;    // per frame, by the compositing exchange
  double bytes_read = 0.0;    // voxel bytes taken from the volume file (coarse pass and own box)
  double voxels_held = 0.0;   // voxels it holds for its bricks: its box, or the whole volume
};

// --error-estimate: the step-size error from a half-step render of a tile (render_error.hpp).
struct StepErrorRecord {
  StepErrorEstimate estimate;
  double half_step = 0.0;
  double ms = 0.0;  // the tile's render, outside the frame timings
};

struct RenderReport {
  std::string renderer;  // "gpu" or "reference"
  std::string reference_kind;  // the reference's: "exact" or "lattice" (exact_reference.hpp); empty on the GPU
  double reference_max_bound = 0.0, reference_rms_bound = 0.0;  // exact: its stated error bound, worst eye
  std::string device;
  int devices = 1;
  int width = 0, height = 0;
  double step = 0.0;
  double startup_ms = 0.0;  // volume upload and pipeline compilation, outside frame timings
  int bricks = 1, empty_bricks = 0, uploads = 0, dispatches = 0, devices_lost = 0;
  std::vector<std::string> events;  // devices dropped, bricks moved
  std::vector<FrameRecord> frames;
  std::string composite_strategy;  // across MPI ranks; empty in one process
  std::string composite_decision;  // --composite auto: which strategy and why (StrategySelector::decision)
  std::vector<RankRecord> ranks;   // under MPI, on rank 0
  double volume_bytes = 0.0, volume_voxels = 0.0;  // under MPI: one whole time step, for comparison
  double ert_error_bound = 0.0;    // per channel, from early termination (render_error.hpp)
  std::optional<StepErrorRecord> step_error;
  std::optional<ToleranceChoice> tolerance;  // --tolerance: what was chosen, and the pilot that chose it
  // Time-varying volumes (docs/time-varying.md).
  int time_steps = 1;
  std::string residency;  // cache, stream or async (empty for the reference)
  int slots_per_brick = 1;
  std::string partition;  // bricks or time
  std::vector<std::string> transfer_queues;  // per device: which queue uploads
  // What was allocated on each device (vk/device_memory.hpp), taken after the last frame; the budget
  // covers the volume slots only. Empty for the reference.
  std::uint64_t device_budget = 0;
  std::vector<vk::MemoryCounts> device_memory;
};

double median(std::vector<double> values);
std::string stats_json(const RenderReport& report);  // the --stats file's text
// Into `outputs`, made visible at its commit. Throws InputError "<path>: <reason>" for a failed write.
void write_stats_json(OutputSet& outputs, const RenderReport& report, const std::filesystem::path& path);
std::string summary_line(const RenderReport& report);

// Checks every --out path before any work is done, creating nothing: .exr or .png, a frame pattern
// only in the file name (frame_plan.hpp), and a file that can be written (OutputSet::check_target).
void check_output_paths(const std::vector<std::string>& outputs);
// Each output by its extension, into `set`. Throws InputError "<path>: <reason>" for a failed write.
void write_outputs(OutputSet& set, const Image& image, glm::dvec4 background, const std::vector<std::string>& outputs);

// A one-line progress display on a terminal (stderr), silent otherwise or with --quiet.
class Progress {
 public:
  Progress(std::string what, int total, bool quiet);
  void update(int done, const std::string& detail);
  ~Progress();

 private:
  std::string what_;
  int total_;
  bool active_;
};

}  // namespace strata::app
