#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

#include <gtest/gtest.h>

#include "temp_dir.hpp"
#include <nlohmann/json.hpp>

#include <strata/core/scene.hpp>
#include <strata/io/scene_file.hpp>

namespace strata {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

Scene parse(const std::string& text, const fs::path& origin = "scene.json") {
  return parse_scene(json::parse(text), origin);
}

// Parses text and returns the InputError's message, or a marker that fails any expectation below.
std::string error_of(const std::string& text) {
  try {
    parse(text);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(parsed without error)";
}

// A valid scene with `extra` spliced in after the volume, e.g. R"("render": {"step": -1})".
std::string with(const std::string& extra) {
  return R"({"volume": {"generator": "constant", "dims": [2, 2, 2]})" + (extra.empty() ? "" : ", " + extra) + "}";
}

std::string with_volume(const std::string& volume) { return R"({"volume": )" + volume + "}"; }

// The message must start with the origin and key path and be one line.
#define EXPECT_INPUT_ERROR(text, prefix)                                          \
  do {                                                                            \
    std::string message_ = error_of(text);                                        \
    EXPECT_EQ(message_.rfind(std::string("scene.json: ") + (prefix), 0), 0u)      \
        << "message: " << message_ << "\nexpected prefix: scene.json: " << (prefix); \
    EXPECT_EQ(message_.find('\n'), std::string::npos) << message_;                \
  } while (0)

// Not __FILE__: a compiler cache may hand the compiler relative paths.
fs::path source_dir() { return STRATA_SOURCE_DIR; }

using testing::TempDir;

void write_text(const fs::path& file, const std::string& text) { std::ofstream(file) << text; }

TEST(SceneDefaults, MinimalSceneGetsDocumentedDefaults) {
  Scene scene = parse(with_volume(R"({"generator": "marschner-lobb", "dims": [4, 5, 6]})"));
  ASSERT_TRUE(scene.volume.generator.has_value());
  EXPECT_EQ(*scene.volume.generator, Generator::marschner_lobb);
  EXPECT_EQ(scene.volume.dims, glm::ivec3(4, 5, 6));
  EXPECT_EQ(scene.volume.type, VoxelType::uint8);
  EXPECT_FALSE(scene.volume.range.has_value());
  EXPECT_EQ(scene.spacing, glm::dvec3(1.0));
  ASSERT_EQ(scene.transfer_function.points().size(), 2u);
  EXPECT_EQ(scene.transfer_function.evaluate(0.0), glm::dvec4(0.0));
  EXPECT_EQ(scene.transfer_function.evaluate(1.0), glm::dvec4(1.0));
  EXPECT_EQ(scene.camera.projection, Projection::perspective);
  EXPECT_EQ(scene.camera.eye, glm::dvec3(0.0, -3.0, 0.0));
  EXPECT_EQ(scene.camera.target, glm::dvec3(0.0));
  EXPECT_EQ(scene.camera.up, glm::dvec3(0.0, 0.0, 1.0));
  EXPECT_EQ(scene.camera.fov_y_deg, 35.0);
  EXPECT_EQ(scene.width, 512);
  EXPECT_EQ(scene.height, 512);
  EXPECT_EQ(scene.render.step, 0.5);
  EXPECT_EQ(scene.render.ert_transmittance, 1e-3);
  EXPECT_EQ(scene.render.background, glm::dvec4(0.0));
}

TEST(SceneDefaults, EmptySectionsKeepDefaults) {
  Scene scene = parse(with(R"("transfer_function": {}, "camera": {}, "image": {}, "render": {})"));
  EXPECT_EQ(scene.transfer_function.points().size(), 2u);
  EXPECT_EQ(scene.width, 512);
  EXPECT_EQ(scene.render.step, 0.5);
  EXPECT_EQ(scene.volume.value, 0.5);
}

TEST(SceneParse, FullExample) {
  Scene scene = parse(R"({
    "volume": {"generator": "marschner-lobb", "dims": [256, 256, 256], "type": "int16"},
    "spacing": [1, 2, 0.5],
    "transfer_function": {"points": [[0.0, 0, 0, 0, 0], [0.3, 0.2, 0.4, 1.0, 0.0], [1.0, 1.0, 0.9, 0.6, 0.05]]},
    "camera": {"eye": [300, 200, 250], "target": [1, 2, 3], "up": [0, 0, 1], "fov_y_deg": 35},
    "image": {"width": 1024, "height": 768},
    "render": {"step": 0.25, "ert_transmittance": 0, "background": [0.1, 0.2, 0.3, 1]}})");
  EXPECT_EQ(scene.volume.type, VoxelType::int16);
  EXPECT_EQ(scene.spacing, glm::dvec3(1.0, 2.0, 0.5));
  ASSERT_EQ(scene.transfer_function.points().size(), 3u);
  EXPECT_EQ(scene.transfer_function.points()[1].value, 0.3);
  EXPECT_EQ(scene.transfer_function.points()[1].color, glm::dvec3(0.2, 0.4, 1.0));
  EXPECT_EQ(scene.transfer_function.points()[2].sigma, 0.05);
  EXPECT_EQ(scene.camera.eye, glm::dvec3(300, 200, 250));
  EXPECT_EQ(scene.camera.target, glm::dvec3(1, 2, 3));
  EXPECT_EQ(scene.width, 1024);
  EXPECT_EQ(scene.height, 768);
  EXPECT_EQ(scene.render.step, 0.25);
  EXPECT_EQ(scene.render.ert_transmittance, 0.0);
  EXPECT_EQ(scene.render.background, glm::dvec4(0.1, 0.2, 0.3, 1.0));
}

TEST(SceneParse, GeneratorKeys) {
  Scene constant = parse(with_volume(R"({"generator": "constant", "dims": [1, 1, 1], "value": 0.25, "type": "float32"})"));
  EXPECT_EQ(*constant.volume.generator, Generator::constant);
  EXPECT_EQ(constant.volume.value, 0.25);
  EXPECT_EQ(constant.volume.type, VoxelType::float32);
  Scene sphere = parse(with_volume(
      R"({"generator": "sphere", "dims": [8, 8, 8], "value_inside": 0.9, "value_outside": 0.1, "radius": 2.5})"));
  EXPECT_EQ(*sphere.volume.generator, Generator::sphere);
  EXPECT_EQ(sphere.volume.value_inside, 0.9);
  EXPECT_EQ(sphere.volume.value_outside, 0.1);
  EXPECT_EQ(sphere.volume.radius, 2.5);
}

TEST(SceneParse, OrthographicCamera) {
  Scene scene = parse(with(R"("camera": {"projection": "orthographic", "eye": [0, 0, 5], "up": [0, 1, 0], "height": 3})"));
  EXPECT_EQ(scene.camera.projection, Projection::orthographic);
  EXPECT_EQ(scene.camera.ortho_height, 3.0);
  EXPECT_EQ(scene.camera.up, glm::dvec3(0, 1, 0));
}

TEST(SceneParse, BuiltJsonWithSignedIntegers) {
  // json built in code holds signed integers, unlike parsed text.
  json j = {{"volume", {{"generator", "constant"}, {"dims", {3, 4, 5}}}}, {"image", {{"width", 640}, {"height", 480}}}};
  Scene scene = parse_scene(j, "built");
  EXPECT_EQ(scene.volume.dims, glm::ivec3(3, 4, 5));
  EXPECT_EQ(scene.width, 640);
  j["image"]["width"] = -3;
  EXPECT_THROW(parse_scene(j, "built"), InputError);
  j["image"]["width"] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(parse_scene(j, "built"), InputError);
  j["image"]["width"] = 640;
  j["render"] = {{"step", std::numeric_limits<double>::infinity()}};
  EXPECT_THROW(parse_scene(j, "built"), InputError);
}

// render.tolerance chooses the step, the termination and pre-integration: a scene that fixes one of
// them as well is refused, naming both keys, instead of having it silently ignored.
TEST(SceneParse, ToleranceAndWhatItChooses) {
  json j = {{"volume", {{"generator", "constant"}, {"dims", {3, 4, 5}}}}, {"render", {{"tolerance", 1e-3}}}};
  EXPECT_EQ(parse_scene(j, "built").render.tolerance, 1e-3);
  for (const char* chosen : {"step", "ert_transmittance", "preintegration", "max_level", "level_tolerance"}) {
    json both = j;
    const std::string key = chosen;
    both["render"][chosen] = key == "preintegration" ? json(true) : key == "max_level" ? json(2) : json(0.5);
    try {
      parse_scene(both, "s.json");
      ADD_FAILURE() << chosen << " with a tolerance was accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("render.tolerance"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(std::string("render.") + chosen), std::string::npos) << e.what();
    }
  }
  for (double bad : {0.0, -1e-3, std::numeric_limits<double>::infinity()}) {
    j["render"]["tolerance"] = bad;
    EXPECT_THROW(parse_scene(j, "built"), InputError) << bad;
  }
}

TEST(SceneParse, AdaptiveSamplingKeys) {
  json j = {{"volume", {{"generator", "constant"}, {"dims", {3, 4, 5}}}},
            {"render", {{"max_level", 3}, {"level_tolerance", 0.5}}}};
  Scene scene = parse_scene(j, "built");
  EXPECT_EQ(scene.render.max_level, 3);
  EXPECT_EQ(scene.render.level_tolerance, 0.5);
  j["render"]["max_level"] = 4;
  EXPECT_THROW(parse_scene(j, "built"), InputError);
  j["render"]["max_level"] = 1;
  j["render"]["level_tolerance"] = 0.0;
  EXPECT_THROW(parse_scene(j, "built"), InputError);
}

TEST(SceneFilePaths, RelativeToSceneFolder) {
  const std::string raw = with_volume(R"({"file": "data/v.raw", "dims": [1, 1, 1]})");
  EXPECT_EQ(parse(raw, "/scenes/x/scene.json").volume.file, fs::path("/scenes/x/data/v.raw"));
  const std::string up = with_volume(R"({"file": "../v.raw", "dims": [1, 1, 1]})");
  EXPECT_EQ(parse(up, "/scenes/x/scene.json").volume.file, fs::path("/scenes/v.raw"));
  const std::string absolute = with_volume(R"({"file": "/data/v.raw", "dims": [1, 1, 1]})");
  EXPECT_EQ(parse(absolute, "/scenes/x/scene.json").volume.file, fs::path("/data/v.raw"));
  // An origin with no folder resolves against the working directory, and the result is absolute.
  fs::path resolved = parse(raw, "scene.json").volume.file;
  EXPECT_TRUE(resolved.is_absolute());
  EXPECT_EQ(resolved, (fs::current_path() / "data/v.raw").lexically_normal());
  EXPECT_FALSE(parse(raw, "scene.json").volume.generator.has_value());
}

TEST(SceneFilePaths, LoadSceneFileAndMakeVolumeReadRelativeRawFile) {
  TempDir dir;
  fs::create_directories(dir.path() / "data");
  const std::uint16_t voxels[4] = {0, 65535, 1000, 2000};
  std::ofstream(dir.path() / "data" / "v.raw", std::ios::binary)
      .write(reinterpret_cast<const char*>(voxels), sizeof voxels);  // host order; tests run little-endian
  write_text(dir.path() / "scene.json",
             R"({"volume": {"file": "data/v.raw", "dims": [2, 2, 1], "type": "uint16"}, "spacing": [0.5, 0.5, 2]})");
  Scene scene = load_scene_file(dir.path() / "scene.json");
  EXPECT_EQ(scene.volume.file, (dir.path() / "data" / "v.raw").lexically_normal());
  Volume volume = make_volume(scene);
  EXPECT_EQ(volume.dims, glm::ivec3(2, 2, 1));
  EXPECT_EQ(volume.spacing, glm::dvec3(0.5, 0.5, 2.0));
  EXPECT_EQ(volume.normalized(1, 0, 0), 1.0);
  EXPECT_DOUBLE_EQ(volume.normalized(0, 1, 0), 1000.0 / 65535.0);
}

TEST(SceneFilePaths, MakeVolumeGeneratesWithSceneSpacing) {
  Scene scene = parse(R"({"volume": {"generator": "constant", "dims": [2, 3, 4], "value": 1}, "spacing": [2, 2, 2]})");
  Volume volume = make_volume(scene);
  EXPECT_EQ(volume.dims, glm::ivec3(2, 3, 4));
  EXPECT_EQ(volume.spacing, glm::dvec3(2.0));
  EXPECT_EQ(volume.normalized(5), 1.0);
}

TEST(SceneFilePaths, MakeVolumeReportsMissingRawFile) {
  Scene scene = parse(with_volume(R"({"file": "/nonexistent/strata/v.raw", "dims": [1, 1, 1]})"));
  try {
    make_volume(scene);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/strata/v.raw"), std::string::npos) << e.what();
  }
}

TEST(SceneFile, MissingFile) {
  TempDir dir;
  fs::path path = dir.path() / "nope.json";
  try {
    load_scene_file(path);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), path.string() + ": cannot open scene file: no such file");
  }
  EXPECT_THROW(load_scene_file(dir.path()), InputError);
}

