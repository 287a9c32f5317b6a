// DICOM files through GDCM (one file: the enhanced multi-frame path), after Strata's own checks of
// the file meta information and of the pixel data's length.
#include "fuzz_volume_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  strata::fuzz::read_volume(strata::fuzz::write_input("f.dcm", data, size));
  return 0;
}
