// The XML property-list parser of InVesalius projects, directly.
#include <string_view>

#include <nlohmann/json.hpp>

#include <strata/core/scene.hpp>
#include <strata/io/invesalius_reader.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    strata::parse_plist(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz");
  } catch (const strata::InputError&) {
  }
  return 0;
}