TEST(SceneFile, InvalidJson) {
  TempDir dir;
  fs::path path = dir.path() / "bad.json";
  // A syntax error, and a number too large for a double (nlohmann's out_of_range, not parse_error).
  for (const char* text : {R"({"volume": {"generator": "constant",})", R"({"render": {"step": 1e400}})"}) {
    write_text(path, text);
    try {
      load_scene_file(path);
      ADD_FAILURE() << "no error for " << text;
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()).rfind(path.string() + ": invalid JSON: ", 0), 0u) << e.what();
    }
  }
}

TEST(SceneFile, ErrorsFromFileNameTheFile) {
  TempDir dir;
  fs::path path = dir.path() / "s.json";
  write_text(path, with(R"("render": {"step": -1})"));
  try {
    load_scene_file(path);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), path.string() + ": render.step: must be > 0, got -1");
  }
}

TEST(SceneErrors, ExactMessages) {
  EXPECT_EQ(error_of(with(R"("render": {"step": -1})")), "scene.json: render.step: must be > 0, got -1");
  EXPECT_EQ(error_of(with(R"("camera": {"fovy": 30})")), "scene.json: camera.fovy: unknown key");
  EXPECT_EQ(error_of(with(R"("transfer_function": {"points": [[0, 0, 0, 0, 0], [0.5, 1, 1, 1, 1], [1, 2]]})")),
            "scene.json: transfer_function.points[2]: expected [v, r, g, b, sigma]");
}

