#pragma once
// A time series of volume files, one per step: a directory (its volume files) or a name whose last part
// has wildcards (`*`, `?`: "frames/t_*.nrrd"). Steps are in natural name order, so t_2 comes before t_10.
#include <filesystem>
#include <vector>

namespace strata {

bool is_series(const std::filesystem::path& file);
// The files of the series, in step order. Throws InputError for a missing folder or no matching files.
std::vector<std::filesystem::path> series_files(const std::filesystem::path& file);

}  // namespace strata
