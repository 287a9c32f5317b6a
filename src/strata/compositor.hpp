#pragma once
// Strata's compositor alone (link strata::compositor, which needs no Vulkan and no file formats):
// premultiplied partial images blended front to back in visibility order in one process
// (composite_front_to_back), or across ranks with direct send, binary swap, radix-k or tree over a
// Communicator (make_strategy, StrategySelector, whose auto asks the cost model of
// composite/model/composite_model.hpp), as IceT's icetCompositeImage does for a renderer
// that is not Strata's. The order comes from the application, or from a kd partition of its bricks
// (visibility_order). Transports: InProcessHub (threads), strata::mpi (<strata/mpi.hpp>).
#include "strata/composite/communicator.hpp"
#include "strata/composite/composite.hpp"
#include "strata/composite/in_process_communicator.hpp"
#include "strata/composite/model/composite_model.hpp"
#include "strata/composite/over.hpp"
#include "strata/composite/strategies/strategy.hpp"
#include "strata/composite/strategy_selector.hpp"
#include "strata/core/errors.hpp"
#include "strata/core/image.hpp"
#include "strata/core/partial_image.hpp"
#include "strata/core/version.hpp"
#include "strata/partition/visibility_order.hpp"
