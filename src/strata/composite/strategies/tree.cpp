// Binary tree (IceT's tree.c, a reduce): ceil(log2 P) rounds; in each, neighbours in the visibility
// order pair up and the farther hands its whole layer to the nearer, so the nearest active rank
// ends with the image and sends it to rank 0 (nothing to send when that is rank 0). Each round
// halves the ranks that work: on few cores, or when the layers are small, fewer busy ranks and no
// final gather of pieces beat the balance of binary swap.
#include <vector>

#include "strata/composite/strategies/exchange.hpp"
#include "strata/composite/strategies/strategy.hpp"

namespace strata {

void tree_strategy(Communicator& communicator, std::vector<PartialImage> local, const CompositeOrder& order, int width,
                   int height, CompositeBuffers& buffers, Image& out) {
  exchange::State state = exchange::begin(communicator, std::move(local), order, width, height);
  while (state.ranks.size() > 1) exchange::fold(communicator, state, int(state.ranks.size() + 1) / 2, buffers);
  exchange::gather_on_root(communicator, state, buffers, out);
}

}  // namespace strata
