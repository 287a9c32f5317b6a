#pragma once
// The files one command writes, made visible together or not at all (README: "nothing is written"
// when a run fails). Each file is written to a temporary file beside its target (same folder, so the
// rename cannot cross file systems) and every write and close is checked; commit() renames them all
// once every one has succeeded. A set destroyed without commit() (an exception, a failed write, bad
// input found late) removes its temporary files and the folders it created. Folders are created only
// when the first file in them is written, never by the checks.
//
// A run killed by a signal cannot clean up: it leaves its temporary files, hidden names of the form
// ".<name>.<pid>.tmp" beside the targets, and the folders it made, but never a partial file under a
// target's name.
//
// One thread at a time (FrameSink calls come from one thread at a time).
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace strata::app {

class OutputSet {
 public:
  OutputSet() = default;
  ~OutputSet();
  OutputSet(const OutputSet&) = delete;
  OutputSet& operator=(const OutputSet&) = delete;

  // Checks, before any work, that `target` can be written: it is not a folder nor a device or other
  // non-regular file (a rename would replace it), and its folder exists and takes new files, or can be
  // created in the nearest folder that exists. Creates nothing that stays (a probe file is made and
  // removed at once). Throws InputError "<flag> <target>: <why>".
  static void check_target(const std::string& flag, const std::filesystem::path& target);

  // Writes `target`: creates its folder if needed, then calls `write` with the temporary path to write
  // to. Writing a target again replaces its temporary file (frames that show a step again). Throws
  // InputError "<target>: <reason>" (e.g. "out/a.exr: No space left on device") when a folder cannot
  // be made or `write` fails with std::system_error; other exceptions pass through, their message
  // naming the target instead of the temporary file.
  void write(const std::filesystem::path& target, const std::function<void(const std::filesystem::path&)>& write);

  // Renames every temporary file onto its target, in the order first written. If a rename fails, the
  // targets already renamed are removed too (they are this run's) and InputError names the target.
  void commit();

  // The targets written so far, each once, in the order first written.
  std::vector<std::filesystem::path> targets() const;

 private:
  struct Entry {
    std::filesystem::path target, temporary, key;
  };
  void create_folders(const std::filesystem::path& folder, const std::filesystem::path& target);
  void discard() noexcept;  // removes what the set made, unless committed

  std::vector<Entry> entries_;
  std::vector<std::filesystem::path> created_folders_;  // outermost first
  std::size_t renamed_ = 0;                               // entries_ [0, renamed_) are at their targets
  bool finished_ = false;  // committed, or discarded after a failed commit
};

// The same set for one file: written and committed at once (a cache file, a screenshot).
void write_output_file(const std::filesystem::path& target,
                       const std::function<void(const std::filesystem::path&)>& write);

}  // namespace strata::app
