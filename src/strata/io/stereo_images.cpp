#include "strata/io/stereo_images.hpp"

#include <algorithm>
#include <stdexcept>

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfMultiView.h>
#include <ImfStandardAttributes.h>

#include "strata/io/exr_output.hpp"
#include "strata/io/image_files.hpp"
#include "strata/io/input_file.hpp"
#include "strata/core/errors.hpp"

namespace strata {
namespace {

void check_same_size(const Image& left, const Image& right) {
  if (left.width != right.width || left.height != right.height)
    throw std::invalid_argument("stereo: the two eyes' images differ in size");
}

// Dubois, "A projection method to generate anaglyph stereo images" (2001), red-cyan, rows = output
// R, G, B, columns = input R, G, B.
constexpr float kLeft[3][3] = {{0.456f, 0.500f, 0.176f}, {-0.040f, -0.038f, -0.016f}, {-0.015f, -0.021f, -0.005f}};
constexpr float kRight[3][3] = {{-0.043f, -0.088f, -0.002f}, {0.378f, 0.734f, -0.018f}, {-0.072f, -0.113f, 1.226f}};

void add_slices(Imf::FrameBuffer& buffer, const Image& image, const std::string& prefix, Imf::Header* header) {
  const char* names[] = {"R", "G", "B", "A"};
  char* base = reinterpret_cast<char*>(const_cast<glm::vec4*>(image.pixels.data()));
  for (int c = 0; c < 4; ++c) {
    std::string name = prefix + names[c];
    if (header != nullptr) header->channels().insert(name, Imf::Channel(Imf::FLOAT));
    buffer.insert(name, Imf::Slice(Imf::FLOAT, base + c * sizeof(float), sizeof(glm::vec4),
                                   sizeof(glm::vec4) * std::size_t(image.width)));
  }
}

}  // namespace

Image side_by_side(const Image& left, const Image& right) {
  check_same_size(left, right);
  Image out(2 * left.width, left.height);
  for (int y = 0; y < left.height; ++y)
    for (int x = 0; x < left.width; ++x) {
      out.at(x, y) = left.at(x, y);
      out.at(left.width + x, y) = right.at(x, y);
    }
  return out;
}

Image top_bottom(const Image& left, const Image& right) {
  check_same_size(left, right);
  Image out(left.width, 2 * left.height);
  std::copy(left.pixels.begin(), left.pixels.end(), out.pixels.begin());
  std::copy(right.pixels.begin(), right.pixels.end(), out.pixels.begin() + std::ptrdiff_t(left.pixels.size()));
  return out;
}

Image anaglyph_dubois(const Image& left, const Image& right) {
  check_same_size(left, right);
  Image out(left.width, left.height);
  for (std::size_t i = 0; i < out.pixels.size(); ++i) {
    const glm::vec4 l = left.pixels[i], r = right.pixels[i];
    for (int row = 0; row < 3; ++row) {
      float v = 0.0f;
      for (int c = 0; c < 3; ++c) v += kLeft[row][c] * l[c] + kRight[row][c] * r[c];
      out.pixels[i][row] = std::clamp(v, 0.0f, 1.0f);
    }
    out.pixels[i].a = std::max(l.a, r.a);
  }
  return out;
}

void write_multiview_exr(const Image& left, const Image& right, const std::filesystem::path& path) {
  check_same_size(left, right);
  check_finite(left, path);
  check_finite(right, path);
  Imf::Header header(left.width, left.height);
  header.compression() = Imf::ZIP_COMPRESSION;
  Imf::addMultiView(header, Imf::StringVector{"left", "right"});
  Imf::FrameBuffer buffer;
  add_slices(buffer, left, "", &header);
  add_slices(buffer, right, "right.", &header);
  write_exr_file(path, header, buffer, left.height);
}

std::pair<Image, Image> read_multiview_exr(const std::filesystem::path& path) {
  require_input_file(path, path.string(), "image");
  try {
    Imf::InputFile file(path.c_str());
    const Imf::Header& header = file.header();
    if (!Imf::hasMultiView(header) || Imf::multiView(header) != Imf::StringVector{"left", "right"})
      throw std::invalid_argument("no multiView attribute with views left and right");
    if (header.channels().findChannel("right.R") == nullptr) throw std::invalid_argument("no right.R channel");
    Imath::Box2i window = header.dataWindow();
    int width = window.max.x - window.min.x + 1, height = window.max.y - window.min.y + 1;
    Image left(width, height), right(width, height);
    Imf::FrameBuffer buffer;
    add_slices(buffer, left, "", nullptr);
    add_slices(buffer, right, "right.", nullptr);
    file.setFrameBuffer(buffer);
    file.readPixels(window.min.y, window.max.y);
    return {std::move(left), std::move(right)};
  } catch (const std::exception& e) {
    throw InputError(path.string() + ": not a stereo multi-view EXR: " + e.what());
  }
}

}  // namespace strata
