#include "viewer/presenter.hpp"

#include <cstring>
#include <stdexcept>

#include <strata/vk/vk_check.hpp>

namespace strata::viewer {
namespace {

constexpr std::size_t kFramesInFlight = 2;

vk::Owned<VkSemaphore> binary_semaphore(VkDevice device) {
  VkSemaphoreCreateInfo create{VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO};
  VkSemaphore semaphore = VK_NULL_HANDLE;
  STRATA_VK(vkCreateSemaphore(device, &create, nullptr, &semaphore));
  return vk::Owned<VkSemaphore>(device, semaphore);
}

VkSemaphoreSubmitInfo semaphore_info(VkSemaphore semaphore, VkPipelineStageFlags2 stage) {
  VkSemaphoreSubmitInfo info{VK_STRUCTURE_TYPE_SEMAPHORE_SUBMIT_INFO};
  info.semaphore = semaphore;
  info.stageMask = stage;
  return info;
}

VkBufferImageCopy whole_image(VkExtent2D extent) {
  VkBufferImageCopy region{};
  region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
  region.imageExtent = {extent.width, extent.height, 1};
  return region;
}

}  // namespace

struct Presenter::Slot {
  vk::CommandBuffer commands;
  vk::Owned<VkSemaphore> acquired;
  vk::Buffer staging, readback;
  vk::SyncPoint done;  // the slot's last submission
  VkExtent2D extent{};
};

Presenter::Presenter(vk::Device& device, VkSurfaceKHR surface, VkExtent2D wanted)
    : device_(device), surface_(surface) {
  swapchain_ = std::make_unique<vk::Swapchain>(device_, surface_, wanted);
  make_slots();
}

Presenter::~Presenter() { wait_until_presents_are_done(); }

void Presenter::wait_until_presents_are_done() const {
  // Only at shutdown and on a resize. A present has no completion signal of its own (short of
  // VK_EXT_swapchain_maintenance1), so the semaphores and the swapchain it uses can only be released
  // once the queue is idle. Never called per frame. Not checked: this runs in a destructor.
  vkQueueWaitIdle(device_.compute_queue());
}

void Presenter::make_slots() {
  const VkExtent2D extent = swapchain_->extent();
  const VkDeviceSize bytes = VkDeviceSize(extent.width) * extent.height * 4;
  slots_.clear();
  for (std::size_t i = 0; i < kFramesInFlight; ++i) {
    auto slot = std::make_unique<Slot>();
    slot->commands = device_.allocate_command_buffer();
    slot->acquired = binary_semaphore(device_.get());
    slot->staging = vk::Buffer(device_, bytes, VK_BUFFER_USAGE_TRANSFER_SRC_BIT, vk::MemoryAccess::host_mapped);
    slot->readback = vk::Buffer(device_, bytes, VK_BUFFER_USAGE_TRANSFER_DST_BIT, vk::MemoryAccess::host_mapped);
    slot->extent = extent;
    slots_.push_back(std::move(slot));
  }
  // Kept across swapchains (only ever grown): a semaphore an earlier present waited on may be reused
  // once a later submission on the same queue signals it again.
  while (ready_.size() < swapchain_->images().size()) ready_.push_back(binary_semaphore(device_.get()));
}

SizeChange size_change(VkExtent2D framebuffer, VkExtent2D swapchain) {
  if (framebuffer.width == 0 || framebuffer.height == 0) return SizeChange::minimized;
  if (framebuffer.width != swapchain.width || framebuffer.height != swapchain.height) return SizeChange::resized;
  return SizeChange::none;
}

void Presenter::resize(VkExtent2D wanted) {
  wait_until_presents_are_done();
  auto fresh = std::make_unique<vk::Swapchain>(device_, surface_, wanted, swapchain_->get());
  if (overlay_) overlay_->swapchain_going();
  swapchain_ = std::move(fresh);  // the old one, retired by the new, goes now
  make_slots();
  if (overlay_) overlay_->swapchain_made(*swapchain_);
}

void Presenter::set_overlay(OverlayPass* overlay) {
  wait_until_presents_are_done();
  if (overlay_) overlay_->swapchain_going();
  overlay_ = overlay;
  if (!overlay_) return;
  if (!swapchain_->color_attachment())
    throw std::runtime_error("view: the swapchain's images cannot be drawn into; run with --overlay off");
  overlay_->swapchain_made(*swapchain_);
}

bool Presenter::present(const Fill& fill, bool read_back, VkExtent2D wanted) {
  Slot& slot = *slots_[frame_++ % slots_.size()];
  device_.wait(slot.done);  // its staging buffer and semaphore are free again
  std::optional<uint32_t> index = swapchain_->acquire(slot.acquired.get());
  if (!index) {
    resize(wanted);
    return false;
  }
  fill(slot.staging.mapped());  // host writes before the submit are visible to it
  record(slot, *index, read_back);
  // The layout transition waits for the acquire at the copy stage, the stage it is chained to.
  VkSemaphoreSubmitInfo wait = semaphore_info(slot.acquired.get(), VK_PIPELINE_STAGE_2_COPY_BIT);
  VkSemaphoreSubmitInfo signal = semaphore_info(ready_[*index].get(), VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT);
  slot.done = device_.submit(slot.commands, std::span(&wait, 1), std::span(&signal, 1));
  if (read_back) keep_screenshot(slot);
  if (!swapchain_->present(*index, ready_[*index].get())) resize(wanted);
  return true;
}

void Presenter::record(Slot& slot, uint32_t index, bool read_back) const {
  VkCommandBuffer cb = slot.commands.get();
  const VkImage image = swapchain_->images()[index];
  const VkBufferImageCopy region = whole_image(slot.extent);
  slot.commands.begin();
  vk::image_barrier(cb, image, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                    VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_NONE, VK_PIPELINE_STAGE_2_COPY_BIT,
                    VK_ACCESS_2_TRANSFER_WRITE_BIT);
  vkCmdCopyBufferToImage(cb, slot.staging.get(), image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &region);
  // What the image's last writer was: each step below starts from it.
  VkImageLayout layout = VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL;
  VkPipelineStageFlags2 last_stage = VK_PIPELINE_STAGE_2_COPY_BIT;
  VkAccessFlags2 last_access = VK_ACCESS_2_TRANSFER_WRITE_BIT;
  if (overlay_ && overlay_->shown()) {
    // The overlay's render pass loads the copied frame (a read) and blends over it (a write).
    vk::image_barrier(cb, image, layout, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, last_stage, last_access,
                      VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                      VK_ACCESS_2_COLOR_ATTACHMENT_READ_BIT | VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT);
    overlay_->record(cb, index);
    layout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
    last_stage = VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT;
    last_access = VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT;
  }
  if (read_back) {
    vk::image_barrier(cb, image, layout, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, last_stage, last_access,
                      VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_READ_BIT);
    vkCmdCopyImageToBuffer(cb, image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, slot.readback.get(), 1, &region);
    vk::memory_barrier(cb, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_2_HOST_BIT,
                       VK_ACCESS_2_HOST_READ_BIT);
    layout = VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL;
    last_stage = VK_PIPELINE_STAGE_2_COPY_BIT;
    last_access = VK_ACCESS_2_NONE;  // a read: nothing to make available
  }
  // The present waits on the semaphore signalled after all commands, which orders it after this.
  vk::image_barrier(cb, image, layout, VK_IMAGE_LAYOUT_PRESENT_SRC_KHR, last_stage, last_access,
                    VK_PIPELINE_STAGE_2_NONE, VK_ACCESS_2_NONE);
  slot.commands.end();
}

void Presenter::keep_screenshot(const Slot& slot) {
  // A host wait on this frame's timeline point, only on frames that are read back: the copy must be
  // taken before a resize could free the buffer.
  device_.wait(slot.done);
  screenshot_ = Screenshot{int(slot.extent.width), int(slot.extent.height), format().order, {}};
  const std::size_t bytes = std::size_t(slot.extent.width) * slot.extent.height * 4;
  screenshot_->pixels.assign(slot.readback.mapped(), slot.readback.mapped() + bytes);
}

const Screenshot& Presenter::screenshot() const {
  if (!screenshot_) throw std::logic_error("Presenter::screenshot: no frame was read back");
  return *screenshot_;
}

}  // namespace strata::viewer
