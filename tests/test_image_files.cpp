// EXR and PNG files: bit-exact float round trips, the sRGB curve and 8-bit values, and errors that name
// the file. OpenEXR is only reached through image_files.hpp; the test checks EXR headers and writes
// special EXR files byte by byte, so it needs no OpenEXR headers of its own.
#include <gtest/gtest.h>
#include <png.h>

#include <unistd.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <limits>
#include <map>
#include <random>
#include <string>
#include <vector>

#include <strata/core/image_difference.hpp>
#include <strata/io/image_files.hpp>
#include <strata/core/scene.hpp>

namespace strata {
namespace {

namespace fs = std::filesystem;

class ImageFilesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / ("strata_image_files_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path file(const std::string& name) const { return dir_ / name; }

  fs::path dir_;
};

std::vector<char> read_bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write_bytes(const fs::path& path, const std::vector<char>& bytes) {
  std::ofstream(path, std::ios::binary).write(bytes.data(), std::streamsize(bytes.size()));
}

// Expects `call` to throw E whose message starts with the path and is one line.
template <typename E>
void expect_error_naming(const fs::path& path, const std::function<void()>& call) {
  try {
    call();
    ADD_FAILURE() << "no exception for " << path;
  } catch (const E& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.rfind(path.string() + ": ", 0), 0u) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  }
}

Image random_premultiplied(int width, int height, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  Image image(width, height);
  for (auto& p : image.pixels) {
    const float a = unit(rng);
    p = glm::vec4(unit(rng) * a, unit(rng) * a, unit(rng) * a, a);
  }
  return image;
}

// ------------------------------------------------------------------------------------- raw EXR bytes

void put_i32(std::vector<char>& out, std::int32_t v) {
  const auto u = std::uint32_t(v);
  for (int i = 0; i < 4; ++i) out.push_back(char((u >> (8 * i)) & 0xff));
}
void put_u64(std::vector<char>& out, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) out.push_back(char((v >> (8 * i)) & 0xff));
}
void put_f32(std::vector<char>& out, float v) { put_i32(out, std::bit_cast<std::int32_t>(v)); }
void put_str(std::vector<char>& out, const std::string& s) { out.insert(out.end(), s.c_str(), s.c_str() + s.size() + 1); }
void put_attribute(std::vector<char>& out, const std::string& name, const std::string& type,
                   const std::vector<char>& value) {
  put_str(out, name);
  put_str(out, type);
  put_i32(out, std::int32_t(value.size()));
  out.insert(out.end(), value.begin(), value.end());
}
std::vector<char> box(int x0, int y0, int x1, int y1) {
  std::vector<char> v;
  for (int c : {x0, y0, x1, y1}) put_i32(v, c);
  return v;
}
std::int32_t get_i32(const std::vector<char>& in, std::size_t at) {
  std::uint32_t u = 0;
  for (int i = 0; i < 4; ++i) u |= std::uint32_t(std::uint8_t(in.at(at + i))) << (8 * i);
  return std::int32_t(u);
}

struct RawWindow {
  int x0, y0, x1, y1;
};

