#include "strata/composite/in_process_communicator.hpp"

#include <stdexcept>
#include <string>

namespace strata {

class InProcessHub::Rank final : public Communicator {
 public:
  Rank(InProcessHub& hub, int rank) : hub_(hub), rank_(rank) {}
  int rank() const override { return rank_; }
  int size() const override { return hub_.size(); }

  void send(int to, std::vector<std::byte> message) override {
    Mailbox& box = hub_.mailbox(rank_, to);
    {
      std::lock_guard lock(box.mutex);
      box.messages.push_back(std::move(message));
    }
    box.arrived.notify_one();  // one receiver per mailbox: the rank `to`
  }

  std::vector<std::byte> receive(int from) override {
    Mailbox& box = hub_.mailbox(from, rank_);
    std::unique_lock lock(box.mutex);
    box.arrived.wait(lock, [&] { return !box.messages.empty(); });
    std::vector<std::byte> message = std::move(box.messages.front());
    box.messages.pop_front();
    return message;
  }

 private:
  InProcessHub& hub_;
  int rank_;
};

InProcessHub::InProcessHub(int ranks) {
  if (ranks < 1) throw std::invalid_argument("InProcessHub: needs at least one rank, not " + std::to_string(ranks));
  for (int i = 0; i < ranks * ranks; ++i) mailboxes_.push_back(std::make_unique<Mailbox>());
  for (int r = 0; r < ranks; ++r) ranks_.push_back(std::make_unique<Rank>(*this, r));
}

InProcessHub::~InProcessHub() = default;

Communicator& InProcessHub::rank(int r) {
  check_rank(r);
  return *ranks_[std::size_t(r)];
}

InProcessHub::Mailbox& InProcessHub::mailbox(int from, int to) {
  check_rank(from);
  check_rank(to);
  return *mailboxes_[std::size_t(from) * ranks_.size() + std::size_t(to)];
}

void InProcessHub::check_rank(int r) const {
  if (r < 0 || r >= size())
    throw std::out_of_range("InProcessHub: rank " + std::to_string(r) + " of " + std::to_string(size()));
}

}  // namespace strata
