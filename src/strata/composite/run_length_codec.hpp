#pragma once
// The wire format of one layer over one piece of the image, between compositing ranks: only active
// pixels travel. A pixel is empty when all four premultiplied components are 0 (nothing to blend:
// acc over 0 is acc exactly); the pixels of the layer's rect inside the piece are run-length coded as
// alternating (empty, active) counts, row-major, and only the active pixels' RGBA32F values follow.
// A layer outside its rect is transparent, so the bounding rectangle is the first cut and the runs
// the second. Host byte order: all ranks share one architecture.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "strata/core/image.hpp"
#include "strata/core/partial_image.hpp"

namespace strata {

// rect ∩ piece; empty when they do not meet.
Rect intersect(Rect a, Rect b);
// The bounding rectangle of both; the other one when one is empty.
Rect bounding_union(Rect a, Rect b);

// Encodes the pixels of `layer` (dense over layer.rect) inside `piece`.
std::vector<std::byte> encode_runs(const PartialImage& layer, Rect piece);
// The same into `out`, resized to the message: a buffer reused across frames keeps its pages mapped.
void encode_runs(const PartialImage& layer, Rect piece, std::vector<std::byte>& out);
// The same over all of `piece` (the message's rect), pixels outside the layer's rect empty: the
// receiver writes the piece whole (paste_covering) and need not clear its image first.
void encode_runs_covering(const PartialImage& layer, Rect piece, std::vector<std::byte>& out);

// A decoded message, read in place (copied only where misaligned): its rect and runs, and the active
// pixels in run order. The message must outlive the view.
// Throws std::runtime_error on a malformed message (wrong tag, counts that disagree with its size).
class RunView {
 public:
  explicit RunView(std::span<const std::byte> message);
  const Rect& rect() const { return rect_; }
  // Calls visit(x, y, pixels, count) for every active run, inside one row at a time.
  template <class Visit>
  void for_each_run(Visit&& visit) const;
  // The same for every run, empty ones with pixels == nullptr, up to the end of the rect.
  template <class Visit>
  void for_each_span(Visit&& visit) const;

 private:
  Rect rect_;
  std::span<const uint32_t> runs_;  // empty, active, empty, active, ...
  const glm::vec4* pixels_ = nullptr;
  std::vector<uint32_t> runs_copy_;   // aligned copies, for a message whose bytes are not aligned
  std::vector<glm::vec4> pixels_copy_;
};

// acc = acc over src for every active pixel of `src` (inside acc's rect, which must contain src's).
void blend_behind(PartialImage& acc, const RunView& src);
// The same for a dense layer, over the part of its rect inside `piece`.
void blend_behind(PartialImage& acc, const PartialImage& src, Rect piece);
// Copies the active pixels into `image` (pieces are disjoint: a paste, not a blend).
void paste(Image& image, const RunView& src);
void paste(Image& image, const PartialImage& src);
// Writes every pixel of the message's rect (or of `piece`): active ones copied, the others zeroed.
void paste_covering(Image& image, const RunView& src);
void paste_covering(Image& image, const PartialImage& src, Rect piece);

template <class Visit>
void RunView::for_each_span(Visit&& visit) const {
  std::size_t at = 0;  // linear pixel index inside rect_
  const glm::vec4* next = pixels_;
  const std::size_t w = std::size_t(rect_.width);
  auto emit = [&](std::size_t left, bool is_active) {
    while (left > 0) {
      const std::size_t x = at % w, count = std::min(left, w - x);  // split at row ends
      visit(rect_.x + int(x), rect_.y + int(at / w), is_active ? next : nullptr, int(count));
      if (is_active) next += count;
      at += count;
      left -= count;
    }
  };
  for (std::size_t i = 0; i + 1 < runs_.size(); i += 2) {
    emit(runs_[i], false);
    emit(runs_[i + 1], true);
  }
  emit(rect_.area() - at, false);
}

template <class Visit>
void RunView::for_each_run(Visit&& visit) const {
  for_each_span([&](int x, int y, const glm::vec4* pixels, int count) {
    if (pixels) visit(x, y, pixels, count);
  });
}

}  // namespace strata
