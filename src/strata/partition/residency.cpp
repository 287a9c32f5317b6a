#include "strata/partition/residency.hpp"

#include <algorithm>
#include <stdexcept>

#include "strata/core/byte_size.hpp"
#include "strata/core/errors.hpp"

namespace strata {
std::string to_string(Residency residency) {
  switch (residency) {
    case Residency::automatic: return "auto";
    case Residency::cache: return "cache";
    case Residency::stream: return "stream";
    case Residency::async: return "async";
  }
  return "unknown";
}

std::string to_string(Partition partition) { return partition == Partition::bricks ? "bricks" : "time"; }

Residency parse_residency(const std::string& name) {
  for (Residency r : {Residency::automatic, Residency::cache, Residency::stream, Residency::async})
    if (to_string(r) == name) return r;
  throw std::invalid_argument("unknown residency \"" + name + "\", expected auto, cache, stream or async");
}

Partition parse_partition(const std::string& name) {
  if (name == "bricks") return Partition::bricks;
  if (name == "time") return Partition::time;
  throw std::invalid_argument("unknown partition \"" + name + "\", expected bricks or time");
}

std::pair<int, int> time_partition_range(int steps, int rank, int ranks, int device, int devices) {
  const int lo = steps * rank / ranks, hi = steps * (rank + 1) / ranks;
  return {lo + (hi - lo) * device / devices, lo + (hi - lo) * (device + 1) / devices};
}

void check_brick_fits(std::uint64_t brick_bytes, std::uint64_t step_bytes, std::uint64_t budget, int device,
                      bool at_least) {
  if (brick_bytes <= budget) return;
  const std::uint64_t mib = (brick_bytes + (1u << 20) - 1) >> 20;
  const std::string bound = at_least ? "at least " : "";
  throw InputError("--device-memory: one time step needs " + byte_size_text(std::max(step_bytes, brick_bytes)) +
                   " on device " + std::to_string(device) + ", more than its budget of " + byte_size_text(budget) +
                   ", and one brick with its ghost layers needs " + bound + byte_size_text(brick_bytes) +
                   ": the smallest budget that holds one brick is " + bound + "--device-memory " +
                   std::to_string(mib) + "; or use more devices (--devices)");
}

ResidencyPlan plan_residency(Residency mode, int prefetch, int steps, std::uint64_t step_bytes,
                             std::uint64_t budget, int device) {
  const std::string where = "device " + std::to_string(device);
  if (step_bytes > budget)
    throw InputError("--device-memory: one time step needs " + byte_size_text(step_bytes) + " on " + where +
                     ", more than its budget of " + byte_size_text(budget) + "; use more devices (--devices) or a larger budget");
  const std::uint64_t fit = budget / std::max<std::uint64_t>(step_bytes, 1);
  const int fitting = int(std::min<std::uint64_t>(fit, std::uint64_t(steps)));
  ResidencyPlan plan;
  plan.step_bytes = step_bytes;
  if (mode == Residency::automatic) {
    plan.mode = fitting >= steps ? Residency::cache : Residency::async;
    plan.note = "residency auto: " + to_string(plan.mode) + " (" + std::to_string(steps) + " steps of " +
                byte_size_text(step_bytes) + " on " + where + ", budget " + byte_size_text(budget) + ")";
  } else {
    plan.mode = mode;
  }
  switch (plan.mode) {
    case Residency::cache:
      if (fitting < steps)
        throw InputError("--residency cache: " + std::to_string(steps) + " time steps need " +
                         byte_size_text(step_bytes * std::uint64_t(steps)) + " on " + where + ", more than its budget of " +
                         byte_size_text(budget) + " (" + std::to_string(fitting) + " fit); use --residency async or stream");
      plan.slots = std::max(steps, 1);
      break;
    case Residency::stream: plan.slots = 1; break;
    case Residency::async: {
      int wanted = std::min(std::max(prefetch, 1) + 1, std::max(steps, 1));
      plan.slots = std::min(wanted, fitting);
      if (plan.slots < wanted)
        plan.note = "residency async: " + std::to_string(plan.slots) + " slots per brick fit the budget of " +
                    byte_size_text(budget) + " on " + where + ", not " + std::to_string(wanted);
      if (plan.slots == 1) plan.mode = Residency::stream;
      break;
    }
    case Residency::automatic: break;
  }
  return plan;
}

}  // namespace strata
