#include "strata/vk/instance.hpp"

#include <cstdlib>
#include <cstring>
#include <iostream>
#include <mutex>
#include <stdexcept>

#include "strata/vk/vk_check.hpp"

namespace strata::vk {
namespace {

constexpr const char* kValidationLayer = "VK_LAYER_KHRONOS_validation";

bool layer_available(const char* name) {
  uint32_t count = 0;
  STRATA_VK(vkEnumerateInstanceLayerProperties(&count, nullptr));
  std::vector<VkLayerProperties> layers(count);
  STRATA_VK(vkEnumerateInstanceLayerProperties(&count, layers.data()));
  for (const auto& layer : layers)
    if (std::strcmp(layer.layerName, name) == 0) return true;
  return false;
}

std::string device_type_name(VkPhysicalDeviceType type) {
  switch (type) {
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return "integrated-gpu";
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return "discrete-gpu";
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return "virtual-gpu";
    case VK_PHYSICAL_DEVICE_TYPE_CPU: return "cpu";
    default: return "other";
  }
}

std::string version_string(uint32_t v) {
  return std::to_string(VK_API_VERSION_MAJOR(v)) + "." + std::to_string(VK_API_VERSION_MINOR(v)) + "." +
         std::to_string(VK_API_VERSION_PATCH(v));
}

// Layers named in STRATA_LAYERS_BELOW_VALIDATION (colon-separated), enabled after the validation layer, so
// nearer the driver: the tests' queue-family shim (tools/queue_family_shim, docs/copy-engine.md) must sit
// there for validation to see its two families, and the loader puts every VK_INSTANCE_LAYERS layer above
// the application's. Read only when validation is on.
std::vector<std::string> layers_below_validation() {
  std::vector<std::string> names;
  const char* value = std::getenv("STRATA_LAYERS_BELOW_VALIDATION");
  for (std::string rest = value ? value : ""; !rest.empty();) {
    std::size_t end = rest.find(':');
    if (end != 0) names.push_back(rest.substr(0, end));
    rest = end == std::string::npos ? "" : rest.substr(end + 1);
  }
  return names;
}

}  // namespace

bool validation_requested_by_environment() {
  const char* value = std::getenv("STRATA_VALIDATION");
  return value != nullptr && std::strcmp(value, "0") != 0 && value[0] != '\0';
}

std::string queue_flags_to_string(VkQueueFlags flags) {
  std::string out;
  auto add = [&](VkQueueFlags bit, const char* name) {
    if (flags & bit) out += out.empty() ? name : std::string("|") + name;
  };
  add(VK_QUEUE_GRAPHICS_BIT, "graphics");
  add(VK_QUEUE_COMPUTE_BIT, "compute");
  add(VK_QUEUE_TRANSFER_BIT, "transfer");
  add(VK_QUEUE_SPARSE_BINDING_BIT, "sparse");
  return out.empty() ? "none" : out;
}

Instance::Instance(InstanceCreateInfo info)
    : validation_(info.validation || validation_requested_by_environment()) {
  if (validation_ && !layer_available(kValidationLayer))
    throw std::runtime_error(std::string("validation was requested but ") + kValidationLayer +
                             " is not installed (Debian: vulkan-validationlayers)");
  VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
  app.pApplicationName = "strata";
  app.apiVersion = VK_API_VERSION_1_3;

  // Synchronization validation is off by default in the layer; every Strata test needs it on.
  VkValidationFeatureEnableEXT enables[] = {VK_VALIDATION_FEATURE_ENABLE_SYNCHRONIZATION_VALIDATION_EXT};
  VkValidationFeaturesEXT features{VK_STRUCTURE_TYPE_VALIDATION_FEATURES_EXT};
  features.enabledValidationFeatureCount = 1;
  features.pEnabledValidationFeatures = enables;

  const std::vector<std::string> below = validation_ ? layers_below_validation() : std::vector<std::string>{};
  for (const std::string& name : below)
    if (!layer_available(name.c_str()))
      throw std::runtime_error("STRATA_LAYERS_BELOW_VALIDATION names " + name + ", which the loader does not find");
  std::vector<const char*> layers = {kValidationLayer};
  for (const std::string& name : below) layers.push_back(name.c_str());
  std::vector<const char*> extensions;
  for (const std::string& name : info.extensions) extensions.push_back(name.c_str());
  VkInstanceCreateInfo create{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
  create.pApplicationInfo = &app;
  if (validation_) {
    create.pNext = &features;
    create.enabledLayerCount = uint32_t(layers.size());
    create.ppEnabledLayerNames = layers.data();
    extensions.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
  }
  create.enabledExtensionCount = uint32_t(extensions.size());
  create.ppEnabledExtensionNames = extensions.data();
  STRATA_VK(vkCreateInstance(&create, nullptr, &instance_));
  if (validation_) create_messenger();
  enumerate_physical_devices();
}

Instance::Instance(const InstanceAdoptInfo& adopt)
    : instance_(adopt.instance), validation_(adopt.debug_messenger), adopted_(true) {
  if (instance_ == VK_NULL_HANDLE) throw std::invalid_argument("adopted Vulkan instance: the handle is null");
  if (adopt.api_version < VK_API_VERSION_1_3)
    throw std::invalid_argument("adopted Vulkan instance: created for Vulkan " + version_string(adopt.api_version) +
                                "; Strata needs an apiVersion of 1.3 or later");
  if (validation_) create_messenger();
  enumerate_physical_devices();
}

Instance::~Instance() {
  if (messenger_ != VK_NULL_HANDLE) {
    auto destroy = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
        vkGetInstanceProcAddr(instance_, "vkDestroyDebugUtilsMessengerEXT"));
    destroy(instance_, messenger_, nullptr);
  }
  if (!adopted_) vkDestroyInstance(instance_, nullptr);
}

void Instance::create_messenger() {
  VkDebugUtilsMessengerCreateInfoEXT create{VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT};
  create.messageSeverity =
      VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
  create.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT |
                       VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                       VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
  create.pfnUserCallback = &Instance::on_message;
  create.pUserData = this;
  auto make = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
      vkGetInstanceProcAddr(instance_, "vkCreateDebugUtilsMessengerEXT"));
  if (make == nullptr) throw std::runtime_error("VK_EXT_debug_utils is not available");
  STRATA_VK(make(instance_, &create, nullptr, &messenger_));
}

