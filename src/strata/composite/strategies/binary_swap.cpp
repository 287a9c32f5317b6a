// Binary swap (Ma et al., 1994; IceT's bswap.c): log2(P) rounds, in each a rank swaps half of its
// current piece with its partner, so every rank blends 1 / P of the image in the end and sends about
// as many bytes as one image in total. A rank count that is not a power of two is folded first
// (neighbours in the visibility order merge), as IceT's bswap folds its "extra" processes.
#include <vector>

#include "strata/composite/strategies/exchange.hpp"
#include "strata/composite/strategies/strategy.hpp"

namespace strata {

void binary_swap_strategy(Communicator& communicator, std::vector<PartialImage> local, const CompositeOrder& order,
                          int width, int height, CompositeBuffers& buffers, Image& out) {
  exchange::State state = exchange::begin(communicator, std::move(local), order, width, height);
  int power = 1;
  while (power * 2 <= int(state.ranks.size())) power *= 2;
  exchange::fold(communicator, state, power, buffers);
  std::vector<int> factors;
  for (int p = power; p > 1; p /= 2) factors.push_back(2);
  exchange::rounds(communicator, state, factors, buffers);
  exchange::gather_on_root(communicator, state, buffers, out);
}

}  // namespace strata
