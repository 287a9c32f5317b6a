// strata bench sweep: results.csv, results.json and summary.md, each written whole with every write checked.
#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>

#include <nlohmann/json.hpp>

#include "bench_sweep.hpp"
#include <strata/io/checked_file.hpp>

namespace strata::app::sweep {
namespace {

// The files are built in memory and written whole through a CheckedFile (a full disk is an error).
std::ostringstream text_output() {
  std::ostringstream out;
  out.precision(6);
  return out;
}

nlohmann::json error_json(const ErrorStats& e) {
  return {{"rmse", e.rmse}, {"max_abs", e.max_abs}, {"psnr_db", e.psnr_db}};
}

nlohmann::json measurement_json(const SweepResults& results, const Measurement& m) {
  nlohmann::json j = {{"step", m.step}, {"ert_transmittance", m.ert}, {"frame_ms", m.frame_ms},
                      {"frame_ms_min", m.frame_ms_min}, {"frame_ms_max", m.frame_ms_max}, {"samples", m.samples},
                      {"linear", error_json(m.linear)}, {"srgb8", error_json(m.srgb8)},
                      {"opaque_rgb_rmse", m.opaque_rgb_rmse}};
  // A tolerance point has no axis values: the pilot chose its settings.
  for (std::size_t a = 0; a < results.axes.size() && a < m.axis_values.size(); ++a)
    j["axes"][results.axes[a]] = m.axis_values[a];
  return j;
}

// The fastest measurement with linear RMSE at most `limit`, or null.
const Measurement* fastest_within(const SceneResult& scene, double limit) {
  const Measurement* best = nullptr;
  for (const Measurement& m : scene.measurements)
    if (m.linear.rmse <= limit && (best == nullptr || m.frame_ms < best->frame_ms)) best = &m;
  return best;
}

// The axes after step and ERT (the accelerations) are named with their values.
std::string setting_text(const SweepResults& results, const SceneResult& scene, const Measurement& m) {
  std::ostringstream text;
  text.precision(4);
  text << "step " << m.step / scene.voxel << " voxel (" << m.step << "), ERT " << m.ert;
  for (std::size_t a = 2; a < results.axes.size() && a < m.axis_values.size(); ++a)
    text << ", " << results.axes[a] << " " << m.axis_values[a];
  text << ": " << m.frame_ms
       << " ms, RMSE " << m.linear.rmse << ", max abs " << m.linear.max_abs << ", sRGB8 PSNR " << m.srgb8.psnr_db
       << " dB";
  return text.str();
}

}  // namespace

std::vector<std::size_t> pareto_front(const std::vector<Measurement>& measurements) {
  // A render whose error is not a number (a NaN image) is on no front, and NaN would break the sort.
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < measurements.size(); ++i)
    if (std::isfinite(measurements[i].linear.rmse)) order.push_back(i);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    const Measurement &x = measurements[a], &y = measurements[b];
    return x.frame_ms != y.frame_ms ? x.frame_ms < y.frame_ms : x.linear.rmse < y.linear.rmse;
  });
  std::vector<std::size_t> front;
  for (std::size_t i : order)
    if (front.empty() || measurements[i].linear.rmse < measurements[front.back()].linear.rmse) front.push_back(i);
  return front;
}

void write_results_csv(const SweepResults& results, const std::filesystem::path& path) {
  std::ostringstream out = text_output();
  out << "scene,width,height";
  for (const std::string& axis : results.axes) out << "," << axis;
  out << ",step_world,frame_ms,frame_ms_min,frame_ms_max,samples,rmse,max_abs,psnr_db,"
         "rmse_srgb8,max_abs_srgb8,psnr_srgb8_db\n";
  for (const SceneResult& s : results.scenes)
    for (const Measurement& m : s.measurements) {
      out << s.name << "," << s.width << "," << s.height;
      for (double v : m.axis_values) out << "," << v;
      out << "," << m.step << "," << m.frame_ms << "," << m.frame_ms_min << "," << m.frame_ms_max
          << "," << m.samples << "," << m.linear.rmse << "," << m.linear.max_abs << "," << m.linear.psnr_db << ","
          << m.srgb8.rmse << "," << m.srgb8.max_abs << "," << m.srgb8.psnr_db << "\n";
    }
  write_file(path, out.str());
}

