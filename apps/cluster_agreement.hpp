#pragma once
// How the ranks of a cluster render stop together. Work that can fail on one rank alone (reading the
// scene, the volume, building the renderer, a frame's render, rank 0's writes) runs inside a step;
// at the end of every step all ranks agree on whether every rank succeeded, and if one did not,
// every rank throws the same AgreedFailure: no rank waits in a collective for one that gave up.
// Between steps come only collectives whose pattern follows from agreed state (compositing, frames
// to rank 0), which cannot fail on bad input. docs/cluster.md, "When a rank fails".
//
// One RankAgreement per rank, used by the thread that calls the communicator.
#include <exception>
#include <functional>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>

#include <strata/composite/communicator.hpp>

namespace strata::app {

// What a rank failed with: the exit code (kExitBadInput for bad input, kExitFailure otherwise) and
// the one-line message, without the "strata: " prefix.
struct RankFailure {
  int exit_code = 0;
  std::string message;
};
// The failure a caught exception stands for: InputError is bad input, anything else a failure.
RankFailure failure_of(std::exception_ptr error);

// Thrown on every rank when a step failed on any rank: the exit code of the first failing rank (by
// rank number) and, on rank 0, the line to print ("rank 1: vol.raw: cannot open ..."; without the
// rank when every rank failed, as when all read the same bad scene). Other ranks print nothing.
class AgreedFailure : public std::exception {
 public:
  AgreedFailure(int exit_code, std::string line) : exit_code_(exit_code), line_(std::move(line)) {}
  int exit_code() const { return exit_code_; }
  const std::string& line() const { return line_; }  // empty except on rank 0
  const char* what() const noexcept override { return line_.c_str(); }

 private:
  int exit_code_;
  std::string line_;
};

class RankAgreement {
 public:
  explicit RankAgreement(Communicator& communicator) : communicator_(communicator) {}

  // Runs `work` on this rank, then agrees with every rank: returns work's result when every rank's
  // work succeeded, and throws AgreedFailure on every rank otherwise. `work` must not call the
  // communicator (no collective, no nested step). A failure held by defer skips `work` and fails
  // the step.
  template <class Work>
  std::invoke_result_t<Work&> step(Work&& work) {
    using Result = std::invoke_result_t<Work&>;
    if constexpr (std::is_void_v<Result>) {
      run(work);
      agree();
    } else {
      std::optional<Result> result;
      run([&] { result.emplace(work()); });
      agree();
      return std::move(*result);
    }
  }
  // Runs `work` now and holds its failure for the next step: for rank 0's writes between frames,
  // which the other ranks need not wait for. Until that step the rank must call no collective.
  void defer(const std::function<void()>& work) { run(work); }

  Communicator& communicator() { return communicator_; }

 private:
  void run(const std::function<void()>& work);
  void agree();  // the collective: throws AgreedFailure when any rank holds a failure

  Communicator& communicator_;
  std::optional<RankFailure> held_;
  bool in_step_ = false;
};

}  // namespace strata::app
