#include "strata/composite/all_gather.hpp"

namespace strata {

std::vector<std::vector<std::byte>> all_gather(Communicator& communicator, std::vector<std::byte> mine) {
  const int size = communicator.size(), rank = communicator.rank();
  // Sends first (they may return before delivery, as Communicator promises), then receives.
  for (int to = 0; to < size; ++to)
    if (to != rank) communicator.send(to, mine);
  std::vector<std::vector<std::byte>> all(static_cast<std::size_t>(size));
  for (int from = 0; from < size; ++from)
    all[std::size_t(from)] = from == rank ? std::move(mine) : communicator.receive(from);
  return all;
}

}  // namespace strata
