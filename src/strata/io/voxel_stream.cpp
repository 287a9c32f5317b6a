#include "strata/io/voxel_stream.hpp"

#include "strata/io/dicom_reader.hpp"

#include <algorithm>
#include <climits>

#include "strata/io/input_file.hpp"
#include "strata/core/host_memory.hpp"
#include "strata/core/errors.hpp"
#include "strata/io/voxel_decode.hpp"

namespace strata {

namespace {

constexpr std::size_t input_chunk = 1 << 16;
// Reading grows the buffer in steps this large until one step has arrived whole; only then is the
// rest reserved, so a small corrupt file claiming gigabytes fails before it allocates them.
constexpr std::size_t growth_chunk = std::size_t(64) << 20;

// "a 352-byte header and 12 time steps of dims 2x2x2 of uint16", the layout a size is checked against:
// the file's for raw data, the decompressed stream's for gzip and zlib (a text header before the
// stream is not in it).
std::string layout_phrase(const VolumeFileInfo& info) {
  std::uint64_t first_step = info.data.offset - std::uint64_t(info.file_step) * info.time_step_bytes;
  std::uint64_t header = (info.data.encoding == Encoding::raw ? info.data.stream_start : 0) + first_step;
  std::string text = header > 0 ? "a " + std::to_string(header) + "-byte header and " : "";
  int steps = info.series.empty() ? info.time_steps : 1;
  if (steps > 1) text += std::to_string(steps) + " time steps of ";
  return text + shape_text(info.dims, info.stored_type);
}

std::string size_error(const VolumeFileInfo& info, const std::string& what, std::uint64_t size, std::uint64_t need) {
  return data_file_phrase(info) + ": " + what + " " + std::to_string(size) + " bytes, but " + layout_phrase(info) +
         " need " + std::to_string(need) + " bytes";
}

void check_raw_size(const VolumeFileInfo& info, std::uint64_t size, std::uint64_t bytes) {
  const DataLocation& d = info.data;
  if (d.stream_bytes) {
    std::uint64_t need = d.stream_start + *d.stream_bytes;
    if (size != need) throw InputError(size_error(info, "size", size, need));
  }
  std::uint64_t need = d.file_offset() + bytes;
  if (size < need) throw InputError(size_error(info, "size", size, need));
}

template <class Source>
std::vector<std::byte> read_growing(Source&& read, std::uint64_t bytes) {
  std::vector<std::byte> data;
  while (data.size() < bytes) {
    std::size_t old = data.size();
    std::size_t chunk = std::size_t(std::min<std::uint64_t>(bytes - old, growth_chunk));
    data.resize(old + chunk);
    std::size_t got = read(data.data() + old, chunk);
    if (got < chunk) {
      data.resize(old + got);
      break;
    }
    if (old == 0) data.reserve(std::size_t(bytes));
  }
  return data;
}

std::ifstream open_checked_raw(const VolumeFileInfo& info, std::uint64_t bytes) {
  const std::string name = data_file_phrase(info);
  std::uint64_t size = input_file_size(info.data.file, name, "volume file");
  std::ifstream in = open_input_file(info.data.file, name, "volume file");
  check_raw_size(info, size, bytes);
  return in;
}

// After what the file holds was checked against its header, so that a short file is called short.
void require_decode_memory(const VolumeFileInfo& info) {
  require_host_memory(decode_peak_bytes(info, info.dims), info.file.string(), shape_text(info.dims, info.stored_type));
}

std::vector<std::byte> read_raw_bytes(const VolumeFileInfo& info, std::uint64_t bytes) {
  const std::string name = data_file_phrase(info);
  std::ifstream in = open_checked_raw(info, bytes);
  require_decode_memory(info);
  in.seekg(std::streamoff(info.data.file_offset()));
  std::vector<std::byte> data = read_growing(
      [&](std::byte* out, std::size_t n) {
        in.read(reinterpret_cast<char*>(out), std::streamsize(n));
        return std::size_t(in.gcount());
      },
      bytes);
  if (data.size() != bytes) throw InputError(name + ": cannot read volume file");
  return data;
}

std::string ended_phrase(const InflateReader& reader) {
  return reader.truncated() ? std::string(reader.label()) + " data is truncated: it ends after"
                            : "decompressed size";
}

// Where the format says the data ends the stream, nothing may follow the last step. One byte more
// tells: inflating the rest to count it would let a small file (a gzip bomb) make gigabytes of work.
void check_stream_end(const VolumeFileInfo& info, InflateReader& reader) {
  const DataLocation& d = info.data;
  if (!d.stream_bytes || reader.position() != *d.stream_bytes) return;
  std::byte extra{};
  if (reader.read(&extra, 1) == 1)
    throw InputError(data_file_phrase(info) + ": decompressed data goes on past the " + std::to_string(*d.stream_bytes) +
                     " bytes that " + layout_phrase(info) + " need");
  if (reader.truncated()) throw InputError(size_error(info, ended_phrase(reader), reader.position(), *d.stream_bytes));
}

// Deflate (gzip, zlib) expands its input at most 1032-fold: a 258-byte match coded in 2 bits. A header
// that declares more data than its compressed bytes can hold is refused before anything is inflated
// or allocated.
constexpr std::uint64_t max_deflate_ratio = 1032;

void check_compressed_size(const VolumeFileInfo& info, std::uint64_t need) {
  const DataLocation& d = info.data;
  const std::string name = data_file_phrase(info);
  std::uint64_t size = input_file_size(d.file, name, "volume file");
  std::uint64_t compressed = size > d.stream_start ? size - d.stream_start : 0;
  std::uint64_t most = compressed > UINT64_MAX / max_deflate_ratio ? UINT64_MAX : compressed * max_deflate_ratio;
  if (need <= most) return;
  throw InputError(name + ": " + layout_phrase(info) + " need " + std::to_string(need) + " bytes, but " +
                   std::to_string(compressed) + " bytes of " + to_string(d.encoding) + " data hold at most " +
                   std::to_string(most) + " (deflate expands at most 1032-fold)");
}

std::vector<std::byte> read_inflated_bytes(const VolumeFileInfo& info, std::uint64_t bytes) {
  const DataLocation& d = info.data;
  std::uint64_t need = d.offset + bytes;
  check_compressed_size(info, need);
  require_decode_memory(info);
  InflateReader reader(d.file, d.stream_start, d.encoding, data_file_phrase(info));
  if (reader.skip(d.offset) == d.offset) {
    std::vector<std::byte> data =
        read_growing([&](std::byte* out, std::size_t n) { return reader.read(out, n); }, bytes);
    if (data.size() == bytes) {
      check_stream_end(info, reader);
      return data;
    }
  }
  throw InputError(size_error(info, ended_phrase(reader), reader.position(), need));
}

}  // namespace

InflateReader::InflateReader(const std::filesystem::path& file, std::uint64_t start, Encoding encoding, std::string name)
    : in_(open_input_file(file, name, "volume file")), input_(input_chunk), encoding_(encoding), name_(std::move(name)) {
  in_.seekg(std::streamoff(start));
  unsigned char magic[2] = {0, 0};
  in_.read(reinterpret_cast<char*>(magic), 2);
  bool gzip = magic[0] == 0x1f && magic[1] == 0x8b;
  if (encoding == Encoding::gzip && !gzip) throw InputError(name_ + ": not gzip data (no 1f 8b signature)");
  in_.clear();
  in_.seekg(std::streamoff(start));
  // zlib's window bits: 15 + 16 reads gzip, plain 15 reads the zlib format of MetaImage.
  if (inflateInit2(&z_, encoding == Encoding::gzip ? 15 + 16 : 15) != Z_OK)
    throw InputError(name_ + ": cannot start zlib");
}

InflateReader::~InflateReader() { inflateEnd(&z_); }

const char* InflateReader::label() const { return encoding_ == Encoding::gzip ? "gzip" : "zlib"; }

bool InflateReader::fill_input() {
  if (z_.avail_in > 0) return true;
  in_.read(reinterpret_cast<char*>(input_.data()), std::streamsize(input_.size()));
  z_.next_in = input_.data();
  z_.avail_in = uInt(in_.gcount());
  return z_.avail_in > 0;
}

// gzip allows several members one after another (as `cat a.gz b.gz` makes); anything else after the
// end of the stream is ignored, as gzip itself does.
void InflateReader::next_member() {
  bool more = encoding_ == Encoding::gzip && fill_input() && z_.avail_in >= 2 && z_.next_in[0] == 0x1f &&
              z_.next_in[1] == 0x8b;
  if (more) {
    inflateReset(&z_);
  } else {
    ended_ = true;
  }
}

std::size_t InflateReader::read(std::byte* out, std::size_t n) {
  std::size_t done = 0;
  while (done < n && !ended_ && !truncated_) {
    // Without new input inflate may still hold output; only "no progress" (Z_BUF_ERROR) at the end of
    // the file means the stream was cut short.
    bool has_input = fill_input();
    z_.next_out = reinterpret_cast<Bytef*>(out + done);
    z_.avail_out = uInt(std::min<std::size_t>(n - done, UINT_MAX));
    uInt before = z_.avail_out;
    int result = inflate(&z_, Z_NO_FLUSH);
    done += before - z_.avail_out;
    if (result == Z_STREAM_END) {
      next_member();
    } else if (result == Z_BUF_ERROR && !has_input) {
      truncated_ = true;
    } else if (result != Z_OK) {
      throw InputError(name_ + ": corrupt " + label() + " data: " + (z_.msg ? z_.msg : "inflate failed"));
    }
  }
  position_ += done;
  return done;
}

std::uint64_t InflateReader::skip(std::uint64_t n) {
  std::vector<std::byte> scratch(std::size_t(std::min<std::uint64_t>(n, input_chunk)));
  std::uint64_t skipped = 0;
  while (skipped < n) {
    std::size_t want = std::size_t(std::min<std::uint64_t>(n - skipped, scratch.size()));
    std::size_t got = read(scratch.data(), want);
    skipped += got;
    if (got < want) break;
  }
  return skipped;
}

std::vector<std::byte> read_step_bytes(const VolumeFileInfo& info) {
  std::uint64_t bytes = info.step_bytes();
  switch (info.data.encoding) {
    case Encoding::raw: return read_raw_bytes(info, bytes);
    case Encoding::gzip:
    case Encoding::zlib: return read_inflated_bytes(info, bytes);
    case Encoding::dicom: return read_dicom_voxels(info);
    case Encoding::netcdf: break;
  }
  throw std::logic_error("read_step_bytes: NetCDF data is read by the NetCDF reader");
}

std::ifstream open_raw_data(const VolumeFileInfo& info) { return open_checked_raw(info, info.step_bytes()); }

std::string dims_text(glm::ivec3 d) {
  return std::to_string(d.x) + "x" + std::to_string(d.y) + "x" + std::to_string(d.z);
}

std::string shape_text(glm::ivec3 dims, StoredType type) { return "dims " + dims_text(dims) + " of " + to_string(type); }

std::string data_file_phrase(const VolumeFileInfo& info) {
  std::string name = info.file.string();
  if (info.data.file.empty() || info.data.file == info.file) return name;
  return name + ": data file " + info.data.file.string();
}

}  // namespace strata
