// VK_LAYER_STRATA_queue_family_shim: a test-only Vulkan layer that makes a driver with one queue family
// (Mesa's lavapipe) look like a GPU with a copy engine, so that Strata's transfer-family path and its
// queue-family ownership transfers run, under the Khronos validation layer, in CI (docs/copy-engine.md).
//
// What the layers above it (validation, then Strata) see: the driver's family 0, unchanged, and one more
// family, 1, with VK_QUEUE_TRANSFER_BIT only and one queue. Every presented queue is a wrapper handle of
// its own (VkQueue is dispatchable: the wrapper's first word is the loader's dispatch data) that maps to
// the driver's queue (0, 0); submits through any wrapper take one lock per driver queue. Family indices
// are rewritten on the way down (queue creation, command pools, barriers, sharing modes): both presented
// families become the driver's family 0, so a release/acquire pair becomes two ordinary barriers there.
//
// Built twice from this file. With STRATA_QFSHIM_DROP_RELEASE it is instead
// VK_LAYER_STRATA_drop_release, a fault layer meant to sit ABOVE validation: it turns every barrier that
// releases ownership from the transfer-only family (src 1, dst 0) into a barrier without ownership
// transfer, so that validation must report the acquire that follows it (tests/copy_engine_tests.sh).
#include <vulkan/vk_layer.h>
#include <vulkan/vulkan.h>

#include <cstring>
#include <memory>
#include <mutex>
#include <unordered_map>
#include <vector>

