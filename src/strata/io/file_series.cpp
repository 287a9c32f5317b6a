#include "strata/io/file_series.hpp"

#include <algorithm>
#include <cctype>
#include <string_view>

#include "strata/core/errors.hpp"
#include "strata/io/sidecar_reader.hpp"
#include "strata/io/volume_file.hpp"

namespace strata {

namespace {

bool has_wildcard(std::string_view text) { return text.find_first_of("*?") != std::string_view::npos; }

// Glob matching of one name: `*` any run of characters, `?` one character.
bool matches(std::string_view pattern, std::string_view name) {
  std::size_t p = 0, n = 0, star = std::string_view::npos, resume = 0;
  while (n < name.size()) {
    if (p < pattern.size() && (pattern[p] == '?' || pattern[p] == name[n])) {
      ++p, ++n;
    } else if (p < pattern.size() && pattern[p] == '*') {
      star = p++, resume = n;
    } else if (star != std::string_view::npos) {
      p = star + 1, n = ++resume;
    } else {
      return false;
    }
  }
  while (p < pattern.size() && pattern[p] == '*') ++p;
  return p == pattern.size();
}

// "t2" < "t10": runs of digits compare as numbers.
bool natural_less(const std::string& a, const std::string& b) {
  std::size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    if (std::isdigit(static_cast<unsigned char>(a[i])) && std::isdigit(static_cast<unsigned char>(b[j]))) {
      std::size_t i0 = i, j0 = j;
      while (i < a.size() && std::isdigit(static_cast<unsigned char>(a[i]))) ++i;
      while (j < b.size() && std::isdigit(static_cast<unsigned char>(b[j]))) ++j;
      std::string_view da = std::string_view(a).substr(i0, i - i0), db = std::string_view(b).substr(j0, j - j0);
      while (da.size() > 1 && da.front() == '0') da.remove_prefix(1);
      while (db.size() > 1 && db.front() == '0') db.remove_prefix(1);
      if (da.size() != db.size()) return da.size() < db.size();
      if (da != db) return da < db;
    } else {
      if (a[i] != b[j]) return a[i] < b[j];
      ++i, ++j;
    }
  }
  return a.size() - i < b.size() - j;
}

// In a folder, the entries that are steps: a known extension, or raw data with a sidecar. Sidecars
// themselves and detached data files (a .nhdr's .raw) are not steps. A step that is not a regular
// file (a FIFO named t3.nrrd) is still a step, and its reader refuses it: skipping it would quietly
// renumber the steps after it.
bool is_volume_file(const std::filesystem::path& file) {
  std::error_code error;
  if (format_from_name(file)) return true;
  return std::filesystem::exists(sidecar_of(file), error) && !std::filesystem::is_directory(file, error);
}

}  // namespace

bool is_series(const std::filesystem::path& file) {
  std::error_code error;
  return std::filesystem::is_directory(file, error) || has_wildcard(file.filename().string());
}

std::vector<std::filesystem::path> series_files(const std::filesystem::path& file) {
  std::error_code error;
  bool folder = std::filesystem::is_directory(file, error);
  std::filesystem::path dir = folder ? file : file.parent_path();
  std::string pattern = folder ? "*" : file.filename().string();
  if (has_wildcard(dir.string())) throw InputError(file.string() + ": wildcards may only be in the file name");
  if (!std::filesystem::is_directory(dir, error)) throw InputError(file.string() + ": cannot open folder " + dir.string());
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(dir, error))
    if (matches(pattern, entry.path().filename().string()) && is_volume_file(entry.path())) files.push_back(entry.path());
  if (files.empty()) throw InputError(file.string() + ": no volume files in the series");
  std::sort(files.begin(), files.end(), [](const auto& a, const auto& b) { return natural_less(a.filename().string(), b.filename().string()); });
  return files;
}

}  // namespace strata
