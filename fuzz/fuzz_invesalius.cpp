// InVesalius projects: the input is the tar, gzip-compressed here before the reader sees it, so that the
// fuzzer explores tar headers and main.plist rather than zlib's checks.
#include <vector>

#include <zlib.h>

#include "fuzz_volume_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace strata::fuzz;
  std::vector<std::uint8_t> gz(compressBound(uLong(size)) + 64);
  z_stream z{};
  deflateInit2(&z, Z_BEST_SPEED, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY);
  z.next_in = const_cast<Bytef*>(data);
  z.avail_in = uInt(size);
  z.next_out = gz.data();
  z.avail_out = uInt(gz.size());
  deflate(&z, Z_FINISH);
  gz.resize(z.total_out);
  deflateEnd(&z);
  read_volume(write_input("f.inv3", gz.data(), gz.size()));
  return 0;
}