// A minimal uncompressed scanline EXR with FLOAT channels `names` (sorted, as the format requires),
// for files write_exr never makes: no alpha, or a data window that is not the display window.
void write_raw_exr(const fs::path& path, const std::vector<std::string>& names, RawWindow data,
                   RawWindow display, const std::function<float(int, int, int)>& value) {
  std::vector<char> out = {0x76, 0x2f, 0x31, 0x01};
  put_i32(out, 2);
  std::vector<char> channels;
  for (const auto& name : names) {
    put_str(channels, name);
    for (std::int32_t v : {2, 0, 1, 1}) put_i32(channels, v);  // FLOAT, pLinear + reserved, sampling
  }
  channels.push_back(0);
  put_attribute(out, "channels", "chlist", channels);
  put_attribute(out, "compression", "compression", {0});
  put_attribute(out, "dataWindow", "box2i", box(data.x0, data.y0, data.x1, data.y1));
  put_attribute(out, "displayWindow", "box2i", box(display.x0, display.y0, display.x1, display.y1));
  put_attribute(out, "lineOrder", "lineOrder", {0});
  std::vector<char> one, center;
  put_f32(one, 1.0f);
  put_f32(center, 0.0f);
  put_f32(center, 0.0f);
  put_attribute(out, "pixelAspectRatio", "float", one);
  put_attribute(out, "screenWindowCenter", "v2f", center);
  put_attribute(out, "screenWindowWidth", "float", one);
  out.push_back(0);
  const int width = data.x1 - data.x0 + 1, height = data.y1 - data.y0 + 1;
  const std::size_t block = 8 + std::size_t(width) * names.size() * 4;
  const std::size_t first = out.size() + std::size_t(height) * 8;
  for (int y = 0; y < height; ++y) put_u64(out, first + std::size_t(y) * block);
  for (int y = data.y0; y <= data.y1; ++y) {
    put_i32(out, y);
    put_i32(out, std::int32_t(block - 8));
    for (int c = 0; c < int(names.size()); ++c)
      for (int x = data.x0; x <= data.x1; ++x) put_f32(out, value(c, x, y));
  }
  write_bytes(path, out);
}

struct ExrHeaderFacts {
  std::int32_t version = 0;
  int compression = -1;
  std::map<std::string, int> channel_types;  // 0 UINT, 1 HALF, 2 FLOAT
};

ExrHeaderFacts parse_exr_header(const std::vector<char>& bytes) {
  ExrHeaderFacts facts;
  facts.version = get_i32(bytes, 4);
  std::size_t at = 8;
  auto get_str = [&] {
    std::string s(&bytes.at(at));
    at += s.size() + 1;
    return s;
  };
  for (std::string name = get_str(); !name.empty(); name = get_str()) {
    const std::string type = get_str();
    const std::size_t size = std::size_t(get_i32(bytes, at));
    at += 4;
    const std::size_t end = at + size;
    if (name == "compression") facts.compression = std::uint8_t(bytes.at(at));
    if (type == "chlist") {
      for (std::string channel = get_str(); !channel.empty(); channel = get_str()) {
        facts.channel_types[channel] = get_i32(bytes, at);
        at += 16;
      }
    }
    at = end;
  }
  return facts;
}

// ------------------------------------------------------------------------------------- raw PNG bytes

struct RawPng {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgba;
};

RawPng read_raw_png(const fs::path& path) {
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  EXPECT_TRUE(png_image_begin_read_from_file(&png, path.string().c_str())) << png.message;
  png.format = PNG_FORMAT_RGBA;
  RawPng raw{int(png.width), int(png.height), std::vector<std::uint8_t>(PNG_IMAGE_SIZE(png))};
  EXPECT_TRUE(png_image_finish_read(&png, nullptr, raw.rgba.data(), 0, nullptr)) << png.message;
  return raw;
}

// ----------------------------------------------------------------------------------------------- sRGB

TEST(Srgb, CurveMatchesTheStandard) {
  EXPECT_EQ(srgb_encode(0.0), 0.0);
  EXPECT_NEAR(srgb_encode(1.0), 1.0, 1e-12);
  EXPECT_NEAR(srgb_encode(0.5), 0.735356983, 1e-9);
  EXPECT_NEAR(srgb_encode(0.0031308), 0.040449936, 1e-9);  // the two pieces meet here
  EXPECT_NEAR(srgb_encode(0.001), 0.01292, 1e-12);
  for (double x = 0.0; x <= 1.0; x += 1.0 / 64) EXPECT_NEAR(srgb_decode(srgb_encode(x)), x, 1e-12) << x;
}

// ------------------------------------------------------------------------------------------------ EXR