namespace {

constexpr uint32_t kTransferFamily = 1;  // the presented transfer-only family
constexpr uint32_t kPresentedFamilies = 2;

void* dispatch_key(const void* handle) { return *static_cast<void* const*>(handle); }

struct InstanceData {
  PFN_vkGetInstanceProcAddr next_gipa = nullptr;
  VkInstance instance = VK_NULL_HANDLE;
  PFN_vkDestroyInstance destroy = nullptr;
  PFN_vkGetPhysicalDeviceQueueFamilyProperties family_properties = nullptr;
  PFN_vkGetPhysicalDeviceQueueFamilyProperties2 family_properties2 = nullptr;
  PFN_vkGetPhysicalDeviceSurfaceSupportKHR surface_support = nullptr;
};

struct DeviceData;

// A presented queue: the loader's dispatch pointer first, as in every dispatchable handle.
struct QueueWrapper {
  void* loader_data = nullptr;
  VkQueue real = VK_NULL_HANDLE;
  DeviceData* device = nullptr;
};

struct DeviceData {
  VkDevice device = VK_NULL_HANDLE;
  PFN_vkGetDeviceProcAddr next_gdpa = nullptr;
  PFN_vkSetDeviceLoaderData set_loader_data = nullptr;
  std::mutex real_queue_mutex;  // the one driver queue behind every wrapper
  std::mutex wrappers_mutex;
  std::unordered_map<uint64_t, std::unique_ptr<QueueWrapper>> wrappers;  // key: family << 32 | index
#define STRATA_QFSHIM_DEVICE_FUNCTIONS(X)                                                                    \
  X(DestroyDevice) X(GetDeviceQueue) X(GetDeviceQueue2) X(QueueSubmit) X(QueueSubmit2) X(QueueWaitIdle)     \
  X(QueueBindSparse) X(QueuePresentKHR) X(DeviceWaitIdle) X(CreateCommandPool) X(CmdPipelineBarrier)        \
  X(CmdPipelineBarrier2) X(CmdWaitEvents) X(CmdWaitEvents2) X(CreateBuffer) X(CreateImage) X(CreateSwapchainKHR)
#define STRATA_QFSHIM_MEMBER(name) PFN_vk##name name = nullptr;
  STRATA_QFSHIM_DEVICE_FUNCTIONS(STRATA_QFSHIM_MEMBER)
};
#define STRATA_QFSHIM_LOAD(name) data->name = reinterpret_cast<PFN_vk##name>(gdpa(*device, "vk" #name));

std::mutex g_mutex;
std::unordered_map<void*, std::unique_ptr<InstanceData>> g_instances;
std::unordered_map<void*, std::unique_ptr<DeviceData>> g_devices;

InstanceData& instance_of(const void* handle) {
  std::lock_guard lock(g_mutex);
  return *g_instances.at(dispatch_key(handle));
}

DeviceData& device_of(const void* handle) {
  std::lock_guard lock(g_mutex);
  return *g_devices.at(dispatch_key(handle));
}

template <class Info>
Info* find_layer_info(const void* next, VkStructureType type, VkLayerFunction function) {
  auto* info = static_cast<Info*>(const_cast<void*>(next));
  while (info && !(info->sType == type && info->function == function))
    info = static_cast<Info*>(const_cast<void*>(info->pNext));
  return info;
}

// ---- the fault layer's one rewrite, and the shim's family map

#ifdef STRATA_QFSHIM_DROP_RELEASE
// The mistake of writing IGNORED for the families of the release: its layout change stays, and happens
// on the transfer queue without a transfer of ownership.
template <class Barrier>
void map_family(Barrier& b) {
  if (b.srcQueueFamilyIndex == kTransferFamily && b.dstQueueFamilyIndex == 0)
    b.srcQueueFamilyIndex = b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
}
#else
uint32_t real_family(uint32_t family) { return family < kPresentedFamilies ? 0 : family; }

template <class Barrier>
void map_family(Barrier& b) {
  b.srcQueueFamilyIndex = real_family(b.srcQueueFamilyIndex);
  b.dstQueueFamilyIndex = real_family(b.dstQueueFamilyIndex);
}
#endif

template <class Barrier>
std::vector<Barrier> mapped(const Barrier* barriers, uint32_t count) {
  std::vector<Barrier> out(barriers, barriers + count);
  for (Barrier& b : out) map_family(b);
  return out;
}

// The barriers of dependency infos, mapped; `storage` keeps the arrays alive for the call.
struct MappedDependencies {
  std::vector<VkDependencyInfo> infos;
  std::vector<std::vector<VkBufferMemoryBarrier2>> buffers;
  std::vector<std::vector<VkImageMemoryBarrier2>> images;
};

MappedDependencies map_dependencies(const VkDependencyInfo* infos, uint32_t count) {
  MappedDependencies out;
  out.infos.assign(infos, infos + count);
  for (VkDependencyInfo& info : out.infos) {
    out.buffers.push_back(mapped(info.pBufferMemoryBarriers, info.bufferMemoryBarrierCount));
    out.images.push_back(mapped(info.pImageMemoryBarriers, info.imageMemoryBarrierCount));
    info.pBufferMemoryBarriers = out.buffers.back().data();
    info.pImageMemoryBarriers = out.images.back().data();
  }
  return out;
}

// ---- barriers (both layers)

VKAPI_ATTR void VKAPI_CALL CmdPipelineBarrier2(VkCommandBuffer cb, const VkDependencyInfo* info) {
  MappedDependencies m = map_dependencies(info, 1);
  device_of(cb).CmdPipelineBarrier2(cb, m.infos.data());
}

VKAPI_ATTR void VKAPI_CALL CmdWaitEvents2(VkCommandBuffer cb, uint32_t count, const VkEvent* events,
                                          const VkDependencyInfo* infos) {
  MappedDependencies m = map_dependencies(infos, count);
  device_of(cb).CmdWaitEvents2(cb, count, events, m.infos.data());
}

VKAPI_ATTR void VKAPI_CALL CmdPipelineBarrier(VkCommandBuffer cb, VkPipelineStageFlags src, VkPipelineStageFlags dst,
                                              VkDependencyFlags flags, uint32_t memory_count,
                                              const VkMemoryBarrier* memory, uint32_t buffer_count,
                                              const VkBufferMemoryBarrier* buffers, uint32_t image_count,
                                              const VkImageMemoryBarrier* images) {
  auto b = mapped(buffers, buffer_count);
  auto i = mapped(images, image_count);
  device_of(cb).CmdPipelineBarrier(cb, src, dst, flags, memory_count, memory, buffer_count, b.data(), image_count,
                                   i.data());
}

VKAPI_ATTR void VKAPI_CALL CmdWaitEvents(VkCommandBuffer cb, uint32_t event_count, const VkEvent* events,
                                         VkPipelineStageFlags src, VkPipelineStageFlags dst, uint32_t memory_count,
                                         const VkMemoryBarrier* memory, uint32_t buffer_count,
                                         const VkBufferMemoryBarrier* buffers, uint32_t image_count,
                                         const VkImageMemoryBarrier* images) {
  auto b = mapped(buffers, buffer_count);
  auto i = mapped(images, image_count);
  device_of(cb).CmdWaitEvents(cb, event_count, events, src, dst, memory_count, memory, buffer_count, b.data(),
                              image_count, i.data());
}

#ifndef STRATA_QFSHIM_DROP_RELEASE

// ---- physical device: the presented families

VkQueueFamilyProperties transfer_only(VkQueueFamilyProperties real) {
  real.queueFlags = VK_QUEUE_TRANSFER_BIT;
  real.queueCount = 1;
  return real;
}

VKAPI_ATTR void VKAPI_CALL GetPhysicalDeviceQueueFamilyProperties(VkPhysicalDevice physical, uint32_t* count,
                                                                  VkQueueFamilyProperties* properties) {
  InstanceData& inst = instance_of(physical);
  if (!properties) {
    *count = kPresentedFamilies;
    return;
  }
  uint32_t one = 1;
  VkQueueFamilyProperties real{};
  inst.family_properties(physical, &one, &real);
  VkQueueFamilyProperties presented[kPresentedFamilies] = {real, transfer_only(real)};
  *count = std::min(*count, kPresentedFamilies);
  std::memcpy(properties, presented, *count * sizeof(VkQueueFamilyProperties));
}

VKAPI_ATTR void VKAPI_CALL GetPhysicalDeviceQueueFamilyProperties2(VkPhysicalDevice physical, uint32_t* count,
                                                                   VkQueueFamilyProperties2* properties) {
  InstanceData& inst = instance_of(physical);
  if (!properties) {
    *count = kPresentedFamilies;
    return;
  }
  *count = std::min(*count, kPresentedFamilies);
  // Each presented family asks the driver for family 0, so that the caller's pNext chains are filled.
  for (uint32_t i = 0; i < *count; ++i) {
    uint32_t one = 1;
    inst.family_properties2(physical, &one, &properties[i]);
  }
  if (*count > kTransferFamily)
    properties[kTransferFamily].queueFamilyProperties = transfer_only(properties[kTransferFamily].queueFamilyProperties);
}

VKAPI_ATTR VkResult VKAPI_CALL GetPhysicalDeviceSurfaceSupportKHR(VkPhysicalDevice physical, uint32_t family,
                                                                  VkSurfaceKHR surface, VkBool32* supported) {
  if (family == kTransferFamily) {  // a copy engine does not present
    *supported = VK_FALSE;
    return VK_SUCCESS;
  }
  return instance_of(physical).surface_support(physical, real_family(family), surface, supported);
}

// ---- queues: wrappers in, the driver's queue out, one lock for it

QueueWrapper& wrapper_of(VkQueue queue) { return *reinterpret_cast<QueueWrapper*>(queue); }

VkQueue wrap(DeviceData& data, uint32_t family, uint32_t index) {
  std::lock_guard lock(data.wrappers_mutex);
  std::unique_ptr<QueueWrapper>& w = data.wrappers[uint64_t(family) << 32 | index];
  if (!w) {
    w = std::make_unique<QueueWrapper>();
    data.GetDeviceQueue(data.device, 0, 0, &w->real);
    w->device = &data;
    data.set_loader_data(data.device, w.get());
  }
  return reinterpret_cast<VkQueue>(w.get());
}

VKAPI_ATTR void VKAPI_CALL GetDeviceQueue(VkDevice device, uint32_t family, uint32_t index, VkQueue* queue) {
  *queue = wrap(device_of(device), family, index);
}

VKAPI_ATTR void VKAPI_CALL GetDeviceQueue2(VkDevice device, const VkDeviceQueueInfo2* info, VkQueue* queue) {
  *queue = wrap(device_of(device), info->queueFamilyIndex, info->queueIndex);
}

VKAPI_ATTR VkResult VKAPI_CALL QueueSubmit(VkQueue queue, uint32_t count, const VkSubmitInfo* submits, VkFence fence) {
  QueueWrapper& w = wrapper_of(queue);
  std::lock_guard lock(w.device->real_queue_mutex);
  return w.device->QueueSubmit(w.real, count, submits, fence);
}

VKAPI_ATTR VkResult VKAPI_CALL QueueSubmit2(VkQueue queue, uint32_t count, const VkSubmitInfo2* submits,
                                            VkFence fence) {
  QueueWrapper& w = wrapper_of(queue);
  std::lock_guard lock(w.device->real_queue_mutex);
  return w.device->QueueSubmit2(w.real, count, submits, fence);
}

VKAPI_ATTR VkResult VKAPI_CALL QueueBindSparse(VkQueue queue, uint32_t count, const VkBindSparseInfo* binds,
                                               VkFence fence) {
  QueueWrapper& w = wrapper_of(queue);
  std::lock_guard lock(w.device->real_queue_mutex);
  return w.device->QueueBindSparse(w.real, count, binds, fence);
}

VKAPI_ATTR VkResult VKAPI_CALL QueueWaitIdle(VkQueue queue) {
  QueueWrapper& w = wrapper_of(queue);
  std::lock_guard lock(w.device->real_queue_mutex);
  return w.device->QueueWaitIdle(w.real);
}

VKAPI_ATTR VkResult VKAPI_CALL QueuePresentKHR(VkQueue queue, const VkPresentInfoKHR* present) {
  QueueWrapper& w = wrapper_of(queue);
  std::lock_guard lock(w.device->real_queue_mutex);
  return w.device->QueuePresentKHR(w.real, present);
}

// The application locks each presented queue; the driver needs its one queue locked too.
VKAPI_ATTR VkResult VKAPI_CALL DeviceWaitIdle(VkDevice device) {
  DeviceData& data = device_of(device);
  std::lock_guard lock(data.real_queue_mutex);
  return data.DeviceWaitIdle(device);
}

// ---- family indices in objects

VKAPI_ATTR VkResult VKAPI_CALL CreateCommandPool(VkDevice device, const VkCommandPoolCreateInfo* create,
                                                 const VkAllocationCallbacks* allocator, VkCommandPool* pool) {
  VkCommandPoolCreateInfo real = *create;
  real.queueFamilyIndex = real_family(real.queueFamilyIndex);
  return device_of(device).CreateCommandPool(device, &real, allocator, pool);
}

// CONCURRENT over the presented families is one family on the driver, where CONCURRENT needs two.
void collapse_sharing(VkSharingMode& mode, uint32_t& count, const uint32_t*& indices) {
  if (mode != VK_SHARING_MODE_CONCURRENT) return;
  for (uint32_t i = 0; i < count; ++i)
    if (real_family(indices[i]) != 0) return;  // a family the shim does not present: leave it to the driver
  mode = VK_SHARING_MODE_EXCLUSIVE;
  count = 0;
  indices = nullptr;
}

VKAPI_ATTR VkResult VKAPI_CALL CreateBuffer(VkDevice device, const VkBufferCreateInfo* create,
                                            const VkAllocationCallbacks* allocator, VkBuffer* buffer) {
  VkBufferCreateInfo real = *create;
  collapse_sharing(real.sharingMode, real.queueFamilyIndexCount, real.pQueueFamilyIndices);
  return device_of(device).CreateBuffer(device, &real, allocator, buffer);
}

VKAPI_ATTR VkResult VKAPI_CALL CreateImage(VkDevice device, const VkImageCreateInfo* create,
                                           const VkAllocationCallbacks* allocator, VkImage* image) {
  VkImageCreateInfo real = *create;
  collapse_sharing(real.sharingMode, real.queueFamilyIndexCount, real.pQueueFamilyIndices);
  return device_of(device).CreateImage(device, &real, allocator, image);
}

VKAPI_ATTR VkResult VKAPI_CALL CreateSwapchainKHR(VkDevice device, const VkSwapchainCreateInfoKHR* create,
                                                  const VkAllocationCallbacks* allocator, VkSwapchainKHR* swapchain) {
  VkSwapchainCreateInfoKHR real = *create;
  collapse_sharing(real.imageSharingMode, real.queueFamilyIndexCount, real.pQueueFamilyIndices);
  return device_of(device).CreateSwapchainKHR(device, &real, allocator, swapchain);
}

#endif

// ---- device creation (both layers): the shim gives the driver only its queue (0, 0) for every
// presented queue; the fault layer passes the create info through

VKAPI_ATTR VkResult VKAPI_CALL CreateDevice(VkPhysicalDevice physical, const VkDeviceCreateInfo* create,
                                            const VkAllocationCallbacks* allocator, VkDevice* device) {
  auto* link = find_layer_info<VkLayerDeviceCreateInfo>(create->pNext, VK_STRUCTURE_TYPE_LOADER_DEVICE_CREATE_INFO,
                                                        VK_LAYER_LINK_INFO);
  if (!link) return VK_ERROR_INITIALIZATION_FAILED;
  PFN_vkGetInstanceProcAddr gipa = link->u.pLayerInfo->pfnNextGetInstanceProcAddr;
  PFN_vkGetDeviceProcAddr gdpa = link->u.pLayerInfo->pfnNextGetDeviceProcAddr;
  link->u.pLayerInfo = link->u.pLayerInfo->pNext;
  auto next_create = reinterpret_cast<PFN_vkCreateDevice>(gipa(instance_of(physical).instance, "vkCreateDevice"));

#ifdef STRATA_QFSHIM_DROP_RELEASE
  VkResult result = next_create(physical, create, allocator, device);
#else
  auto* callback = find_layer_info<VkLayerDeviceCreateInfo>(
      create->pNext, VK_STRUCTURE_TYPE_LOADER_DEVICE_CREATE_INFO, VK_LOADER_DATA_CALLBACK);
  if (!callback) return VK_ERROR_INITIALIZATION_FAILED;
  // One create info for the driver's family 0 with its first queue, whatever the caller asked for (the
  // driver must not see a family twice, nor family 1 at all).
  if (create->queueCreateInfoCount == 0) return VK_ERROR_INITIALIZATION_FAILED;
  VkDeviceQueueCreateInfo queue = create->pQueueCreateInfos[0];
  queue.queueFamilyIndex = 0;
  queue.queueCount = 1;
  VkDeviceCreateInfo real = *create;
  real.queueCreateInfoCount = 1;
  real.pQueueCreateInfos = &queue;
  VkResult result = next_create(physical, &real, allocator, device);
#endif
  if (result != VK_SUCCESS) return result;

  auto data = std::make_unique<DeviceData>();
  data->device = *device;
  data->next_gdpa = gdpa;
#ifndef STRATA_QFSHIM_DROP_RELEASE
  data->set_loader_data = callback->u.pfnSetDeviceLoaderData;
#endif
  STRATA_QFSHIM_DEVICE_FUNCTIONS(STRATA_QFSHIM_LOAD)
  std::lock_guard lock(g_mutex);
  g_devices[dispatch_key(*device)] = std::move(data);
  return VK_SUCCESS;
}

VKAPI_ATTR void VKAPI_CALL DestroyDevice(VkDevice device, const VkAllocationCallbacks* allocator) {
  std::unique_ptr<DeviceData> data;
  {
    std::lock_guard lock(g_mutex);
    auto it = g_devices.find(dispatch_key(device));
    if (it == g_devices.end()) return;
    data = std::move(it->second);
    g_devices.erase(it);
  }
  data->DestroyDevice(device, allocator);
}

// ---- instance and the entry points

VKAPI_ATTR VkResult VKAPI_CALL CreateInstance(const VkInstanceCreateInfo* create,
                                              const VkAllocationCallbacks* allocator, VkInstance* instance) {
  auto* link = find_layer_info<VkLayerInstanceCreateInfo>(
      create->pNext, VK_STRUCTURE_TYPE_LOADER_INSTANCE_CREATE_INFO, VK_LAYER_LINK_INFO);
  if (!link) return VK_ERROR_INITIALIZATION_FAILED;
  PFN_vkGetInstanceProcAddr gipa = link->u.pLayerInfo->pfnNextGetInstanceProcAddr;
  link->u.pLayerInfo = link->u.pLayerInfo->pNext;
  auto next_create = reinterpret_cast<PFN_vkCreateInstance>(gipa(VK_NULL_HANDLE, "vkCreateInstance"));
  VkResult result = next_create(create, allocator, instance);
  if (result != VK_SUCCESS) return result;
  auto data = std::make_unique<InstanceData>();
  data->next_gipa = gipa;
  data->instance = *instance;
  data->destroy = reinterpret_cast<PFN_vkDestroyInstance>(gipa(*instance, "vkDestroyInstance"));
  data->family_properties = reinterpret_cast<PFN_vkGetPhysicalDeviceQueueFamilyProperties>(
      gipa(*instance, "vkGetPhysicalDeviceQueueFamilyProperties"));
  data->family_properties2 = reinterpret_cast<PFN_vkGetPhysicalDeviceQueueFamilyProperties2>(
      gipa(*instance, "vkGetPhysicalDeviceQueueFamilyProperties2"));
  data->surface_support = reinterpret_cast<PFN_vkGetPhysicalDeviceSurfaceSupportKHR>(
      gipa(*instance, "vkGetPhysicalDeviceSurfaceSupportKHR"));
  std::lock_guard lock(g_mutex);
  g_instances[dispatch_key(*instance)] = std::move(data);
  return VK_SUCCESS;
}

VKAPI_ATTR void VKAPI_CALL DestroyInstance(VkInstance instance, const VkAllocationCallbacks* allocator) {
  std::unique_ptr<InstanceData> data;
  {
    std::lock_guard lock(g_mutex);
    auto it = g_instances.find(dispatch_key(instance));
    if (it == g_instances.end()) return;
    data = std::move(it->second);
    g_instances.erase(it);
  }
  data->destroy(instance, allocator);
}

struct Intercept {
  const char* name;
  PFN_vkVoidFunction function;
};

#define STRATA_QFSHIM_ENTRY(name) {"vk" #name, reinterpret_cast<PFN_vkVoidFunction>(&name)},
#define STRATA_QFSHIM_ALIAS(alias, name) {"vk" #alias, reinterpret_cast<PFN_vkVoidFunction>(&name)},

const Intercept kDeviceIntercepts[] = {
    STRATA_QFSHIM_ENTRY(DestroyDevice) STRATA_QFSHIM_ENTRY(CmdPipelineBarrier)
    STRATA_QFSHIM_ENTRY(CmdPipelineBarrier2) STRATA_QFSHIM_ALIAS(CmdPipelineBarrier2KHR, CmdPipelineBarrier2)
    STRATA_QFSHIM_ENTRY(CmdWaitEvents) STRATA_QFSHIM_ENTRY(CmdWaitEvents2)
    STRATA_QFSHIM_ALIAS(CmdWaitEvents2KHR, CmdWaitEvents2)
#ifndef STRATA_QFSHIM_DROP_RELEASE
    STRATA_QFSHIM_ENTRY(GetDeviceQueue) STRATA_QFSHIM_ENTRY(GetDeviceQueue2) STRATA_QFSHIM_ENTRY(QueueSubmit)
    STRATA_QFSHIM_ENTRY(QueueSubmit2) STRATA_QFSHIM_ALIAS(QueueSubmit2KHR, QueueSubmit2)
    STRATA_QFSHIM_ENTRY(QueueWaitIdle) STRATA_QFSHIM_ENTRY(QueueBindSparse) STRATA_QFSHIM_ENTRY(QueuePresentKHR)
    STRATA_QFSHIM_ENTRY(DeviceWaitIdle) STRATA_QFSHIM_ENTRY(CreateCommandPool) STRATA_QFSHIM_ENTRY(CreateBuffer)
    STRATA_QFSHIM_ENTRY(CreateImage) STRATA_QFSHIM_ENTRY(CreateSwapchainKHR)
#endif
};

const Intercept kInstanceIntercepts[] = {
    STRATA_QFSHIM_ENTRY(CreateInstance) STRATA_QFSHIM_ENTRY(DestroyInstance) STRATA_QFSHIM_ENTRY(CreateDevice)
#ifndef STRATA_QFSHIM_DROP_RELEASE
    STRATA_QFSHIM_ENTRY(GetPhysicalDeviceQueueFamilyProperties)
    STRATA_QFSHIM_ENTRY(GetPhysicalDeviceQueueFamilyProperties2)
    STRATA_QFSHIM_ALIAS(GetPhysicalDeviceQueueFamilyProperties2KHR, GetPhysicalDeviceQueueFamilyProperties2)
    STRATA_QFSHIM_ENTRY(GetPhysicalDeviceSurfaceSupportKHR)
#endif
};

PFN_vkVoidFunction find(const Intercept* table, std::size_t size, const char* name) {
  for (std::size_t i = 0; i < size; ++i)
    if (std::strcmp(table[i].name, name) == 0) return table[i].function;
  return nullptr;
}

// The layer's own names: the exported vkGetInstanceProcAddr would resolve to the loader's (already in the
// global namespace) if this library took its address through the exported symbol.
VKAPI_ATTR PFN_vkVoidFunction VKAPI_CALL layer_gdpa(VkDevice device, const char* name) {
  if (auto f = find(kDeviceIntercepts, std::size(kDeviceIntercepts), name)) {
    // Only what the device below has: a layer must not offer an entry point the driver lacks.
    DeviceData& data = device_of(device);
    return data.next_gdpa(device, name) ? f : nullptr;
  }
  return device_of(device).next_gdpa(device, name);
}

VKAPI_ATTR PFN_vkVoidFunction VKAPI_CALL layer_gipa(VkInstance instance, const char* name) {
  if (std::strcmp(name, "vkGetInstanceProcAddr") == 0) return reinterpret_cast<PFN_vkVoidFunction>(&layer_gipa);
  if (std::strcmp(name, "vkGetDeviceProcAddr") == 0) return reinterpret_cast<PFN_vkVoidFunction>(&layer_gdpa);
  if (auto f = find(kInstanceIntercepts, std::size(kInstanceIntercepts), name)) return f;
  if (instance == VK_NULL_HANDLE) return nullptr;
  if (auto f = find(kDeviceIntercepts, std::size(kDeviceIntercepts), name)) return f;
  return instance_of(instance).next_gipa(instance, name);
}

}  // namespace

extern "C" {

VK_LAYER_EXPORT VKAPI_ATTR PFN_vkVoidFunction VKAPI_CALL vkGetDeviceProcAddr(VkDevice device, const char* name) {
  return layer_gdpa(device, name);
}

VK_LAYER_EXPORT VKAPI_ATTR PFN_vkVoidFunction VKAPI_CALL vkGetInstanceProcAddr(VkInstance instance, const char* name) {
  return layer_gipa(instance, name);
}

VK_LAYER_EXPORT VKAPI_ATTR VkResult VKAPI_CALL vkNegotiateLoaderLayerInterfaceVersion(VkNegotiateLayerInterface* v) {
  if (v->sType != LAYER_NEGOTIATE_INTERFACE_STRUCT) return VK_ERROR_INITIALIZATION_FAILED;
  if (v->loaderLayerInterfaceVersion > 2) v->loaderLayerInterfaceVersion = 2;
  v->pfnGetInstanceProcAddr = &layer_gipa;
  v->pfnGetDeviceProcAddr = &layer_gdpa;
  v->pfnGetPhysicalDeviceProcAddr = nullptr;
  return VK_SUCCESS;
}

}  // extern "C"
