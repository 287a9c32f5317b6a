#include "strata/render/brick_layout.hpp"

#include "strata/partition/brick_emptiness.hpp"

namespace strata {

BrickLayout::BrickLayout(const VolumeSequence& sequence, const TransferFunction& transfer_function,
                         BrickPartition partition, SampleReach reach, std::pair<int, int> judged, Clipping clip)
    : volume_(sequence.description()),
      time_varying_(sequence.steps() > 1),
      transparency_(transfer_function),
      partition_(std::move(partition)),
      reach_(reach),
      clip_(std::move(clip)) {
  for (const Brick& brick : partition_.bricks()) {
    empty_.push_back(brick.empty);
    clipped_.push_back(brick_clipped_away(clip_, volume_, brick.lo, brick.hi));
  }
  if (!time_varying_ && reach_.values > 1 && judged.first < judged.second) {
    std::vector<bool> cells_empty;
    for (const Brick& brick : partition_.bricks()) cells_empty.push_back(brick.empty);
    judge_again(*sequence.load(0), judged, cells_empty);
  }
}

// The partition's judgement is exact for samples that read the trilinear cell past a face; settings
// that read further (cubic, pre-integration) are judged again on the values within their reach,
// which can only turn empty bricks into non-empty ones.
void BrickLayout::judge_again(const Volume& volume, std::pair<int, int> bricks, const std::vector<bool>& cells_empty) {
  for (int id = bricks.first; id < bricks.second; ++id) {
    const Brick& brick = partition_.bricks()[std::size_t(id)];
    if (cells_empty[std::size_t(id)])
      empty_[std::size_t(id)] =
          step_brick_empty(volume, transparency_, brick_region(volume_, brick.lo, brick.hi, reach_.values));
  }
}

std::vector<int> BrickLayout::set_transfer_function(const TransferFunction& transfer_function, const Volume& volume,
                                                    std::pair<int, int> judged) {
  transparency_ = Transparency(transfer_function);
  std::vector<int> filled;
  if (time_varying_) return filled;
  // As the constructor judges: the partition's cell count, then the reach's second look.
  const std::vector<bool> cells_empty = partition_.empty_bricks(volume, transfer_function);
  const std::vector<bool> before = empty_;
  for (int id = judged.first; id < judged.second; ++id) empty_[std::size_t(id)] = cells_empty[std::size_t(id)];
  if (reach_.values > 1) judge_again(volume, judged, cells_empty);
  for (int id = judged.first; id < judged.second; ++id)
    if (before[std::size_t(id)] && !empty_[std::size_t(id)] && !clipped(id)) filled.push_back(id);
  return filled;
}

std::vector<int> BrickLayout::set_clip(Clipping clip) {
  std::vector<bool> before;
  for (int id = 0; id < size(); ++id) before.push_back(empty(id));
  clip_ = std::move(clip);
  for (const Brick& brick : partition_.bricks())
    clipped_[std::size_t(brick.id)] = brick_clipped_away(clip_, volume_, brick.lo, brick.hi);
  std::vector<int> shown;
  for (int id = 0; id < size(); ++id)
    if (before[std::size_t(id)] && !empty(id)) shown.push_back(id);
  return shown;
}

BrickRegion BrickLayout::region(int id) const {
  const Brick& brick = partition_.bricks()[std::size_t(id)];
  return brick_region(volume_, brick.lo, brick.hi, reach_.ghosts);
}

bool BrickLayout::empty_at(int brick, const Volume& step) const {
  if (!time_varying_ || clipped(brick)) return empty(brick);
  return step_brick_empty(step, transparency_, region(brick));
}

}  // namespace strata