TEST_F(ImageFilesTest, ExrRoundTripIsBitExactWithAttributes) {
  Image image = random_premultiplied(37, 23, 1);
  image.at(0, 0) = glm::vec4(-0.0f, 1e-40f, 1e30f, std::numeric_limits<float>::max());  // NaN, Inf: refused
  image.at(36, 22) = glm::vec4(-2.5f, 65505.0f, 1.0f / 3.0f, 1.0f);  // outside what half could keep
  const std::map<std::string, std::string> attributes = {
      {"strata:brick_min", "0 0 0"}, {"strata:brick_max", "64 64 32"}, {"empty", ""}};
  write_exr(image, file("a.exr"), attributes);

  const ExrImage read = read_exr(file("a.exr"));
  ASSERT_EQ(read.image.width, 37);
  ASSERT_EQ(read.image.height, 23);
  ASSERT_EQ(read.image.pixels.size(), image.pixels.size());
  EXPECT_TRUE(bit_identical(read.image, image));
  EXPECT_EQ(read.attributes, attributes);
}

TEST_F(ImageFilesTest, ExrIsFloatRgbaZipScanline) {
  write_exr(random_premultiplied(8, 300, 2), file("a.exr"));
  const ExrHeaderFacts facts = parse_exr_header(read_bytes(file("a.exr")));
  EXPECT_EQ(facts.version & 0xff, 2);
  EXPECT_EQ(facts.version & 0x200, 0) << "tiled";
  EXPECT_EQ(facts.compression, 3) << "ZIP_COMPRESSION";
  const std::map<std::string, int> float_rgba = {{"A", 2}, {"B", 2}, {"G", 2}, {"R", 2}};
  EXPECT_EQ(facts.channel_types, float_rgba);
}

TEST_F(ImageFilesTest, ExrWithoutAlphaReadsOpaque) {
  write_raw_exr(file("rgb.exr"), {"B", "G", "R"}, {0, 0, 2, 1}, {0, 0, 2, 1},
                [](int c, int x, int y) { return float(c * 100 + y * 10 + x); });
  const Image image = read_exr(file("rgb.exr")).image;
  ASSERT_EQ(image.width, 3);
  ASSERT_EQ(image.height, 2);
  EXPECT_EQ(image.at(2, 1), glm::vec4(212.0f, 112.0f, 12.0f, 1.0f));
  EXPECT_EQ(image.at(0, 0), glm::vec4(200.0f, 100.0f, 0.0f, 1.0f));
}

TEST_F(ImageFilesTest, ExrDataWindowIsPlacedInTheDisplayWindow) {
  // Data window x 2..5, y -1..1 (partly above the display window 0..7 x 0..3).
  write_raw_exr(file("crop.exr"), {"A", "B", "G", "R"}, {2, -1, 5, 1}, {0, 0, 7, 3},
                [](int c, int x, int y) { return c == 0 ? 0.5f : float(x + 10 * y); });
  const Image image = read_exr(file("crop.exr")).image;
  ASSERT_EQ(image.width, 8);
  ASSERT_EQ(image.height, 4);
  EXPECT_EQ(image.at(2, 0), glm::vec4(2.0f, 2.0f, 2.0f, 0.5f));
  EXPECT_EQ(image.at(5, 1), glm::vec4(15.0f, 15.0f, 15.0f, 0.5f));
  EXPECT_EQ(image.at(1, 0), glm::vec4(0.0f));  // left of the data window
  EXPECT_EQ(image.at(3, 2), glm::vec4(0.0f));  // below it
}

TEST_F(ImageFilesTest, ReadExrOfMissingFileThrowsInputErrorNamingIt) {
  expect_error_naming<InputError>(file("missing.exr"), [&] { read_exr(file("missing.exr")); });
  expect_error_naming<InputError>(dir_, [&] { read_exr(dir_); });
}