TEST(SceneErrors, TopLevel) {
  EXPECT_INPUT_ERROR("[1, 2]", "expected a JSON object");
  EXPECT_INPUT_ERROR("{}", "volume: missing");
  EXPECT_INPUT_ERROR(with(R"("colour": 1)"), "colour: unknown key");
  EXPECT_INPUT_ERROR(with(R"("camera": 5)"), "camera: expected an object");
  EXPECT_INPUT_ERROR(with(R"("render": [])"), "render: expected an object");
  EXPECT_INPUT_ERROR(R"({"volume": "ml"})", "volume: expected an object");
}

TEST(SceneErrors, Volume) {
  EXPECT_INPUT_ERROR(with_volume(R"({"dims": [1, 1, 1]})"), "volume: needs exactly one");
  EXPECT_INPUT_ERROR(with_volume(R"({"generator": "sphere", "file": "a.raw", "dims": [1, 1, 1]})"), "volume: needs exactly one");
  EXPECT_INPUT_ERROR(with_volume(R"({"generator": "cube", "dims": [1, 1, 1]})"), "volume.generator: unknown generator");
  EXPECT_INPUT_ERROR(with_volume(R"({"generator": 3, "dims": [1, 1, 1]})"), "volume.generator: expected a string");
  EXPECT_INPUT_ERROR(with_volume(R"({"generator": "sphere"})"), "volume.dims: missing");
  EXPECT_INPUT_ERROR(with_volume(R"({"generator": "sphere", "dims": [1, 1]})"), "volume.dims: expected");
  EXPECT_INPUT_ERROR(with_volume(R"({"generator": "sphere", "dims": 8})"), "volume.dims: expected");
  EXPECT_INPUT_ERROR(with_volume(R"({"generator": "sphere", "dims": [0, 1, 1]})"),
                     "volume.dims[0]: must be an integer in [1, 65536], got 0");
  EXPECT_INPUT_ERROR(with_volume(R"({"generator": "sphere", "dims": [1, 1, -4]})"), "volume.dims[2]: must be an integer");
  EXPECT_INPUT_ERROR(with_volume(R"({"generator": "sphere", "dims": [1, 65537, 1]})"), "volume.dims[1]: must be an integer");
  EXPECT_INPUT_ERROR(with_volume(R"({"generator": "sphere", "dims": [1, 2.5, 1]})"), "volume.dims[1]: expected an integer");
  EXPECT_INPUT_ERROR(with_volume(R"({"generator": "sphere", "dims": [1, 1, 18446744073709551615]})"),
                     "volume.dims[2]: must be an integer");
  EXPECT_INPUT_ERROR(with_volume(R"({"generator": "sphere", "dims": [65536, 65536, 65536]})"), "volume.dims: ");
  EXPECT_INPUT_ERROR(with_volume(R"({"generator": "sphere", "dims": [4096, 4096, 512], "type": "float32"})"),
                     "volume.dims: ");
  EXPECT_INPUT_ERROR(with_volume(R"({"generator": "sphere", "dims": [1, 1, 1], "type": "int32"})"),
                     "volume.type: unknown voxel type");
  EXPECT_INPUT_ERROR(with_volume(R"({"generator": "sphere", "dims": [1, 1, 1], "size": 1})"), "volume.size: unknown key");
}

