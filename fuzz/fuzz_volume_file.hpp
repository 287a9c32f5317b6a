#pragma once
// What every reader's fuzz target does: write the input where the reader expects a file (a folder of
// this process on tmpfs), read its header, and read the voxels when they are small. InputError is the
// expected answer to bad input; a crash, a sanitizer report or any other exception is a bug.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

#include <strata/core/scene.hpp>
#include <strata/io/volume_file.hpp>

namespace strata::fuzz {

// Voxels are read only up to this size, so that a header claiming gigabytes costs no memory here.
inline constexpr std::uint64_t max_fuzz_voxel_bytes = std::uint64_t(1) << 24;

inline const std::filesystem::path& fuzz_dir() {
  static const std::filesystem::path dir = [] {
    std::error_code error;
    std::filesystem::path base = std::filesystem::is_directory("/dev/shm", error) ? "/dev/shm" : std::filesystem::temp_directory_path();
    std::filesystem::path d = base / ("strata_fuzz_" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

inline std::filesystem::path write_input(const std::string& name, const std::uint8_t* data, std::size_t size) {
  std::filesystem::path file = fuzz_dir() / name;
  std::ofstream(file, std::ios::binary | std::ios::trunc).write(reinterpret_cast<const char*>(data), std::streamsize(size));
  return file;
}

// Headers name detached data files; a name with a folder could reach any file on the machine, so such
// inputs are left out (the readers resolve plain names next to the header, in fuzz_dir()).
inline bool names_a_folder(const std::uint8_t* data, std::size_t size) {
  return std::memchr(data, '/', size) != nullptr;
}

inline void read_volume(const std::filesystem::path& file, const VolumeFileRequest& request = {}) {
  try {
    VolumeFileInfo info = read_volume_file_info(file, request);
    if (info.step_bytes() <= max_fuzz_voxel_bytes) read_volume_file(info, std::nullopt);
  } catch (const InputError&) {
  }
}

}  // namespace strata::fuzz
