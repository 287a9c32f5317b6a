#pragma once
// A time-varying (4D) volume: T steps of one grid (same dims, type and spacing), loaded one step at a
// time, on demand and from any thread, so that a renderer can stream steps rather than hold them all.
// Sources: a "files" pattern (one volume file per step), a file or series that holds several steps
// (NetCDF time, a wildcard series), the blobs generator, one static volume (T = 1), or the
// application's callback.
#include <filesystem>
#include <functional>
#include <future>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "strata/core/scene.hpp"
#include "strata/core/volume.hpp"

namespace strata {

// `pattern` with its one integer conversion (%d, %i, %u, optionally with flags 0 or - and a width:
// %03d) replaced by `number`; "%%" is a literal percent sign. Throws std::invalid_argument for a
// pattern with no conversion, two, or any other.
std::string format_step_pattern(const std::string& pattern, int number);

// The time steps VolumeSequence(scene) would have, from headers and file names only (no voxels read).
int count_time_steps(const Scene& scene);
// The scene step number of its first step (VolumeSequence::step_number(0)), from the scene alone: a
// "files" pattern's first number (plus time_step when the scene picks one), else time_step or 0.
int first_step_number(const Scene& scene);

class VolumeSequence {
 public:
  // The scene's volume: every step it has, or only volume.time_step when the scene names one. Step 0
  // is read; every later step's header is checked against it before any frame is rendered (dims,
  // type, and an uncompressed file's size), so a bad step late in a sequence fails the run before its
  // first frame. Throws InputError naming the step's file.
  explicit VolumeSequence(const Scene& scene);
  // One static volume, borrowed: it must outlive the sequence.
  explicit VolumeSequence(const Volume& volume);

  // Step t of the application's sequence. load() calls it on the thread that asks for a step it does
  // not keep (a renderer's upload threads), possibly for several steps at once, again for a step
  // loaded before and since dropped; an exception it throws is load()'s.
  using StepSource = std::function<std::shared_ptr<const Volume>(int step)>;
  // `steps` steps, each from `source`, each of the dims, type, spacing and value range of
  // `description` (whose voxels, if any, are not used). A step may borrow memory (borrow_volume):
  // that memory must stay valid and unchanged while the returned pointer lives (the sequence keeps
  // the last few steps; a renderer holds one while it uploads it), which a pointer that owns it gives
  // (the aliasing constructor). Throws InputError for a shape borrow_volume refuses or steps < 1;
  // load() throws InputError naming the step for a null step, one of another shape or not holding
  // every voxel, or a float voxel that is not finite (volume.hpp's rule: each float step is read once
  // for that check).
  VolumeSequence(const Volume& description, int steps, StepSource source);

  int steps() const { return steps_; }
  // dims, spacing, type and value range of every step; no voxels.
  const Volume& description() const { return description_; }
  // The voxels of step t (0 <= t < steps()). Thread-safe; steps loaded recently are kept (a few),
  // and a step asked for by several threads at once is loaded once. Throws InputError for a step
  // whose dims or type differ from step 0's (a callback's: from the description), or a missing or
  // corrupt file.
  std::shared_ptr<const Volume> load(int step) const;
  // Warnings said while loading step 0 (for the app to print).
  const std::vector<std::string>& warnings() const { return warnings_; }
  // The scene step number of step t (a "files" pattern may start at 5; a chosen time_step stands alone).
  int step_number(int step) const { return first_number_ + step; }

 private:
  std::shared_ptr<const Volume> load_now(int step) const;
  void check_later_steps() const;

  std::optional<Scene> scene_;                 // absent for a borrowed volume or a callback
  const Volume* borrowed_ = nullptr;
  StepSource source_;                          // empty but for a callback
  int steps_ = 1;
  int first_number_ = 0;
  Volume description_;
  std::vector<std::string> warnings_;
  std::optional<glm::dvec2> float_range_;      // float data: step 0's range maps every step
  mutable std::mutex mutex_;
  mutable std::map<int, std::shared_future<std::shared_ptr<const Volume>>> loaded_;
  mutable std::vector<int> load_order_;
  static constexpr std::size_t kept_steps_ = 6;
};

}  // namespace strata