TEST(SceneErrors, VolumeAtSizeLimitIsAccepted) {
  // 4096 * 4096 * 1024 bytes is exactly 16 GiB.
  EXPECT_NO_THROW(parse(with_volume(R"({"generator": "sphere", "dims": [4096, 4096, 1024]})")));
}

TEST(SceneErrors, GeneratorKeysOnTheWrongGenerator) {
  EXPECT_INPUT_ERROR(with_volume(R"({"generator": "constant", "dims": [1, 1, 1], "radius": 1})"),
                     "volume.radius: not a key of the constant generator");
  EXPECT_INPUT_ERROR(with_volume(R"({"generator": "sphere", "dims": [1, 1, 1], "value": 1})"),
                     "volume.value: not a key of the sphere generator");
  EXPECT_INPUT_ERROR(with_volume(R"({"generator": "marschner-lobb", "dims": [1, 1, 1], "value_inside": 1})"),
                     "volume.value_inside: not a key of the marschner-lobb generator");
  EXPECT_INPUT_ERROR(with_volume(R"({"generator": "constant", "dims": [1, 1, 1], "type": "float32", "range": [0, 1]})"),
                     "volume.range: not a key of the constant generator");
  EXPECT_INPUT_ERROR(with_volume(R"({"file": "v.raw", "dims": [1, 1, 1], "value": 0.5})"),
                     "volume.value: not a key of a file volume");
}