VkBool32 Instance::on_message(VkDebugUtilsMessageSeverityFlagBitsEXT severity, VkDebugUtilsMessageTypeFlagsEXT,
                              const VkDebugUtilsMessengerCallbackDataEXT* data, void* self) {
  static std::mutex print_mutex;  // messages can come from every device's thread
  static_cast<Instance*>(self)->messages_.fetch_add(1);
  std::lock_guard lock(print_mutex);
  std::cerr << "strata: validation "
            << (severity & VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT ? "error" : "warning") << ": "
            << (data->pMessage ? data->pMessage : "") << "\n";
  return VK_FALSE;
}

void Instance::enumerate_physical_devices() {
  uint32_t count = 0;
  STRATA_VK(vkEnumeratePhysicalDevices(instance_, &count, nullptr));
  std::vector<VkPhysicalDevice> handles(count);
  STRATA_VK(vkEnumeratePhysicalDevices(instance_, &count, handles.data()));
  for (VkPhysicalDevice handle : handles) {
    VkPhysicalDeviceDriverProperties driver{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_DRIVER_PROPERTIES};
    VkPhysicalDeviceProperties2 props{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2, &driver};
    vkGetPhysicalDeviceProperties2(handle, &props);
    PhysicalDeviceInfo info;
    info.handle = handle;
    info.name = props.properties.deviceName;
    info.type = device_type_name(props.properties.deviceType);
    info.api_version = version_string(props.properties.apiVersion);
    info.driver = std::string(driver.driverName) + " " + driver.driverInfo;
    uint32_t families = 0;
    vkGetPhysicalDeviceQueueFamilyProperties(handle, &families, nullptr);
    info.queue_families.resize(families);
    vkGetPhysicalDeviceQueueFamilyProperties(handle, &families, info.queue_families.data());
    physical_devices_.push_back(std::move(info));
  }
}

}  // namespace strata::vk
