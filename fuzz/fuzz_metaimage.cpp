// MetaImage headers and data (LOCAL, or a detached d.raw beside the header).
#include "fuzz_volume_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace strata::fuzz;
  if (names_a_folder(data, size)) return 0;
  static const std::uint8_t detached[64] = {1, 2, 3, 4, 5, 6, 7, 8};
  static const bool written = (write_input("d.raw", detached, sizeof detached), true);
  (void)written;
  read_volume(write_input("f.mha", data, size));
  return 0;
}
