#pragma once
// Move-only RAII owners for Vulkan handles. Each handle type names its destroy call exactly once, in
// the traits below; no other code destroys Vulkan objects.
#include <utility>

#include <vulkan/vulkan.h>

namespace strata::vk {

template <class Handle>
struct DestroyTraits;

#define STRATA_DEVICE_CHILD(Handle, destroy_call)                                       \
  template <>                                                                          \
  struct DestroyTraits<Handle> {                                                       \
    static void destroy(VkDevice device, Handle h) { destroy_call(device, h, nullptr); } \
  };

STRATA_DEVICE_CHILD(VkBuffer, vkDestroyBuffer)
STRATA_DEVICE_CHILD(VkImage, vkDestroyImage)
STRATA_DEVICE_CHILD(VkImageView, vkDestroyImageView)
STRATA_DEVICE_CHILD(VkSampler, vkDestroySampler)
STRATA_DEVICE_CHILD(VkDeviceMemory, vkFreeMemory)
STRATA_DEVICE_CHILD(VkCommandPool, vkDestroyCommandPool)
STRATA_DEVICE_CHILD(VkDescriptorPool, vkDestroyDescriptorPool)
STRATA_DEVICE_CHILD(VkDescriptorSetLayout, vkDestroyDescriptorSetLayout)
STRATA_DEVICE_CHILD(VkPipelineLayout, vkDestroyPipelineLayout)
STRATA_DEVICE_CHILD(VkPipeline, vkDestroyPipeline)
STRATA_DEVICE_CHILD(VkShaderModule, vkDestroyShaderModule)
STRATA_DEVICE_CHILD(VkFence, vkDestroyFence)
STRATA_DEVICE_CHILD(VkSemaphore, vkDestroySemaphore)
STRATA_DEVICE_CHILD(VkQueryPool, vkDestroyQueryPool)
STRATA_DEVICE_CHILD(VkRenderPass, vkDestroyRenderPass)
STRATA_DEVICE_CHILD(VkFramebuffer, vkDestroyFramebuffer)
#undef STRATA_DEVICE_CHILD

// Owns one handle created from `device`; destroys it when it goes out of scope. The owner of the
// device must outlive every Owned made from it (members are declared after the device they use).
template <class Handle>
class Owned {
 public:
  Owned() = default;
  Owned(VkDevice device, Handle handle) : device_(device), handle_(handle) {}
  Owned(Owned&& other) noexcept
      : device_(other.device_), handle_(std::exchange(other.handle_, VK_NULL_HANDLE)) {}
  Owned& operator=(Owned&& other) noexcept {
    if (this != &other) {
      reset();
      device_ = other.device_;
      handle_ = std::exchange(other.handle_, VK_NULL_HANDLE);
    }
    return *this;
  }
  Owned(const Owned&) = delete;
  Owned& operator=(const Owned&) = delete;
  ~Owned() { reset(); }

  Handle get() const { return handle_; }
  explicit operator bool() const { return handle_ != VK_NULL_HANDLE; }
  void reset() {
    if (handle_ != VK_NULL_HANDLE) DestroyTraits<Handle>::destroy(device_, handle_);
    handle_ = VK_NULL_HANDLE;
  }

 private:
  VkDevice device_ = VK_NULL_HANDLE;
  Handle handle_ = VK_NULL_HANDLE;
};

}  // namespace strata::vk
