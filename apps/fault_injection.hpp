#pragma once
// Device failures injected for tests, read from the environment: only the command line reads
// variables; the engine takes a FaultInjection as a renderer option (MultiDeviceOptions::fault).
#include <optional>

#include <strata/render/multi_device_renderer.hpp>

namespace strata::app {

// STRATA_FAULT=device-lost:K[,K...] or out-of-memory:K[,K...]; nothing when unset. Throws InputError
// naming the variable when malformed. The renderer checks the indices against its device count.
std::optional<FaultInjection> fault_from_environment();

}  // namespace strata::app
