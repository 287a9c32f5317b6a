#include "strata/render/step_ring.hpp"

#include <algorithm>
#include <utility>

#include "strata/core/errors.hpp"

namespace strata {

StepRing::StepRing(RayCaster& caster, const StepRingCreateInfo& info) : caster_(caster), info_(info) {
  if (info_.prefetch > 0) uploader_ = std::make_unique<WorkerThread>();
}

void StepRing::add_brick(int brick, int handle) {
  keep_prefetch_failure();
  bricks_[brick] = handle;
  std::lock_guard lock(mutex_);
  resident_[brick] = std::vector<Resident>(std::size_t(info_.slots));
}

void StepRing::set_transfer_function(const TransferFunction& transfer_function) {
  finish_prefetch();
  std::map<int, int> id_of;  // caster handle -> brick id
  for (const auto& [id, handle] : bricks_) id_of[handle] = id;
  caster_.set_transfer_function(transfer_function, [&](int handle, int slot) -> std::shared_ptr<const Volume> {
    auto found = id_of.find(handle);
    if (found == id_of.end()) return nullptr;
    Resident held;
    {
      std::lock_guard lock(mutex_);
      held = resident_.at(found->second).at(std::size_t(slot));
    }
    return held.step >= 0 && held.held ? info_.sequence->load(held.step) : nullptr;
  });
  judge_again();
}

void StepRing::judge_again() {
  finish_prefetch();
  std::lock_guard lock(mutex_);
  for (auto& [id, slots] : resident_)
    for (Resident& slot : slots) {
      if (slot.step < 0) continue;
      slot.empty = info_.layout->empty_at(id, *info_.sequence->load(slot.step));
      if (!slot.empty && !slot.held) slot.step = -1;  // never uploaded: missing() asks for it
    }
}

int StepRing::slot_of(int step) const {
  const int slots = info_.slots;
  return ((step - info_.steps.first) % slots + slots) % slots;
}

StepRing::Resident StepRing::resident(int brick, int step) const {
  std::lock_guard lock(mutex_);
  return resident_.at(brick)[std::size_t(slot_of(step))];
}

void StepRing::throw_if_cancelled() const {
  if (info_.cancel != nullptr && info_.cancel->load()) throw Cancelled();
}

std::vector<int> StepRing::missing(int step) const {
  std::vector<int> ids;
  const std::size_t slot = std::size_t(slot_of(step));
  std::lock_guard lock(mutex_);
  for (const auto& [id, handle] : bricks_)
    if (resident_.at(id)[slot].step != step) ids.push_back(id);
  return ids;
}

void StepRing::upload_step(int step) {
  throw_if_cancelled();
  const std::vector<int> ids = missing(step);
  if (ids.empty()) return;
  UploadBatch batch(info_.progress, int(ids.size()));
  std::shared_ptr<const Volume> volume = info_.sequence->load(step);
  const int slot = slot_of(step);
  for (int id : ids) {
    throw_if_cancelled();
    bool empty = info_.layout->empty_at(id, *volume);
    if (!empty) caster_.upload(bricks_.at(id), slot, *volume);
    {
      std::lock_guard lock(mutex_);
      resident_.at(id)[std::size_t(slot)] = {step, empty, !empty};
    }
    batch.uploaded();
  }
}

// The steps after `step`, as far ahead as the ring reaches; playback loops. It stops before a step
// whose slot is taken, by `step` itself (the render about to read it) or by an earlier step of the
// list: when the step count is not a multiple of the ring, the steps either side of the wrap share a
// slot, and the later one is uploaded when its turn comes.
std::vector<int> StepRing::steps_after(int step) const {
  std::vector<int> next;
  const StepRange& range = info_.steps;
  if (!range.contains(step)) return next;
  std::vector<bool> taken(std::size_t(info_.slots), false);
  taken[std::size_t(slot_of(step))] = true;
  for (int i = 1; i <= std::min(info_.prefetch, range.count() - 1); ++i) {
    int s = range.first + (step - range.first + i) % range.count();
    if (taken[std::size_t(slot_of(s))]) break;
    taken[std::size_t(slot_of(s))] = true;
    next.push_back(s);
  }
  return next;
}

void StepRing::prefetch_after(int step) {
  std::vector<int> next = steps_after(step);
  if (next.empty() || !uploader_) return;
  uploader_->post([this, next] {
    for (int s : next) upload_step(s);
  });
}

void StepRing::keep_prefetch_failure() {
  if (!uploader_) return;
  std::exception_ptr failure = uploader_->wait();
  if (failure && !prefetch_failure_) prefetch_failure_ = failure;
}

void StepRing::finish_prefetch() {
  keep_prefetch_failure();
  std::exception_ptr failure = std::exchange(prefetch_failure_, nullptr);
  if (!failure) return;
  try {
    std::rethrow_exception(failure);
  } catch (const Cancelled&) {
    // The uploads it made are recorded; the frame that needs the rest uploads them itself.
  }
}

}  // namespace strata
