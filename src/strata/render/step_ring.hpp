#pragma once
// One device's bricks and the time steps resident in their slots. The step a frame shows lives in
// slot (step - first) mod slots of each brick (residency.hpp); the ring records which step each slot
// holds, and whether that step of the brick was empty (judged, not uploaded). In async mode its
// uploader thread, created with the ring, uploads the next `prefetch` steps while the current one
// renders; a frame waits for that prefetch (finish_prefetch) before it looks at its own slots.
//
// The render side (add_brick, upload_step, prefetch_after, finish_prefetch, resident) is used from
// one thread at a time; the uploader shares the resident table under a lock. Cancellation (the
// options' flag) is checked before each step's upload and each brick's: a cancelled upload throws
// Cancelled, a cancelled prefetch just stops, and what was uploaded stays valid.
#include <atomic>
#include <exception>
#include <map>
#include <memory>
#include <mutex>
#include <vector>

#include "strata/io/volume_sequence.hpp"
#include "strata/render/brick_layout.hpp"
#include "strata/render/ray_caster.hpp"
#include "strata/render/upload_progress.hpp"
#include "strata/render/worker_thread.hpp"

namespace strata {

struct StepRange {
  int first = 0, last = 0;  // [first, last)
  int count() const { return last - first; }
  bool contains(int step) const { return step >= first && step < last; }
};

struct StepRingCreateInfo {
  const VolumeSequence* sequence = nullptr;
  const BrickLayout* layout = nullptr;
  StepRange steps;   // the steps the device renders
  int slots = 1;     // per brick
  int prefetch = 0;  // async: steps uploaded ahead of the one rendering; 0: no uploader thread
  const std::atomic<bool>* cancel = nullptr;
  UploadProgress* progress = nullptr;
};

class StepRing {
 public:
  struct Resident {
    int step = -1;  // -1: none yet
    bool empty = false;
    bool held = false;  // the step's voxels are in the slot (not when it was empty as it came)
  };

  // Uploads through `caster`, which must outlive the ring.
  StepRing(RayCaster& caster, const StepRingCreateInfo& info);

  // Waits for the uploader first: it reads the brick list.
  void add_brick(int brick, int handle);
  const std::map<int, int>& bricks() const { return bricks_; }  // brick id -> the caster's handle
  const StepRange& steps() const { return info_.steps; }
  int slots() const { return info_.slots; }
  int slot_of(int step) const;
  Resident resident(int brick, int step) const;
  // Another transfer function (the layout judged with it already): the caster's tables and every held
  // slot's occupancy, and each resident step judged again; a step that was empty as it came and is
  // not now is uploaded when next needed. Waits for the uploader first. Between frames.
  void set_transfer_function(const TransferFunction& transfer_function);
  // Each resident step judged again by the layout (after its clipping changed), as above.
  void judge_again();

  // Uploads the bricks of `step` that are not resident yet (empty ones are only marked).
  void upload_step(int step);
  // async: starts uploading the steps after `step` on the uploader thread.
  void prefetch_after(int step);
  // Waits for the prefetch and rethrows its failure; a cancelled prefetch is none.
  void finish_prefetch();

 private:
  std::vector<int> steps_after(int step) const;
  std::vector<int> missing(int step) const;
  void throw_if_cancelled() const;
  void keep_prefetch_failure();

  RayCaster& caster_;
  StepRingCreateInfo info_;
  std::map<int, int> bricks_;  // changed only while the uploader is idle
  mutable std::mutex mutex_;   // guards resident_, between the uploader and the render thread
  std::map<int, std::vector<Resident>> resident_;  // by brick id, then slot
  std::exception_ptr prefetch_failure_;
  std::unique_ptr<WorkerThread> uploader_;  // declared last: joined before the rest goes
};

}  // namespace strata
