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
    pool.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;  // the readback is recorded again each frame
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

// The application's own image (device-local, optimal tiling) and its own readback: a copy into a
// host-visible buffer, submitted by the application on the queue it shares with Strata.
class AppImage {
 public:
  AppImage(AppVulkan& app, int width, int height) : app_(app), width_(width), height_(height) {
    VkImageCreateInfo image{VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
    image.imageType = VK_IMAGE_TYPE_2D;
    image.format = VK_FORMAT_R32G32B32A32_SFLOAT;
    image.extent = {uint32_t(width), uint32_t(height), 1};
    image.mipLevels = image.arrayLayers = 1;
    image.samples = VK_SAMPLE_COUNT_1_BIT;
    image.tiling = VK_IMAGE_TILING_OPTIMAL;
    image.usage = VK_IMAGE_USAGE_TRANSFER_DST_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
    check(vkCreateImage(app.device(), &image, nullptr, &image_));
    VkMemoryRequirements needs;
    vkGetImageMemoryRequirements(app.device(), image_, &needs);
    image_memory_ = allocate(needs, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT);
    check(vkBindImageMemory(app.device(), image_, image_memory_, 0));

    VkBufferCreateInfo buffer{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
    buffer.size = VkDeviceSize(width) * height * sizeof(glm::vec4);
    buffer.usage = VK_BUFFER_USAGE_TRANSFER_DST_BIT;
    check(vkCreateBuffer(app.device(), &buffer, nullptr, &buffer_));
    vkGetBufferMemoryRequirements(app.device(), buffer_, &needs);
    buffer_memory_ = allocate(needs, VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT);
    check(vkBindBufferMemory(app.device(), buffer_, buffer_memory_, 0));
    check(vkMapMemory(app.device(), buffer_memory_, 0, VK_WHOLE_SIZE, 0, &mapped_));

    VkCommandBufferAllocateInfo allocate{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
    allocate.commandPool = app.pool();
    allocate.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    allocate.commandBufferCount = 1;
    check(vkAllocateCommandBuffers(app.device(), &allocate, &commands_));
  }
  ~AppImage() {
    vkDeviceWaitIdle(app_.device());
    vkFreeCommandBuffers(app_.device(), app_.pool(), 1, &commands_);
    vkDestroyBuffer(app_.device(), buffer_, nullptr);
    vkFreeMemory(app_.device(), buffer_memory_, nullptr);
    vkDestroyImage(app_.device(), image_, nullptr);
    vkFreeMemory(app_.device(), image_memory_, nullptr);
  }
  VkImage get() const { return image_; }

  // Waits on the host for `timeline` to reach `ready` (Strata's signal), then copies the image (in
  // TRANSFER_SRC_OPTIMAL) to the buffer in a submission that also waits for `ready` and signals
  // `done`, waits for that and returns the texels. A wait that times out returns an empty image.
  Image read(VkSemaphore timeline, uint64_t ready, uint64_t done) {
    if (!wait(timeline, ready)) return Image();
    VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    check(vkBeginCommandBuffer(commands_, &begin));
    VkBufferImageCopy region{};
    region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    region.imageExtent = {uint32_t(width_), uint32_t(height_), 1};
    vkCmdCopyImageToBuffer(commands_, image_, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, buffer_, 1, &region);
    VkMemoryBarrier2 to_host{VK_STRUCTURE_TYPE_MEMORY_BARRIER_2};
    to_host.srcStageMask = VK_PIPELINE_STAGE_2_COPY_BIT;
    to_host.srcAccessMask = VK_ACCESS_2_TRANSFER_WRITE_BIT;
    to_host.dstStageMask = VK_PIPELINE_STAGE_2_HOST_BIT;
    to_host.dstAccessMask = VK_ACCESS_2_HOST_READ_BIT;
    VkDependencyInfo dependency{VK_STRUCTURE_TYPE_DEPENDENCY_INFO};
    dependency.memoryBarrierCount = 1;
    dependency.pMemoryBarriers = &to_host;
    vkCmdPipelineBarrier2(commands_, &dependency);
    check(vkEndCommandBuffer(commands_));
    VkSemaphoreSubmitInfo wait_info{VK_STRUCTURE_TYPE_SEMAPHORE_SUBMIT_INFO};
    wait_info.semaphore = timeline;
    wait_info.value = ready;
    wait_info.stageMask = VK_PIPELINE_STAGE_2_COPY_BIT;
    VkSemaphoreSubmitInfo signal_info = wait_info;
    signal_info.value = done;
    signal_info.stageMask = VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT;
    VkCommandBufferSubmitInfo buffer{VK_STRUCTURE_TYPE_COMMAND_BUFFER_SUBMIT_INFO};
    buffer.commandBuffer = commands_;
    VkSubmitInfo2 submit{VK_STRUCTURE_TYPE_SUBMIT_INFO_2};
    submit.waitSemaphoreInfoCount = 1;
    submit.pWaitSemaphoreInfos = &wait_info;
    submit.commandBufferInfoCount = 1;
    submit.pCommandBufferInfos = &buffer;
    submit.signalSemaphoreInfoCount = 1;
    submit.pSignalSemaphoreInfos = &signal_info;
    {
      std::lock_guard lock(app_.queue_mutex());  // the queue is shared with Strata
      check(vkQueueSubmit2(app_.queue(), 1, &submit, VK_NULL_HANDLE));
    }
    if (!wait(timeline, done)) return Image();
    Image texels(width_, height_);
    std::memcpy(texels.pixels.data(), mapped_, texels.pixels.size() * sizeof(glm::vec4));
    return texels;
  }

 private:
  static void check(VkResult result) {
    if (result != VK_SUCCESS) throw std::runtime_error("application Vulkan call failed: " + std::to_string(result));
  }
  bool wait(VkSemaphore timeline, uint64_t value) {
    VkSemaphoreWaitInfo wait{VK_STRUCTURE_TYPE_SEMAPHORE_WAIT_INFO};
    wait.semaphoreCount = 1;
    wait.pSemaphores = &timeline;
    wait.pValues = &value;
    const VkResult result = vkWaitSemaphores(app_.device(), &wait, 20'000'000'000ull);  // 20 s
    EXPECT_EQ(result, VK_SUCCESS) << "the timeline never reached " << value;
    return result == VK_SUCCESS;
  }
  VkDeviceMemory allocate(const VkMemoryRequirements& needs, VkMemoryPropertyFlags flags) {
    VkPhysicalDeviceMemoryProperties memory;
    vkGetPhysicalDeviceMemoryProperties(app_.physical(), &memory);
    uint32_t type = 0;
    while (type < memory.memoryTypeCount &&
           !((needs.memoryTypeBits & (1u << type)) && (memory.memoryTypes[type].propertyFlags & flags) == flags))
      ++type;
    VkMemoryAllocateInfo info{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
    info.allocationSize = needs.size;
    info.memoryTypeIndex = type;
    VkDeviceMemory handle = VK_NULL_HANDLE;
    check(vkAllocateMemory(app_.device(), &info, nullptr, &handle));
    return handle;
  }

  AppVulkan& app_;
  int width_, height_;
  VkImage image_ = VK_NULL_HANDLE;
  VkDeviceMemory image_memory_ = VK_NULL_HANDLE;
  VkBuffer buffer_ = VK_NULL_HANDLE;
  VkDeviceMemory buffer_memory_ = VK_NULL_HANDLE;
  void* mapped_ = nullptr;
  VkCommandBuffer commands_ = VK_NULL_HANDLE;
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

// Strata's own messenger on the application's instance counts what Strata's paths report, and is
// Strata's to destroy (the application's vkDestroyInstance would report it otherwise).
TEST_F(InteropTest, StratasMessengerOnTheApplicationsInstance) {
  const Scene scene = interop_scene();
  const Volume volume = make_volume(scene);
  AppVulkan app;
  {
    vk::InstanceAdoptInfo adopt = app.instance_info();
    adopt.debug_messenger = true;
    vk::Instance instance(adopt);
    EXPECT_TRUE(instance.validation());
    vk::Device device(instance, app.device_info());
    RendererOptions options = options_for(scene);
    options.adopted_devices = {&device};
    Renderer(instance, volume, scene.transfer_function, options).render(view_of(scene));
    EXPECT_EQ(instance.validation_messages(), 0);
  }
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

// The viewer's case: its presenting device first, a device of Strata's own for the rest.
TEST_F(InteropTest, AGivenDeviceFirstAndStratasOwnForTheRest) {
  Scene scene = interop_scene();
  scene.render.ert_transmittance = 0.0;
  const Volume volume = make_volume(scene);
  RendererOptions own = options_for(scene);
  own.devices = 2;
  Image reference = Renderer(testing::test_instance(), volume, scene.transfer_function, own).render(view_of(scene)).eyes.at(0);
  AppVulkan app;
  {
    vk::Instance instance(app.instance_info());
    vk::Device device(instance, app.device_info());
    RendererOptions options = options_for(scene);
    options.devices = 2;
    options.adopted_devices = {&device};
    Renderer renderer(instance, volume, scene.transfer_function, options);
    EXPECT_EQ(renderer.devices().partition().bricks().size(), 2u);
    EXPECT_EQ(&renderer.devices().final_image_device(), &device);
    EXPECT_TRUE(bit_identical(renderer.render(view_of(scene)).eyes.at(0), reference));
  }
  app.destroy_device();
  EXPECT_EQ(app.messages(), 0);
}

ImageTarget target_for(vk::Device& device, const AppImage& image, VkSemaphore timeline, uint64_t signal) {
  ImageTarget target;
  target.device = &device;
  target.image = image.get();
  target.old_layout = VK_IMAGE_LAYOUT_UNDEFINED;
  target.final_layout = VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL;
  target.signal = timeline;
  target.signal_value = signal;
  return target;
}

TEST_F(InteropTest, AFrameInTheApplicationsImageEqualsRender) {
  const Scene scene = interop_scene();
  const Volume volume = make_volume(scene);
  const Image reference = reference_image(scene, volume);
  AppVulkan app;
  {
    VkSemaphore timeline = app.timeline();
    AppImage image(app, scene.width, scene.height);
    vk::Instance instance(app.instance_info());
    vk::Device device(instance, app.device_info());
    RendererOptions options = options_for(scene);
    options.adopted_devices = {&device};
    Renderer renderer(instance, volume, scene.transfer_function, options);
    const FrameStats stats = renderer.render_into(view_of(scene), target_for(device, image, timeline, 1));
    EXPECT_GT(stats.samples, 0u);
    EXPECT_TRUE(bit_identical(image.read(timeline, 1, 2), reference));
  }
  app.destroy_device();
  EXPECT_EQ(app.messages(), 0);
}

TEST_F(InteropTest, TwoFramesInARowIntoTheSameImage) {
  const Scene first = interop_scene();
  Scene second = first;
  second.camera.eye = {-2.6, 3.9, 2.25};
  const Volume volume = make_volume(first);
  const Image first_reference = reference_image(first, volume);
  const Image second_reference = reference_image(second, volume);
  ASSERT_FALSE(bit_identical(first_reference, second_reference));
  AppVulkan app;
  {
    VkSemaphore timeline = app.timeline();
    AppImage image(app, first.width, first.height);
    vk::Instance instance(app.instance_info());
    vk::Device device(instance, app.device_info());
    RendererOptions options = options_for(first);
    options.adopted_devices = {&device};
    Renderer renderer(instance, volume, first.transfer_function, options);
    renderer.render_into(view_of(first), target_for(device, image, timeline, 1));
    EXPECT_TRUE(bit_identical(image.read(timeline, 1, 2), first_reference));
    // The second frame keeps what the first left (its layout) and waits for the application's read.
    ImageTarget again = target_for(device, image, timeline, 3);
    again.old_layout = VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL;
    again.wait = timeline;
    again.wait_value = 2;
    renderer.render_into(view_of(second), again);
    EXPECT_TRUE(bit_identical(image.read(timeline, 3, 4), second_reference));
  }
  app.destroy_device();
  EXPECT_EQ(app.messages(), 0);
}

TEST_F(InteropTest, ATargetWithoutASignalIsRefusedBeforeRendering) {
  const Scene scene = interop_scene();
  const Volume volume = make_volume(scene);
  AppVulkan app;
  {
    AppImage image(app, scene.width, scene.height);
    vk::Instance instance(app.instance_info());
    vk::Device device(instance, app.device_info());
    RendererOptions options = options_for(scene);
    options.adopted_devices = {&device};
    Renderer renderer(instance, volume, scene.transfer_function, options);
    EXPECT_THROW(renderer.render_into(view_of(scene), target_for(device, image, VK_NULL_HANDLE, 1)),
                 std::invalid_argument);
    ImageTarget right_eye = target_for(device, image, app.timeline(), 1);
    right_eye.eye = 1;  // a mono view has one eye
    EXPECT_THROW(renderer.render_into(view_of(scene), right_eye), std::invalid_argument);
  }
  app.destroy_device();
  EXPECT_EQ(app.messages(), 0);
}

}  // namespace
}  // namespace strata
