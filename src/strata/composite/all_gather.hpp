#pragma once
// Every rank's message to every rank, over any Communicator: what cluster ranks exchange once at
// start-up (the coarse cost grid of docs/cluster.md), not per frame, so P(P - 1) point-to-point
// messages are fine and no adapter needs a collective of its own. A rank whose share failed does
// not get here: the ranks agree first (apps/cluster_agreement.hpp), so no rank waits for a share
// that never comes.
#include <cstddef>
#include <vector>

#include "strata/composite/communicator.hpp"

namespace strata {

// Returns all ranks' messages, indexed by rank (this rank's own included). Called by every rank.
std::vector<std::vector<std::byte>> all_gather(Communicator& communicator, std::vector<std::byte> mine);

}  // namespace strata
