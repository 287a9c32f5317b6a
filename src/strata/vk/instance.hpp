#pragma once
// The Vulkan instance, with the Khronos validation layer (synchronization validation on) and a debug
// messenger when STRATA_VALIDATION=1 or when asked for explicitly. Validation messages are printed to
// stderr and counted, so tests and the command line can fail on any of them.
#include <atomic>
#include <string>
#include <vector>

#include <vulkan/vulkan.h>

namespace strata::vk {

struct InstanceCreateInfo {
  bool validation = false;  // also turned on by STRATA_VALIDATION=1 in the environment
  // Instance extensions beyond Strata's own, e.g. VK_KHR_surface and the window system's surface
  // extension for a viewer that presents.
  std::vector<std::string> extensions;
};

struct PhysicalDeviceInfo {
  VkPhysicalDevice handle = VK_NULL_HANDLE;
  std::string name;
  std::string type;          // "cpu", "discrete-gpu", ...
  std::string api_version;
  std::string driver;
  std::vector<VkQueueFamilyProperties> queue_families;
};

class Instance {
 public:
  explicit Instance(InstanceCreateInfo info = {});
  ~Instance();
  Instance(const Instance&) = delete;
  Instance& operator=(const Instance&) = delete;

  VkInstance get() const { return instance_; }
  bool validation() const { return validation_; }
  // Warnings and errors the validation layer reported since the instance was made.
  int validation_messages() const { return messages_.load(); }
  const std::vector<PhysicalDeviceInfo>& physical_devices() const { return physical_devices_; }

 private:
  static VkBool32 VKAPI_PTR on_message(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                       VkDebugUtilsMessageTypeFlagsEXT types,
                                       const VkDebugUtilsMessengerCallbackDataEXT* data, void* self);
  void create_messenger();
  void enumerate_physical_devices();

  VkInstance instance_ = VK_NULL_HANDLE;
  VkDebugUtilsMessengerEXT messenger_ = VK_NULL_HANDLE;
  bool validation_ = false;
  std::atomic<int> messages_{0};
  std::vector<PhysicalDeviceInfo> physical_devices_;
};

bool validation_requested_by_environment();
std::string queue_flags_to_string(VkQueueFlags flags);

}  // namespace strata::vk
