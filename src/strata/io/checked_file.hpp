#pragma once
// A file being written where every write and the close are checked: a full disk (ENOSPC), a file size
// limit (EFBIG) or an I/O error is kept with its errno from the first failure on, and close() reports
// it. The image, stats and table writers all go through it, so none of them can report success for a
// file that did not reach the disk whole. One thread at a time.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string_view>

namespace strata {

class CheckedFile {
 public:
  // Opens `path` for writing, truncating it. Throws std::system_error "<path>: <reason>".
  explicit CheckedFile(std::filesystem::path path);
  // Closes a file the caller gave up on, ignoring errors (the caller is already failing).
  ~CheckedFile();
  CheckedFile(const CheckedFile&) = delete;
  CheckedFile& operator=(const CheckedFile&) = delete;

  // These do not throw, so libraries that cannot take an exception (libpng) can call them: they
  // return false after the first failure, whose errno close() reports.
  bool write(const void* data, std::size_t bytes) noexcept;
  bool seek(std::uint64_t position) noexcept;
  std::uint64_t tell() noexcept;
  bool flush() noexcept;
  bool failed() const { return error_ != 0; }

  // Flushes and closes. Throws std::system_error "<path>: <reason>" for the first failure of any
  // write, seek or flush before, or of the close itself.
  void close();
  const std::filesystem::path& path() const { return path_; }

 private:
  bool fail() noexcept;  // records errno (EIO where the library left none); returns false

  std::filesystem::path path_;
  std::FILE* file_ = nullptr;
  int error_ = 0;
};

// Writes `bytes` to `path` through a CheckedFile. Throws std::system_error "<path>: <reason>".
void write_file(const std::filesystem::path& path, std::string_view bytes);

}  // namespace strata
