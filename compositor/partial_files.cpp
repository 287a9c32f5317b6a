#include "partial_files.hpp"

#include <charconv>
#include <cmath>
#include <sstream>

#include "composite.hpp"
#include "image_difference.hpp"
#include "image_files.hpp"
#include "scene.hpp"

namespace strata {
namespace {

std::string number(double value) {
  char text[32];
  return std::string(text, std::to_chars(text, text + sizeof(text), value).ptr);
}

template <int N>
std::string numbers(glm::vec<N, double> v) {
  std::string text;
  for (int i = 0; i < N; ++i) text += (i ? " " : "") + number(v[i]);
  return text;
}

template <int N>
glm::vec<N, double> parse_numbers(const std::string& text, const std::string& what) {
  glm::vec<N, double> v(0.0);
  const char* at = text.data();
  const char* end = text.data() + text.size();
  for (int i = 0; i < N; ++i) {
    while (at < end && *at == ' ') ++at;
    auto result = std::from_chars(at, end, v[i]);
    if (result.ec != std::errc()) throw std::invalid_argument(what + " needs " + std::to_string(N) + " numbers");
    if (!std::isfinite(v[i])) throw std::invalid_argument(what + " holds a number that is not finite");
    at = result.ptr;
  }
  if (at != end) throw std::invalid_argument(what + " has extra text");
  return v;
}

const std::string& attribute(const ExrImage& exr, const std::string& name) {
  auto found = exr.attributes.find("strata." + name);
  if (found == exr.attributes.end()) throw std::invalid_argument("no strata." + name + " attribute");
  return found->second;
}

}  // namespace

void write_partial_exr(const PartialImage& partial, const PartialMetadata& metadata,
                       const std::filesystem::path& path) {
  Image pixels(partial.rect.width, partial.rect.height);
  pixels.pixels = partial.pixels;
  const Camera& camera = metadata.camera;
  std::map<std::string, std::string> attributes = {
      {"strata.brick", std::to_string(partial.brick)},
      {"strata.footprint", numbers(glm::dvec4(partial.rect.x, partial.rect.y, partial.rect.width, partial.rect.height))},
      {"strata.image_size", numbers(glm::dvec2(metadata.image_width, metadata.image_height))},
      {"strata.brick_lo", numbers(metadata.brick_lo)},
      {"strata.brick_hi", numbers(metadata.brick_hi)},
      {"strata.kd_path", to_string(metadata.kd_path)},
      {"strata.projection", camera.projection == Projection::orthographic ? "orthographic" : "perspective"},
      {"strata.eye", numbers(camera.eye)},
      {"strata.target", numbers(camera.target)},
      {"strata.background", numbers(metadata.background)},
  };
  write_exr(pixels, path, attributes);
}

PartialFile read_partial_exr(const std::filesystem::path& path) {
  ExrImage exr = read_exr(path);
  // Blending would carry a NaN into every pixel behind it; Strata never writes one (check_finite).
  if (NonFinitePixels bad = non_finite_pixels(exr.image); bad.count > 0)
    throw InputError(path.string() + ": " + std::to_string(bad.count) + " pixels are NaN or Inf (first at x " +
                     std::to_string(bad.x) + ", y " + std::to_string(bad.y) + "), not a partial image Strata wrote");
  try {
    PartialFile file;
    PartialImage& partial = file.partial;
    PartialMetadata& meta = file.metadata;
    partial.brick = std::stoi(attribute(exr, "brick"));
    glm::dvec4 rect = parse_numbers<4>(attribute(exr, "footprint"), "strata.footprint");
    partial.rect = Rect{int(rect.x), int(rect.y), int(rect.z), int(rect.w)};
    glm::dvec2 size = parse_numbers<2>(attribute(exr, "image_size"), "strata.image_size");
    meta.image_width = int(size.x);
    meta.image_height = int(size.y);
    meta.brick_lo = parse_numbers<3>(attribute(exr, "brick_lo"), "strata.brick_lo");
    meta.brick_hi = parse_numbers<3>(attribute(exr, "brick_hi"), "strata.brick_hi");
    meta.kd_path = parse_kd_path(attribute(exr, "kd_path"));
    meta.camera.projection =
        attribute(exr, "projection") == "orthographic" ? Projection::orthographic : Projection::perspective;
    meta.camera.eye = parse_numbers<3>(attribute(exr, "eye"), "strata.eye");
    meta.camera.target = parse_numbers<3>(attribute(exr, "target"), "strata.target");
    meta.background = parse_numbers<4>(attribute(exr, "background"), "strata.background");
    if (exr.image.width != partial.rect.width || exr.image.height != partial.rect.height)
      throw std::invalid_argument("the pixels are not the footprint's size");
    if (partial.rect.x < 0 || partial.rect.y < 0 || partial.rect.x + partial.rect.width > meta.image_width ||
        partial.rect.y + partial.rect.height > meta.image_height)
      throw std::invalid_argument("the footprint lies outside the image");
    partial.pixels = std::move(exr.image.pixels);
    return file;
  } catch (const std::exception& e) {
    throw InputError(path.string() + ": not a Strata partial image: " + e.what());
  }
}

Image composite_partial_files(const std::vector<PartialFile>& files) {
  if (files.empty()) throw InputError("composite: no partial images given");
  const PartialMetadata& first = files.front().metadata;
  std::vector<KdPath> paths;
  for (std::size_t i = 0; i < files.size(); ++i) {
    const PartialMetadata& m = files[i].metadata;
    if (m.image_width != first.image_width || m.image_height != first.image_height ||
        m.camera.eye != first.camera.eye || m.camera.target != first.camera.target ||
        m.camera.projection != first.camera.projection)
      throw InputError("composite: partial " + std::to_string(i + 1) +
                       " was rendered for another image or camera than the first");
    paths.push_back(m.kd_path);
  }
  std::vector<const PartialImage*> ordered;
  for (int index : order_by_kd_path(paths, first.camera)) ordered.push_back(&files[std::size_t(index)].partial);
  return composite_front_to_back(ordered, first.image_width, first.image_height);
}

}  // namespace strata
