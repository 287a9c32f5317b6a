// NetCDF classic, 64-bit offset and CDF-5 files through the NetCDF library; the variable is chosen by
// the reader (the only gridded one) or, when there are several, the first name that fits. netCDF-4 files
// are HDF5, whose own parser is not what this target tests, so inputs with the HDF5 signature are skipped.
#include "fuzz_volume_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace strata::fuzz;
  if (size >= 4 && std::memcmp(data, "\x89HDF", 4) == 0) return 0;
  std::filesystem::path file = write_input("f.nc", data, size);
  read_volume(file);
  read_volume(file, {"TEMP", 1});
  return 0;
}
