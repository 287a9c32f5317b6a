// Vulkan interop: Strata on an application's VkInstance and VkDevice (made here with raw Vulkan calls,
// as an application would), rendering the same image as on devices of its own, and destroying nothing
// of the application's: the application destroys its device last, and the validation layer, which
// reports every child object left at vkDestroyDevice, must stay silent.
#include <atomic>
#include <cstring>
#include <iostream>
#include <mutex>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include <strata/core/image_difference.hpp>
#include <strata/io/scene_file.hpp>
#include <strata/render/renderer.hpp>
#include <strata/vk/device.hpp>
#include <strata/vk/instance.hpp>
#include "test_scenes.hpp"
#include "vulkan_test_support.hpp"

namespace strata {
namespace {

#define APP_VK(call) ASSERT_EQ((call), VK_SUCCESS) << #call

// What an application holds: its instance with the validation layer (synchronization validation on)
// and its own messenger, one device with Strata's required features and one queue, which it shares
// with Strata under its own mutex.
class AppVulkan {
 public:
  AppVulkan() { create(); }
  ~AppVulkan() {
    destroy_device();
    if (messenger_) destroy_messenger_(instance_, messenger_, nullptr);
    if (instance_) vkDestroyInstance(instance_, nullptr);
  }
  // The application's teardown of its device: after Strata is gone, everything of its own destroyed.
  void destroy_device() {
    if (!device_) return;
    vkDeviceWaitIdle(device_);
    for (VkSemaphore s : semaphores_) vkDestroySemaphore(device_, s, nullptr);
    semaphores_.clear();
    if (pool_) vkDestroyCommandPool(device_, pool_, nullptr);
    vkDestroyDevice(device_, nullptr);
    device_ = VK_NULL_HANDLE;
  }

  VkInstance instance() const { return instance_; }
  VkPhysicalDevice physical() const { return physical_; }
  VkDevice device() const { return device_; }
  VkQueue queue() const { return queue_; }
  uint32_t family() const { return family_; }
  VkCommandPool pool() const { return pool_; }
  std::mutex& queue_mutex() { return queue_mutex_; }
  int messages() const { return messages_.load(); }
  VkSemaphore timeline() {
    VkSemaphoreTypeCreateInfo type{VK_STRUCTURE_TYPE_SEMAPHORE_TYPE_CREATE_INFO};
    type.semaphoreType = VK_SEMAPHORE_TYPE_TIMELINE;
    VkSemaphoreCreateInfo create{VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO, &type};
    VkSemaphore s = VK_NULL_HANDLE;
    EXPECT_EQ(vkCreateSemaphore(device_, &create, nullptr, &s), VK_SUCCESS);
    semaphores_.push_back(s);
    return s;
  }
  strata::vk::InstanceAdoptInfo instance_info() const { return {instance_, VK_API_VERSION_1_3}; }
  strata::vk::DeviceAdoptInfo device_info() {
    strata::vk::DeviceAdoptInfo info;
    info.physical = physical_;
    info.device = device_;
    info.compute_family = family_;
    info.compute_queue_mutex = &queue_mutex_;
    return info;
  }

 private:
  static VkBool32 VKAPI_PTR on_message(VkDebugUtilsMessageSeverityFlagBitsEXT, VkDebugUtilsMessageTypeFlagsEXT,
                                       const VkDebugUtilsMessengerCallbackDataEXT* data, void* self) {
    static_cast<AppVulkan*>(self)->messages_.fetch_add(1);
    std::cerr << "application: validation: " << (data->pMessage ? data->pMessage : "") << "\n";
    return VK_FALSE;
  }

