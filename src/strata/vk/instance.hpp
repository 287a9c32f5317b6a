#pragma once
// The Vulkan instance, with the Khronos validation layer (synchronization validation on) and a debug
// messenger when STRATA_VALIDATION=1 or when asked for explicitly. Validation messages are printed to
// stderr and counted, so tests and the command line can fail on any of them.
//
// Or an application's VkInstance, adopted (InstanceAdoptInfo): Strata then owns only the debug
// messenger it was asked to make, never the instance. Threads: construction and destruction on one
// thread; the getters from any. Throws vk::VulkanError from Vulkan, std::runtime_error when validation
// is asked for and the layer is missing, std::invalid_argument for an adopted instance Strata cannot use.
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

// An application's VkInstance for Strata to use (not destroy). Strata needs Vulkan 1.3: the
// application states the apiVersion it passed in VkApplicationInfo, since Vulkan cannot be asked what
// an instance was created with; below 1.3 is refused. Strata needs no instance extension of its own.
// debug_messenger: Strata makes (and destroys) its own messenger and counts messages, as with
// validation above; the application must have enabled VK_EXT_debug_utils (and, to see anything, the
// validation layer). The instance must outlive the vk::Instance and everything made from it.
struct InstanceAdoptInfo {
  VkInstance instance = VK_NULL_HANDLE;
  uint32_t api_version = 0;  // VkApplicationInfo::apiVersion the application created it with
  bool debug_messenger = false;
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
  // Adopts the application's instance (see InstanceAdoptInfo); throws std::invalid_argument naming
  // what is wrong (a null handle, an API version below 1.3).
  explicit Instance(const InstanceAdoptInfo& adopt);
  ~Instance();
  Instance(const Instance&) = delete;
  Instance& operator=(const Instance&) = delete;

  VkInstance get() const { return instance_; }
  bool validation() const { return validation_; }
  // The instance is the application's: Strata does not destroy it.
  bool adopted() const { return adopted_; }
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
  bool adopted_ = false;
  std::atomic<int> messages_{0};
  std::vector<PhysicalDeviceInfo> physical_devices_;
};

bool validation_requested_by_environment();
std::string queue_flags_to_string(VkQueueFlags flags);

}  // namespace strata::vk