TEST_F(ImageFilesTest, ReadExrOfGarbageThrowsInputErrorNamingIt) {
  write_bytes(file("text.exr"), {'h', 'e', 'l', 'l', 'o', '\n'});
  expect_error_naming<InputError>(file("text.exr"), [&] { read_exr(file("text.exr")); });
  write_bytes(file("empty.exr"), {});
  expect_error_naming<InputError>(file("empty.exr"), [&] { read_exr(file("empty.exr")); });

  // A real file cut short anywhere: in the header, the offset table or the pixel data.
  write_exr(random_premultiplied(64, 64, 3), file("good.exr"));
  const std::vector<char> good = read_bytes(file("good.exr"));
  for (std::size_t length : {std::size_t(4), std::size_t(20), std::size_t(200), good.size() / 2, good.size() - 1}) {
    write_bytes(file("cut.exr"), std::vector<char>(good.begin(), good.begin() + std::ptrdiff_t(length)));
    expect_error_naming<InputError>(file("cut.exr"), [&] { read_exr(file("cut.exr")); });
  }
}

TEST_F(ImageFilesTest, ReadExrOfCorruptHeaderThrowsInputError) {
  // A data window of 2^31 x 2^31 pixels must not be allocated.
  write_raw_exr(file("big.exr"), {"R"}, {0, 0, 0, 0}, {0, 0, 0, 0}, [](int, int, int) { return 1.0f; });
  std::vector<char> bytes = read_bytes(file("big.exr"));
  const std::string key = std::string("dataWindow") + '\0' + "box2i" + '\0';
  const auto at = std::search(bytes.begin(), bytes.end(), key.begin(), key.end()) - bytes.begin();
  std::vector<char> huge = box(-0x40000000, -0x40000000, 0x3fffffff, 0x3fffffff);
  std::copy(huge.begin(), huge.end(), bytes.begin() + at + std::ptrdiff_t(key.size()) + 4);
  write_bytes(file("big.exr"), bytes);
  expect_error_naming<InputError>(file("big.exr"), [&] { read_exr(file("big.exr")); });
}

TEST_F(ImageFilesTest, WriteExrToUnwritablePathThrowsNamingIt) {
  const fs::path path = file("no_such_dir") / "a.exr";
  expect_error_naming<std::runtime_error>(path, [&] { write_exr(Image(2, 2), path); });
}

TEST_F(ImageFilesTest, WriteExrRejectsReservedAttributesAndEmptyImages) {
  EXPECT_THROW(write_exr(Image(2, 2), file("a.exr"), {{"compression", "none"}}), std::invalid_argument);
  EXPECT_THROW(write_exr(Image(2, 2), file("a.exr"), {{"", "x"}}), std::invalid_argument);
  EXPECT_THROW(write_exr(Image(), file("a.exr")), std::invalid_argument);
}

// ------------------------------------------------------------------------------------------------ PNG

TEST_F(ImageFilesTest, PngKnownValues) {
  Image image(5, 1);
  image.at(0, 0) = glm::vec4(0.5f, 0.5f, 0.5f, 1.0f);
  image.at(1, 0) = glm::vec4(0.0f, 0.0f, 0.0f, 1.0f);
  image.at(2, 0) = glm::vec4(1.0f, 1.0f, 1.0f, 1.0f);
  image.at(3, 0) = glm::vec4(0.25f, 0.0f, 0.5f, 0.5f);  // straight 0.5, 0, 1 at alpha 0.5
  image.at(4, 0) = glm::vec4(2.0f, -1.0f, -0.0f, 1.0f);  // clamped (NaN is refused: test_finite_images.cpp)
  write_png(image, glm::dvec4(0.0), file("a.png"));

  const RawPng raw = read_raw_png(file("a.png"));
  ASSERT_EQ(raw.width, 5);
  ASSERT_EQ(raw.height, 1);
  const std::vector<std::uint8_t> expected = {188, 188, 188, 255, 0, 0, 0, 255, 255, 255, 255, 255,
                                              188, 0, 255, 128, 255, 0, 0, 255};
  EXPECT_EQ(raw.rgba, expected);
}

