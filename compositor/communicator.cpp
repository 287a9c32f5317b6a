#include "communicator.hpp"

namespace strata {

// Out of line: one home for the vtable, whichever transports are linked.
Communicator::~Communicator() = default;

}  // namespace strata
