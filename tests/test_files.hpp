#pragma once
// Small helpers the file-reading tests share: writing bytes, deflating them, and the message of the
// InputError a call throws.
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include <zlib.h>

#include <strata/core/scene.hpp>

namespace strata::testing {

inline std::filesystem::path write_file(const std::filesystem::path& file, const std::string& bytes) {
  std::ofstream(file, std::ios::binary).write(bytes.data(), std::streamsize(bytes.size()));
  return file;
}

// The message of the InputError `f` throws, or "(no InputError)".
inline std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no InputError)";
}

// `data` deflated with zlib's window_bits (15: zlib, 15 + 16: gzip, -15: raw deflate), ended with
// `flush` (Z_FINISH: a whole stream; Z_SYNC_FLUSH: flushed to a byte boundary, open for more blocks).
inline std::string deflate_bytes(const std::string& data, int window_bits, int level = Z_BEST_SPEED,
                                 int flush = Z_FINISH) {
  z_stream z{};
  deflateInit2(&z, level, Z_DEFLATED, window_bits, 8, Z_DEFAULT_STRATEGY);
  std::string out(deflateBound(&z, uLong(data.size())) + 64, '\0');
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(data.data()));
  z.avail_in = uInt(data.size());
  z.next_out = reinterpret_cast<Bytef*>(out.data());
  z.avail_out = uInt(out.size());
  deflate(&z, flush);
  out.resize(z.total_out);
  deflateEnd(&z);
  return out;
}
inline std::string gzip_bytes(const std::string& data) { return deflate_bytes(data, 15 + 16); }
inline std::string zlib_bytes(const std::string& data) { return deflate_bytes(data, 15); }

}  // namespace strata::testing
