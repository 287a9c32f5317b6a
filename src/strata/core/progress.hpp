#pragma once
// Long work as it goes, and a way to stop it: what the engine's callers (a terminal, a viewer, a
// notebook) are told while uploads, frames and reference renders run.
#include <atomic>
#include <functional>

namespace strata {

struct ProgressEvent {
  const char* what = "";  // "upload" (bricks or steps to the devices), "frame" or "reference rows"
  int done = 0, total = 0;
};
// Called from one thread at a time, not necessarily the caller's; it must not call back into the
// object that reports.
using ProgressCallback = std::function<void(const ProgressEvent&)>;

// What long work is given: whom to tell, and a flag that stops it (set from any thread; the work
// throws Cancelled at its next check).
struct WorkControl {
  ProgressCallback progress;
  const std::atomic<bool>* cancel = nullptr;
  bool cancelled() const { return cancel != nullptr && cancel->load(std::memory_order_relaxed); }
};

}  // namespace strata
