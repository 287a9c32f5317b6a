#pragma once
// One descriptor set per brick slot: what a dispatch from that slot reads (its voxels and occupancy,
// the transfer tables) and writes (the frame's parameters, output image and sample counts, bound at
// dynamic offsets). A set is written again only between frames, when nothing submitted reads it.
// Used from one host thread at a time.
#include <vector>

#include <vulkan/vulkan.h>

#include "strata/render/brick_storage.hpp"
#include "strata/render/transfer_tables.hpp"
#include "strata/vk/compute_pipeline.hpp"
#include "strata/vk/device.hpp"

namespace strata {

// The frame's buffers and output as each set binds them; a null output: none made yet.
struct FrameBindings {
  VkBuffer params = VK_NULL_HANDLE;
  VkDeviceSize params_range = 0;  // one dispatch's block, at a dynamic offset
  VkImageView output = VK_NULL_HANDLE;
  VkBuffer sample_counts = VK_NULL_HANDLE;
  VkDeviceSize sample_counts_range = 0;  // one dispatch's counts, at a dynamic offset
};

class SlotBindings {
 public:
  SlotBindings(const vk::Device& device, VkDescriptorSetLayout layout) : device_(device.get()), layout_(layout) {}

  // Sets for every slot of brick `handle` (handles are added in order, from 0).
  void add_brick(int handle, const StoredBrick& brick, const TransferTables& tables, const FrameBindings& frame);
  VkDescriptorSet set(int brick, int slot) const { return sets_.at(std::size_t(brick)).at(std::size_t(slot)).set; }
  void write_preintegrated(const TransferTables& tables);
  // Both tables in every set, after TransferTables::set.
  void write_transfer_tables(const TransferTables& tables);
  // Adaptive sampling's global level grid (one image per device, every slot's set names it).
  // Before the first brick: a stand-in, as the pre-integrated table has (every pipeline declares it).
  void write_sample_levels(VkSampler sampler, VkImageView levels);
  void write_frame(const FrameBindings& frame);

 private:
  void write_frame(VkDescriptorSet set, const FrameBindings& frame) const;
  void write_preintegrated(VkDescriptorSet set, const TransferTables& tables) const;
  void write_sample_levels(VkDescriptorSet set, VkImageView levels) const;

  VkDevice device_;
  VkDescriptorSetLayout layout_;
  VkSampler sampler_ = VK_NULL_HANDLE;       // the tables' sampler (only texelFetch reads the levels)
  VkImageView levels_ = VK_NULL_HANDLE;      // the level grid every new set names
  std::vector<std::vector<vk::DescriptorSet>> sets_;  // by brick handle, then slot
};

}  // namespace strata
