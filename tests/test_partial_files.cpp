// Partial image files (strata render --partials, strata composite): one render's set composites to
// the in-process image; duplicates, mixes of renders or views, missing bricks and broken attributes
// are refused with a message naming the file.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <strata/composite/composite.hpp>
#include <strata/io/image_files.hpp>
#include <strata/io/partial_files.hpp>
#include <strata/core/scene.hpp>
#include "temp_dir.hpp"

namespace strata {
namespace {

using testing::TempDir;

// Three side-by-side bricks of a 12x4 image; brick b covers columns [4b, 4b + 4) with alpha 0.5.
struct ThreeBricks {
  std::vector<PartialImage> partials;
  std::vector<PartialMetadata> metadata;
};

ThreeBricks three_bricks(const std::string& render, const std::string& view = "") {
  ThreeBricks set;
  PartialSet identity{render, view, 3, {0, 1, 2}};
  for (int b = 0; b < 3; ++b) {
    PartialImage p;
    p.brick = b;
    p.rect = Rect{4 * b, 0, 4, 4};
    p.pixels.assign(16, glm::vec4(0.1f * float(b + 1), 0.2f, 0.3f, 0.5f));
    set.partials.push_back(p);
    PartialMetadata m;
    m.brick_lo = {double(b), 0.0, 0.0};
    m.brick_hi = {double(b + 1), 1.0, 1.0};
    m.image_width = 12;
    m.image_height = 4;
    m.kd_path = b == 0 ? KdPath{{0, 1.0, true}} : KdPath{{0, 1.0, false}, {0, 2.0, b == 1}};
    m.camera.eye = {-5.0, 0.5, 0.5};
    m.camera.target = {0.0, 0.5, 0.5};
    m.set = identity;
    set.metadata.push_back(m);
  }
  return set;
}

std::vector<std::filesystem::path> write_set(const ThreeBricks& set, const TempDir& dir, const std::string& prefix) {
  std::vector<std::filesystem::path> paths;
  for (std::size_t b = 0; b < set.partials.size(); ++b) {
    paths.push_back(dir / (prefix + std::to_string(b) + ".exr"));
    write_partial_exr(set.partials[b], set.metadata[b], paths.back());
  }
  return paths;
}

Image composite_paths(const std::vector<std::filesystem::path>& paths) {
  std::vector<PartialFile> files;
  for (const auto& path : paths) files.push_back(read_partial_exr(path));
  return composite_partial_files(files);
}

// The message of the InputError that compositing `paths` throws, or "" if it does not throw.
std::string refusal(const std::vector<std::filesystem::path>& paths) {
  try {
    composite_paths(paths);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

const std::string kRender = "0123456789abcdef0123456789abcdef";
const std::string kOtherRender = "fedcba9876543210fedcba9876543210";

TEST(PartialFiles, OneSetCompositesLikeTheInProcessImage) {
  TempDir dir;
  ThreeBricks set = three_bricks(kRender);
  std::vector<std::filesystem::path> paths = write_set(set, dir, "b");
  std::vector<const PartialImage*> ordered = {&set.partials[0], &set.partials[1], &set.partials[2]};
  EXPECT_EQ(composite_paths(paths).pixels, composite_front_to_back(ordered, 12, 4).pixels);
  std::swap(paths[0], paths[2]);  // any order of the files
  EXPECT_EQ(composite_paths(paths).pixels, composite_front_to_back(ordered, 12, 4).pixels);
}

TEST(PartialFiles, TheSameFileTwiceIsRefused) {
  TempDir dir;
  std::vector<std::filesystem::path> paths = write_set(three_bricks(kRender), dir, "b");
  paths.push_back(paths[1]);
  EXPECT_NE(refusal(paths).find("given twice"), std::string::npos) << refusal(paths);
  // A copy under another name is the same brick again.
  std::filesystem::copy_file(paths[1], dir / "copy.exr");
  paths.back() = dir / "copy.exr";
  EXPECT_NE(refusal(paths).find("brick 1 again"), std::string::npos) << refusal(paths);
}

TEST(PartialFiles, PartialsOfTwoRendersAreRefused) {
  TempDir dir;
  std::vector<std::filesystem::path> a = write_set(three_bricks(kRender), dir, "a");
  std::vector<std::filesystem::path> b = write_set(three_bricks(kOtherRender), dir, "b");
  std::string message = refusal({a[0], a[1], b[2]});
  EXPECT_NE(message.find("from another render"), std::string::npos) << message;
  EXPECT_NE(message.find("b2.exr"), std::string::npos) << message;
}

TEST(PartialFiles, LeftAndRightViewsAreNotOneSet) {
  TempDir dir;
  std::vector<std::filesystem::path> left = write_set(three_bricks(kRender, "left"), dir, "l");
  std::vector<std::filesystem::path> right = write_set(three_bricks(kRender, "right"), dir, "r");
  EXPECT_NE(refusal({left[0], left[1], right[2]}).find("the right view"), std::string::npos);
}

TEST(PartialFiles, AMissingBrickIsRefused) {
  TempDir dir;
  std::vector<std::filesystem::path> paths = write_set(three_bricks(kRender), dir, "b");
  std::string message = refusal({paths[0], paths[2]});
  EXPECT_NE(message.find("brick 1 of render " + kRender + " is missing"), std::string::npos) << message;
}

// Each broken attribute, written with write_exr's own attribute support, must be refused by name.
TEST(PartialFiles, BrokenAttributesAreRefused) {
  TempDir dir;
  ThreeBricks set = three_bricks(kRender);
  std::vector<std::filesystem::path> paths = write_set(set, dir, "b");
  ExrImage good = read_exr(paths[0]);
  const std::vector<std::pair<std::string, std::string>> broken = {
      {"strata.brick", "0abc"},          {"strata.brick", "3"},           {"strata.brick", "-1"},
      {"strata.footprint", "0 0 1e300 4"}, {"strata.footprint", "0 0 4"}, {"strata.image_size", "12 0"},
      {"strata.written", "1 2"},         {"strata.written", "2 1 0"},     {"strata.written", "0 0 1"},
      {"strata.bricks", "0"},            {"strata.render", "xyz"},        {"strata.view", "middle"},
  };
  for (const auto& [name, value] : broken) {
    std::map<std::string, std::string> attributes = good.attributes;
    attributes[name] = value;
    write_exr(good.image, dir / "broken.exr", attributes);
    try {
      read_partial_exr(dir / "broken.exr");
      ADD_FAILURE() << name << " = '" << value << "' was accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("broken.exr: not a Strata partial image"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace strata