TEST(SceneErrors, GeneratorValues) {
  EXPECT_INPUT_ERROR(with_volume(R"({"generator": "constant", "dims": [1, 1, 1], "value": 1.5})"),
                     "volume.value: must be in [0, 1], got 1.5");
  EXPECT_INPUT_ERROR(with_volume(R"({"generator": "constant", "dims": [1, 1, 1], "value": "high"})"),
                     "volume.value: expected a number");
  EXPECT_INPUT_ERROR(with_volume(R"({"generator": "sphere", "dims": [1, 1, 1], "value_inside": -0.1})"),
                     "volume.value_inside: must be in [0, 1]");
  EXPECT_INPUT_ERROR(with_volume(R"({"generator": "sphere", "dims": [1, 1, 1], "value_outside": 2})"),
                     "volume.value_outside: must be in [0, 1]");
  EXPECT_INPUT_ERROR(with_volume(R"({"generator": "sphere", "dims": [1, 1, 1], "radius": -1})"),
                     "volume.radius: must be >= 0");
  EXPECT_INPUT_ERROR(with_volume(R"({"generator": "sphere", "dims": [1, 1, 1], "radius": true})"),
                     "volume.radius: expected a number");
}

// A transfer function in the volume's own values (HU for CT): the points are normalized through
// volume.range, which defaults to [first point, last point].
TEST(Scene, TransferFunctionInVolumeValuesIsNormalizedThroughTheRange) {
  const std::string volume = R"({"file": "v.raw", "dims": [1, 1, 1], "type": "int16")";
  const std::string scene = R"({"volume": )" + volume + R"(}, "transfer_function": {"values": "volume", "points":
      [[-1000, 0, 0, 0, 0], [0, 1, 0, 0, 1], [3000, 1, 1, 1, 10]]}})";
  Scene s = parse(scene);
  ASSERT_TRUE(s.volume.range);
  EXPECT_EQ(*s.volume.range, glm::dvec2(-1000.0, 3000.0));
  const std::vector<ControlPoint>& p = s.transfer_function.points();
  EXPECT_EQ(p[0].value, 0.0);
  EXPECT_EQ(p[1].value, 0.25);
  EXPECT_EQ(p[2].value, 1.0);
  // A given range holds the points.
  Scene ranged = parse(R"({"volume": )" + volume + R"(, "range": [-2000, 2000]}, "transfer_function":
      {"values": "volume", "points": [[-1000, 0, 0, 0, 0], [1000, 1, 1, 1, 1]]}})");
  EXPECT_EQ(ranged.transfer_function.points()[0].value, 0.25);
  EXPECT_EQ(ranged.transfer_function.points()[1].value, 0.75);
  EXPECT_INPUT_ERROR(R"({"volume": )" + volume + R"(, "range": [0, 10]}, "transfer_function":
      {"values": "volume", "points": [[-1, 0, 0, 0, 0], [5, 1, 1, 1, 1]]}})",
                     "transfer_function.points[0]: value -1 is outside volume.range [0, 10]");
  EXPECT_INPUT_ERROR(with(R"("transfer_function": {"values": "volume", "points": [[0, 0, 0, 0, 0], [1, 1, 1, 1, 1]]})"),
                     "transfer_function.values: \"volume\" needs a volume file or array");
  EXPECT_INPUT_ERROR(with(R"("transfer_function": {"values": "HU", "points": [[0, 0, 0, 0, 0]]})"),
                     "transfer_function.values: unknown \"HU\", expected normalized or volume");
  EXPECT_INPUT_ERROR(R"({"volume": )" + volume + R"(}, "transfer_function": {"values": "volume", "points": [[5, 0, 0, 0, 0]]}})",
                     "transfer_function.points: with \"values\": \"volume\" and no volume.range, needs at least two points");
}

