#include "strata/io/volume_sequence.hpp"

#include <algorithm>
#include <cctype>
#include <stdexcept>

#include "strata/core/number_text.hpp"
#include "strata/io/volume_file.hpp"
#include "strata/io/voxel_stream.hpp"
#include "strata/core/volume_generators.hpp"
#include "strata/io/scene_file.hpp"

namespace strata {

std::string format_step_pattern(const std::string& pattern, int number) {
  std::string out;
  int conversions = 0;
  for (std::size_t i = 0; i < pattern.size(); ++i) {
    if (pattern[i] != '%') {
      out += pattern[i];
      continue;
    }
    if (i + 1 < pattern.size() && pattern[i + 1] == '%') {
      out += '%';
      ++i;
      continue;
    }
    std::size_t j = i + 1;
    bool zero = false, left = false;
    for (; j < pattern.size() && (pattern[j] == '0' || pattern[j] == '-'); ++j) (pattern[j] == '0' ? zero : left) = true;
    std::size_t width_start = j;
    while (j < pattern.size() && std::isdigit(static_cast<unsigned char>(pattern[j]))) ++j;
    if (j - width_start > 2 || j == pattern.size() || std::string("diu").find(pattern[j]) == std::string::npos)
      throw std::invalid_argument("\"" + pattern + "\": expected one integer conversion such as %d or %03d, got \"" +
                                  pattern.substr(i, std::min<std::size_t>(j + 1, pattern.size()) - i) + "\"");
    std::size_t width = j > width_start ? std::stoul(pattern.substr(width_start, j - width_start)) : 0;
    std::string digits = std::to_string(number);
    std::size_t pad = digits.size() < width ? width - digits.size() : 0;
    if (left) out += digits + std::string(pad, ' ');
    else out += std::string(pad, zero ? '0' : ' ') + digits;
    ++conversions;
    i = j;
  }
  if (conversions != 1)
    throw std::invalid_argument("\"" + pattern + "\": needs exactly one integer conversion such as %03d, it has " +
                                std::to_string(conversions));
  return out;
}

std::filesystem::path step_file(const VolumeSource& source, int step) {
  return format_step_pattern(source.files.string(), source.file_steps.x + step);
}

namespace {

std::pair<int, int> scene_steps(const Scene& scene);

}  // namespace

int count_time_steps(const Scene& scene) { return scene_steps(scene).first; }

int first_step_number(const Scene& scene) { return scene_steps(scene).second; }

namespace {

// How many steps a scene's volume has, and the scene step number of the first.
std::pair<int, int> scene_steps(const Scene& scene) {
  const VolumeSource& source = scene.volume;
  if (source.time_step_given) return {1, (source.files.empty() ? 0 : source.file_steps.x) + source.time_step};
  if (source.given) return {1, 0};
  if (source.generator) return {source.steps, 0};
  if (!source.files.empty()) {
    for (int t = 0; t < source.steps; ++t)
      if (!std::filesystem::exists(step_file(source, t)))
        throw InputError(step_file(source, t).string() + ": time step " +
                         std::to_string(source.file_steps.x + t) + " of volume.files does not exist");
    return {source.steps, source.file_steps.x};
  }
  VolumeFileRequest request;
  request.variable = source.variable;
  if (source.dims != glm::ivec3(0)) request.dims = source.dims, request.type = source.type;
  return {read_volume_file_info(source.file, request).time_steps, 0};
}

std::string dims_text(glm::ivec3 dims, VoxelType type) {
  return std::to_string(dims.x) + "x" + std::to_string(dims.y) + "x" + std::to_string(dims.z) + " " + to_string(type);
}

std::string dims_text(const Volume& v) { return dims_text(v.dims, v.type); }

// What every step of a sequence shares: the volume without voxels, warnings or file.


// A callback's step checked against the sequence's description, as a file's step is against step 0.
std::shared_ptr<const Volume> checked_step(std::shared_ptr<const Volume> volume, const Volume& description, int step) {
  const std::string name = "VolumeSequence: time step " + std::to_string(step) + " from the callback";
  if (!volume) throw InputError(name + " is null");
  if (volume->dims != description.dims || volume->type != description.type)
    throw InputError(name + " is " + dims_text(*volume) + ", but the sequence is " + dims_text(description));
  if (volume->spacing != description.spacing || volume->value_range != description.value_range)
    throw InputError(name + " has spacing " + vector_text(volume->spacing) + " and value range " +
                     vector_text(volume->value_range) + ", but the sequence has " + vector_text(description.spacing) +
                     " and " + vector_text(description.value_range));
  if (volume->held_dims() != volume->dims || volume->voxels().size() != volume_bytes(volume->dims, volume->type))
    throw InputError(name + " holds " + std::to_string(volume->voxels().size()) + " bytes of voxels, not the " +
                     std::to_string(volume_bytes(volume->dims, volume->type)) + " of all of them");
  check_voxel_values(*volume, name);
  return volume;
}

// The headers of steps 1.. of a file volume, where each step has a file of its own (a "files" pattern
// or a series); empty where one file holds every step (its one header was read with step 0, and step
// 0's read checked the whole file's size).
std::vector<VolumeFileInfo> later_step_headers(const VolumeSource& source, int steps) {
  std::vector<VolumeFileInfo> headers;
  if (!source.files.empty()) {
    for (int t = 1; t < steps; ++t) {
      VolumeSource step = source;
      step.file = step_file(source, t);
      step.time_step = 0;
      headers.push_back(volume_file_info(step));
    }
    return headers;
  }
  VolumeSource first = source;
  first.time_step = 0;
  const VolumeFileInfo info = volume_file_info(first);
  for (std::size_t t = 1; t < info.series.size(); ++t)
    headers.push_back(read_volume_file_info(info.series[t], VolumeFileRequest{source.variable, 0, {}, {}}));
  return headers;
}

}  // namespace

VolumeSequence::VolumeSequence(const Scene& scene) : scene_(scene) {
  auto [steps, first] = scene_steps(scene);
  steps_ = steps;
  first_number_ = first;
  std::shared_ptr<const Volume> step0 = load(0);
  description_ = shape_of(*step0);
  warnings_ = step0->warnings;
  // Float steps without a declared range would each map their own min and max to [0, 1], and the
  // same value would change colour from frame to frame: step 0's range maps them all.
  // In the file's rescaled units, as a scene's range is (load_now hands it on as one).
  if (step0->type == VoxelType::float32)
    float_range_ = step0->file_info ? rescaled_range(*step0->file_info, step0->value_range) : step0->value_range;
  check_later_steps();
}

void VolumeSequence::check_later_steps() const {
  const VolumeSource& source = scene_->volume;
  if (steps_ < 2 || source.generator || source.time_step_given) return;
  const std::vector<VolumeFileInfo> headers = later_step_headers(source, steps_);
  for (std::size_t i = 0; i < headers.size(); ++i) {
    const VolumeFileInfo& header = headers[i];
    const int step = int(i) + 1;
    if (header.dims != description_.dims || header.type != description_.type)
      throw InputError(header.file.string() + ": time step " + std::to_string(step_number(step)) + " is " +
                       dims_text(header.dims, header.type) + ", but the first step is " + dims_text(description_));
    // A compressed step's length is known only by inflating it, which is reading it: checked then.
    if (header.data.encoding == Encoding::raw) open_raw_data(header);
  }
}

VolumeSequence::VolumeSequence(const Volume& volume) : borrowed_(&volume) {
  description_ = shape_of(volume);
  warnings_ = volume.warnings;
}

VolumeSequence::VolumeSequence(const Volume& description, int steps, StepSource source)
    : source_(std::move(source)), steps_(steps), description_(shape_of(description)) {
  check_volume_shape(description_, "VolumeSequence");
  if (steps < 1) throw InputError("VolumeSequence: " + std::to_string(steps) + " time steps; it needs at least 1");
  if (!source_) throw std::invalid_argument("VolumeSequence: no step source");
}

std::shared_ptr<const Volume> VolumeSequence::load_now(int step) const {
  if (borrowed_ != nullptr) return std::shared_ptr<const Volume>(std::shared_ptr<const Volume>{}, borrowed_);
  if (source_) return checked_step(source_(step), description_, step);
  Scene scene = *scene_;
  VolumeSource& source = scene.volume;
  if (!source.time_step_given) source.time_step = step;
  if (float_range_ && !source.range) source.range = float_range_;
  auto volume = std::make_shared<Volume>(make_volume(scene));
  if (step > 0 && (volume->dims != description_.dims || volume->type != description_.type)) {
    std::filesystem::path file = source.files.empty() ? source.file : step_file(source, step);
    throw InputError(file.string() + ": time step " + std::to_string(step_number(step)) + " is " +
                     dims_text(*volume) + ", but the first step is " + dims_text(description_));
  }
  return volume;
}

std::shared_ptr<const Volume> VolumeSequence::load(int step) const {
  if (step < 0 || step >= steps_)
    throw std::out_of_range("VolumeSequence: step " + std::to_string(step) + " of " + std::to_string(steps_));
  std::promise<std::shared_ptr<const Volume>> promise;
  std::shared_future<std::shared_ptr<const Volume>> future;
  bool mine = false;
  {
    std::lock_guard lock(mutex_);
    auto found = loaded_.find(step);
    if (found != loaded_.end()) {
      future = found->second;
    } else {
      future = promise.get_future().share();
      mine = true;
      loaded_[step] = future;
      load_order_.push_back(step);
      while (load_order_.size() > kept_steps_) {
        loaded_.erase(load_order_.front());
        load_order_.erase(load_order_.begin());
      }
    }
  }
  if (mine) {
    try {
      promise.set_value(load_now(step));
    } catch (...) {
      promise.set_exception(std::current_exception());
    }
  }
  return future.get();
}

}  // namespace strata
