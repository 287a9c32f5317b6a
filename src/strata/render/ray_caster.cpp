#include "strata/render/ray_caster.hpp"

#include <chrono>
#include <cmath>
#include <cstring>
#include <iterator>
#include <numeric>
#include <stdexcept>
#include <vector>

#include "strata/shaders/embedded_shaders.hpp"
#include "strata/partition/macro_cells.hpp"
#include "strata/core/preintegration.hpp"
#include "strata/render/brick_texels.hpp"
#include "strata/vk/compute_pipeline.hpp"
#include "strata/vk/vk_check.hpp"

namespace strata {
namespace {

constexpr uint32_t kWorkgroupSize = 16;  // 16 x 16: the best or tied-best shape on lavapipe

uint32_t group_count(int pixels) { return (uint32_t(pixels) + kWorkgroupSize - 1) / kWorkgroupSize; }

double elapsed_ms(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - since).count();
}

}  // namespace

struct RayCaster::BrickSlot {
  vk::Image image;
  vk::Image occupancy;  // R8 per macro cell of the step uploaded (macro_cells.hpp)
  vk::Owned<VkDescriptorPool> pool;
  VkDescriptorSet set = VK_NULL_HANDLE;
  vk::SyncPoint uploaded;   // transfer timeline: the texels are in place
  vk::SyncPoint last_read;  // compute timeline: the last render that samples this image
  bool acquire_pending = false;  // the compute queue still has to take ownership (other family)
  glm::dvec2 value_range{0.0, 1.0};  // of the step uploaded (float data maps each step's own range)
};

struct RayCaster::ResidentBrick {
  Volume info;  // dims, spacing, type and range of the whole volume; no voxels
  BrickRegion region;
  std::vector<BrickSlot> slots;
};

