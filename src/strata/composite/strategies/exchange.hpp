#pragma once
// The steps the compositing strategies share (IceT keeps the same in its image and communication
// layers): turning a rank's partials into one layer, folding, rounds of grouped piece exchange, and
// the gather on rank 0. Internal to compositor/strategies/.
#include <span>
#include <vector>

#include "strata/composite/communicator.hpp"
#include "strata/core/image.hpp"
#include "strata/core/partial_image.hpp"
#include "strata/composite/strategies/strategy.hpp"

namespace strata::exchange {

struct State {
  std::vector<int> ranks;  // ranks still exchanging, nearest layer first
  int position = -1;       // this rank's index in `ranks`; -1 once it takes no (more) part
  Rect whole;              // the image
  Rect region;             // the piece of the image this rank's layer covers
  PartialImage layer;      // dense over layer.rect (inside region); transparent elsewhere in region
};

// Checks the order and this rank's partials, finds the active ranks in visibility order and blends
// this rank's partials front to back into its layer over the whole image.
State begin(const Communicator& communicator, std::vector<PartialImage> local, const CompositeOrder& order, int width,
            int height);

// Reduces the exchanging ranks to `count`: the first 2 * (size - count) pair up, the farther of each
// pair sends its whole layer to the nearer one. Neighbours in the order, so each merged layer is still
// a contiguous run of the visibility order.
void fold(Communicator& communicator, State& state, int count, CompositeBuffers& buffers);

// One round per factor (product = number of exchanging ranks): groups of k ranks that differ in one
// mixed-radix digit of their position; member t keeps piece t of the region and receives it from the
// others, blending the k layers in position order.
void rounds(Communicator& communicator, State& state, std::span<const int> factors, CompositeBuffers& buffers);

// Each exchanging rank sends its finished piece to rank 0, which pastes them into `out`. The layer's
// pixels go back to `buffers`.
void gather_on_root(Communicator& communicator, State& state, CompositeBuffers& buffers, Image& out);

// `region` cut into k pieces along its longer side (some empty when the side is shorter than k).
std::vector<Rect> split(Rect region, int k);

}  // namespace strata::exchange
