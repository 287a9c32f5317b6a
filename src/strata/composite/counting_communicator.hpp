#pragma once
// A Communicator that forwards to another and counts what this rank sends point to point: the
// bytes-sent figure of --stats and `strata bench composite-ranks`, the same for every transport.
#include <cstdint>

#include "strata/composite/communicator.hpp"

namespace strata {

class CountingCommunicator final : public Communicator {
 public:
  explicit CountingCommunicator(Communicator& inner) : inner_(inner) {}
  int rank() const override { return inner_.rank(); }
  int size() const override { return inner_.size(); }
  void send(int to, std::vector<std::byte> message) override {
    bytes_sent_ += message.size();
    ++messages_sent_;
    inner_.send(to, std::move(message));
  }
  std::vector<std::byte> receive(int from) override { return inner_.receive(from); }
  std::vector<std::byte> spare_buffer() override { return inner_.spare_buffer(); }
  std::span<const std::byte> receive_into(int from, std::vector<std::byte>& buffer) override {
    return inner_.receive_into(from, buffer);
  }
  // The inner transport's own collectives (MPI's), and not counted: they are agreement, not the
  // compositing exchange the count measures.
  void all_reduce_min(std::span<int> values) override { inner_.all_reduce_min(values); }
  std::vector<std::byte> broadcast(std::vector<std::byte> message) override {
    return inner_.broadcast(std::move(message));
  }

  uint64_t bytes_sent() const { return bytes_sent_; }
  uint64_t messages_sent() const { return messages_sent_; }
  void reset() { bytes_sent_ = messages_sent_ = 0; }

 private:
  Communicator& inner_;
  uint64_t bytes_sent_ = 0;
  uint64_t messages_sent_ = 0;
};

}  // namespace strata
