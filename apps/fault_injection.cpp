#include "fault_injection.hpp"

#include <algorithm>
#include <charconv>
#include <cstdlib>
#include <string>

#include <strata/core/errors.hpp>

namespace strata::app {

std::optional<FaultInjection> fault_from_environment() {
  const char* value = std::getenv("STRATA_FAULT");
  if (value == nullptr || *value == '\0') return std::nullopt;
  const std::string text(value);
  auto malformed = [&] {
    return InputError("STRATA_FAULT: expected device-lost:K[,K...] or out-of-memory:K[,K...] (device indices), got '" +
                      text + "'");
  };
  const std::size_t colon = text.find(':');
  if (colon == std::string::npos) throw malformed();
  FaultInjection fault;
  const std::string kind = text.substr(0, colon);
  if (kind == "device-lost") fault.kind = FaultKind::device_lost;
  else if (kind == "out-of-memory") fault.kind = FaultKind::out_of_memory;
  else throw malformed();
  for (std::size_t at = colon + 1;; ++at) {
    const std::size_t end = std::min(text.find(',', at), text.size());
    int device = -1;
    auto [ptr, error] = std::from_chars(text.data() + at, text.data() + end, device);
    if (error != std::errc() || ptr != text.data() + end || device < 0) throw malformed();
    if (std::find(fault.devices.begin(), fault.devices.end(), device) != fault.devices.end())
      throw InputError("STRATA_FAULT: lists device " + std::to_string(device) + " twice");
    fault.devices.push_back(device);
    at = end;
    if (at == text.size()) break;
  }
  return fault;
}

}  // namespace strata::app
