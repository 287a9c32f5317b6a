#pragma once
// The one place a VkResult is checked. A failing call throws a VulkanError that carries the call's
// text, the result's name, and where it was made; device loss and memory exhaustion get their own
// types because the renderer reacts to them (a lost device is dropped, not fatal).
#include <source_location>
#include <stdexcept>
#include <string>

#include <vulkan/vulkan.h>

namespace strata::vk {

class VulkanError : public std::runtime_error {
 public:
  VulkanError(VkResult result, const std::string& what) : std::runtime_error(what), result_(result) {}
  VkResult result() const { return result_; }

 private:
  VkResult result_;
};

class DeviceLostError : public VulkanError {
 public:
  using VulkanError::VulkanError;
};

class OutOfDeviceMemoryError : public VulkanError {
 public:
  using VulkanError::VulkanError;
};

std::string result_name(VkResult result);

// Throws unless result is VK_SUCCESS (or another non-error code the caller names as acceptable).
void check(VkResult result, const char* call, std::source_location where = std::source_location::current());

}  // namespace strata::vk

namespace strata {
// The engine's names for them (api.md): exit code 1 of the command, each.
using VulkanError = vk::VulkanError;
using DeviceLost = vk::DeviceLostError;
using OutOfDeviceMemory = vk::OutOfDeviceMemoryError;
}  // namespace strata

#define STRATA_VK(call) ::strata::vk::check((call), #call)
