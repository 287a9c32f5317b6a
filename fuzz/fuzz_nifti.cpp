// NIfTI-1 and NIfTI-2 files through niftilib, plain or (when the input starts like gzip) .nii.gz.
#include "fuzz_volume_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace strata::fuzz;
  bool gzip = size >= 2 && data[0] == 0x1f && data[1] == 0x8b;
  read_volume(write_input(gzip ? "f.nii.gz" : "f.nii", data, size));
  return 0;
}
