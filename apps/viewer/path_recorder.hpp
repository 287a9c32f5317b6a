#pragma once
// `strata view --record path.json`: the keyframes K records, written as a camera path file
// (io/camera_path_file.hpp) for `strata render --path`. The file is written whole on every keyframe,
// to a temporary file renamed over it (output_files.hpp), so it always holds every keyframe so far and
// a viewer that is killed leaves a complete path, never half a file. Nothing is written before the
// first K: a session that records nothing leaves an existing file as it was.
//
// Part of the `strata` command (it writes through the command's OutputSet), not of strata_viewer.
// One thread.
#include <filesystem>

#include <strata/core/camera_path.hpp>

namespace strata::viewer {

class PathRecorder {
 public:
  // Checks that `file` can be written (OutputSet::check_target, "--record FILE: <why>"); creates nothing.
  explicit PathRecorder(std::filesystem::path file);
  // Appends `key` and rewrites the file. Throws InputError "<file>: <why>" when it cannot be written.
  void add(const Keyframe& key);
  int keyframes() const { return int(path_.keyframes.size()); }

 private:
  std::filesystem::path file_;
  CameraPath path_;
};

}  // namespace strata::viewer
