#include "strata/render/device_pool.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "strata/core/errors.hpp"
#include "strata/vk/vk_check.hpp"

namespace strata {

DevicePool::DevicePool(const vk::Instance& instance, int devices, const std::optional<FaultInjection>& fault,
                       std::span<vk::Device* const> adopted)
    : fault_(fault) {
  if (adopted.size() > std::size_t(devices))
    throw std::invalid_argument(std::to_string(devices) + " devices asked for but " + std::to_string(adopted.size()) +
                                " adopted devices given");
  for (int i = 0; i < devices; ++i) {
    auto member = std::make_unique<Member>();
    if (std::size_t(i) >= adopted.size()) {
      member->owned = std::make_unique<vk::Device>(instance, std::size_t(i));  // round-robin over GPUs
      member->device = member->owned.get();
    } else if ((member->device = adopted[std::size_t(i)]) == nullptr) {
      throw std::invalid_argument("adopted device " + std::to_string(i) + " is null");
    }
    if (fault && std::find(fault->devices.begin(), fault->devices.end(), i) != fault->devices.end())
      member->fault = fault->kind;
    member->thread = std::make_unique<WorkerThread>();
    members_.push_back(std::move(member));
  }
}

std::vector<int> DevicePool::alive_devices() const {
  std::vector<int> alive;
  for (int i = 0; i < size(); ++i)
    if (members_[std::size_t(i)]->alive) alive.push_back(i);
  return alive;
}

std::vector<int> DevicePool::working_devices() const {
  std::vector<int> working;
  for (int i : alive_devices())
    if (lane(i) != nullptr && lane(i)->has_bricks()) working.push_back(i);
  return working;
}

void DevicePool::inject_fault(int i) {
  Member& member = *members_.at(std::size_t(i));
  if (!member.fault || fault_->frame != frames_) return;
  FaultKind kind = *std::exchange(member.fault, std::nullopt);
  if (kind == FaultKind::device_lost) throw vk::DeviceLostError(VK_ERROR_DEVICE_LOST, "injected: device lost");
  throw vk::OutOfDeviceMemoryError(VK_ERROR_OUT_OF_DEVICE_MEMORY, "injected: out of device memory");
}

DevicePool::Round DevicePool::run(std::span<const int> devices, const std::function<void(DeviceLane&)>& job) {
  for (int i : devices) {
    DeviceLane* lane = this->lane(i);
    members_.at(std::size_t(i))->thread->post([&job, lane] { job(*lane); });
  }
  Round round;
  for (int i : devices) classify(i, members_[std::size_t(i)]->thread->wait(), round);
  return round;
}

namespace {

bool device_failure(const vk::VulkanError& e) {
  return e.result() == VK_ERROR_DEVICE_LOST || e.result() == VK_ERROR_OUT_OF_DEVICE_MEMORY ||
         e.result() == VK_ERROR_OUT_OF_HOST_MEMORY;
}

}  // namespace

void DevicePool::classify(int i, std::exception_ptr failure, Round& round) {
  if (!failure) return;
  try {
    std::rethrow_exception(failure);
  } catch (const vk::VulkanError& e) {
    if (!device_failure(e)) {
      if (!round.unexpected) round.unexpected = failure;
      return;
    }
    Member& member = *members_[std::size_t(i)];
    member.alive = false;
    member.failure = e.what();
    round.dropped.push_back(i);
  } catch (const Cancelled&) {
    round.cancelled = true;
  } catch (...) {
    if (!round.unexpected) round.unexpected = failure;
  }
}

}  // namespace strata
