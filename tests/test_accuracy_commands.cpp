// The accuracy commands end to end: a tiny `strata bench sweep` and `strata render --error-estimate`,
// run as a user would (validation on, any message fails: exit code 3).
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "temp_dir.hpp"

namespace strata {
namespace {

namespace fs = std::filesystem;

int run(const std::string& arguments) {
  std::string command = std::string(STRATA_BINARY) + " " + arguments + " >/dev/null";
  int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string read_text(const fs::path& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

nlohmann::json read_json(const fs::path& path) { return nlohmann::json::parse(read_text(path)); }

TEST(BenchSweep, TinySweepWritesParsableFilesAndErrorFallsWithTheStep) {
  testing::TempDir dir;
  std::string scene = std::string(STRATA_SOURCE_DIR) + "/scenes/default.json";
  ASSERT_EQ(run("bench sweep --scenes " + scene + " --size 32 --steps 0.5,4 --ert 0 --shading 0,1 --preintegration 0 " +
                "--frames 1 --quiet --out " + dir.path().string()),
            0);
  nlohmann::json results = read_json(dir.path() / "results.json");
  ASSERT_EQ(results["scenes"].size(), 1u);
  const nlohmann::json& points = results["scenes"][0]["results"];
  ASSERT_EQ(points.size(), 8u);  // steps x skipping off, on x shading off, on (the last fastest)
  // Unshaded settings against the exact reference, shaded ones against the point-sampled one.
  EXPECT_EQ(results["scenes"][0]["reference"], "exact, lattice");
  EXPECT_GT(results["scenes"][0]["reference_max_bound"].get<double>(), 0.0);
  EXPECT_LT(results["scenes"][0]["reference_max_bound"].get<double>(), 1e-5);
  for (const nlohmann::json& p : points) {
    EXPECT_GT(p["frame_ms"].get<double>(), 0.0);
    EXPECT_GT(p["samples"].get<double>(), 0.0);
    EXPECT_GT(p["linear"]["rmse"].get<double>(), 0.0);
    EXPECT_LE(p["linear"]["rmse"].get<double>(), p["linear"]["max_abs"].get<double>());
    EXPECT_LT(p["linear"]["max_abs"].get<double>(), 1.0);
  }
  EXPECT_EQ(points[0]["axes"]["step_voxels"], 0.5);
  EXPECT_EQ(points[2]["axes"]["skipping"], 1.0);
  EXPECT_EQ(points[1]["axes"]["shading"], 1.0);
  for (int shaded : {0, 1}) {  // each against its own reference
    EXPECT_LT(points[shaded]["linear"]["rmse"].get<double>(), 0.5 * points[4 + shaded]["linear"]["rmse"].get<double>());
    EXPECT_LT(points[shaded]["srgb8"]["rmse"].get<double>(), points[4 + shaded]["srgb8"]["rmse"].get<double>());
  }
  for (int i : {0, 1, 4, 5}) {  // skipping is lossless: the same error to the last digit
    EXPECT_EQ(points[i]["linear"]["rmse"], points[i + 2]["linear"]["rmse"]);
    EXPECT_EQ(points[i]["linear"]["max_abs"], points[i + 2]["linear"]["max_abs"]);
  }
  std::string csv = read_text(dir.path() / "results.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 9) << csv;
  EXPECT_NE(read_text(dir.path() / "time_vs_error.svg").find("<polyline"), std::string::npos);
  EXPECT_NE(read_text(dir.path() / "summary.md").find("fastest at RMSE <= 0.01: step 0.5 voxel"), std::string::npos);
  // A second run reads the cached reference: no reference time.
  ASSERT_EQ(run("bench sweep --scenes " + scene + " --size 32 --steps 1 --ert 0 --frames 1 --quiet --out " +
                dir.path().string()),
            0);
  nlohmann::json again = read_json(dir.path() / "results.json")["scenes"][0];
  EXPECT_EQ(again["reference_ms"], 0.0);
  EXPECT_EQ(again["reference"], "exact");
  EXPECT_EQ(again["reference_max_bound"], results["scenes"][0]["reference_max_bound"]);  // from the cache file
}

TEST(RenderStats, TheReferenceIsExactWhereItAppliesAndSaysItsBound) {
  testing::TempDir dir;
  fs::path stats = dir.path() / "s.json";
  ASSERT_EQ(run("render --reference --width 16 --height 16 --quiet --stats " + stats.string()), 0);
  nlohmann::json j = read_json(stats);
  EXPECT_EQ(j["reference"], "exact");
  EXPECT_GT(j["reference_error_bound"]["max"].get<double>(), 0.0);
  EXPECT_LT(j["reference_error_bound"]["max"].get<double>(), 1e-5);
  EXPECT_LE(j["reference_error_bound"]["rms"].get<double>(), j["reference_error_bound"]["max"].get<double>());
  ASSERT_EQ(run("render --reference --reference-kind lattice --width 16 --height 16 --quiet --stats " + stats.string()), 0);
  EXPECT_EQ(read_json(stats)["reference"], "lattice");
  EXPECT_EQ(read_json(stats).count("reference_error_bound"), 0u);
  ASSERT_EQ(run("render --reference --shading on --width 8 --height 8 --quiet --stats " + stats.string()), 0);
  EXPECT_EQ(read_json(stats)["reference"], "lattice");  // shading: the exact reference does not apply
  EXPECT_EQ(run("render --reference --reference-kind exact --shading on --width 8 --height 8 --quiet 2>/dev/null"), 2);
}

TEST(RenderStats, ReportsTheTerminationBoundAndTheStepErrorEstimate) {
  testing::TempDir dir;
  fs::path stats = dir.path() / "s.json";
  ASSERT_EQ(run("render --width 48 --height 48 --ert-transmittance 0.01 --error-estimate --quiet --stats " +
                stats.string()),
            0);
  nlohmann::json j = read_json(stats);
  EXPECT_DOUBLE_EQ(j["ert_error_bound"].get<double>(), 0.01);  // the default scene's colours are <= 1
  const nlohmann::json& e = j["error_estimate"];
  EXPECT_EQ(e["order"], 2);
  EXPECT_EQ(e["tile"], nlohmann::json({0, 0, 48, 48}));
  EXPECT_GT(e["rmse"].get<double>(), 0.0);
  EXPECT_LT(e["rmse"].get<double>(), e["max_abs"].get<double>());
  EXPECT_DOUBLE_EQ(e["half_step"].get<double>(), 0.5 * j["step"].get<double>());
  ASSERT_EQ(run("render --width 8 --height 8 --ert-transmittance 0 --quiet --stats " + stats.string()), 0);
  EXPECT_EQ(read_json(stats)["ert_error_bound"], 0.0);
  EXPECT_EQ(read_json(stats).count("error_estimate"), 0u);
  EXPECT_EQ(run("render --reference --error-estimate --quiet 2>/dev/null"), 2);
}

}  // namespace
}  // namespace strata
