#include "viewer/path_recorder.hpp"

#include <strata/io/camera_path_file.hpp>
#include <strata/io/checked_file.hpp>
#include "output_files.hpp"

namespace strata::viewer {

PathRecorder::PathRecorder(std::filesystem::path file) : file_(std::move(file)) {
  app::OutputSet::check_target("--record", file_);
}

void PathRecorder::add(const Keyframe& key) {
  path_.keyframes.push_back(key);
  const std::string text = camera_path_text(path_);
  app::write_output_file(file_, [&](const std::filesystem::path& temporary) { write_file(temporary, text); });
}

}  // namespace strata::viewer