TEST(SceneErrors, FileVolume) {
  EXPECT_INPUT_ERROR(with_volume(R"({"file": "", "dims": [1, 1, 1]})"), "volume.file: must not be empty");
  EXPECT_INPUT_ERROR(with_volume(R"({"file": 7, "dims": [1, 1, 1]})"), "volume.file: expected a string");
  // Integer data takes a range too: the window of stored (or rescaled) values that maps to [0, 1].
  EXPECT_EQ(parse(with_volume(R"({"file": "v.raw", "dims": [1, 1, 1], "type": "int16", "range": [-1000, 3000]})")).volume.range,
            glm::dvec2(-1000.0, 3000.0));
  EXPECT_INPUT_ERROR(with_volume(R"({"file": "v.raw", "dims": [1, 1, 1], "type": "uint16", "range": [5, 5]})"),
                     "volume.range: needs hi > lo");
  EXPECT_INPUT_ERROR(with_volume(R"({"file": "v.raw", "dims": [1, 1, 1], "type": "float32", "range": [2, 2]})"),
                     "volume.range: needs hi > lo");
  EXPECT_INPUT_ERROR(with_volume(R"({"file": "v.raw", "dims": [1, 1, 1], "type": "float32", "range": [0]})"),
                     "volume.range: expected");
  EXPECT_INPUT_ERROR(with_volume(R"({"file": "v.raw", "dims": [1, 1, 1], "type": "float32", "range": [0, "x"]})"),
                     "volume.range[1]: expected a number");
  Scene ok = parse(with_volume(R"({"file": "v.raw", "dims": [1, 1, 1], "type": "float32", "range": [-5, 5]})"));
  ASSERT_TRUE(ok.volume.range.has_value());
  EXPECT_EQ(*ok.volume.range, glm::dvec2(-5, 5));
}

TEST(SceneErrors, Spacing) {
  EXPECT_INPUT_ERROR(with(R"("spacing": [1, 0, 1])"), "spacing[1]: must be > 0, got 0");
  EXPECT_INPUT_ERROR(with(R"("spacing": [1, 1, -2])"), "spacing[2]: must be > 0");
  EXPECT_INPUT_ERROR(with(R"("spacing": [1, 1])"), "spacing: expected");
  EXPECT_INPUT_ERROR(with(R"("spacing": 1)"), "spacing: expected");
  EXPECT_INPUT_ERROR(with(R"("spacing": [1, null, 1])"), "spacing[1]: expected a number");
}

TEST(SceneErrors, TransferFunction) {
  EXPECT_INPUT_ERROR(with(R"("transfer_function": {"point": []})"), "transfer_function.point: unknown key");
  EXPECT_INPUT_ERROR(with(R"("transfer_function": [])"), "transfer_function: expected an object");
  EXPECT_INPUT_ERROR(with(R"("transfer_function": {"points": {}})"), "transfer_function.points: expected");
  EXPECT_INPUT_ERROR(with(R"("transfer_function": {"points": []})"), "transfer_function.points: needs at least one");
  EXPECT_INPUT_ERROR(with(R"("transfer_function": {"points": [[0, 0, 0, 0]]})"),
                     "transfer_function.points[0]: expected [v, r, g, b, sigma]");
  EXPECT_INPUT_ERROR(with(R"("transfer_function": {"points": [[0, 0, 0, 0, "a"]]})"),
                     "transfer_function.points[0]: expected [v, r, g, b, sigma]");
  EXPECT_INPUT_ERROR(with(R"("transfer_function": {"points": [0.5]})"),
                     "transfer_function.points[0]: expected [v, r, g, b, sigma]");
  EXPECT_INPUT_ERROR(with(R"("transfer_function": {"points": [[0.5, 0, 0, 0, 0], [0.5, 1, 1, 1, 1]]})"),
                     "transfer_function.points[1]: values must be strictly increasing");
  EXPECT_INPUT_ERROR(with(R"("transfer_function": {"points": [[0.6, 0, 0, 0, 0], [0.2, 1, 1, 1, 1]]})"),
                     "transfer_function.points[1]: values must be strictly increasing");
  EXPECT_INPUT_ERROR(with(R"("transfer_function": {"points": [[1.5, 0, 0, 0, 0]]})"),
                     "transfer_function.points[0]: value must be in [0, 1]");
  EXPECT_INPUT_ERROR(with(R"("transfer_function": {"points": [[0, 0, 0, 0, 0], [1, 0, -1, 0, 0]]})"),
                     "transfer_function.points[1]: colour must be >= 0");
  EXPECT_INPUT_ERROR(with(R"("transfer_function": {"points": [[0, 0, 0, 0, -3]]})"),
                     "transfer_function.points[0]: sigma must be >= 0");
}

