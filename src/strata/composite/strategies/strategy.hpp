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

#include "strata/composite/communicator.hpp"
#include "strata/core/image.hpp"
#include "strata/core/partial_image.hpp"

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

// What a strategy keeps from one frame to the next. Every buffer here would otherwise be allocated
// fresh each frame, and the first write to fresh memory runs at 1-2 GB/s on this machine (page
// faults): for a 2048^2 frame that was most of the compositing time. Not shared between threads.
struct CompositeBuffers {
  std::vector<std::vector<std::byte>> received;  // one per peer of a round or of the gather
  std::vector<std::vector<glm::vec4>> layers;    // spare layer pixels, for the next blend's result
};

// A strategy that reuses `buffers` and writes rank 0's image into `out` (resized if its size differs;
// other ranks' `out` is left as it is). The same image as the CompositeStrategy of the same kind.
using ReusingStrategy = std::function<void(Communicator&, std::vector<PartialImage> local, const CompositeOrder& order,
                                           int width, int height, CompositeBuffers& buffers, Image& out)>;

// Direct send: one round in which every active rank owns 1 / P of the image and sends every other
// rank its piece of its layer; then the pieces are gathered on rank 0.
void direct_send_strategy(Communicator& communicator, std::vector<PartialImage> local, const CompositeOrder& order,
                          int width, int height, CompositeBuffers& buffers, Image& out);

// Binary swap: log2(P) rounds of pairwise exchange of halves. P that is not a power of two is first
// folded: the first 2 * (P - 2^floor(log2 P)) ranks in visibility order pair up and one of each pair
// hands its whole layer to the other.
void binary_swap_strategy(Communicator& communicator, std::vector<PartialImage> local, const CompositeOrder& order,
                          int width, int height, CompositeBuffers& buffers, Image& out);

// Radix-k: rounds of groups of k_i ranks with prod k_i = P, each k_i <= k where P's prime factors
// allow (a prime factor above k is a round of its own). k = 2 on 2^n ranks is binary swap; k >= P is
// direct send. Throws std::invalid_argument for k < 2.
void radix_k_strategy(Communicator& communicator, std::vector<PartialImage> local, const CompositeOrder& order,
                      int width, int height, int k, CompositeBuffers& buffers, Image& out);
// The group sizes of radix-k's rounds for `ranks` exchanging ranks: prime factors, largest first,
// merged greedily while the product stays <= k (the cost model replays the same rounds).
std::vector<int> radix_k_factors(int ranks, int k);

// Binary tree (reduce): rounds in which neighbours in the visibility order pair up and the farther
// sends its whole layer to the nearer; the last layer is the image, sent to rank 0.
void tree_strategy(Communicator& communicator, std::vector<PartialImage> local, const CompositeOrder& order, int width,
                   int height, CompositeBuffers& buffers, Image& out);

enum class StrategyKind { direct, binary_swap, radix_k, tree };
std::string to_string(StrategyKind kind);
// "direct", "binary-swap", "radix-k", "tree"; throws std::invalid_argument for anything else.
StrategyKind parse_strategy(const std::string& name);
CompositeStrategy make_strategy(StrategyKind kind, int radix_k = 4);
ReusingStrategy make_reusing_strategy(StrategyKind kind, int radix_k = 4);

}  // namespace strata
