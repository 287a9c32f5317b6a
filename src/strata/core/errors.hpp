#pragma once
// The errors Strata throws for what a user gave it, beside the Vulkan errors (vk/vk_check.hpp:
// VulkanError, DeviceLostError, OutOfDeviceMemoryError). Each has the meaning of an exit code of the
// `strata` command: InputError is exit 2 (bad input: nothing was written), a Vulkan error exit 1.
// Cancelled is not a failure: the caller asked for it.
#include <stdexcept>

namespace strata {

// A bad scene, volume file, flag or value: the message names the file (or key path, or flag) and
// what is wrong, in one line.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A frame, upload or reference render stopped because cancel() was called (from any thread): nothing
// was written, and the object that threw can render again.
class Cancelled : public std::runtime_error {
 public:
  Cancelled() : std::runtime_error("cancelled") {}
};

}  // namespace strata
