#include "run_length_codec.hpp"

#include <algorithm>
#include <cstring>
#include <stdexcept>
#include <string>

#include "over.hpp"

namespace strata {
namespace {

constexpr uint32_t kMagic = 0x314c5253;  // "SRL1" little-endian
constexpr std::size_t kHeaderInts = 6;   // magic, x, y, width, height, run count

bool active(const glm::vec4& p) { return p.x != 0.0f || p.y != 0.0f || p.z != 0.0f || p.w != 0.0f; }

// Alternating empty/active counts over the crop of `layer`, row-major; `pixels` gets the active ones.
std::vector<uint32_t> runs_of(const PartialImage& layer, Rect crop, std::size_t& active_pixels) {
  std::vector<uint32_t> runs;
  uint32_t count = 0;
  bool in_active = false;
  active_pixels = 0;
  for (int y = crop.y; y < crop.y + crop.height; ++y) {
    const glm::vec4* row = &layer.at(crop.x, y);
    for (int x = 0; x < crop.width; ++x) {
      if (active(row[x]) != in_active) {
        runs.push_back(count);
        count = 0;
        in_active = !in_active;
      }
      ++count;
      active_pixels += in_active;
    }
  }
  runs.push_back(count);
  if (!in_active) runs.push_back(0);  // the list always ends with an active count
  if (runs.size() == 2 && runs[1] == 0) runs.clear();
  return runs;
}

void append(std::vector<std::byte>& out, const void* data, std::size_t bytes) {
  const auto* p = static_cast<const std::byte*>(data);
  out.insert(out.end(), p, p + bytes);
}

}  // namespace

Rect intersect(Rect a, Rect b) {
  const int x0 = std::max(a.x, b.x), y0 = std::max(a.y, b.y);
  const int x1 = std::min(a.x + a.width, b.x + b.width), y1 = std::min(a.y + a.height, b.y + b.height);
  if (x1 <= x0 || y1 <= y0) return Rect{};
  return Rect{x0, y0, x1 - x0, y1 - y0};
}

Rect bounding_union(Rect a, Rect b) {
  if (a.empty()) return b;
  if (b.empty()) return a;
  const int x0 = std::min(a.x, b.x), y0 = std::min(a.y, b.y);
  const int x1 = std::max(a.x + a.width, b.x + b.width), y1 = std::max(a.y + a.height, b.y + b.height);
  return Rect{x0, y0, x1 - x0, y1 - y0};
}

std::vector<std::byte> encode_runs(const PartialImage& layer, Rect piece) {
  const Rect crop = intersect(layer.rect, piece);
  std::size_t active_pixels = 0;
  const std::vector<uint32_t> runs = runs_of(layer, crop, active_pixels);
  const int32_t header[kHeaderInts] = {int32_t(kMagic), crop.x, crop.y, crop.width, crop.height, int32_t(runs.size())};
  std::vector<std::byte> out;
  out.reserve(sizeof(header) + runs.size() * sizeof(uint32_t) + active_pixels * sizeof(glm::vec4));
  append(out, header, sizeof(header));
  append(out, runs.data(), runs.size() * sizeof(uint32_t));
  std::size_t at = 0;
  for (std::size_t i = 0; i + 1 < runs.size(); i += 2) {
    at += runs[i];
    for (uint32_t k = 0; k < runs[i + 1]; ++k, ++at) {
      const int x = crop.x + int(at % std::size_t(crop.width)), y = crop.y + int(at / std::size_t(crop.width));
      append(out, &layer.at(x, y), sizeof(glm::vec4));
    }
  }
  return out;
}

RunView::RunView(std::span<const std::byte> message) {
  int32_t header[kHeaderInts];
  if (message.size() < sizeof(header)) throw std::runtime_error("run message: shorter than its header");
  std::memcpy(header, message.data(), sizeof(header));
  if (uint32_t(header[0]) != kMagic) throw std::runtime_error("run message: not a run-length layer message");
  rect_ = Rect{header[1], header[2], header[3], header[4]};
  if (rect_.width < 0 || rect_.height < 0 || header[5] < 0 || header[5] % 2 != 0)
    throw std::runtime_error("run message: negative size or odd run count");
  const std::size_t run_bytes = std::size_t(header[5]) * sizeof(uint32_t);
  if (message.size() - sizeof(header) < run_bytes) throw std::runtime_error("run message: runs truncated");
  runs_copy_.resize(std::size_t(header[5]));
  // memcpy with a null pointer (an empty vector's data()) is undefined even for 0 bytes.
  if (run_bytes > 0) std::memcpy(runs_copy_.data(), message.data() + sizeof(header), run_bytes);
  uint64_t total = 0, active_pixels = 0;
  for (std::size_t i = 0; i < runs_copy_.size(); ++i) {
    total += runs_copy_[i];
    if (i % 2) active_pixels += runs_copy_[i];
  }
  const std::size_t pixel_bytes = message.size() - sizeof(header) - run_bytes;
  if (total > rect_.area() || pixel_bytes != active_pixels * sizeof(glm::vec4))
    throw std::runtime_error("run message: " + std::to_string(total) + " pixels of runs for a rect of " +
                             std::to_string(rect_.area()) + ", " + std::to_string(pixel_bytes) + " bytes of pixels");
  pixels_copy_.resize(active_pixels);
  if (pixel_bytes > 0) std::memcpy(pixels_copy_.data(), message.data() + sizeof(header) + run_bytes, pixel_bytes);
  runs_ = runs_copy_;
  pixels_ = pixels_copy_.data();
}

void blend_behind(PartialImage& acc, const RunView& src) {
  src.for_each_run([&](int x, int y, const glm::vec4* pixels, int count) {
    glm::vec4* dst = &acc.pixels[std::size_t(y - acc.rect.y) * std::size_t(acc.rect.width) + std::size_t(x - acc.rect.x)];
    for (int i = 0; i < count; ++i) dst[i] = over(dst[i], pixels[i]);
  });
}

void blend_behind(PartialImage& acc, const PartialImage& src, Rect piece) {
  const Rect crop = intersect(src.rect, piece);
  for (int y = crop.y; y < crop.y + crop.height; ++y) {
    glm::vec4* dst = &acc.pixels[std::size_t(y - acc.rect.y) * std::size_t(acc.rect.width) +
                                 std::size_t(crop.x - acc.rect.x)];
    const glm::vec4* from = &src.at(crop.x, y);
    for (int i = 0; i < crop.width; ++i) dst[i] = over(dst[i], from[i]);
  }
}

void paste(Image& image, const RunView& src) {
  src.for_each_run([&](int x, int y, const glm::vec4* pixels, int count) {
    std::copy(pixels, pixels + count, &image.at(x, y));
  });
}

void paste(Image& image, const PartialImage& src) {
  for (int y = src.rect.y; y < src.rect.y + src.rect.height; ++y)
    std::copy_n(&src.at(src.rect.x, y), src.rect.width, &image.at(src.rect.x, y));
}

}  // namespace strata
