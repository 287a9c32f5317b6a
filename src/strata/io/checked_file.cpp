#include "strata/io/checked_file.hpp"

#include <cerrno>
#include <system_error>

namespace strata {

namespace {

[[noreturn]] void throw_errno(int error, const std::filesystem::path& path) {
  throw std::system_error(error, std::generic_category(), path.string());
}

}  // namespace

CheckedFile::CheckedFile(std::filesystem::path path) : path_(std::move(path)) {
  file_ = std::fopen(path_.c_str(), "wb");
  if (file_ == nullptr) throw_errno(errno, path_);
}

CheckedFile::~CheckedFile() {
  if (file_ != nullptr) std::fclose(file_);
}

bool CheckedFile::fail() noexcept {
  if (error_ == 0) error_ = errno != 0 ? errno : EIO;
  return false;
}

bool CheckedFile::write(const void* data, std::size_t bytes) noexcept {
  if (error_ != 0) return false;
  errno = 0;
  return std::fwrite(data, 1, bytes, file_) == bytes || fail();
}

bool CheckedFile::seek(std::uint64_t position) noexcept {
  if (error_ != 0) return false;
  errno = 0;
  return fseeko(file_, off_t(position), SEEK_SET) == 0 || fail();
}

std::uint64_t CheckedFile::tell() noexcept {
  errno = 0;
  const off_t position = ftello(file_);
  if (position < 0) return fail(), 0;
  return std::uint64_t(position);
}

bool CheckedFile::flush() noexcept {
  if (error_ != 0) return false;
  errno = 0;
  return std::fflush(file_) == 0 || fail();
}

void CheckedFile::close() {
  flush();
  errno = 0;
  const bool closed = std::fclose(file_) == 0;
  file_ = nullptr;
  if (!closed) fail();
  if (error_ != 0) throw_errno(error_, path_);
}

void write_file(const std::filesystem::path& path, std::string_view bytes) {
  CheckedFile file(path);
  file.write(bytes.data(), bytes.size());
  file.close();
}

}  // namespace strata
