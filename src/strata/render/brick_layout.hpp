#pragma once
// The kd-tree's bricks as one rank's renderer uses them: each brick's resident region (its voxels plus
// the ghost layers the options' reach asks for), its world box, and whether it is empty. A static
// volume's bricks are judged once, here, and empty ones are neither uploaded nor dispatched; a
// time-varying volume's bricks are judged step by step before each upload (empty_at). Read-only after
// construction: the devices' threads and the uploader threads share it.
#include <utility>
#include <vector>

#include <glm/glm.hpp>

#include "strata/core/clipping.hpp"
#include "strata/core/ray_cast_setup.hpp"
#include "strata/core/transfer_function.hpp"
#include "strata/core/volume.hpp"
#include "strata/io/volume_sequence.hpp"
#include "strata/partition/brick_partition.hpp"
#include "strata/partition/transparency.hpp"

namespace strata {

class BrickLayout {
 public:
  // `judged`: the bricks [first, last) of a static volume to judge again when the reach reads past
  // the trilinear cell (this rank's, under --partition bricks; none otherwise).
  // `clip`: bricks it removes entirely are empty, for static and time-varying volumes alike.
  BrickLayout(const VolumeSequence& sequence, const TransferFunction& transfer_function, BrickPartition partition,
              SampleReach reach, std::pair<int, int> judged, Clipping clip = {});

  const BrickPartition& partition() const { return partition_; }
  const Volume& volume() const { return volume_; }  // the description of every step: no voxels
  int size() const { return int(partition_.bricks().size()); }
  SampleReach reach() const { return reach_; }
  BrickRegion region(int brick) const;
  std::pair<glm::dvec3, glm::dvec3> bounds(int brick) const { return partition_.world_bounds(brick, volume_); }
  // The brick is clipped away, or (static volumes) empty for the transfer function within the reach.
  bool empty(int brick) const { return clipped(brick) || (!time_varying_ && empty_.at(std::size_t(brick))); }
  // The clipping removes every sample the brick could own (brick_clipped_away).
  bool clipped(int brick) const { return clipped_.at(std::size_t(brick)); }
  const Clipping& clip() const { return clip_; }
  // Whether the brick of this step can contribute to the image (static: as judged at construction).
  bool empty_at(int brick, const Volume& step) const;
  // Another transfer function for the same partition: the static volume's bricks [first, last) are
  // judged again on `volume` (held whole) as the constructor judges them, the others keep their
  // judgement. Returns the bricks that were empty and are not.
  // Not while another thread reads the layout (between frames, uploads finished).
  std::vector<int> set_transfer_function(const TransferFunction& transfer_function, const Volume& volume,
                                         std::pair<int, int> judged);
  // Another clipping: each brick's clipped-away judgement made again. Returns the bricks that were
  // empty and are not (static volumes; a time-varying volume's are judged step by step). Not while
  // another thread reads the layout.
  std::vector<int> set_clip(Clipping clip);

 private:
  // `cells_empty`: the partition's judgement of each brick for the current transfer function.
  void judge_again(const Volume& volume, std::pair<int, int> bricks, const std::vector<bool>& cells_empty);

  const Volume& volume_;
  const bool time_varying_;
  Transparency transparency_;
  BrickPartition partition_;
  SampleReach reach_;
  std::vector<bool> empty_;  // static volumes, by brick id
  Clipping clip_;
  std::vector<bool> clipped_;  // by brick id
};

}  // namespace strata
