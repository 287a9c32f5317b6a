#include "strata/io/partial_files.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <random>
#include <sstream>

#include "strata/composite/composite.hpp"
#include "strata/core/image_difference.hpp"
#include "strata/io/image_files.hpp"
#include "strata/core/errors.hpp"

namespace strata {
namespace {

std::string number(double value) {
  char text[32];
  return std::string(text, std::to_chars(text, text + sizeof(text), value).ptr);
}

template <int N>
std::string numbers(glm::vec<N, double> v) {
  std::string text;
  for (int i = 0; i < N; ++i) {
    if (i) text += ' ';
    text += number(v[i]);
  }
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

// A whole decimal integer in [lo, hi]: no sign games, no trailing text, no rounding of 1e300.
int parse_int(const std::string& text, const std::string& what, int lo, int hi) {
  int value = 0;
  auto [ptr, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || ptr != text.data() + text.size() || value < lo || value > hi)
    throw std::invalid_argument(what + " '" + text + "' is not an integer in [" + std::to_string(lo) + ", " +
                                std::to_string(hi) + "]");
  return value;
}

std::vector<int> parse_ints(const std::string& text, const std::string& what, int lo, int hi) {
  std::vector<int> values;
  std::istringstream words(text);
  for (std::string word; words >> word;) values.push_back(parse_int(word, what, lo, hi));
  return values;
}

std::string ints(const std::vector<int>& values) {
  std::string text;
  for (int v : values) {
    if (!text.empty()) text += ' ';
    text += std::to_string(v);
  }
  return text;
}

constexpr int kMaxImageSide = 1 << 20;

}  // namespace

std::string new_render_id() {
  std::random_device entropy;
  std::string id;
  for (int i = 0; i < 4; ++i) {
    char word[9];
    std::snprintf(word, sizeof(word), "%08x", unsigned(entropy()));
    id += word;
  }
  return id;
}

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
      {"strata.render", metadata.set.render},
      {"strata.view", metadata.set.view.empty() ? "mono" : metadata.set.view},
      {"strata.bricks", std::to_string(metadata.set.bricks)},
      {"strata.written", ints(metadata.set.written)},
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
    file.path = path;
    PartialImage& partial = file.partial;
    PartialMetadata& meta = file.metadata;
    PartialSet& set = meta.set;
    set.render = attribute(exr, "render");
    if (set.render.size() != 32 || set.render.find_first_not_of("0123456789abcdef") != std::string::npos)
      throw std::invalid_argument("strata.render '" + set.render + "' is not 32 hex digits");
    set.view = attribute(exr, "view");
    if (set.view != "mono" && set.view != "left" && set.view != "right")
      throw std::invalid_argument("strata.view '" + set.view + "' is not mono, left or right");
    if (set.view == "mono") set.view.clear();
    set.bricks = parse_int(attribute(exr, "bricks"), "strata.bricks", 1, 1 << 24);
    set.written = parse_ints(attribute(exr, "written"), "strata.written", 0, set.bricks - 1);
    if (set.written.empty() || !std::is_sorted(set.written.begin(), set.written.end()) ||
        std::adjacent_find(set.written.begin(), set.written.end()) != set.written.end())
      throw std::invalid_argument("strata.written is not an ascending list of distinct bricks");
    partial.brick = parse_int(attribute(exr, "brick"), "strata.brick", 0, set.bricks - 1);
    if (!std::binary_search(set.written.begin(), set.written.end(), partial.brick))
      throw std::invalid_argument("brick " + std::to_string(partial.brick) + " is not in its own strata.written");
    std::vector<int> rect = parse_ints(attribute(exr, "footprint"), "strata.footprint", 0, kMaxImageSide);
    std::vector<int> size = parse_ints(attribute(exr, "image_size"), "strata.image_size", 1, kMaxImageSide);
    if (rect.size() != 4 || size.size() != 2)
      throw std::invalid_argument("strata.footprint needs 4 integers and strata.image_size 2");
    partial.rect = Rect{rect[0], rect[1], rect[2], rect[3]};
    meta.image_width = size[0];
    meta.image_height = size[1];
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

namespace {

// The files must be one set: one render and view, each written brick exactly once.
void check_one_set(const std::vector<PartialFile>& files) {
  const PartialFile& first = files.front();
  const PartialSet& set = first.metadata.set;
  std::vector<const PartialFile*> by_brick(std::size_t(set.bricks), nullptr);
  for (const PartialFile& file : files) {
    const PartialSet& other = file.metadata.set;
    if (other.render != set.render)
      throw InputError(file.path.string() + ": from another render than " + first.path.string() + " (render " +
                       other.render + ", not " + set.render + ")");
    if (other.view != set.view)
      throw InputError(file.path.string() + ": the " + (other.view.empty() ? "mono" : other.view) + " view, but " +
                       first.path.string() + " is the " + (set.view.empty() ? "mono" : set.view) + " view");
    if (other != set) throw InputError(file.path.string() + ": its set of bricks differs from " + first.path.string());
    const PartialFile*& slot = by_brick[std::size_t(file.partial.brick)];
    if (slot != nullptr && slot->path == file.path) throw InputError(file.path.string() + ": given twice");
    if (slot != nullptr)
      throw InputError(file.path.string() + ": brick " + std::to_string(file.partial.brick) + " again (also " +
                       slot->path.string() + ")");
    slot = &file;
  }
  for (int brick : set.written)
    if (by_brick[std::size_t(brick)] == nullptr)
      throw InputError("composite: brick " + std::to_string(brick) + " of render " + set.render + " is missing: " +
                       "that render wrote " + std::to_string(set.written.size()) + " partial files, " +
                       std::to_string(files.size()) + " were given");
}

}  // namespace

Image composite_partial_files(const std::vector<PartialFile>& files) {
  if (files.empty()) throw InputError("composite: no partial images given");
  check_one_set(files);
  const PartialMetadata& first = files.front().metadata;
  std::vector<KdPath> paths;
  for (std::size_t i = 0; i < files.size(); ++i) {
    const PartialMetadata& m = files[i].metadata;
    if (m.image_width != first.image_width || m.image_height != first.image_height ||
        m.camera.eye != first.camera.eye || m.camera.target != first.camera.target ||
        m.camera.projection != first.camera.projection)
      throw InputError(files[i].path.string() + ": rendered for another image or camera than " +
                       files.front().path.string());
    paths.push_back(m.kd_path);
  }
  std::vector<const PartialImage*> ordered;
  for (int index : order_by_kd_path(paths, first.camera)) ordered.push_back(&files[std::size_t(index)].partial);
  return composite_front_to_back(ordered, first.image_width, first.image_height);
}

}  // namespace strata
