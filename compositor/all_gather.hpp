#pragma once
// Every rank's message to every rank, over any Communicator: what cluster ranks exchange once at
// start-up (the coarse cost grid of docs/cluster.md), not per frame, so P(P - 1) point-to-point
// messages are fine and no adapter needs a collective of its own.
#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "communicator.hpp"

namespace strata {

// Returns all ranks' messages, indexed by rank (this rank's own included). Called by every rank.
std::vector<std::vector<std::byte>> all_gather(Communicator& communicator, std::vector<std::byte> mine);

// A rank's share of work that may fail on that rank alone (a bad voxel in its part of a file): either
// its payload or the error text, so that every rank learns of any rank's failure instead of waiting
// for a message that never comes.
struct GatheredShare {
  std::vector<std::byte> payload;
  std::string error;  // empty: payload is valid
};
std::vector<std::byte> encode_share(const GatheredShare& share);
GatheredShare decode_share(std::span<const std::byte> message);  // throws std::runtime_error if malformed

}  // namespace strata
