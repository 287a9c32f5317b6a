#include "all_gather.hpp"

#include <cstring>
#include <stdexcept>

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

std::vector<std::byte> encode_share(const GatheredShare& share) {
  const bool failed = !share.error.empty();
  const std::size_t n = failed ? share.error.size() : share.payload.size();
  std::vector<std::byte> out(1 + n);
  out[0] = std::byte(failed ? 1 : 0);
  if (n > 0) std::memcpy(out.data() + 1, failed ? static_cast<const void*>(share.error.data()) : share.payload.data(), n);
  return out;
}

GatheredShare decode_share(std::span<const std::byte> message) {
  if (message.empty() || std::to_integer<int>(message[0]) > 1) throw std::runtime_error("share: a malformed message");
  GatheredShare share;
  if (std::to_integer<int>(message[0]) == 1) {
    for (std::byte b : message.subspan(1)) share.error.push_back(char(b));
    if (share.error.empty()) share.error = "failed";
  } else {
    share.payload.assign(message.begin() + 1, message.end());
  }
  return share;
}

}  // namespace strata
