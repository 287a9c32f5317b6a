#include "strata/io/netcdf_classic_header.hpp"

#include <algorithm>

#include "strata/core/errors.hpp"

namespace strata {

namespace {

constexpr std::uint64_t dimension_tag = 0x0A, variable_tag = 0x0B, attribute_tag = 0x0C;

}  // namespace

ClassicHeader::ClassicHeader(std::string bytes, std::uint64_t file_size, char version, std::string name)
    : bytes_(std::move(bytes)), file_size_(file_size), name_(std::move(name)), width_(version == 5 ? 8 : 4),
      offset_width_(version == 1 ? 4 : 8) {}

bool ClassicHeader::walk() {
  try {
    pos_ = 4;
    numrecs_ = take(width_);
    list(dimension_tag, [&] { name(), dim_lengths_.push_back(take(width_)); });
    // Length 0 marks the one unlimited (record) dimension. libnetcdf 4.9 divides by a product of
    // dimension lengths when it checks variable sizes, so a second zero-length dimension, or the record
    // dimension anywhere but first in a variable, makes it die of a division by zero (found by fuzzing).
    if (std::count(dim_lengths_.begin(), dim_lengths_.end(), 0) > 1) fail("more than one unlimited dimension");
    list(attribute_tag, [&] { attribute(); });
    list(variable_tag, [&] { variable(); });
    return true;
  } catch (const Incomplete&) {
    return false;
  }
}

std::uint64_t ClassicHeader::record_bytes() const {
  std::uint64_t bytes = 0;
  for (const ClassicVariable& v : variables_) bytes += v.record ? v.vsize : 0;
  return bytes;
}

void ClassicHeader::check_data_in_file() const {
  bool streaming = numrecs_ == (width_ == 8 ? UINT64_MAX : 0xffffffffu);
  for (const ClassicVariable& v : variables_) {
    // A vsize of 2^32 - 1 stands for "too large to say"; a streamed or empty record count says nothing.
    if (v.vsize == 0xffffffffu || (v.record && (streaming || numrecs_ == 0))) continue;
    std::uint64_t records = v.record ? (numrecs_ - 1) : 0, end = 0;
    bool overflow = __builtin_mul_overflow(records, record_bytes(), &end) || __builtin_add_overflow(end, v.begin, &end) ||
                    __builtin_add_overflow(end, v.vsize, &end);
    // The last record of a file with one record variable is not padded to 4 bytes.
    if (overflow || end > file_size_ + 3)
      throw InputError(name_ + ": truncated: the data of " + v.name + " ends at byte " +
                       (overflow ? std::string("2^64 or beyond") : std::to_string(end)) +
                       ", but the file has " + std::to_string(file_size_) + " bytes");
  }
}

void ClassicHeader::fail(const std::string& what) const {
  throw InputError(name_ + ": corrupt NetCDF header: " + what + " at byte " + std::to_string(pos_));
}

std::uint64_t ClassicHeader::left() const { return file_size_ - std::min(pos_, file_size_); }

std::uint64_t ClassicHeader::take(int width) {
  if (pos_ + std::uint64_t(width) > bytes_.size()) {
    if (bytes_.size() < file_size_) throw Incomplete{};
    fail("the header ends early");
  }
  std::uint64_t value = 0;
  for (int i = 0; i < width; ++i) value = value << 8 | static_cast<unsigned char>(bytes_[std::size_t(pos_++)]);
  return value;
}

// Each dimension, attribute, variable, name character or value takes at least a byte, so no count
// may exceed the bytes left in the file.
std::uint64_t ClassicHeader::count() {
  std::uint64_t n = take(width_);
  if (n > left()) fail("a count of " + std::to_string(n) + ", more than the file holds");
  return n;
}

std::string ClassicHeader::skip(std::uint64_t n) {
  std::uint64_t padded = (n + 3) / 4 * 4;
  if (padded > left()) fail("an entry longer than the file");
  if (pos_ + padded > bytes_.size()) throw Incomplete{};
  std::string text = bytes_.substr(std::size_t(pos_), std::size_t(n));
  pos_ += padded;
  return text;
}

template <class Item>
void ClassicHeader::list(std::uint64_t tag, Item item) {
  std::uint64_t t = take(4), n = count();
  if (t == 0 && n == 0) return;  // ABSENT
  if (t != tag) fail("tag " + std::to_string(t) + " where " + std::to_string(tag) + " belongs");
  for (std::uint64_t i = 0; i < n; ++i) item();
}

std::string ClassicHeader::name() { return skip(count()); }

void ClassicHeader::attribute() {
  name();
  static const int sizes[] = {0, 1, 1, 2, 4, 4, 8, 1, 2, 4, 8, 8};  // by nc_type, NC_BYTE (1) to NC_UINT64 (11)
  std::uint64_t type = take(4), n = count();
  if (type < 1 || type > 11) fail("attribute type " + std::to_string(type));
  skip(n * std::uint64_t(sizes[type]));
}

void ClassicHeader::variable() {
  ClassicVariable v;
  v.name = name();
  std::uint64_t dims = count();
  for (std::uint64_t i = 0; i < dims; ++i) {
    std::uint64_t id = take(width_);
    if (id >= dim_lengths_.size()) fail("dimension id " + std::to_string(id));
    bool unlimited = dim_lengths_[std::size_t(id)] == 0;
    if (i == 0) v.record = unlimited;
    else if (unlimited) fail("the unlimited dimension is not the first of variable " + v.name);
  }
  list(attribute_tag, [&] { attribute(); });
  std::uint64_t type = take(4);
  if (type < 1 || type > 11) fail("variable type " + std::to_string(type));
  v.vsize = take(width_);
  v.begin = take(offset_width_);
  variables_.push_back(std::move(v));
}

}  // namespace strata
