#include "strata/vk/swapchain.hpp"

#include <algorithm>
#include <stdexcept>
#include <utility>

#include "strata/vk/vk_check.hpp"

namespace strata::vk {
namespace {

constexpr VkImageUsageFlags kUsage = VK_IMAGE_USAGE_TRANSFER_DST_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;

// 8-bit formats the host can fill directly, best first. sRGB formats first: a compositor that blends
// the window treats their bytes correctly.
SwapchainFormat choose_format(VkPhysicalDevice physical, VkSurfaceKHR surface) {
  uint32_t count = 0;
  STRATA_VK(vkGetPhysicalDeviceSurfaceFormatsKHR(physical, surface, &count, nullptr));
  std::vector<VkSurfaceFormatKHR> formats(count);
  STRATA_VK(vkGetPhysicalDeviceSurfaceFormatsKHR(physical, surface, &count, formats.data()));
  const SwapchainFormat wanted[] = {{VK_FORMAT_B8G8R8A8_SRGB, PixelOrder::bgra, true},
                                    {VK_FORMAT_R8G8B8A8_SRGB, PixelOrder::rgba, true},
                                    {VK_FORMAT_B8G8R8A8_UNORM, PixelOrder::bgra, false},
                                    {VK_FORMAT_R8G8B8A8_UNORM, PixelOrder::rgba, false}};
  for (const SwapchainFormat& w : wanted)
    for (const VkSurfaceFormatKHR& f : formats)
      if (f.format == w.format && f.colorSpace == VK_COLOR_SPACE_SRGB_NONLINEAR_KHR) return w;
  throw std::runtime_error("the window offers no 8-bit RGBA or BGRA swapchain format");
}

// Mailbox, then immediate: a CPU device renders far below the refresh rate, so waiting for vertical
// blank (FIFO, always available) would only add latency.
VkPresentModeKHR choose_present_mode(VkPhysicalDevice physical, VkSurfaceKHR surface) {
  uint32_t count = 0;
  STRATA_VK(vkGetPhysicalDeviceSurfacePresentModesKHR(physical, surface, &count, nullptr));
  std::vector<VkPresentModeKHR> modes(count);
  STRATA_VK(vkGetPhysicalDeviceSurfacePresentModesKHR(physical, surface, &count, modes.data()));
  for (VkPresentModeKHR wanted : {VK_PRESENT_MODE_MAILBOX_KHR, VK_PRESENT_MODE_IMMEDIATE_KHR})
    if (std::find(modes.begin(), modes.end(), wanted) != modes.end()) return wanted;
  return VK_PRESENT_MODE_FIFO_KHR;
}

VkExtent2D choose_extent(const VkSurfaceCapabilitiesKHR& caps, VkExtent2D wanted) {
  if (caps.currentExtent.width != UINT32_MAX) return caps.currentExtent;
  return {std::clamp(wanted.width, caps.minImageExtent.width, caps.maxImageExtent.width),
          std::clamp(wanted.height, caps.minImageExtent.height, caps.maxImageExtent.height)};
}

void require_presentable(const Device& device, VkSurfaceKHR surface, const VkSurfaceCapabilitiesKHR& caps) {
  VkBool32 supported = VK_FALSE;
  STRATA_VK(vkGetPhysicalDeviceSurfaceSupportKHR(device.physical(), device.compute_family(), surface, &supported));
  if (!supported) throw std::runtime_error(device.name() + ": its compute queue cannot present to this window");
  if ((caps.supportedUsageFlags & kUsage) != kUsage)
    throw std::runtime_error(device.name() + ": swapchain images cannot be transfer source and destination");
}

}  // namespace

Surface::Surface(Surface&& other) noexcept
    : instance_(other.instance_), surface_(std::exchange(other.surface_, VK_NULL_HANDLE)) {}

Surface& Surface::operator=(Surface&& other) noexcept {
  if (this != &other) {
    this->~Surface();
    instance_ = other.instance_;
    surface_ = std::exchange(other.surface_, VK_NULL_HANDLE);
  }
  return *this;
}

Surface::~Surface() {
  if (surface_ != VK_NULL_HANDLE) vkDestroySurfaceKHR(instance_, surface_, nullptr);
  surface_ = VK_NULL_HANDLE;
}

Swapchain::Swapchain(const Device& device, VkSurfaceKHR surface, VkExtent2D wanted, VkSwapchainKHR old)
    : device_(device.get()), queue_(device.compute_queue()) {
  VkSurfaceCapabilitiesKHR caps;
  STRATA_VK(vkGetPhysicalDeviceSurfaceCapabilitiesKHR(device.physical(), surface, &caps));
  require_presentable(device, surface, caps);
  format_ = choose_format(device.physical(), surface);
  present_mode_ = choose_present_mode(device.physical(), surface);
  extent_ = choose_extent(caps, wanted);

  VkSwapchainCreateInfoKHR create{VK_STRUCTURE_TYPE_SWAPCHAIN_CREATE_INFO_KHR};
  create.surface = surface;
  create.minImageCount = caps.maxImageCount == 0 ? caps.minImageCount + 1
                                                 : std::min(caps.minImageCount + 1, caps.maxImageCount);
  create.imageFormat = format_.format;
  create.imageColorSpace = VK_COLOR_SPACE_SRGB_NONLINEAR_KHR;
  create.imageExtent = extent_;
  create.imageArrayLayers = 1;  // no stereo swapchain: see docs/viewer.md
  // Drawn into as well where the surface allows it: the viewer's overlay is a render pass over the
  // copied frame.
  color_attachment_ = (caps.supportedUsageFlags & VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT) != 0;
  create.imageUsage = kUsage | (color_attachment_ ? VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT : 0);
  create.imageSharingMode = VK_SHARING_MODE_EXCLUSIVE;
  create.preTransform = caps.currentTransform;
  create.compositeAlpha = (caps.supportedCompositeAlpha & VK_COMPOSITE_ALPHA_OPAQUE_BIT_KHR)
                              ? VK_COMPOSITE_ALPHA_OPAQUE_BIT_KHR
                              : VkCompositeAlphaFlagBitsKHR(caps.supportedCompositeAlpha & -caps.supportedCompositeAlpha);
  create.presentMode = present_mode_;
  create.clipped = VK_TRUE;
  create.oldSwapchain = old;
  VkSwapchainKHR handle = VK_NULL_HANDLE;
  STRATA_VK(vkCreateSwapchainKHR(device_, &create, nullptr, &handle));
  swapchain_ = Owned<VkSwapchainKHR>(device_, handle);

  uint32_t count = 0;
  STRATA_VK(vkGetSwapchainImagesKHR(device_, handle, &count, nullptr));
  images_.resize(count);
  STRATA_VK(vkGetSwapchainImagesKHR(device_, handle, &count, images_.data()));
}

std::optional<uint32_t> Swapchain::acquire(VkSemaphore acquired) const {
  uint32_t index = 0;
  VkResult result = vkAcquireNextImageKHR(device_, swapchain_.get(), UINT64_MAX, acquired, VK_NULL_HANDLE, &index);
  if (result == VK_ERROR_OUT_OF_DATE_KHR) return std::nullopt;
  STRATA_VK(result);
  return index;
}

bool Swapchain::present(uint32_t index, VkSemaphore ready) const {
  VkSwapchainKHR handle = swapchain_.get();
  VkPresentInfoKHR present{VK_STRUCTURE_TYPE_PRESENT_INFO_KHR};
  present.waitSemaphoreCount = 1;
  present.pWaitSemaphores = &ready;
  present.swapchainCount = 1;
  present.pSwapchains = &handle;
  present.pImageIndices = &index;
  VkResult result = vkQueuePresentKHR(queue_, &present);
  if (result == VK_ERROR_OUT_OF_DATE_KHR) return false;
  STRATA_VK(result);
  return result == VK_SUCCESS;
}

}  // namespace strata::vk
