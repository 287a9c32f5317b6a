#include "cluster_agreement.hpp"

#include <climits>
#include <stdexcept>

#include "commands.hpp"
#include <strata/core/scene.hpp>
#include <strata/vk/vk_check.hpp>

namespace strata::app {

RankFailure failure_of(std::exception_ptr error) {
  try {
    std::rethrow_exception(error);
  } catch (const InputError& e) {
    return {kExitBadInput, e.what()};
  } catch (const vk::VulkanError& e) {
    return {kExitFailure, std::string("Vulkan: ") + e.what()};
  } catch (const std::exception& e) {
    return {kExitFailure, e.what()};
  } catch (...) {
    return {kExitFailure, "an unknown error"};
  }
}

void RankAgreement::run(const std::function<void()>& work) {
  // A step inside a step would put a collective inside work that other ranks may have skipped.
  if (in_step_) throw std::logic_error("RankAgreement: a step or defer inside a step");
  if (held_) return;
  in_step_ = true;
  try {
    work();
  } catch (...) {
    held_ = failure_of(std::current_exception());
  }
  in_step_ = false;
}

void RankAgreement::agree() {
  // One reduction says who failed first and with which code ([0]: rank * 256 + code, or INT_MAX
  // for none) and whether every rank failed ([1]: 0 when none succeeded).
  constexpr int kCodes = 256;
  const int rank = communicator_.rank();
  int status[2] = {held_ ? rank * kCodes + held_->exit_code : INT_MAX, held_ ? 0 : -1};
  communicator_.all_reduce_min(status);
  if (status[0] == INT_MAX) return;
  const int first = status[0] / kCodes, code = status[0] % kCodes;
  std::string line;
  if (rank == first && rank != 0) {
    const std::string& message = held_->message;
    communicator_.send(0, std::vector<std::byte>(reinterpret_cast<const std::byte*>(message.data()),
                                                 reinterpret_cast<const std::byte*>(message.data() + message.size())));
  }
  if (rank == 0) {
    std::string message = held_ && first == 0 ? held_->message : std::string();
    if (first != 0)
      for (std::byte b : communicator_.receive(first)) message.push_back(char(b));
    line = status[1] == 0 ? message : "rank " + std::to_string(first) + ": " + message;
  }
  held_.reset();
  throw AgreedFailure(code, line);
}

}  // namespace strata::app
