// Radix-k (Peterka et al., 2009; IceT's radixk.c): rounds of groups of k ranks exchanging k pieces,
// between binary swap (k = 2, most rounds) and direct send (k = P, one round): fewer, larger rounds
// overlap more transfers with blending. Any rank count works without folding: P is factored, and a
// prime factor above k is a round of its own.
#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

#include "strata/composite/strategies/exchange.hpp"
#include "strata/composite/strategies/strategy.hpp"

namespace strata {

// Prime factors, largest first, merged greedily while the product stays <= k.
std::vector<int> radix_k_factors(int ranks, int k) {
  std::vector<int> primes;
  for (int n = ranks, p = 2; n > 1;) {
    if (p * p > n) p = n;
    if (n % p == 0) primes.push_back(p), n /= p;
    else ++p;
  }
  std::sort(primes.rbegin(), primes.rend());
  std::vector<int> factors;
  for (int p : primes) {
    if (!factors.empty() && factors.back() * p <= k) factors.back() *= p;
    else factors.push_back(p);
  }
  return factors;
}

void radix_k_strategy(Communicator& communicator, std::vector<PartialImage> local, const CompositeOrder& order,
                      int width, int height, int k, CompositeBuffers& buffers, Image& out) {
  if (k < 2) throw std::invalid_argument("radix-k: k must be at least 2, not " + std::to_string(k));
  exchange::State state = exchange::begin(communicator, std::move(local), order, width, height);
  exchange::rounds(communicator, state, radix_k_factors(int(state.ranks.size()), k), buffers);
  exchange::gather_on_root(communicator, state, buffers, out);
}

}  // namespace strata