  void create() {
    VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
    app.pApplicationName = "interop test";
    app.apiVersion = VK_API_VERSION_1_3;
    VkValidationFeatureEnableEXT enables[] = {VK_VALIDATION_FEATURE_ENABLE_SYNCHRONIZATION_VALIDATION_EXT};
    VkValidationFeaturesEXT features{VK_STRUCTURE_TYPE_VALIDATION_FEATURES_EXT};
    features.enabledValidationFeatureCount = 1;
    features.pEnabledValidationFeatures = enables;
    const char* layers[] = {"VK_LAYER_KHRONOS_validation"};
    const char* extensions[] = {VK_EXT_DEBUG_UTILS_EXTENSION_NAME};
    VkInstanceCreateInfo create{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO, &features};
    create.pApplicationInfo = &app;
    create.enabledLayerCount = 1;
    create.ppEnabledLayerNames = layers;
    create.enabledExtensionCount = 1;
    create.ppEnabledExtensionNames = extensions;
    if (vkCreateInstance(&create, nullptr, &instance_) != VK_SUCCESS) throw std::runtime_error("vkCreateInstance");

    VkDebugUtilsMessengerCreateInfoEXT messenger{VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT};
    messenger.messageSeverity =
        VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
    messenger.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT |
                            VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                            VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
    messenger.pfnUserCallback = &AppVulkan::on_message;
    messenger.pUserData = this;
    auto make = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
        vkGetInstanceProcAddr(instance_, "vkCreateDebugUtilsMessengerEXT"));
    destroy_messenger_ = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
        vkGetInstanceProcAddr(instance_, "vkDestroyDebugUtilsMessengerEXT"));
    if (make(instance_, &messenger, nullptr, &messenger_) != VK_SUCCESS) throw std::runtime_error("messenger");

    uint32_t count = 1;
    VkResult r = vkEnumeratePhysicalDevices(instance_, &count, &physical_);
    if ((r != VK_SUCCESS && r != VK_INCOMPLETE) || count == 0) throw std::runtime_error("no physical device");
    uint32_t families = 0;
    vkGetPhysicalDeviceQueueFamilyProperties(physical_, &families, nullptr);
    std::vector<VkQueueFamilyProperties> props(families);
    vkGetPhysicalDeviceQueueFamilyProperties(physical_, &families, props.data());
    while (family_ < families && !(props[family_].queueFlags & VK_QUEUE_COMPUTE_BIT)) ++family_;

