#pragma once
// The logical devices of this rank, each with its persistent worker thread (created with the pool,
// fed work each frame) and its lane (device_lane.hpp). This is the one place device failures are
// caught: a device lost or out of memory during a round is marked dropped, and retire() is the one
// teardown of its lane. A dropped device keeps its VkDevice until the pool goes: objects that others
// made on it (the GPU compositor's buffers on the final-image device) must be destroyed before it,
// and their owners learn of the drop only after the frame.
//
// The pool is driven from one thread (the renderer's caller); the jobs of a round run on the devices'
// threads at once.
#include <exception>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "strata/render/device_lane.hpp"
#include "strata/render/multi_device_options.hpp"
#include "strata/render/worker_thread.hpp"
#include "strata/vk/device.hpp"
#include "strata/vk/instance.hpp"

namespace strata {

class DevicePool {
 public:
  // `devices` logical devices: first those of `adopted` (borrowed; at most `devices` of them), then
  // devices of the pool's own, round-robin over the instance's GPUs (device i on GPU i). `fault`:
  // indices below `devices`.
  DevicePool(const vk::Instance& instance, int devices, const std::optional<FaultInjection>& fault,
             std::span<vk::Device* const> adopted = {});

  int size() const { return int(members_.size()); }
  vk::Device& device(int i) const { return *members_.at(std::size_t(i))->device; }
  void set_lane(int i, std::unique_ptr<DeviceLane> lane) { members_.at(std::size_t(i))->lane = std::move(lane); }
  DeviceLane* lane(int i) const { return members_.at(std::size_t(i))->lane.get(); }  // null once retired
  bool alive(int i) const { return members_.at(std::size_t(i))->alive; }
  const std::string& failure(int i) const { return members_.at(std::size_t(i))->failure; }
  std::vector<int> alive_devices() const;
  // Alive devices whose lanes hold bricks.
  std::vector<int> working_devices() const;

  // Frames count from 0; an injected fault fires when its device starts the frame it names.
  void frame_done() { ++frames_; }
  // Throws device i's injected failure if it is due now (once). Called on the device's thread.
  void inject_fault(int i);

  struct Round {
    std::vector<int> dropped;      // devices that failed (lost, out of memory), in index order
    bool cancelled = false;        // some job threw Cancelled
    std::exception_ptr unexpected;  // the first other failure, by device index
  };
  // Runs job(lane) on the thread of each listed device at once and waits for them all.
  Round run(std::span<const int> devices, const std::function<void(DeviceLane&)>& job);
  // A dropped device's lane goes now (its uploader stopped, its memory freed); its VkDevice stays.
  void retire(int i) { members_.at(std::size_t(i))->lane.reset(); }

 private:
  struct Member {
    // Destroyed in reverse: the thread is joined, then the lane goes, then the device (if owned).
    std::unique_ptr<vk::Device> owned;
    vk::Device* device = nullptr;  // owned, or one of the caller's
    std::unique_ptr<DeviceLane> lane;
    std::unique_ptr<WorkerThread> thread;
    bool alive = true;
    std::string failure;
    std::optional<FaultKind> fault;
  };
  void classify(int i, std::exception_ptr failure, Round& round);

  std::vector<std::unique_ptr<Member>> members_;
  std::optional<FaultInjection> fault_;
  int frames_ = 0;
};

}  // namespace strata
