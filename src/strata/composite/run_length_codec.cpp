#include "strata/composite/run_length_codec.hpp"

#include <algorithm>
#include <cstring>
#include <stdexcept>
#include <string>

#include "strata/composite/over.hpp"

namespace strata {
namespace {

constexpr uint32_t kMagic = 0x314c5253;  // "SRL1" little-endian
constexpr std::size_t kHeaderInts = 6;   // magic, x, y, width, height, run count

bool active(const glm::vec4& p) { return p.x != 0.0f || p.y != 0.0f || p.z != 0.0f || p.w != 0.0f; }

// Alternating empty/active counts, row-major over `span` (which contains `crop`, the part of the
// layer's rect inside it); pixels outside crop are empty. `active_pixels` counts the active ones.
class RunBuilder {
 public:
  void add(bool is_active, uint32_t n) {
    if (n == 0) return;
    if (is_active != in_active_) {
      runs.push_back(count_);
      count_ = 0;
      in_active_ = is_active;
    }
    count_ += n;
    active_pixels += is_active ? n : 0;
  }
  std::vector<uint32_t> finish() {
    runs.push_back(count_);
    if (!in_active_) runs.push_back(0);  // the list always ends with an active count
    if (runs.size() == 2 && runs[1] == 0) runs.clear();
    return std::move(runs);
  }
  std::vector<uint32_t> runs;
  std::size_t active_pixels = 0;

 private:
  uint32_t count_ = 0;
  bool in_active_ = false;
};

std::vector<uint32_t> runs_of(const PartialImage& layer, Rect crop, Rect span, std::size_t& active_pixels) {
  RunBuilder b;
  const uint32_t w = uint32_t(span.width);
  const uint32_t left = uint32_t(crop.x - span.x), right = w - left - uint32_t(crop.width);
  b.add(false, w * uint32_t(crop.y - span.y));
  for (int y = crop.y; y < crop.y + crop.height; ++y) {
    b.add(false, left);
    const glm::vec4* row = &layer.at(crop.x, y);
    for (int x = 0; x < crop.width; ++x) b.add(active(row[x]), 1);
    b.add(false, right);
  }
  b.add(false, w * uint32_t(span.y + span.height - crop.y - crop.height));
  active_pixels = b.active_pixels;
  return b.finish();
}

bool aligned_for(const std::byte* p, std::size_t alignment) { return reinterpret_cast<uintptr_t>(p) % alignment == 0; }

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

namespace {

// The message over `span` (crop = layer's rect inside it, contained in span).
void encode_span(const PartialImage& layer, Rect crop, Rect span, std::vector<std::byte>& out) {
  std::size_t active_pixels = 0;
  const std::vector<uint32_t> runs = crop.empty() ? std::vector<uint32_t>{} : runs_of(layer, crop, span, active_pixels);
  const int32_t header[kHeaderInts] = {int32_t(kMagic), span.x, span.y, span.width, span.height, int32_t(runs.size())};
  const std::size_t run_bytes = runs.size() * sizeof(uint32_t);
  // Resized, not cleared: a reused buffer keeps its pages, and every byte is written below.
  out.resize(sizeof(header) + run_bytes + active_pixels * sizeof(glm::vec4));
  std::byte* at = out.data();
  std::memcpy(at, header, sizeof(header));
  if (run_bytes > 0) std::memcpy(at + sizeof(header), runs.data(), run_bytes);
  at += sizeof(header) + run_bytes;
  const std::size_t w = std::size_t(span.width);
  std::size_t pixel = 0;  // linear index inside span
  for (std::size_t i = 0; i + 1 < runs.size(); i += 2) {
    pixel += runs[i];
    for (std::size_t left = runs[i + 1]; left > 0;) {  // a run may wrap rows; the layer's rows are not adjacent
      const std::size_t x = pixel % w, count = std::min(left, w - x);
      const std::size_t bytes = count * sizeof(glm::vec4);
      std::memcpy(at, &layer.at(span.x + int(x), span.y + int(pixel / w)), bytes);
      at += bytes;
      pixel += count;
      left -= count;
    }
  }
}

}  // namespace

void encode_runs(const PartialImage& layer, Rect piece, std::vector<std::byte>& out) {
  const Rect crop = intersect(layer.rect, piece);
  encode_span(layer, crop, crop, out);
}

void encode_runs_covering(const PartialImage& layer, Rect piece, std::vector<std::byte>& out) {
  encode_span(layer, intersect(layer.rect, piece), piece, out);
}

std::vector<std::byte> encode_runs(const PartialImage& layer, Rect piece) {
  std::vector<std::byte> out;
  encode_runs(layer, piece, out);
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
  const std::byte* runs_at = message.data() + sizeof(header);
  const std::byte* pixels_at = runs_at + run_bytes;
  // Read in place when the bytes are aligned (a receive buffer from operator new is): copying a
  // message of megabytes into fresh vectors cost as much as blending it.
  if (!aligned_for(runs_at, alignof(uint32_t))) {
    runs_copy_.resize(std::size_t(header[5]));
    // memcpy with a null pointer (an empty vector's data()) is undefined even for 0 bytes.
    if (run_bytes > 0) std::memcpy(runs_copy_.data(), runs_at, run_bytes);
    runs_ = runs_copy_;
  } else {
    runs_ = std::span<const uint32_t>(reinterpret_cast<const uint32_t*>(runs_at), std::size_t(header[5]));
  }
  uint64_t total = 0, active_pixels = 0;
  for (std::size_t i = 0; i < runs_.size(); ++i) {
    total += runs_[i];
    if (i % 2) active_pixels += runs_[i];
  }
  const std::size_t pixel_bytes = message.size() - sizeof(header) - run_bytes;
  if (total > rect_.area() || pixel_bytes != active_pixels * sizeof(glm::vec4))
    throw std::runtime_error("run message: " + std::to_string(total) + " pixels of runs for a rect of " +
                             std::to_string(rect_.area()) + ", " + std::to_string(pixel_bytes) + " bytes of pixels");
  if (aligned_for(pixels_at, alignof(glm::vec4))) {
    pixels_ = reinterpret_cast<const glm::vec4*>(pixels_at);
    return;
  }
  pixels_copy_.resize(active_pixels);
  if (pixel_bytes > 0) std::memcpy(pixels_copy_.data(), pixels_at, pixel_bytes);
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

void paste_covering(Image& image, const RunView& src) {
  src.for_each_span([&](int x, int y, const glm::vec4* pixels, int count) {
    glm::vec4* to = &image.at(x, y);
    if (pixels) std::copy(pixels, pixels + count, to);
    else std::fill(to, to + count, glm::vec4(0.0f));
  });
}

void paste_covering(Image& image, const PartialImage& src, Rect piece) {
  const Rect crop = intersect(src.rect, piece);
  for (int y = piece.y; y < piece.y + piece.height; ++y) {
    glm::vec4* row = &image.at(0, y);
    if (crop.empty() || y < crop.y || y >= crop.y + crop.height) {
      std::fill(row + piece.x, row + piece.x + piece.width, glm::vec4(0.0f));
      continue;
    }
    std::fill(row + piece.x, row + crop.x, glm::vec4(0.0f));
    std::copy_n(&src.at(crop.x, y), crop.width, row + crop.x);
    std::fill(row + crop.x + crop.width, row + piece.x + piece.width, glm::vec4(0.0f));
  }
}

void paste(Image& image, const PartialImage& src) {
  for (int y = src.rect.y; y < src.rect.y + src.rect.height; ++y)
    std::copy_n(&src.at(src.rect.x, y), src.rect.width, &image.at(src.rect.x, y));
}

}  // namespace strata