    const float priority = 1.0f;
    VkDeviceQueueCreateInfo queue{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
    queue.queueFamilyIndex = family_;
    queue.queueCount = 1;
    queue.pQueuePriorities = &priority;
    VkPhysicalDeviceVulkan13Features f13{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
    f13.synchronization2 = VK_TRUE;
    f13.maintenance4 = VK_TRUE;
    VkPhysicalDeviceVulkan12Features f12{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES, &f13};
    f12.timelineSemaphore = VK_TRUE;
    VkDeviceCreateInfo device{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO, &f12};
    device.queueCreateInfoCount = 1;
    device.pQueueCreateInfos = &queue;
    if (vkCreateDevice(physical_, &device, nullptr, &device_) != VK_SUCCESS) throw std::runtime_error("vkCreateDevice");
    vkGetDeviceQueue(device_, family_, 0, &queue_);
    VkCommandPoolCreateInfo pool{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
    pool.queueFamilyIndex = family_;
    if (vkCreateCommandPool(device_, &pool, nullptr, &pool_) != VK_SUCCESS) throw std::runtime_error("pool");
  }

  VkInstance instance_ = VK_NULL_HANDLE;
  VkDebugUtilsMessengerEXT messenger_ = VK_NULL_HANDLE;
  PFN_vkDestroyDebugUtilsMessengerEXT destroy_messenger_ = nullptr;
  VkPhysicalDevice physical_ = VK_NULL_HANDLE;
  uint32_t family_ = 0;
  VkDevice device_ = VK_NULL_HANDLE;
  VkQueue queue_ = VK_NULL_HANDLE;
  VkCommandPool pool_ = VK_NULL_HANDLE;
  std::vector<VkSemaphore> semaphores_;
  std::mutex queue_mutex_;
  std::atomic<int> messages_{0};
};

// The fixture also fails on messages to Strata's own test instance (the reference renders there).
class InteropTest : public testing::VulkanTest {};

Scene interop_scene() { return testing::marschner_lobb_scene(24, 40); }

RendererOptions options_for(const Scene& scene) {
  RendererOptions options;
  options.settings = scene.render;
  return options;
}

Image reference_image(const Scene& scene, const Volume& volume) {
  Renderer renderer(testing::test_instance(), volume, scene.transfer_function, options_for(scene));
  return renderer.render(view_of(scene)).eyes.at(0);
}

TEST_F(InteropTest, AnInstanceBelowVulkan13IsRefused) {
  AppVulkan app;
  try {
    vk::Instance adopted(vk::InstanceAdoptInfo{app.instance(), VK_API_VERSION_1_2});
    FAIL() << "adopted an instance created for Vulkan 1.2";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("1.3"), std::string::npos) << e.what();
  }
  EXPECT_THROW(vk::Instance(vk::InstanceAdoptInfo{VK_NULL_HANDLE, VK_API_VERSION_1_3}), std::invalid_argument);
  EXPECT_EQ(app.messages(), 0);
}

TEST_F(InteropTest, AQueueThatDoesNotExistIsRefused) {
  AppVulkan app;
  vk::Instance instance(app.instance_info());
  vk::DeviceAdoptInfo bad_family = app.device_info();
  bad_family.compute_family = 99;
  EXPECT_THROW(vk::Device(instance, bad_family), std::invalid_argument);
  vk::DeviceAdoptInfo bad_index = app.device_info();
  bad_index.compute_index = 1000;
  EXPECT_THROW(vk::Device(instance, bad_index), std::invalid_argument);
  vk::DeviceAdoptInfo null_device = app.device_info();
  null_device.device = VK_NULL_HANDLE;
  EXPECT_THROW(vk::Device(instance, null_device), std::invalid_argument);
  app.destroy_device();
  EXPECT_EQ(app.messages(), 0);
}

TEST_F(InteropTest, AFrameOnTheApplicationsDeviceEqualsOneOnStratasOwn) {
  const Scene scene = interop_scene();
  const Volume volume = make_volume(scene);
  const Image reference = reference_image(scene, volume);
  AppVulkan app;
  {
    vk::Instance instance(app.instance_info());
    EXPECT_TRUE(instance.adopted());
    vk::Device device(instance, app.device_info());
    EXPECT_TRUE(device.adopted());
    RendererOptions options = options_for(scene);
    options.adopted_devices = {&device};
    Renderer renderer(instance, volume, scene.transfer_function, options);
    EXPECT_EQ(&renderer.devices().final_image_device(), &device);
    EXPECT_TRUE(bit_identical(renderer.render(view_of(scene)).eyes.at(0), reference));
  }
  // Strata is gone; the application's objects are all still its own to destroy, and nothing of
  // Strata's is left on its device (the layer would report it here).
  app.destroy_device();
  EXPECT_EQ(app.messages(), 0);
}

TEST_F(InteropTest, TwoAdoptedDevicesSplitTheBricksLikeTwoOfStratas) {
  Scene scene = interop_scene();
  scene.render.ert_transmittance = 0.0;  // N bricks equal one only without termination
  const Volume volume = make_volume(scene);
  RendererOptions own = options_for(scene);
  own.devices = 2;
  Image reference = Renderer(testing::test_instance(), volume, scene.transfer_function, own).render(view_of(scene)).eyes.at(0);
  AppVulkan app;
  {
    vk::Instance instance(app.instance_info());
    vk::Device first(instance, app.device_info());
    vk::Device second(instance, app.device_info());  // the same queue and mutex: Strata shares them
    RendererOptions options = options_for(scene);
    options.adopted_devices = {&first, &second};
    Renderer renderer(instance, volume, scene.transfer_function, options);
    EXPECT_EQ(renderer.devices().partition().bricks().size(), 2u);
    EXPECT_TRUE(bit_identical(renderer.render(view_of(scene)).eyes.at(0), reference));
  }
  app.destroy_device();
  EXPECT_EQ(app.messages(), 0);
}

}  // namespace
}  // namespace strata
