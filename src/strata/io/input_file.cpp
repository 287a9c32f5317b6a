#include "strata/io/input_file.hpp"

#include <cerrno>
#include <cstring>
#include <iterator>

#include "strata/core/errors.hpp"

namespace strata {

namespace {

// What a file that is not a regular one is, as its type says.
std::string kind_of(std::filesystem::file_type type) {
  switch (type) {
    case std::filesystem::file_type::directory: return "a folder";
    case std::filesystem::file_type::fifo: return "a FIFO";
    case std::filesystem::file_type::socket: return "a socket";
    case std::filesystem::file_type::character: return "a character device";
    case std::filesystem::file_type::block: return "a block device";
    default: return "of unknown type";
  }
}

[[noreturn]] void cannot_open(const std::string& name, const std::string& what, const std::string& why) {
  throw InputError(name + ": cannot open " + what + ": " + why);
}

}  // namespace

void require_input_file(const std::filesystem::path& file, const std::string& name, const std::string& what) {
  std::error_code error;
  const std::filesystem::file_status status = std::filesystem::status(file, error);
  if (status.type() == std::filesystem::file_type::not_found) cannot_open(name, what, "no such file");
  if (error) cannot_open(name, what, error.message());
  if (status.type() != std::filesystem::file_type::regular)
    cannot_open(name, what, "not a regular file (" + kind_of(status.type()) + ")");
}

std::ifstream open_input_file(const std::filesystem::path& file, const std::string& name, const std::string& what) {
  require_input_file(file, name, what);
  errno = 0;
  std::ifstream in(file, std::ios::binary);
  if (!in) cannot_open(name, what, errno != 0 ? std::strerror(errno) : "open failed");
  return in;
}

std::uint64_t input_file_size(const std::filesystem::path& file, const std::string& name, const std::string& what) {
  require_input_file(file, name, what);
  std::error_code error;
  std::uint64_t size = std::filesystem::file_size(file, error);
  if (error) cannot_open(name, what, error.message());
  return size;
}

std::string read_input_file(const std::filesystem::path& file, const std::string& name, const std::string& what) {
  std::ifstream in = open_input_file(file, name, what);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw InputError(name + ": cannot read " + what);
  return text;
}

}  // namespace strata
