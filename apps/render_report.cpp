#include "render_report.hpp"

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <sstream>

#include <nlohmann/json.hpp>
#include <unistd.h>

#include <strata/io/checked_file.hpp>
#include "frame_plan.hpp"
#include <strata/io/image_files.hpp>
#include <strata/core/scene.hpp>

namespace strata::app {
namespace {

std::vector<double> field(const RenderReport& report, double FrameRecord::*member) {
  std::vector<double> values;
  for (const FrameRecord& f : report.frames) values.push_back(f.*member);
  return values;
}

std::string extension_of(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return ext;
}

}  // namespace

double median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  std::size_t n = values.size();
  return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

namespace {

// The settings --tolerance chose, its estimate, and every pilot candidate (docs/accuracy.md).
nlohmann::json tolerance_json(const ToleranceChoice& choice) {
  auto settings = [](const RenderSettings& s) {
    return nlohmann::json{{"step", s.step},
                          {"ert_transmittance", s.ert_transmittance},
                          {"preintegration", s.preintegration},
                          {"max_level", s.max_level},
                          {"level_tolerance", s.level_tolerance}};
  };
  nlohmann::json tried = nlohmann::json::array();
  for (const ToleranceCandidate& c : choice.tried) {
    nlohmann::json entry = settings(c.settings);
    entry["rmse"] = c.rmse;
    entry["samples"] = c.samples;
    entry["cost"] = c.cost;
    tried.push_back(entry);
  }
  return {{"tolerance", choice.tolerance},         {"chosen", settings(choice.settings)},
          {"estimated_rmse", choice.estimated_rmse}, {"pilot", {choice.pilot_width, choice.pilot_height}},
          {"reference", choice.reference},           {"reference_bound", choice.reference_bound},
          {"choose_ms", choice.choose_ms},           {"tried", tried}};
}

// Per device: the peak of the volume slots (what --device-memory budgets) and of everything Strata
// allocated there, with the budget beside them.
nlohmann::json device_memory_json(const RenderReport& report) {
  nlohmann::json devices = nlohmann::json::array();
  for (std::size_t d = 0; d < report.device_memory.size(); ++d) {
    const vk::MemoryCounts& counts = report.device_memory[d];
    devices.push_back({{"device", d},
                       {"volume_peak_bytes", counts.volume.peak},
                       {"total_peak_bytes", counts.total.peak},
                       {"allocations", counts.total.allocations}});
  }
  return {{"budget_bytes", report.device_budget}, {"budget_covers", "volume"}, {"devices", devices}};
}

}  // namespace

std::string stats_json(const RenderReport& report) {
  std::vector<double> frame;
  for (const FrameRecord& f : report.frames) frame.push_back(f.frame_ms());
  uint64_t samples = report.frames.empty() ? 0 : report.frames.front().samples;
  double frame_ms = median(frame);
  nlohmann::json stats = {
      {"renderer", report.renderer},
      {"device", report.device},
      {"devices", report.devices},
      {"width", report.width},
      {"height", report.height},
      {"step", report.step},
      {"frames", report.frames.size()},
      {"frame_ms", frame_ms},
      {"frame_ms_min", frame.empty() ? 0.0 : *std::min_element(frame.begin(), frame.end())},
      {"frame_ms_max", frame.empty() ? 0.0 : *std::max_element(frame.begin(), frame.end())},
      {"render_ms", median(field(report, &FrameRecord::render_ms))},
      {"readback_ms", median(field(report, &FrameRecord::readback_ms))},
      {"composite_ms", median(field(report, &FrameRecord::composite_ms))},
      {"bricks", report.bricks},
      {"empty_bricks", report.empty_bricks},
      {"uploads", report.uploads},
      {"dispatches_per_frame", report.frames.empty() ? 0 : report.dispatches / int(report.frames.size())},
      {"devices_lost", report.devices_lost},
      {"events", report.events},
      {"startup_ms", report.startup_ms},
      {"samples", samples},
      {"samples_per_second", frame_ms > 0.0 ? double(samples) / (frame_ms * 1e-3) : 0.0},
  };
  stats["ert_error_bound"] = report.ert_error_bound;
  if (!report.reference_kind.empty()) stats["reference"] = report.reference_kind;
  if (report.reference_kind == "exact")
    stats["reference_error_bound"] = {{"max", report.reference_max_bound}, {"rms", report.reference_rms_bound}};
  if (!report.residency.empty()) {
    stats["time_steps"] = report.time_steps;
    stats["residency"] = report.residency;
    stats["slots_per_brick"] = report.slots_per_brick;
    stats["partition"] = report.partition;
    stats["transfer_queues"] = report.transfer_queues;
    stats["upload_wait_ms"] = median(field(report, &FrameRecord::upload_wait_ms));
    stats["uploaded_bytes_per_frame"] = median(field(report, &FrameRecord::uploaded_bytes));
    std::vector<int> steps;
    for (const FrameRecord& f : report.frames) steps.push_back(f.step);
    stats["frame_steps"] = steps;
  }
  if (report.step_error) {
    const StepErrorRecord& e = *report.step_error;
    const Rect& tile = e.estimate.tile;
    stats["error_estimate"] = {{"method", "richardson"}, {"order", kStepErrorOrder}, {"half_step", e.half_step},
                               {"tile", {tile.x, tile.y, tile.width, tile.height}}, {"rmse", e.estimate.rmse},
                               {"max_abs", e.estimate.max_abs}, {"ms", e.ms}};
  }
  if (report.tolerance) stats["tolerance"] = tolerance_json(*report.tolerance);
  if (!report.device_memory.empty()) stats["device_memory"] = device_memory_json(report);
  if (!report.ranks.empty()) {
    stats["composite_strategy"] = report.composite_strategy;
    if (!report.composite_decision.empty()) stats["composite_decision"] = report.composite_decision;
    stats["mpi_ranks"] = report.ranks.size();
    stats["volume_bytes"] = report.volume_bytes;
    stats["volume_voxels"] = report.volume_voxels;
    for (const RankRecord& r : report.ranks)
      stats["ranks"].push_back({{"rank", r.rank}, {"render_ms", r.render_ms}, {"composite_ms", r.composite_ms},
                                {"bytes_sent", r.bytes_sent}, {"bytes_read", r.bytes_read},
                                {"voxels_held", r.voxels_held}});
  }
  return stats.dump(2) + "\n";
}

void write_stats_json(OutputSet& outputs, const RenderReport& report, const std::filesystem::path& path) {
  const std::string text = stats_json(report);
  outputs.write(path, [&](const std::filesystem::path& file) { write_file(file, text); });
}

std::string summary_line(const RenderReport& report) {
  std::vector<double> frame;
  for (const FrameRecord& f : report.frames) frame.push_back(f.frame_ms());
  double ms = median(frame);
  uint64_t samples = report.frames.empty() ? 0 : report.frames.front().samples;
  std::ostringstream line;
  line.precision(4);
  line << report.renderer << " on " << report.devices << " x " << report.device << ": " << report.width << "x" << report.height << ", step "
       << report.step << ", frame " << ms << " ms (median of " << frame.size() << "), " << samples / 1e6
       << " M samples, " << (ms > 0 ? samples / (ms * 1e-3) / 1e9 : 0.0) << " G samples/s";
  if (report.reference_kind == "exact")
    line << " (reference: exact, " << samples / 1e6 << " M pieces as samples; error bound max "
         << report.reference_max_bound << ", rms " << report.reference_rms_bound << ")";
  else if (!report.reference_kind.empty())
    line << " (reference: lattice)";
  return line.str();
}

void check_output_paths(const std::vector<std::string>& outputs) {
  for (const std::string& out : outputs) {
    std::string ext = extension_of(out);
    if (ext != ".exr" && ext != ".png")
      throw InputError("--out " + out + ": unknown image format '" + ext + "' (use .exr or .png)");
    is_frame_pattern(out);  // refuses a pattern in a folder part
    OutputSet::check_target("--out", out);
  }
}

void write_outputs(OutputSet& set, const Image& image, glm::dvec4 background, const std::vector<std::string>& outputs) {
  for (const std::string& out : outputs)
    set.write(out, [&](const std::filesystem::path& file) {
      if (extension_of(out) == ".exr")
        write_exr(image, file);
      else
        write_png(image, background, file);
    });
}

Progress::Progress(std::string what, int total, bool quiet)
    : what_(std::move(what)), total_(total), active_(!quiet && total > 1 && isatty(STDERR_FILENO)) {}

void Progress::update(int done, const std::string& detail) {
  if (!active_) return;
  std::fprintf(stderr, "\r%s %d/%d %s   ", what_.c_str(), done, total_, detail.c_str());
  std::fflush(stderr);
}

Progress::~Progress() {
  if (active_) std::fprintf(stderr, "\n");
}

}  // namespace strata::app