TEST(SceneErrors, Camera) {
  EXPECT_INPUT_ERROR(with(R"("camera": {"fov_y_deg": 0})"), "camera.fov_y_deg: must be in (0, 180), got 0");
  EXPECT_INPUT_ERROR(with(R"("camera": {"fov_y_deg": 180})"), "camera.fov_y_deg: must be in (0, 180)");
  EXPECT_INPUT_ERROR(with(R"("camera": {"fov_y_deg": "wide"})"), "camera.fov_y_deg: expected a number");
  EXPECT_INPUT_ERROR(with(R"("camera": {"projection": "fisheye"})"), "camera.projection: unknown projection");
  EXPECT_INPUT_ERROR(with(R"("camera": {"height": 2})"), "camera.height: not a key of a perspective camera");
  EXPECT_INPUT_ERROR(with(R"("camera": {"projection": "orthographic", "fov_y_deg": 30})"),
                     "camera.fov_y_deg: not a key of an orthographic camera");
  EXPECT_INPUT_ERROR(with(R"("camera": {"projection": "orthographic", "height": 0})"), "camera.height: must be > 0");
  EXPECT_INPUT_ERROR(with(R"("camera": {"eye": [1, 2, 3], "target": [1, 2, 3]})"), "camera: eye and target");
  EXPECT_INPUT_ERROR(with(R"("camera": {"eye": [0, 0, 5], "target": [0, 0, 0]})"), "camera: up is parallel");
  EXPECT_INPUT_ERROR(with(R"("camera": {"eye": [0, -3, 0], "up": [0, 2, 0]})"), "camera: up is parallel");
  EXPECT_INPUT_ERROR(with(R"("camera": {"up": [0, 0, 0]})"), "camera.up: must not be the zero vector");
  EXPECT_INPUT_ERROR(with(R"("camera": {"eye": [1, 2]})"), "camera.eye: expected");
  EXPECT_INPUT_ERROR(with(R"("camera": {"target": [1, "2", 3]})"), "camera.target[1]: expected a number");
}

TEST(SceneErrors, Image) {
  EXPECT_INPUT_ERROR(with(R"("image": {"width": 0})"), "image.width: must be an integer in [1, 16384], got 0");
  EXPECT_INPUT_ERROR(with(R"("image": {"height": 16385})"), "image.height: must be an integer in [1, 16384]");
  EXPECT_INPUT_ERROR(with(R"("image": {"width": 512.5})"), "image.width: expected an integer, got 512.5");
  EXPECT_INPUT_ERROR(with(R"("image": {"width": "512"})"), "image.width: expected an integer");
  EXPECT_INPUT_ERROR(with(R"("image": {"depth": 3})"), "image.depth: unknown key");
  EXPECT_EQ(parse(with(R"("image": {"width": 16384, "height": 1})")).width, 16384);
}

TEST(SceneErrors, Render) {
  EXPECT_INPUT_ERROR(with(R"("render": {"step": 0})"), "render.step: must be > 0, got 0");
  EXPECT_INPUT_ERROR(with(R"("render": {"step": "fine"})"), "render.step: expected a number");
  EXPECT_INPUT_ERROR(with(R"("render": {"ert_transmittance": 1})"), "render.ert_transmittance: must be in [0, 1), got 1");
  EXPECT_INPUT_ERROR(with(R"("render": {"ert_transmittance": -0.01})"), "render.ert_transmittance: must be in [0, 1)");
  EXPECT_INPUT_ERROR(with(R"("render": {"background": [0, 0, 0]})"), "render.background: expected");
  EXPECT_INPUT_ERROR(with(R"("render": {"background": [0, 0, 0, 2]})"), "render.background[3]: must be in [0, 1], got 2");
  EXPECT_INPUT_ERROR(with(R"("render": {"background": [0, -1, 0, 1]})"), "render.background[1]: must be in [0, 1]");
  EXPECT_INPUT_ERROR(with(R"("render": {"samples": 4})"), "render.samples: unknown key");
  EXPECT_INPUT_ERROR(with(R"("render": {"skipping": 1})"), "render.skipping: must be true or false");
}

TEST(Scene, LightingTurnsShadingOn) {
  EXPECT_FALSE(parse(with(R"("render": {"step": 0.5})")).render.shading);
  Scene lit = parse(with(R"("lighting": {"ambient": 0.2, "shininess": 40})"));
  EXPECT_TRUE(lit.render.shading);
  EXPECT_EQ(lit.render.lighting.ambient, 0.2);
  EXPECT_EQ(lit.render.lighting.diffuse, Lighting{}.diffuse);
  EXPECT_EQ(lit.render.lighting.shininess, 40.0);
  EXPECT_TRUE(parse(with(R"("lighting": {})")).render.shading);
  EXPECT_INPUT_ERROR(with(R"("lighting": {"shininess": 0.5})"), "lighting.shininess: must be in [1, 10000]");
  EXPECT_INPUT_ERROR(with(R"("lighting": {"colour": 1})"), "lighting.colour: unknown key");
  EXPECT_INPUT_ERROR(with(R"("lighting": 1)"), "lighting: expected an object");
}

