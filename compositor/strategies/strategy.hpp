#pragma once
// Sort-last compositing across ranks: one signature for every strategy (IceT's bswap.c, radixk.c
// behind one selector), one strategy per file. Each rank passes its own partial images; the final
// width x height image comes back on rank 0 (other ranks get an empty Image). Strategies see the
// transport only through Communicator, so they run on InProcessHub ranks (tests, one node) and on
// MpiCommunicator (a cluster) unchanged.
//
// Every strategy first blends the rank's own partials into one layer (they are consecutive in the
// visibility order: a rank's bricks are one kd subtree, see BrickPartition's group_size), then
// exchanges layers between the ranks that have something to show in this view, in groups that are
// contiguous in the visibility order, so "over" is applied in the right order at every step.
#include <functional>
#include <string>
#include <vector>

#include "communicator.hpp"
#include "image.hpp"
#include "partial_image.hpp"

namespace strata {

struct CompositeOrder {
  std::vector<int> front_to_back_bricks;  // every brick id, nearest first; the same on every rank
  std::vector<int> brick_rank;            // indexed by brick id: the rank that renders it
  // Indexed by brick id: false when the brick has nothing to show in this view (empty under the
  // transfer function, footprint off the image). Empty: every brick counts. Must agree on every rank,
  // so it is computed from the partition and the camera, not from pixels. A rank none of whose bricks
  // is active takes no part in the exchange (rank 0 still receives the image).
  std::vector<bool> brick_active;
};

// Throws std::invalid_argument when the order is inconsistent (a repeated brick, a brick without a
// rank, a rank's active bricks not consecutive in the order, pixels for an inactive brick) and
// std::runtime_error on a malformed message. A throw on one rank leaves others waiting: the
// transport decides how to abort (MPI: MPI_Abort).
using CompositeStrategy = std::function<Image(Communicator&, std::vector<PartialImage> local,
                                              const CompositeOrder& order, int width, int height)>;

// Direct send: one round in which every active rank owns 1 / P of the image and sends every other
// rank its piece of its layer; then the pieces are gathered on rank 0.
Image direct_send_strategy(Communicator& communicator, std::vector<PartialImage> local, const CompositeOrder& order,
                           int width, int height);

// Binary swap: log2(P) rounds of pairwise exchange of halves. P that is not a power of two is first
// folded: the first 2 * (P - 2^floor(log2 P)) ranks in visibility order pair up and one of each pair
// hands its whole layer to the other.
Image binary_swap_strategy(Communicator& communicator, std::vector<PartialImage> local, const CompositeOrder& order,
                           int width, int height);

// Radix-k: rounds of groups of k_i ranks with prod k_i = P, each k_i <= k where P's prime factors
// allow (a prime factor above k is a round of its own). k = 2 on 2^n ranks is binary swap; k >= P is
// direct send. Throws std::invalid_argument for k < 2.
Image radix_k_strategy(Communicator& communicator, std::vector<PartialImage> local, const CompositeOrder& order,
                       int width, int height, int k);

enum class StrategyKind { direct, binary_swap, radix_k };
std::string to_string(StrategyKind kind);
// "direct", "binary-swap", "radix-k"; throws std::invalid_argument for anything else.
StrategyKind parse_strategy(const std::string& name);
CompositeStrategy make_strategy(StrategyKind kind, int radix_k = 4);

}  // namespace strata
