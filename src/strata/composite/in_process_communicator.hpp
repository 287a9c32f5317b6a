#pragma once
// N compositing ranks inside one process, one thread each: the transport for tests and for
// single-node runs. Each ordered pair of ranks has its own mailbox (a FIFO queue), so messages
// between a pair arrive in order and a rank never sees another pair's traffic.
#include <condition_variable>
#include <deque>
#include <memory>
#include <mutex>
#include <vector>

#include "strata/composite/communicator.hpp"

namespace strata {

class InProcessHub {
 public:
  explicit InProcessHub(int ranks);  // throws std::invalid_argument unless ranks >= 1
  ~InProcessHub();
  InProcessHub(const InProcessHub&) = delete;
  InProcessHub& operator=(const InProcessHub&) = delete;

  int size() const { return int(ranks_.size()); }
  // Rank r's view of the hub; hand each to its own thread. Throws std::out_of_range.
  Communicator& rank(int r);

 private:
  class Rank;
  struct Mailbox {
    std::mutex mutex;
    std::condition_variable arrived;
    std::deque<std::vector<std::byte>> messages;
  };
  Mailbox& mailbox(int from, int to);
  void check_rank(int r) const;

  std::vector<std::unique_ptr<Mailbox>> mailboxes_;  // [from * size + to]; mutexes cannot move
  std::vector<std::unique_ptr<Rank>> ranks_;
};

}  // namespace strata
