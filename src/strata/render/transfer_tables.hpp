#pragma once
// The transfer function as the ray caster samples it on one device: the point table (1D), the
// pre-integrated table (2D; a 2 x 2 stand-in until a render asks for pre-integration, since every
// pipeline declares its binding) and the one sampler every binding of the ray caster uses.
// Used from one host thread at a time.
#include "strata/core/transfer_function.hpp"
#include "strata/vk/device.hpp"
#include "strata/vk/gpu_resources.hpp"
#include "strata/vk/vk_owner.hpp"

namespace strata {

class TransferTables {
 public:
  TransferTables(vk::Device& device, const TransferFunction& transfer_function);

  VkSampler sampler() const { return sampler_.get(); }
  VkImageView point_table() const { return point_table_.view(); }
  int point_texels() const { return point_texels_; }  // transfer_table_size of the transfer function
  VkImageView preintegrated_table() const { return preintegrated_.view(); }
  // Builds the pre-integrated table once (about 120 ms and 16 MiB, so only casters that render with it
  // pay). Returns true when it was built now: the descriptors naming the stand-in must be written
  // again, which the caller may do only while no submitted work reads them.
  bool ensure_preintegration();
  // Another transfer function: a new point table, and the pre-integrated one back to its stand-in
  // until a render asks for it again. The sampler stays. Call only while no submitted work reads the
  // tables; the descriptors naming them must be written again (SlotBindings::write_transfer_tables).
  void set(const TransferFunction& transfer_function);

 private:
  void upload_preintegrated(const std::vector<glm::vec4>& texels, int n);

  vk::Device& device_;
  TransferFunction transfer_function_;
  int point_texels_ = 0;
  vk::Image point_table_;
  vk::Image preintegrated_;
  bool preintegration_ready_ = false;
  vk::Owned<VkSampler> sampler_;
};

}  // namespace strata
