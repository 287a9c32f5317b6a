#pragma once
// The header of a classic NetCDF file (CDF-1, CDF-2, CDF-5), walked by Strata before the NetCDF library
// opens the file. The library allocates whatever a header claims (a 4 KB file claiming a billion
// dimensions of one variable asks for gigabytes) and reads data past the end of a truncated file as fill
// values, so both are checked here first. The walk also yields where each variable's data sits, which
// the library does not say.
#include <cstdint>
#include <string>
#include <vector>

namespace strata {

// Where a variable's data is: `begin`, and the bytes of one record (or of the whole variable), big-endian.
struct ClassicVariable {
  std::string name;
  std::uint64_t begin = 0, vsize = 0;
  bool record = false;  // its first dimension is the unlimited one: one slab per record, interleaved
};

class ClassicHeader {
 public:
  // `bytes`: the file's first bytes (the header, or as much of it as was read); `version`: 1, 2 or 5.
  // Messages name `name`.
  ClassicHeader(std::string bytes, std::uint64_t file_size, char version, std::string name);

  // Walks the header, checking every count against the bytes left in the file (an InputError if one
  // claims more). False if the header goes on past the bytes given: what was seen was sound.
  bool walk();
  // Every variable's data within the file, or an InputError "truncated: ...".
  void check_data_in_file() const;
  const std::vector<ClassicVariable>& variables() const { return variables_; }
  std::uint64_t record_bytes() const;  // the stride between records: every record variable's slab

 private:
  struct Incomplete {};
  [[noreturn]] void fail(const std::string& what) const;
  std::uint64_t left() const;
  std::uint64_t take(int width);
  std::uint64_t count();
  std::string skip(std::uint64_t n);
  template <class Item>
  void list(std::uint64_t tag, Item item);
  std::string name();
  void attribute();
  void variable();

  std::string bytes_;
  std::uint64_t file_size_;
  std::string name_;
  int width_, offset_width_;  // of counts and sizes (8 in CDF-5), and of offsets (8 from CDF-2 on)
  std::uint64_t pos_ = 0, numrecs_ = 0;
  std::vector<std::uint64_t> dim_lengths_;
  std::vector<ClassicVariable> variables_;
};

}  // namespace strata
