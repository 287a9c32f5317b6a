#include "strata/render/slot_bindings.hpp"

#include <stdexcept>

#include "strata/render/pipeline_cache.hpp"

namespace strata {
namespace {

VkWriteDescriptorSet descriptor_write(VkDescriptorSet set, uint32_t binding) {
  VkWriteDescriptorSet write{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
  write.dstSet = set;
  write.dstBinding = binding;
  write.descriptorCount = 1;
  write.descriptorType = kRayCastBindings[binding];
  return write;
}

constexpr VkImageLayout kSampled = VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL;

}  // namespace

void SlotBindings::add_brick(int handle, const StoredBrick& brick, const TransferTables& tables,
                             const FrameBindings& frame) {
  if (handle != int(sets_.size())) throw std::logic_error("SlotBindings: bricks are added in handle order");
  std::vector<vk::DescriptorSet>& sets = sets_.emplace_back();
  for (const StoredSlot& slot : brick.slots) {
    vk::DescriptorSet descriptors = vk::allocate_descriptor_set(device_, layout_, kRayCastBindings);
    VkDescriptorImageInfo volume{tables.sampler(), slot.image.view(), kSampled};
    VkDescriptorImageInfo transfer{tables.sampler(), tables.point_table(), kSampled};
    VkDescriptorImageInfo occupancy{tables.sampler(), slot.occupancy.view(), kSampled};
    VkWriteDescriptorSet writes[] = {descriptor_write(descriptors.set, STRATA_BINDING_VOLUME),
                                     descriptor_write(descriptors.set, STRATA_BINDING_TRANSFER_FUNCTION),
                                     descriptor_write(descriptors.set, STRATA_BINDING_OCCUPANCY)};
    writes[0].pImageInfo = &volume;
    writes[1].pImageInfo = &transfer;
    writes[2].pImageInfo = &occupancy;
    vkUpdateDescriptorSets(device_, 3, writes, 0, nullptr);
    write_preintegrated(descriptors.set, tables);
    if (levels_ == VK_NULL_HANDLE) throw std::logic_error("SlotBindings: no sample-level grid written before the bricks");
    write_sample_levels(descriptors.set, levels_);
    // A brick added after the first frame (moved from a failed device) needs the current output too.
    if (frame.output != VK_NULL_HANDLE) write_frame(descriptors.set, frame);
    sets.push_back(std::move(descriptors));
  }
}

void SlotBindings::write_preintegrated(const TransferTables& tables) {
  for (const auto& brick : sets_)
    for (const vk::DescriptorSet& slot : brick) write_preintegrated(slot.set, tables);
}

void SlotBindings::write_transfer_tables(const TransferTables& tables) {
  for (const auto& brick : sets_)
    for (const vk::DescriptorSet& slot : brick) {
      VkDescriptorImageInfo transfer{tables.sampler(), tables.point_table(), kSampled};
      VkWriteDescriptorSet write = descriptor_write(slot.set, STRATA_BINDING_TRANSFER_FUNCTION);
      write.pImageInfo = &transfer;
      vkUpdateDescriptorSets(device_, 1, &write, 0, nullptr);
      write_preintegrated(slot.set, tables);
    }
}

void SlotBindings::write_sample_levels(VkSampler sampler, VkImageView levels) {
  sampler_ = sampler;
  levels_ = levels;
  for (const auto& brick : sets_)
    for (const vk::DescriptorSet& slot : brick) write_sample_levels(slot.set, levels);
}

void SlotBindings::write_sample_levels(VkDescriptorSet set, VkImageView levels) const {
  VkDescriptorImageInfo image{sampler_, levels, kSampled};
  VkWriteDescriptorSet write = descriptor_write(set, STRATA_BINDING_SAMPLE_LEVELS);
  write.pImageInfo = &image;
  vkUpdateDescriptorSets(device_, 1, &write, 0, nullptr);
}

void SlotBindings::write_frame(const FrameBindings& frame) {
  for (const auto& brick : sets_)
    for (const vk::DescriptorSet& slot : brick) write_frame(slot.set, frame);
}

void SlotBindings::write_preintegrated(VkDescriptorSet set, const TransferTables& tables) const {
  VkDescriptorImageInfo table{tables.sampler(), tables.preintegrated_table(), kSampled};
  VkWriteDescriptorSet write = descriptor_write(set, STRATA_BINDING_PREINTEGRATED);
  write.pImageInfo = &table;
  vkUpdateDescriptorSets(device_, 1, &write, 0, nullptr);
}

void SlotBindings::write_frame(VkDescriptorSet set, const FrameBindings& frame) const {
  VkDescriptorBufferInfo params{frame.params, 0, frame.params_range};
  VkDescriptorImageInfo output{VK_NULL_HANDLE, frame.output, VK_IMAGE_LAYOUT_GENERAL};
  VkDescriptorBufferInfo counts{frame.sample_counts, 0, frame.sample_counts_range};
  VkWriteDescriptorSet writes[] = {descriptor_write(set, STRATA_BINDING_PARAMS),
                                   descriptor_write(set, STRATA_BINDING_RADIANCE),
                                   descriptor_write(set, STRATA_BINDING_SAMPLE_COUNTS)};
  writes[0].pBufferInfo = &params;
  writes[1].pImageInfo = &output;
  writes[2].pBufferInfo = &counts;
  vkUpdateDescriptorSets(device_, 3, writes, 0, nullptr);
}

}  // namespace strata
