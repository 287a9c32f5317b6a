#include "strata/io/image_files.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <csetjmp>
#include <cstdint>
#include <cstdio>
#include <new>
#include <stdexcept>

#include <ImfChannelList.h>
#include <ImfCompression.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfStringAttribute.h>
#include <png.h>

#include "strata/io/checked_file.hpp"
#include "strata/io/exr_output.hpp"
#include "strata/io/input_file.hpp"
#include "strata/core/image_difference.hpp"
#include "strata/core/errors.hpp"

namespace strata {

namespace {

// More pixels than this in a file header is taken as corruption rather than attempted: it keeps the
// int arithmetic of Image safe and turns an absurd header into an InputError instead of bad_alloc.
constexpr std::int64_t kMaxFilePixels = std::int64_t(1) << 30;

// Library messages sometimes span lines; ours promise one line.
std::string one_line(std::string text) {
  std::replace_if(text.begin(), text.end(), [](char c) { return c == '\n' || c == '\r'; }, ' ');
  while (!text.empty() && (text.back() == ' ' || text.back() == '.')) text.pop_back();
  return text;
}

std::string path_message(const std::filesystem::path& path, const std::string& what) {
  return path.string() + ": " + one_line(what);
}

// Checked before the libraries see the file, so a missing file gets a plain message and a FIFO does
// not block.
void require_regular_file(const std::filesystem::path& path) { require_input_file(path, path.string(), "image"); }

void require_valid_image(const Image& image, const std::filesystem::path& path) {
  if (image.width <= 0 || image.height <= 0)
    throw std::invalid_argument(path_message(path, "cannot write an empty image"));
  if (image.pixels.size() != std::size_t(image.width) * std::size_t(image.height))
    throw std::invalid_argument(path_message(path, "image pixel count does not match its size"));
}

}  // namespace

void check_finite(const Image& image, const std::filesystem::path& path) {
  const NonFinitePixels bad = non_finite_pixels(image);
  if (bad.count == 0) return;
  throw std::runtime_error(path_message(path, "refusing to write an image with " + std::to_string(bad.count) +
                                                  " NaN or Inf pixels (first at x " + std::to_string(bad.x) +
                                                  ", y " + std::to_string(bad.y) + "): a renderer bug"));
}

namespace {

// ---------------------------------------------------------------------------------------------- EXR

constexpr std::array<const char*, 4> kExrChannels = {"R", "G", "B", "A"};

std::int64_t box_width(const Imath::Box2i& box) { return std::int64_t(box.max.x) - box.min.x + 1; }
std::int64_t box_height(const Imath::Box2i& box) { return std::int64_t(box.max.y) - box.min.y + 1; }

bool plausible_box(const Imath::Box2i& box) {
  const std::int64_t w = box_width(box), h = box_height(box);
  return w > 0 && h > 0 && w * h <= kMaxFilePixels;
}

Imf::Header exr_header(const Image& image, const std::map<std::string, std::string>& attributes,
                       const std::filesystem::path& path) {
  Imf::Header header(image.width, image.height);
  header.compression() = Imf::ZIP_COMPRESSION;
  for (const char* name : kExrChannels) header.channels().insert(name, Imf::Channel(Imf::FLOAT));
  for (const auto& [name, value] : attributes) {
    // Overwriting e.g. "compression" with a string would corrupt the file's meaning, so refuse.
    if (name.empty() || header.find(name) != header.end())
      throw std::invalid_argument(path_message(path, "EXR attribute name \"" + name + "\" is empty or reserved"));
    header.insert(name, Imf::StringAttribute(value));
  }
  return header;
}

// Slices for R, G, B, A interleaved in `pixels`, which covers exactly `window`. A missing A channel in
// a file then reads as the fill value 1 (opaque); missing colour as 0.
Imf::FrameBuffer exr_frame_buffer(glm::vec4* pixels, const Imath::Box2i& window) {
  const std::size_t x_stride = sizeof(glm::vec4);
  const std::size_t y_stride = x_stride * std::size_t(box_width(window));
  Imf::FrameBuffer frame_buffer;
  for (std::size_t c = 0; c < kExrChannels.size(); ++c) {
    const float* channel = &pixels->x + c;
    const double fill = c == 3 ? 1.0 : 0.0;
    frame_buffer.insert(kExrChannels[c],
                        Imf::Slice::Make(Imf::FLOAT, channel, window, x_stride, y_stride, 1, 1, fill));
  }
  return frame_buffer;
}

std::map<std::string, std::string> string_attributes(const Imf::Header& header) {
  std::map<std::string, std::string> attributes;
  for (auto it = header.begin(); it != header.end(); ++it) {
    if (const auto* text = dynamic_cast<const Imf::StringAttribute*>(&it.attribute()))
      attributes.emplace(it.name(), text->value());
  }
  return attributes;
}

// Copies the part of `data` (covering `data_window`) that lies inside the display window.
Image place_in_display_window(Image data, const Imath::Box2i& data_window, const Imath::Box2i& display) {
  if (data_window == display) return data;
  Image image(int(box_width(display)), int(box_height(display)));
  const int x0 = std::max(data_window.min.x, display.min.x), x1 = std::min(data_window.max.x, display.max.x);
  const int y0 = std::max(data_window.min.y, display.min.y), y1 = std::min(data_window.max.y, display.max.y);
  for (int y = y0; y <= y1 && x0 <= x1; ++y) {
    const auto* row = &data.at(x0 - data_window.min.x, y - data_window.min.y);
    std::copy(row, row + (x1 - x0 + 1), &image.at(x0 - display.min.x, y - display.min.y));
  }
  return image;
}

ExrImage read_exr_file(const std::filesystem::path& path) {
  Imf::InputFile file(path.string().c_str());
  const Imf::Header& header = file.header();
  const Imath::Box2i data_window = header.dataWindow();
  const Imath::Box2i display_window = header.displayWindow();
  if (!plausible_box(data_window) || !plausible_box(display_window))
    throw InputError(path_message(path, "implausible EXR data or display window"));
  Image data(int(box_width(data_window)), int(box_height(data_window)));
  file.setFrameBuffer(exr_frame_buffer(data.pixels.data(), data_window));
  file.readPixels(data_window.min.y, data_window.max.y);
  return {place_in_display_window(std::move(data), data_window, display_window), string_attributes(header)};
}

// ---------------------------------------------------------------------------------------------- PNG

double clamp01(double v) { return v > 0.0 ? (v < 1.0 ? v : 1.0) : 0.0; }  // NaN goes to 0

std::uint8_t to_byte(double unit) { return std::uint8_t(std::lround(clamp01(unit) * 255.0)); }

// Premultiplied linear over straight background, then straight sRGB bytes.
std::array<std::uint8_t, 4> encode_png_pixel(glm::vec4 pixel, glm::dvec4 background) {
  const glm::dvec4 c(pixel);
  const glm::dvec3 rgb = glm::dvec3(c) + (1.0 - c.a) * glm::dvec3(background) * background.a;
  const double alpha = c.a + (1.0 - c.a) * background.a;
  const glm::dvec3 straight = alpha > 0.0 ? rgb / alpha : glm::dvec3(0.0);
  auto encode = [](double v) { return to_byte(srgb_encode(clamp01(v))); };
  return {encode(straight.r), encode(straight.g), encode(straight.b), to_byte(alpha)};
}

std::vector<std::uint8_t> encode_png_pixels(const Image& image, glm::dvec4 background) {
  std::vector<std::uint8_t> bytes(image.pixels.size() * 4);
  for (std::size_t i = 0; i < image.pixels.size(); ++i) {
    const auto rgba = encode_png_pixel(image.pixels[i], background);
    std::copy(rgba.begin(), rgba.end(), bytes.begin() + std::ptrdiff_t(i * 4));
  }
  return bytes;
}

struct PngError {
  char message[256] = "out of memory";  // libpng's create functions fail only for that
};

[[noreturn]] void on_png_error(png_structp png, png_const_charp message) {
  auto* error = static_cast<PngError*>(png_get_error_ptr(png));
  std::snprintf(error->message, sizeof error->message, "%s", message);
  png_longjmp(png, 1);
}

void on_png_warning(png_structp, png_const_charp) {}  // libpng would print them; they are harmless

// libpng's I/O through the CheckedFile, which keeps the errno of a failed write for the message.
void on_png_write(png_structp png, png_bytep data, std::size_t bytes) {
  if (!static_cast<CheckedFile*>(png_get_io_ptr(png))->write(data, bytes)) png_error(png, "write failed");
}

void on_png_flush(png_structp png) {
  if (!static_cast<CheckedFile*>(png_get_io_ptr(png))->flush()) png_error(png, "write failed");
}

// Into memory: libpng is C, so no exception may cross it; a failed allocation is its error instead.
void on_png_append(png_structp png, png_bytep data, std::size_t bytes) {
  auto* out = static_cast<std::vector<std::uint8_t>*>(png_get_io_ptr(png));
  try {
    out->insert(out->end(), data, data + bytes);
  } catch (const std::bad_alloc&) {
    png_error(png, "out of memory");
  }
}

void on_png_no_flush(png_structp) {}

// The only frame libpng may longjmp out of: it holds nothing with a destructor, which is why the
// buffers are prepared by the caller. Returns false with `error` set on failure.
bool write_png_rows(void* sink, png_rw_ptr write, png_flush_ptr flush, png_uint_32 width, png_uint_32 height,
                    png_bytepp rows, PngError& error) noexcept {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &error, on_png_error, on_png_warning);
  if (!png) return false;
  png_infop info = png_create_info_struct(png);
  if (!info) {
    png_destroy_write_struct(&png, nullptr);
    return false;
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return false;
  }
  png_set_write_fn(png, sink, write, flush);
  png_set_IHDR(png, info, width, height, 8, PNG_COLOR_TYPE_RGBA, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_set_sRGB_gAMA_and_cHRM(png, info, PNG_sRGB_INTENT_PERCEPTUAL);  // says how the bytes are encoded
  png_write_info(png, info);
  png_write_image(png, rows);
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return true;
}

// Frees libpng's simplified-API state if reading stops early (png_image_free is a no-op after).
struct PngImageGuard {
  png_image& image;
  ~PngImageGuard() { png_image_free(&image); }
};

Image decode_png_pixels(const std::vector<std::uint8_t>& bytes, int width, int height) {
  std::array<double, 256> linear{};
  for (int i = 0; i < 256; ++i) linear[std::size_t(i)] = srgb_decode(i / 255.0);
  Image image(width, height);
  for (std::size_t i = 0; i < image.pixels.size(); ++i) {
    const std::uint8_t* p = &bytes[i * 4];
    const double alpha = p[3] / 255.0;
    image.pixels[i] = glm::vec4(glm::dvec4(linear[p[0]] * alpha, linear[p[1]] * alpha, linear[p[2]] * alpha, alpha));
  }
  return image;
}

Image read_png_file(const std::filesystem::path& path) {
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  PngImageGuard guard{png};
  if (!png_image_begin_read_from_file(&png, path.string().c_str()))
    throw InputError(path_message(path, png.message));
  if (std::int64_t(png.width) * png.height > kMaxFilePixels)
    throw InputError(path_message(path, "implausible PNG size"));
  // libpng converts grey, palette and 16-bit files to straight 8-bit sRGB RGBA for us.
  png.format = PNG_FORMAT_RGBA;
  std::vector<std::uint8_t> bytes(PNG_IMAGE_SIZE(png));
  if (!png_image_finish_read(&png, nullptr, bytes.data(), 0, nullptr))
    throw InputError(path_message(path, png.message));
  return decode_png_pixels(bytes, int(png.width), int(png.height));
}

}  // namespace

std::vector<std::uint8_t> srgb8_pixels(const Image& image, glm::dvec4 background) {
  return encode_png_pixels(image, background);
}

double srgb_encode(double linear) {
  return linear <= 0.0031308 ? 12.92 * linear : 1.055 * std::pow(linear, 1.0 / 2.4) - 0.055;
}

double srgb_decode(double encoded) {
  return encoded <= 0.04045 ? encoded / 12.92 : std::pow((encoded + 0.055) / 1.055, 2.4);
}

void write_exr(const Image& image, const std::filesystem::path& path,
               const std::map<std::string, std::string>& attributes) {
  require_valid_image(image, path);
  check_finite(image, path);
  const Imf::Header header = exr_header(image, attributes, path);
  auto* pixels = const_cast<glm::vec4*>(image.pixels.data());  // OpenEXR only reads through it
  write_exr_file(path, header, exr_frame_buffer(pixels, header.dataWindow()), image.height);
}

ExrImage read_exr(const std::filesystem::path& path) {
  require_regular_file(path);
  try {
    return read_exr_file(path);
  } catch (const InputError&) {
    throw;
  } catch (const std::bad_alloc&) {
    throw InputError(path_message(path, "EXR image too large for memory"));
  } catch (const std::exception& e) {
    throw InputError(path_message(path, e.what()));
  }
}

void write_png(const Image& image, glm::dvec4 background, const std::filesystem::path& path) {
  require_valid_image(image, path);
  check_finite(image, path);
  std::vector<std::uint8_t> bytes = encode_png_pixels(image, background);
  std::vector<png_bytep> rows(std::size_t(image.height));
  for (std::size_t y = 0; y < rows.size(); ++y) rows[y] = bytes.data() + y * std::size_t(image.width) * 4;

  CheckedFile file(path);
  PngError error;
  if (!write_png_rows(&file, on_png_write, on_png_flush, png_uint_32(image.width), png_uint_32(image.height),
                      rows.data(), error) &&
      !file.failed())
    throw std::runtime_error(path_message(path, std::string("PNG write failed: ") + error.message));
  file.close();  // throws the first failed write's reason; buffered data may only fail to reach the disk here
}

std::vector<std::uint8_t> png_file_bytes(const Image& image, glm::dvec4 background) {
  const std::filesystem::path name = "<png in memory>";
  require_valid_image(image, name);
  check_finite(image, name);
  std::vector<std::uint8_t> bytes = encode_png_pixels(image, background);
  std::vector<png_bytep> rows(std::size_t(image.height));
  for (std::size_t y = 0; y < rows.size(); ++y) rows[y] = bytes.data() + y * std::size_t(image.width) * 4;
  std::vector<std::uint8_t> file;
  PngError error;
  if (!write_png_rows(&file, on_png_append, on_png_no_flush, png_uint_32(image.width), png_uint_32(image.height),
                      rows.data(), error))
    throw std::runtime_error(std::string("PNG encoding failed: ") + error.message);
  return file;
}

Image read_png(const std::filesystem::path& path) {
  require_regular_file(path);
  try {
    return read_png_file(path);
  } catch (const InputError&) {
    throw;
  } catch (const std::bad_alloc&) {
    throw InputError(path_message(path, "PNG image too large for memory"));
  }
}

}  // namespace strata