void write_results_json(const SweepResults& results, const std::filesystem::path& path) {
  nlohmann::json j = {{"device", results.device}, {"quick", results.quick}, {"frames", results.frames},
                      {"axes", results.axes}, {"scenes", nlohmann::json::array()}, {"skipped", nlohmann::json::array()}};
  for (const SceneResult& s : results.scenes) {
    nlohmann::json scene = {{"name", s.name}, {"file", s.file}, {"width", s.width}, {"height", s.height},
                            {"voxel", s.voxel}, {"reference_step", s.reference_step},
                            {"reference_ms", s.reference_ms}, {"reference", s.reference_kind},
                            {"reference_max_bound", s.reference_max_bound},
                            {"reference_rms_bound", s.reference_rms_bound},
                            {"pareto_front", pareto_front(s.measurements)}};
    for (const Measurement& m : s.measurements) scene["results"].push_back(measurement_json(results, m));
    scene["tolerance_series"] = nlohmann::json::array();
    for (const ToleranceMeasurement& t : s.tolerance_series) {
      nlohmann::json point = {{"tolerance", t.tolerance}, {"chosen", t.chosen}};
      if (t.chosen) {
        point["estimated_rmse"] = t.estimated_rmse;
        point["choose_ms"] = t.choose_ms;
        point["preintegration"] = t.preintegration;
        point["max_level"] = t.max_level;
        point["result"] = measurement_json(results, t.measurement);
      } else {
        point["why"] = t.why;
      }
      scene["tolerance_series"].push_back(point);
    }
    j["scenes"].push_back(scene);
  }
  for (const auto& [name, why] : results.skipped) j["skipped"].push_back({{"scene", name}, {"reason", why}});
  write_file(path, j.dump(2) + "\n");
}

void write_summary(const SweepResults& results, const std::filesystem::path& path) {
  std::ostringstream out = text_output();
  out << "# strata bench sweep" << (results.quick ? " --quick" : "") << "\n\n"
      << "Device: " << results.device << "; frame time: median of " << results.frames
      << " frames; error: linear premultiplied RGBA against the converged CPU reference.\n\n";
  for (const SceneResult& s : results.scenes) {
    out << "## " << s.name << " (" << s.width << "x" << s.height << ")\n\n"
        << "- reference: " << s.reference_kind;
    if (s.reference_max_bound > 0.0)
      out << ", error bound max " << s.reference_max_bound << ", RMS " << s.reference_rms_bound;
    out << "\n";
    for (double limit : {1e-3, 1e-2}) {
      const Measurement* best = fastest_within(s, limit);
      out << "- fastest at RMSE <= " << limit << ": " << (best ? setting_text(results, s, *best) : "none of the settings")
          << "\n";
    }
    for (const ToleranceMeasurement& t : s.tolerance_series) {
      out << "- `--tolerance " << t.tolerance << "`: ";
      if (!t.chosen) {
        out << t.why << "\n";
        continue;
      }
      const Measurement& m = t.measurement;
      out << "step " << m.step / s.voxel << " voxel, ERT " << m.ert << (t.preintegration ? ", pre-integrated" : "")
          << (t.max_level > 0 ? ", adaptive to level " + std::to_string(t.max_level) : "")
          << ": " << m.frame_ms << " ms, RMSE " << m.linear.rmse << " (estimated " << t.estimated_rmse
          << "; the pilot took " << t.choose_ms << " ms)\n";
    }
    out << "\n";
  }
  for (const auto& [name, why] : results.skipped) out << "Skipped " << name << ": " << why << "\n";
  write_file(path, out.str());
}

}  // namespace strata::app::sweep
