// Raw files described by a JSON sidecar: the input is the sidecar, next to a fixed 64-byte raw file.
#include "fuzz_volume_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace strata::fuzz;
  static const std::uint8_t raw[64] = {1, 2, 3, 4, 5, 6, 7, 8, 9};
  static const std::filesystem::path file = write_input("f.raw", raw, sizeof raw);
  write_input("f.raw.json", data, size);
  read_volume(file);
  return 0;
}
