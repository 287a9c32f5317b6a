// NaN and Inf at the command line: `strata compare`, `strata composite` and `strata bench sweep` given
// images that are not finite (written here with OpenEXR directly: Strata itself never writes one).
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <strata/io/image_files.hpp>
#include "raw_exr.hpp"
#include "temp_dir.hpp"

namespace strata {
namespace {

namespace fs = std::filesystem;

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

struct CommandResult {
  int code = -1;
  std::string out, err;
};

std::string read_text(const fs::path& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

CommandResult run(const testing::TempDir& dir, const std::string& arguments) {
  const fs::path out = dir / "stdout.txt", err = dir / "stderr.txt";
  std::string command = std::string(STRATA_BINARY) + " " + arguments + " >" + out.string() + " 2>" + err.string();
  int status = std::system(command.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, read_text(out), read_text(err)};
}

using testing::write_raw_exr;

Image grey(int width, int height) {
  Image image(width, height);
  for (glm::vec4& p : image.pixels) p = glm::vec4(0.25f, 0.25f, 0.25f, 0.5f);
  return image;
}

class CompareCommand : public ::testing::Test {
 protected:
  testing::TempDir dir;
  std::string good, nan;

  void SetUp() override {
    good = (dir / "good.exr").string();
    nan = (dir / "nan.exr").string();
    write_exr(grey(8, 6), good);
    Image bad = grey(8, 6);
    bad.at(3, 2) = glm::vec4(kNaN);
    bad.at(5, 4).g = std::numeric_limits<float>::infinity();
    write_raw_exr(bad, nan);
  }
};

// Regression: `strata compare` printed "max_abs 0 rmse -nan" for a NaN image and exited 0, even
// with --tolerance 0.
TEST_F(CompareCommand, ANaNImageFailsWithOrWithoutATolerance) {
  for (const std::string& pair : {good + " " + nan, nan + " " + good, nan + " " + nan}) {
    for (std::string flags : {"", " --tolerance 0", " --tolerance 1e30", " --min-difference 0"}) {
      CommandResult r = run(dir, "compare " + pair + flags);
      EXPECT_EQ(r.code, 1) << pair << flags << ": " << r.out << r.err;
      EXPECT_NE(r.err.find("nan.exr: 2 of 48 pixels are NaN or Inf (first at x 3, y 2)"), std::string::npos) << r.err;
      EXPECT_EQ(r.out.find("max_abs 0 "), std::string::npos) << r.out;
    }
  }
  CommandResult same = run(dir, "compare " + good + " " + good + " --tolerance 0");
  EXPECT_EQ(same.code, 0) << same.err;
  EXPECT_EQ(same.out, "max_abs 0 rmse 0 psnr_db inf\n");
}

// Regression: --tolerance nan passed any pair. A bound that is not a finite number >= 0 is bad input.
TEST_F(CompareCommand, ABoundThatIsNotAFiniteNonNegativeNumberIsBadInput) {
  for (std::string flag : {"--tolerance", "--min-difference"})
    for (std::string value : {"nan", "inf", "-inf", "-1e-9"}) {
      CommandResult r = run(dir, "compare " + good + " " + good + " " + flag + " " + value);
      EXPECT_EQ(r.code, 2) << flag << " " << value;
      EXPECT_NE(r.err.find(flag + ": must be a finite number >= 0"), std::string::npos) << r.err;
      EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    }
}

TEST_F(CompareCommand, MinDifferenceChecksThatImagesDiffer) {
  Image other = grey(8, 6);
  other.at(0, 0).r = 0.5f;
  write_exr(other, dir / "other.exr");
  EXPECT_EQ(run(dir, "compare " + good + " " + (dir / "other.exr").string() + " --min-difference 0.2").code, 0);
  EXPECT_EQ(run(dir, "compare " + good + " " + (dir / "other.exr").string() + " --min-difference 0.3").code, 1);
  EXPECT_EQ(run(dir, "compare " + good + " " + good + " --min-difference 1e-9").code, 1);
}

// `strata composite` of a partial file holding NaN: bad input, exit 2, and no output.
TEST(CompositeCommand, APartialHoldingNaNIsBadInput) {
  testing::TempDir dir;
  ASSERT_EQ(run(dir, "render --width 16 --height 12 --devices 2 --quiet --out " + (dir / "four.exr").string() +
                         " --partials " + (dir / "p").string()).code,
            0);
  std::vector<fs::path> partials;
  for (const auto& entry : fs::directory_iterator(dir / "p")) partials.push_back(entry.path());
  ASSERT_EQ(partials.size(), 2u);
  ExrImage exr = read_exr(partials[0]);
  exr.image.pixels[0] = glm::vec4(kNaN);
  write_raw_exr(exr.image, partials[0], exr.attributes);  // still a partial Strata wrote, but for the NaN
  const fs::path out = dir / "composited.exr";
  CommandResult r = run(dir, "composite --quiet " + partials[0].string() + " " + partials[1].string() + " --out " + out.string());
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("pixels are NaN or Inf"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

// The bench sweep compared a NaN image with its reference as a perfect match (std::max drops NaN):
// a cached reference holding NaN now gives errors that are not numbers (null in JSON), and such a
// point is never "fastest within the error limit".
TEST(BenchSweep, ANaNReferenceIsNoSmallError) {
  testing::TempDir dir;
  std::string scene = std::string(STRATA_SOURCE_DIR) + "/scenes/default.json";
  std::string sweep = "bench sweep --scenes " + scene + " --size 16 --steps 1 --ert 0 --shading 0 --preintegration 0 " +
                      "--skipping 1 --frames 1 --quiet --out " + dir.path().string();
  ASSERT_EQ(run(dir, sweep).code, 0);
  std::vector<fs::path> cached;
  for (const auto& entry : fs::directory_iterator(dir / "cache")) cached.push_back(entry.path());
  ASSERT_EQ(cached.size(), 1u);
  Image reference = read_exr(cached[0]).image;
  reference.at(4, 4) = glm::vec4(kNaN);
  write_raw_exr(reference, cached[0]);
  ASSERT_EQ(run(dir, sweep).code, 0);
  nlohmann::json results = nlohmann::json::parse(read_text(dir / "results.json"));
  const nlohmann::json& point = results["scenes"][0]["results"][0];
  EXPECT_FALSE(point["linear"]["rmse"].is_number()) << point;
  EXPECT_FALSE(point["linear"]["max_abs"].is_number()) << point;
  EXPECT_FALSE(point["srgb8"]["rmse"].is_number()) << point;
  EXPECT_EQ(read_text(dir / "summary.md").find("fastest at RMSE <= 0.01: step"), std::string::npos);
}

}  // namespace
}  // namespace strata
