// Direct send (IceT's "direct send"; Hsu, "Segmented ray casting", 1993): one round, every active
// rank owns 1 / P of the image and receives that piece from all the others. The fewest rounds, the
// most messages (P * (P - 1)): best for few ranks or sparse layers.
#include "strata/composite/strategies/exchange.hpp"
#include "strata/composite/strategies/strategy.hpp"

namespace strata {

void direct_send_strategy(Communicator& communicator, std::vector<PartialImage> local, const CompositeOrder& order,
                          int width, int height, CompositeBuffers& buffers, Image& out) {
  exchange::State state = exchange::begin(communicator, std::move(local), order, width, height);
  const int factors[] = {int(state.ranks.size())};
  exchange::rounds(communicator, state, factors, buffers);
  exchange::gather_on_root(communicator, state, buffers, out);
}

}  // namespace strata