RayCaster::RayCaster(vk::Device& device, const TransferFunction& transfer_function, RayCastProgram program,
                     VolumeStorage storage, VkDeviceSize staging_slot_bytes)
    : device_(device),
      storage_(storage),
      program_(program),
      transfer_function_(transfer_function),
      transparency_(transfer_function),
      transfer_(device, staging_slot_bytes) {
  const std::vector<glm::vec4> table = transfer_function.table(kTransferTableSize);
  transfer_image_ = vk::Image(device, {VK_IMAGE_TYPE_1D, VK_FORMAT_R32G32B32A32_SFLOAT,
                                       {uint32_t(kTransferTableSize), 1, 1},
                                       VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT});
  vk::upload_image(device, transfer_image_, std::as_bytes(std::span(table)));
  // Every pipeline declares the pre-integrated table, so its binding always needs an image: a 2 x 2
  // stand-in until a render asks for pre-integration (ensure_preintegration).
  create_preintegration_image(std::vector<glm::vec4>(4, glm::vec4(0.0f)), 2);

  VkSamplerCreateInfo sampler{VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
  sampler.magFilter = sampler.minFilter = VK_FILTER_LINEAR;
  sampler.mipmapMode = VK_SAMPLER_MIPMAP_MODE_NEAREST;
  sampler.addressModeU = sampler.addressModeV = sampler.addressModeW = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
  VkSampler sampler_handle = VK_NULL_HANDLE;
  STRATA_VK(vkCreateSampler(device.get(), &sampler, nullptr, &sampler_handle));
  sampler_ = vk::Owned<VkSampler>(device.get(), sampler_handle);

  params_ = vk::Buffer(device, sizeof(shared::RayCastParams), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT,
                       vk::MemoryAccess::host_mapped);
  create_pipelines(program);
  commands_ = device.allocate_command_buffer();
}

RayCaster::RayCaster(vk::Device& device, const Volume& volume, const TransferFunction& transfer_function,
                     RayCastProgram program, VolumeStorage storage)
    : RayCaster(device, transfer_function, program, storage) {
  add_brick(volume, whole_volume_region(volume));
}

RayCaster::~RayCaster() = default;

// By binding number (ray_cast_params.h).
constexpr VkDescriptorType kBindings[] = {
    VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER,  // STRATA_BINDING_VOLUME
    VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER,  // STRATA_BINDING_TRANSFER_FUNCTION
    VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER,          // STRATA_BINDING_PARAMS
    VK_DESCRIPTOR_TYPE_STORAGE_IMAGE,           // STRATA_BINDING_RADIANCE
    VK_DESCRIPTOR_TYPE_STORAGE_BUFFER,          // STRATA_BINDING_SAMPLE_COUNTS
    VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER,  // STRATA_BINDING_OCCUPANCY
    VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER,  // STRATA_BINDING_PREINTEGRATED
};
static_assert(std::size(kBindings) == STRATA_BINDING_COUNT);

void RayCaster::create_pipelines(RayCastProgram) {
  VkDevice device = device_.get();
  set_layout_ = vk::make_descriptor_set_layout(device, kBindings);
  pipeline_layout_ = vk::make_pipeline_layout(device, set_layout_.get());
}

VkPipeline RayCaster::pipeline(unsigned variant) {
  vk::Owned<VkPipeline>& pipeline = pipelines_[variant];
  if (pipeline.get() != VK_NULL_HANDLE) return pipeline.get();
  bool renderer = program_ == RayCastProgram::emission_absorption;
  std::span<const uint32_t> code = renderer ? shaders::ray_cast() : shaders::sampling_loop();
  constexpr uint32_t kConstants = STRATA_CONSTANT_COUNT;
  VkBool32 constants[kConstants];
  VkSpecializationMapEntry entries[kConstants];
  for (uint32_t i = 0; i < kConstants; ++i) {
    constants[i] = (variant >> i) & 1u;
    entries[i] = {i, uint32_t(i * sizeof(VkBool32)), sizeof(VkBool32)};
  }
  VkSpecializationInfo specialization{kConstants, entries, sizeof(constants), constants};
  pipeline = vk::make_compute_pipeline(device_.get(), pipeline_layout_.get(), code,
                                       renderer ? &specialization : nullptr);
  return pipeline.get();
}

namespace {

VkWriteDescriptorSet descriptor_write(VkDescriptorSet set, uint32_t binding) {
  VkWriteDescriptorSet write{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
  write.dstSet = set;
  write.dstBinding = binding;
  write.descriptorCount = 1;
  write.descriptorType = kBindings[binding];
  return write;
}

}  // namespace

void RayCaster::create_preintegration_image(const std::vector<glm::vec4>& texels, int n) {
  preintegration_image_ = vk::Image(device_, {VK_IMAGE_TYPE_2D, VK_FORMAT_R32G32B32A32_SFLOAT,
                                              {uint32_t(n), uint32_t(n), 1},
                                              VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT});
  vk::upload_image(device_, preintegration_image_, std::as_bytes(std::span(texels)));
}

// The table costs about 120 ms to build and 16 MiB, so only casters that render with it pay. Called
// between frames: the renderer waits for each frame, so no pending dispatch reads the old set.
void RayCaster::ensure_preintegration() {
  if (preintegration_ready_) return;
  preintegration_ready_ = true;
  create_preintegration_image(preintegration_table(transfer_function_), kPreintegrationTableSize);
  for (const auto& brick : bricks_)
    for (const BrickSlot& slot : brick->slots) write_preintegration_descriptor(slot);
}

void RayCaster::write_preintegration_descriptor(const BrickSlot& slot) {
  VkDescriptorImageInfo table{sampler_.get(), preintegration_image_.view(), VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
  VkWriteDescriptorSet write = descriptor_write(slot.set, STRATA_BINDING_PREINTEGRATED);
  write.pImageInfo = &table;
  vkUpdateDescriptorSets(device_.get(), 1, &write, 0, nullptr);
}

int RayCaster::add_brick(const Volume& volume, const BrickRegion& region) {
  int handle = add_brick(volume, region, 1);
  upload(handle, 0, volume);
  warm_up(handle);
  return handle;
}

int RayCaster::add_brick(const Volume& volume, const BrickRegion& region, int slots) {
  uint32_t max_3d = device_.limits().maxImageDimension3D;
  glm::ivec3 size = region.resident_hi - region.resident_lo;
  if (uint32_t(glm::max(size.x, glm::max(size.y, size.z))) > max_3d)
    throw InputError("volume: a brick of " + std::to_string(size.x) + "x" + std::to_string(size.y) + "x" +
                     std::to_string(size.z) + " exceeds this device's 3D image limit of " + std::to_string(max_3d) +
                     " (use more bricks)");
  auto brick = std::make_unique<ResidentBrick>();
  brick->info = Volume{volume.dims, volume.spacing, volume.type, volume.value_range, {}};
  brick->region = region;
  brick->slots.resize(std::size_t(std::max(slots, 1)));
  for (BrickSlot& slot : brick->slots) {
    slot.image = vk::Image(device_, {VK_IMAGE_TYPE_3D, texture_format(volume.type, storage_),
                                     {uint32_t(size.x), uint32_t(size.y), uint32_t(size.z)},
                                     VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT});
    glm::ivec3 cells = macro_cells(size);
    slot.occupancy = vk::Image(device_, {VK_IMAGE_TYPE_3D, VK_FORMAT_R8_UNORM,
                                         {uint32_t(cells.x), uint32_t(cells.y), uint32_t(cells.z)},
                                         VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT});
    vk::DescriptorSet descriptors = vk::allocate_descriptor_set(device_.get(), set_layout_.get(), kBindings);
    slot.pool = std::move(descriptors.pool);
    slot.set = descriptors.set;
    VkDescriptorImageInfo volume_info{sampler_.get(), slot.image.view(), VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
    VkDescriptorImageInfo transfer{sampler_.get(), transfer_image_.view(), VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
    VkDescriptorBufferInfo params{params_.get(), 0, VK_WHOLE_SIZE};
    VkDescriptorImageInfo occupancy{sampler_.get(), slot.occupancy.view(), VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
    VkDescriptorImageInfo preintegrated{sampler_.get(), preintegration_image_.view(),
                                        VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
    VkWriteDescriptorSet writes[] = {descriptor_write(slot.set, STRATA_BINDING_VOLUME),
                                     descriptor_write(slot.set, STRATA_BINDING_TRANSFER_FUNCTION),
                                     descriptor_write(slot.set, STRATA_BINDING_PARAMS),
                                     descriptor_write(slot.set, STRATA_BINDING_OCCUPANCY),
                                     descriptor_write(slot.set, STRATA_BINDING_PREINTEGRATED)};
    writes[0].pImageInfo = &volume_info;
    writes[1].pImageInfo = &transfer;
    writes[2].pBufferInfo = &params;
    writes[3].pImageInfo = &occupancy;
    writes[4].pImageInfo = &preintegrated;
    vkUpdateDescriptorSets(device_.get(), 5, writes, 0, nullptr);
    // A brick added after the first frame (moved from a failed device) needs the current output too.
    if (output_image_.get() != VK_NULL_HANDLE) write_output_descriptors(slot);
  }
  std::lock_guard lock(slots_mutex_);
  bricks_.push_back(std::move(brick));
  return int(bricks_.size()) - 1;
}

std::size_t RayCaster::slot_bytes(int brick_handle) const {
  std::lock_guard lock(slots_mutex_);
  const ResidentBrick& brick = *bricks_.at(std::size_t(brick_handle));
  glm::ivec3 size = brick.region.resident_hi - brick.region.resident_lo;
  return resident_bytes(brick.info, brick.region, storage_, 0, size.z);
}

vk::SyncPoint RayCaster::upload(int brick_handle, int slot_index, const Volume& volume) {
  std::lock_guard one_upload_at_a_time(transfer_mutex_);
  ResidentBrick* brick;
  vk::SyncPoint last_read;
  {
    std::lock_guard lock(slots_mutex_);
    brick = bricks_.at(std::size_t(brick_handle)).get();
    last_read = brick->slots.at(std::size_t(slot_index)).last_read;
  }
  if (volume.dims != brick->info.dims || volume.type != brick->info.type)
    throw std::invalid_argument("RayCaster::upload: a volume of other dims or type than the brick's");
  const BrickRegion region = brick->region;
  const std::size_t slice = resident_bytes(volume, region, storage_, 0, 1);
  vk::SyncPoint done = transfer_.upload(
      brick->slots[std::size_t(slot_index)].image, slice,
      [&](int z_lo, int z_hi, std::span<std::byte> out) {
        write_resident_texels(volume, region, storage_, z_lo, z_hi, out);
      },
      std::span(&last_read, 1));
  done = upload_occupancy(*brick, brick->slots[std::size_t(slot_index)], volume, last_read);
  {
    std::lock_guard lock(slots_mutex_);
    BrickSlot& slot = brick->slots[std::size_t(slot_index)];
    slot.uploaded = done;
    slot.acquire_pending = transfer_.releases_ownership();
    slot.value_range = volume.value_range;
  }
  ++uploads_;
  return done;
}

// Classified on the uploading thread, after the texels' copies are submitted so the copy engine works
// meanwhile. Uploaded on the same transfer queue as the texels: its point comes after theirs on the
// queue's timeline, so one wait covers both. Its cost is a pass over the resident voxels.
vk::SyncPoint RayCaster::upload_occupancy(const ResidentBrick& brick, BrickSlot& slot, const Volume& volume,
                                          const vk::SyncPoint& last_read) {
  std::vector<std::uint8_t> occupancy = classify_macro_cells(macro_cell_ranges(volume, brick.region), transparency_);
  glm::ivec3 cells = macro_cells(brick.region.resident_hi - brick.region.resident_lo);
  std::size_t slice = std::size_t(cells.x) * std::size_t(cells.y);
  return transfer_.upload(
      slot.occupancy, slice,
      [&](int z_lo, int z_hi, std::span<std::byte> out) {
        std::memcpy(out.data(), occupancy.data() + std::size_t(z_lo) * slice, std::size_t(z_hi - z_lo) * slice);
      },
      std::span(&last_read, 1));
}

vk::UploadStats RayCaster::upload_stats() const {
  std::lock_guard lock(transfer_mutex_);
  return transfer_.stats();
}

// Lavapipe compiles a pipeline's shader at its first dispatch: pay that here, in start-up, so frame
// timings measure rendering alone.
unsigned RayCaster::pipeline_variant(const ResidentBrick& brick, const RenderSettings& settings) const {
  bool whole = brick.region.voxels_lo == glm::ivec3(0) && brick.region.voxels_hi == brick.info.dims;
  auto bit = [](bool on, unsigned constant) { return on ? 1u << constant : 0u; };
  return bit(!whole, STRATA_CONSTANT_BRICKED) | bit(settings.skipping, STRATA_CONSTANT_SKIPPING) |
         bit(settings.shading, STRATA_CONSTANT_SHADING) | bit(settings.preintegration, STRATA_CONSTANT_PREINTEGRATION) |
         bit(settings.filter == Filter::cubic, STRATA_CONSTANT_CUBIC);
}

void RayCaster::warm_up(int brick, int slot) { warm_up(brick, slot, RenderSettings{}); }

void RayCaster::warm_up(int brick, int slot, const RenderSettings& variant_settings) {
  const ResidentBrick& resident = *bricks_.at(std::size_t(brick));
  unsigned variant = pipeline_variant(resident, variant_settings);
  if (warmed_up_[variant]) return;
  warmed_up_[variant] = true;
  const Volume& volume = resident.info;
  Camera camera;
  camera.eye = glm::dvec3(0.0, -2.0 * glm::length(volume.extent()), 0.0);
  RenderSettings settings = variant_settings;
  settings.step = glm::length(volume.extent()) / 4.0;
  int dispatches = dispatches_;
  CameraRays rays = camera_rays(camera, 1, 1);
  Rect pixel{0, 0, 1, 1};
  render_partials(brick, slot, std::span(&rays, 1), 1, 1, std::span(&pixel, 1), settings);
  dispatches_ = dispatches;
}

void RayCaster::ensure_output(int width, int height) {
  if (width <= output_width_ && height <= output_height_) return;
  width = std::max(width, output_width_);
  height = std::max(height, output_height_);
  output_image_ = vk::Image(device_, {VK_IMAGE_TYPE_2D, VK_FORMAT_R32G32B32A32_SFLOAT,
                                      {uint32_t(width), uint32_t(height), 1},
                                      VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT});
  readback_ = vk::Buffer(device_, VkDeviceSize(width) * VkDeviceSize(height) * sizeof(glm::vec4),
                         VK_BUFFER_USAGE_TRANSFER_DST_BIT, vk::MemoryAccess::host_mapped);
  // Enough for two eyes whose rectangles together fill the output.
  sample_counts_ = vk::Buffer(device_, 2 * VkDeviceSize(group_count(width)) * group_count(height) * sizeof(uint32_t),
                              VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, vk::MemoryAccess::host_mapped);
  output_width_ = width;
  output_height_ = height;
  for (const auto& brick : bricks_)
    for (const BrickSlot& slot : brick->slots) write_output_descriptors(slot);
}

void RayCaster::write_output_descriptors(const BrickSlot& brick) {
  VkDescriptorImageInfo output{VK_NULL_HANDLE, output_image_.view(), VK_IMAGE_LAYOUT_GENERAL};
  VkDescriptorBufferInfo counts{sample_counts_.get(), 0, VK_WHOLE_SIZE};
  VkWriteDescriptorSet writes[] = {descriptor_write(brick.set, STRATA_BINDING_RADIANCE),
                                   descriptor_write(brick.set, STRATA_BINDING_SAMPLE_COUNTS)};
  writes[0].pImageInfo = &output;
  writes[1].pBufferInfo = &counts;
  vkUpdateDescriptorSets(device_.get(), 2, writes, 0, nullptr);
}

void RayCaster::record(VkPipeline pipeline, const BrickSlot& slot, std::span<const Rect> footprints, bool acquire) {
  VkCommandBuffer cb = commands_.get();
  commands_.begin();
  if (acquire) vk::acquire_uploaded_image(cb, device_, slot.image.get());
  if (acquire) vk::acquire_uploaded_image(cb, device_, slot.occupancy.get());
  // The previous frame's contents are discarded: UNDEFINED -> GENERAL, after the last copy read it.
  vk::image_barrier(cb, output_image_.get(), VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_GENERAL,
                    VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_NONE, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                    VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT);
  vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline);
  vkCmdBindDescriptorSets(cb, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline_layout_.get(), 0, 1, &slot.set, 0, nullptr);
  int most_width = 0, most_height = 0;
  for (const Rect& f : footprints) most_width = std::max(most_width, f.width), most_height = std::max(most_height, f.height);
  vkCmdDispatch(cb, group_count(most_width), group_count(most_height), uint32_t(footprints.size()));
  vk::image_barrier(cb, output_image_.get(), VK_IMAGE_LAYOUT_GENERAL, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                    VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                    VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_READ_BIT);
  // Each eye's rectangle is copied tightly packed, eye 1's after eye 0's (stored below it).
  VkBufferImageCopy regions[2] = {};
  uint32_t count = 0;
  VkDeviceSize offset = 0;
  int row = 0;
  for (const Rect& f : footprints) {
    if (!f.empty()) {
      VkBufferImageCopy& region = regions[count++];
      region.bufferOffset = offset;
      region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
      region.imageOffset = {0, row, 0};
      region.imageExtent = {uint32_t(f.width), uint32_t(f.height), 1};
    }
    offset += VkDeviceSize(f.area()) * sizeof(glm::vec4);
    row += f.height;
  }
  if (count > 0)
    vkCmdCopyImageToBuffer(cb, output_image_.get(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, readback_.get(), count,
                           regions);
  // Both the copied pixels and the shader's sample counts are read by the host after the wait.
  vk::memory_barrier(cb, VK_PIPELINE_STAGE_2_COPY_BIT | VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                     VK_ACCESS_2_TRANSFER_WRITE_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                     VK_PIPELINE_STAGE_2_HOST_BIT, VK_ACCESS_2_HOST_READ_BIT);
  commands_.end();
}

std::vector<PartialImage> RayCaster::render_partials(int brick_handle, std::span<const CameraRays> eyes, int width,
                                                     int height, std::span<const Rect> footprints,
                                                     const RenderSettings& settings, FrameTimings* timings) {
  return render_partials(brick_handle, 0, eyes, width, height, footprints, settings, timings);
}

std::vector<PartialImage> RayCaster::render_partials(int brick_handle, int slot_index,
                                                     std::span<const CameraRays> eyes, int width, int height,
                                                     std::span<const Rect> footprints,
                                                     const RenderSettings& settings, FrameTimings* timings) {
  if (settings.preintegration) ensure_preintegration();
  warm_up(brick_handle, slot_index, settings);
  ResidentBrick* resident;
  {
    std::lock_guard lock(slots_mutex_);
    resident = bricks_.at(std::size_t(brick_handle)).get();
  }
  const ResidentBrick& brick = *resident;
  BrickSlot& slot = resident->slots.at(std::size_t(slot_index));
  std::vector<PartialImage> partials;
  int most_width = 0, rows = 0;
  for (const Rect& f : footprints) {
    partials.push_back({brick_handle, f, {}});
    most_width = std::max(most_width, f.width);
    rows += f.height;
  }
  if (timings != nullptr) *timings = {};
  if (most_width == 0 || rows == 0) return partials;
  vk::SyncPoint uploaded;
  Volume info;
  bool acquire = false;
  {
    std::lock_guard lock(slots_mutex_);
    uploaded = slot.uploaded;
    info = brick.info;
    info.value_range = slot.value_range;
    acquire = std::exchange(slot.acquire_pending, false);
  }
  if (uploaded.value == 0) throw std::logic_error("RayCaster: rendering a slot that was never uploaded");
  // The device waits for the upload by itself; waiting here as well only measures how long the render
  // could not start (an upload that was not done in time), which the residency benchmarks report.
  auto wait_start = std::chrono::steady_clock::now();
  device_.wait(uploaded);
  double upload_wait_ms = elapsed_ms(wait_start);

  shared::RayCastParams params = make_ray_cast_params(info, brick.region, eyes, width, height, footprints, settings);
  ensure_output(most_width, rows);
  std::memcpy(params_.mapped(), &params, sizeof(params));
  record(pipeline(pipeline_variant(brick, settings)), slot, footprints, acquire);

  auto start = std::chrono::steady_clock::now();
  vk::SyncPoint rendered = device_.submit(commands_, std::span(&uploaded, 1));
  {
    std::lock_guard lock(slots_mutex_);
    slot.last_read = rendered;
  }
  device_.wait(rendered);
  ++dispatches_;
  double render_ms = elapsed_ms(start);

  start = std::chrono::steady_clock::now();
  const glm::vec4* pixels = reinterpret_cast<const glm::vec4*>(readback_.mapped());
  for (PartialImage& partial : partials) {
    partial.pixels.assign(pixels, pixels + partial.rect.area());
    pixels += partial.rect.area();
  }
  int most_height = 0;
  for (const Rect& f : footprints) most_height = std::max(most_height, f.height);
  const auto* counts = reinterpret_cast<const uint32_t*>(sample_counts_.mapped());
  std::size_t groups = std::size_t(group_count(most_width)) * group_count(most_height) * footprints.size();
  uint64_t samples = std::accumulate(counts, counts + groups, uint64_t(0));
  if (timings != nullptr) *timings = {upload_wait_ms, render_ms, elapsed_ms(start), samples};
  return partials;
}

PartialImage RayCaster::render_partial(int brick_handle, const CameraRays& rays, int width, int height,
                                       Rect footprint, const RenderSettings& settings, FrameTimings* timings) {
  return std::move(render_partials(brick_handle, std::span(&rays, 1), width, height, std::span(&footprint, 1),
                                   settings, timings)
                       .front());
}

Image RayCaster::render(const CameraRays& rays, int width, int height, const RenderSettings& settings,
                        FrameTimings* timings) {
  PartialImage partial = render_partial(0, rays, width, height, Rect{0, 0, width, height}, settings, timings);
  Image image(width, height);
  image.pixels = std::move(partial.pixels);
  return image;
}

}  // namespace strata
