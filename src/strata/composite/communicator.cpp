#include "strata/composite/communicator.hpp"

#include <algorithm>
#include <cstring>
#include <stdexcept>

namespace strata {

// Out of line: one home for the vtable, whichever transports are linked.
Communicator::~Communicator() = default;

void Communicator::all_reduce_min(std::span<int> values) {
  const std::size_t bytes = values.size_bytes();
  if (rank() != 0) {
    std::vector<std::byte> message(bytes);
    if (bytes > 0) std::memcpy(message.data(), values.data(), bytes);
    send(0, std::move(message));
    message = receive(0);
    if (message.size() != bytes) throw std::runtime_error("all_reduce_min: a malformed message");
    if (bytes > 0) std::memcpy(values.data(), message.data(), bytes);
    return;
  }
  std::vector<int> theirs(values.size());
  for (int from = 1; from < size(); ++from) {
    std::vector<std::byte> message = receive(from);
    if (message.size() != bytes) throw std::runtime_error("all_reduce_min: ranks passed different lengths");
    if (bytes > 0) std::memcpy(theirs.data(), message.data(), bytes);
    for (std::size_t i = 0; i < values.size(); ++i) values[i] = std::min(values[i], theirs[i]);
  }
  for (int to = 1; to < size(); ++to) {
    std::vector<std::byte> message(bytes);
    if (bytes > 0) std::memcpy(message.data(), values.data(), bytes);
    send(to, std::move(message));
  }
}

std::vector<std::byte> Communicator::broadcast(std::vector<std::byte> message) {
  if (rank() != 0) return receive(0);
  for (int to = 1; to < size(); ++to) send(to, message);
  return message;
}

}  // namespace strata
