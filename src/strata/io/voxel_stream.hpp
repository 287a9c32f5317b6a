#pragma once
// Reading the bytes a DataLocation points to: raw files by offset, gzip and zlib streams through zlib.
// Memory grows with the data actually read, so a tiny file that claims a huge volume fails before it
// allocates one.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <zlib.h>

#include "strata/io/volume_file.hpp"

namespace strata {

// A decompressing reader over one gzip stream (concatenated members included) or zlib stream that
// starts at byte `start` of `file`. Throws InputError "<name>: ..." for a missing file, a stream
// without the format's signature, or corrupt data.
class InflateReader {
 public:
  InflateReader(const std::filesystem::path& file, std::uint64_t start, Encoding encoding, std::string name);
  ~InflateReader();
  InflateReader(const InflateReader&) = delete;
  InflateReader& operator=(const InflateReader&) = delete;

  // Up to n bytes; fewer only at the end of the stream (then ended() or truncated() says which end).
  std::size_t read(std::byte* out, std::size_t n);
  // Skips up to n bytes; returns how many were skipped.
  std::uint64_t skip(std::uint64_t n);
  std::uint64_t position() const { return position_; }
  bool ended() const { return ended_; }          // the stream's own end
  bool truncated() const { return truncated_; }  // the file ended inside the stream
  const char* label() const;                     // "gzip" or "zlib"

 private:
  bool fill_input();
  void next_member();

  std::ifstream in_;
  z_stream z_{};
  std::vector<unsigned char> input_;
  Encoding encoding_;
  std::string name_;
  std::uint64_t position_ = 0;
  bool ended_ = false;
  bool truncated_ = false;
};

// The bytes of info's chosen time step, in the file's byte order. The length and layout are checked
// against the header: a file (or decompressed stream) shorter or longer than the header says is an
// InputError naming info.file.
std::vector<std::byte> read_step_bytes(const VolumeFileInfo& info);

// For raw encoding: info's data file, open, after the same size check as read_step_bytes (so a reader
// of part of the file rejects what a whole read would).
std::ifstream open_raw_data(const VolumeFileInfo& info);

// "dims 2x3x4 of uint16", as messages write a volume's shape.
std::string shape_text(glm::ivec3 dims, StoredType type);
std::string dims_text(glm::ivec3 dims);

// info.file as messages name it, and how they name a detached data file.
std::string data_file_phrase(const VolumeFileInfo& info);

}  // namespace strata