TEST(Scene, SkippingIsOnUnlessTheSceneTurnsItOff) {
  EXPECT_TRUE(parse(with(R"("render": {"step": 0.5})")).render.skipping);
  EXPECT_FALSE(parse(with(R"("render": {"skipping": false})")).render.skipping);
  EXPECT_FALSE(parse(with(R"("render": {"step": 0.5})")).render.preintegration);
  EXPECT_TRUE(parse(with(R"("render": {"preintegration": true})")).render.preintegration);
  EXPECT_INPUT_ERROR(with(R"("render": {"preintegration": "on"})"), "render.preintegration: must be true or false");
  EXPECT_EQ(parse(with(R"("render": {"step": 0.5})")).render.filter, Filter::linear);
  EXPECT_EQ(parse(with(R"("render": {"filter": "cubic"})")).render.filter, Filter::cubic);
  EXPECT_INPUT_ERROR(with(R"("render": {"filter": "nearest"})"), "render.filter: must be \"linear\" or \"cubic\"");
}

void expect_same_scene(const Scene& a, const Scene& b) {
  EXPECT_EQ(a.volume.generator, b.volume.generator);
  EXPECT_EQ(a.volume.dims, b.volume.dims);
  EXPECT_EQ(a.volume.type, b.volume.type);
  EXPECT_EQ(a.spacing, b.spacing);
  ASSERT_EQ(a.transfer_function.points().size(), b.transfer_function.points().size());
  for (std::size_t i = 0; i < a.transfer_function.points().size(); ++i) {
    EXPECT_EQ(a.transfer_function.points()[i].value, b.transfer_function.points()[i].value);
    EXPECT_EQ(a.transfer_function.points()[i].color, b.transfer_function.points()[i].color);
    EXPECT_EQ(a.transfer_function.points()[i].sigma, b.transfer_function.points()[i].sigma);
  }
  EXPECT_EQ(a.camera.projection, b.camera.projection);
  EXPECT_EQ(a.camera.eye, b.camera.eye);
  EXPECT_EQ(a.camera.target, b.camera.target);
  EXPECT_EQ(a.camera.up, b.camera.up);
  EXPECT_EQ(a.camera.fov_y_deg, b.camera.fov_y_deg);
  EXPECT_EQ(a.width, b.width);
  EXPECT_EQ(a.height, b.height);
  EXPECT_EQ(a.render.step, b.render.step);
  EXPECT_EQ(a.render.ert_transmittance, b.render.ert_transmittance);
  EXPECT_EQ(a.render.background, b.render.background);
}

TEST(DefaultScene, IsTheDocumentedDemo) {
  Scene scene = default_scene();
  ASSERT_TRUE(scene.volume.generator.has_value());
  EXPECT_EQ(*scene.volume.generator, Generator::marschner_lobb);
  EXPECT_EQ(scene.volume.dims, glm::ivec3(128));
  EXPECT_EQ(scene.volume.type, VoxelType::uint8);
  Volume shape;
  shape.dims = scene.volume.dims;
  shape.spacing = scene.spacing;
  EXPECT_EQ(shape.box_lo(), glm::dvec3(-1.0));
  EXPECT_EQ(scene.render.step, 0.5 * scene.spacing.x);
  EXPECT_EQ(scene.render.ert_transmittance, 1e-3);
  EXPECT_EQ(scene.render.background, glm::dvec4(0.0, 0.0, 0.0, 1.0));
  EXPECT_EQ(scene.width, 512);
  EXPECT_EQ(scene.height, 512);
  double distance = glm::length(scene.camera.eye - scene.camera.target);
  EXPECT_NEAR(glm::degrees(std::asin(scene.camera.eye.z / distance)), 30.0, 3.0);
  // The whole box is in the picture: every corner projects inside the image.
  glm::dvec3 forward = glm::normalize(scene.camera.target - scene.camera.eye);
  glm::dvec3 right = glm::normalize(glm::cross(forward, scene.camera.up));
  glm::dvec3 up = glm::cross(right, forward);
  double half = std::tan(glm::radians(scene.camera.fov_y_deg) / 2);
  for (int corner = 0; corner < 8; ++corner) {
    glm::dvec3 c(corner & 1 ? 1.0 : -1.0, corner & 2 ? 1.0 : -1.0, corner & 4 ? 1.0 : -1.0);
    glm::dvec3 v = c - scene.camera.eye;
    EXPECT_LT(std::abs(glm::dot(v, right) / glm::dot(v, forward)), half) << "corner " << corner;
    EXPECT_LT(std::abs(glm::dot(v, up) / glm::dot(v, forward)), half) << "corner " << corner;
  }
}

TEST(DefaultScene, MatchesScenesDefaultJson) {
  fs::path file = source_dir() / "scenes" / "default.json";
  ASSERT_TRUE(fs::exists(file)) << file;
  expect_same_scene(load_scene_file(file), default_scene());
}

TEST(ExampleScenes, AllParse) {
  for (const char* name : {"default.json", "marschner-lobb.json", "sphere.json"}) {
    fs::path file = source_dir() / "scenes" / name;
    ASSERT_TRUE(fs::exists(file)) << file;
    EXPECT_NO_THROW(load_scene_file(file)) << file;
  }
}

}  // namespace
}  // namespace strata