TEST_F(ImageFilesTest, PngCompositesOverTheStraightBackground) {
  Image image(3, 1);
  image.at(0, 0) = glm::vec4(0.0f);                        // transparent: shows the background
  image.at(1, 0) = glm::vec4(0.0f, 0.0f, 0.5f, 0.5f);      // half blue over red: 0.5 red, 0.5 blue
  image.at(2, 0) = glm::vec4(0.0f, 1.0f, 0.0f, 1.0f);      // opaque green hides it
  write_png(image, glm::dvec4(1.0, 0.0, 0.0, 1.0), file("red.png"));
  const std::vector<std::uint8_t> on_red = {255, 0, 0, 255, 188, 0, 188, 255, 0, 255, 0, 255};
  EXPECT_EQ(read_raw_png(file("red.png")).rgba, on_red);

  // A half-transparent white background under a transparent pixel: white at alpha 0.5.
  write_png(Image(1, 1), glm::dvec4(1.0, 1.0, 1.0, 0.5), file("white.png"));
  const std::vector<std::uint8_t> on_white = {255, 255, 255, 128};
  EXPECT_EQ(read_raw_png(file("white.png")).rgba, on_white);
}

TEST_F(ImageFilesTest, PngRoundTripIsWithinQuantization) {
  const Image image = random_premultiplied(61, 17, 4);
  write_png(image, glm::dvec4(0.0), file("a.png"));
  const Image read = read_png(file("a.png"));
  ASSERT_EQ(read.width, image.width);
  ASSERT_EQ(read.height, image.height);
  // Quantization happens on straight sRGB values and linear alpha; there the error is half a step.
  // (In premultiplied linear terms it can reach about 1.6/255 near white.)
  const double tolerance = 0.5 / 255 + 1e-6;
  for (std::size_t i = 0; i < image.pixels.size(); ++i) {
    const glm::dvec4 a(image.pixels[i]), b(read.pixels[i]);
    ASSERT_NEAR(a.a, b.a, tolerance) << i;
    if (b.a < 1e-3) continue;  // colour of an (almost) transparent pixel is not recoverable
    for (int c = 0; c < 3; ++c) ASSERT_NEAR(srgb_encode(a[c] / a.a), srgb_encode(b[c] / b.a), tolerance) << i;
  }
}

TEST_F(ImageFilesTest, ReadPngOfRgbFileIsOpaque) {
  const std::vector<std::uint8_t> rgb = {188, 0, 255};
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  png.width = 1;
  png.height = 1;
  png.format = PNG_FORMAT_RGB;
  ASSERT_TRUE(png_image_write_to_file(&png, file("rgb.png").string().c_str(), 0, rgb.data(), 0, nullptr));
  const Image image = read_png(file("rgb.png"));
  EXPECT_EQ(image.at(0, 0).r, float(srgb_decode(188 / 255.0)));
  EXPECT_EQ(image.at(0, 0).g, 0.0f);
  EXPECT_EQ(image.at(0, 0).b, 1.0f);
  EXPECT_EQ(image.at(0, 0).a, 1.0f);
}

TEST_F(ImageFilesTest, ReadPngOfMissingOrGarbageFileThrowsInputErrorNamingIt) {
  expect_error_naming<InputError>(file("missing.png"), [&] { read_png(file("missing.png")); });
  write_bytes(file("text.png"), {'h', 'e', 'l', 'l', 'o'});
  expect_error_naming<InputError>(file("text.png"), [&] { read_png(file("text.png")); });

  write_png(random_premultiplied(32, 32, 5), glm::dvec4(0.0), file("good.png"));
  const std::vector<char> good = read_bytes(file("good.png"));
  write_bytes(file("cut.png"), std::vector<char>(good.begin(), good.begin() + std::ptrdiff_t(good.size() / 2)));
  expect_error_naming<InputError>(file("cut.png"), [&] { read_png(file("cut.png")); });
}

TEST_F(ImageFilesTest, WritePngToUnwritablePathThrowsNamingIt) {
  const fs::path path = file("no_such_dir") / "a.png";
  expect_error_naming<std::runtime_error>(path, [&] { write_png(Image(2, 2), glm::dvec4(0.0), path); });
  EXPECT_THROW(write_png(Image(), glm::dvec4(0.0), file("empty.png")), std::invalid_argument);
}

}  // namespace
}  // namespace strata
