#include "strata/io/netcdf_reader.hpp"

#include <bit>
#include <cmath>
#include <cstring>
#include <fstream>

#include <netcdf.h>

#include "strata/core/host_memory.hpp"
#include "strata/io/input_file.hpp"
#include "strata/io/netcdf_classic_header.hpp"
#include "strata/io/reader_support.hpp"
#include "strata/core/errors.hpp"
#include "strata/io/voxel_decode.hpp"
#include "strata/io/voxel_stream.hpp"

namespace strata {

namespace {

// One open file; closed however the reader leaves.
class NcFile {
 public:
  NcFile(const std::filesystem::path& file, const std::string& name) : name_(name) {
    check(nc_open(file.c_str(), NC_NOWRITE, &id_), "cannot open");
  }
  ~NcFile() { nc_close(id_); }
  NcFile(const NcFile&) = delete;
  NcFile& operator=(const NcFile&) = delete;
  int id() const { return id_; }
  const std::string& name() const { return name_; }
  void check(int status, const std::string& what) const {
    if (status != NC_NOERR) throw InputError(name_ + ": " + what + ": " + nc_strerror(status));
  }

 private:
  std::string name_;
  int id_ = -1;
};

constexpr std::size_t max_checked_header = std::size_t(1) << 20;

// The signatures nc_open accepts: classic "CDF" 1, 2 or 5, and HDF5 (netCDF-4). A classic header is
// walked first (ClassicHeader); it is returned when the walk reached its end.
std::optional<ClassicHeader> check_file(const std::filesystem::path& file, const std::string& name) {
  std::uint64_t size = input_file_size(file, name, "volume file");
  std::ifstream in = open_input_file(file, name, "volume file");
  std::string bytes(std::size_t(std::min<std::uint64_t>(size, max_checked_header)), '\0');
  in.read(bytes.data(), std::streamsize(bytes.size()));
  bytes.resize(std::size_t(in.gcount()));
  bool classic = bytes.size() >= 4 && bytes.compare(0, 3, "CDF") == 0 && (bytes[3] == 1 || bytes[3] == 2 || bytes[3] == 5);
  bool hdf5 = bytes.size() >= 8 && bytes.compare(0, 8, "\x89HDF\r\n\x1a\n") == 0;
  if (!classic && !hdf5) throw InputError(name + ": not a NetCDF file (no CDF or HDF5 signature)");
  if (!classic) return std::nullopt;
  char version = bytes[3];
  ClassicHeader header(std::move(bytes), size, version, name);
  if (!header.walk()) return std::nullopt;
  header.check_data_in_file();
  return header;
}

std::string var_name(const NcFile& nc, int var) {
  char text[NC_MAX_NAME + 1] = {};
  nc.check(nc_inq_varname(nc.id(), var, text), "variable name");
  return text;
}

std::vector<int> var_dims(const NcFile& nc, int var) {
  int count = 0;
  nc.check(nc_inq_varndims(nc.id(), var, &count), "variable dimensions");
  if (count > NC_MAX_VAR_DIMS || count < 0) throw InputError(nc.name() + ": a variable has " + std::to_string(count) + " dimensions");
  std::vector<int> dims(static_cast<std::size_t>(count));
  if (count > 0) nc.check(nc_inq_vardimid(nc.id(), var, dims.data()), "variable dimensions");
  return dims;
}

std::string dim_name(const NcFile& nc, int dim) {
  char text[NC_MAX_NAME + 1] = {};
  nc.check(nc_inq_dimname(nc.id(), dim, text), "dimension name");
  return text;
}

// A gridded variable: 2 to 4 dimensions, not a coordinate variable.
bool is_gridded(const NcFile& nc, int var) {
  std::vector<int> dims = var_dims(nc, var);
  return dims.size() >= 2 && dims.size() <= 4;
}

int choose_variable(const NcFile& nc, const std::string& name, const std::string& wanted) {
  int count = 0;
  nc.check(nc_inq_nvars(nc.id(), &count), "variables");
  std::vector<int> gridded;
  std::string names;
  for (int var = 0; var < count; ++var) {
    if (!is_gridded(nc, var)) continue;
    if (var_name(nc, var) == wanted) return var;
    gridded.push_back(var);
    names.append(names.empty() ? "" : ", ").append(var_name(nc, var));
  }
  if (gridded.empty()) throw InputError(name + ": no variable with 2 to 4 dimensions");
  if (!wanted.empty()) throw InputError(name + ": no variable \"" + wanted + "\" with 2 to 4 dimensions; it has " + names);
  if (gridded.size() > 1) throw InputError(name + ": several variables (" + names + "); choose one with \"variable\"");
  return gridded[0];
}

StoredType stored_type(const NcFile& nc, int var, const std::string& name) {
  nc_type type = 0;
  nc.check(nc_inq_vartype(nc.id(), var, &type), "variable type");
  switch (type) {
    case NC_BYTE: return StoredType::int8;
    case NC_UBYTE: return StoredType::uint8;
    case NC_SHORT: return StoredType::int16;
    case NC_USHORT: return StoredType::uint16;
    case NC_INT: return StoredType::int32;
    case NC_UINT: return StoredType::uint32;
    case NC_INT64: return StoredType::int64;
    case NC_UINT64: return StoredType::uint64;
    case NC_FLOAT: return StoredType::float32;
    case NC_DOUBLE: return StoredType::float64;
    default: break;
  }
  unsupported_type(name, "NetCDF type " + std::to_string(type));
}

// A numeric attribute of `var` with `count` values, if it has one.
std::optional<std::vector<double>> attribute(const NcFile& nc, int var, const char* key, std::size_t count) {
  nc_type type = 0;
  std::size_t length = 0;
  if (nc_inq_att(nc.id(), var, key, &type, &length) != NC_NOERR || length != count) return std::nullopt;
  if (type == NC_CHAR || type == NC_STRING) return std::nullopt;
  std::vector<double> values(count);
  if (nc_get_att_double(nc.id(), var, key, values.data()) != NC_NOERR) return std::nullopt;
  return values;
}

std::string text_attribute(const NcFile& nc, int var, const char* key) {
  nc_type type = 0;
  std::size_t length = 0;
  if (nc_inq_att(nc.id(), var, key, &type, &length) != NC_NOERR || type != NC_CHAR || length > 256) return {};
  std::string text(length, '\0');
  if (nc_get_att_text(nc.id(), var, key, text.data()) != NC_NOERR) return {};
  return lowercase(trim(text.c_str()));
}

void set_values(VolumeFileInfo& info, const NcFile& nc, int var) {
  auto fill = attribute(nc, var, "_FillValue", 1);
  if (!fill) fill = attribute(nc, var, "missing_value", 1);
  if (fill) info.fill_value = (*fill)[0];
  auto range = attribute(nc, var, "valid_range", 2);
  auto lo = attribute(nc, var, "valid_min", 1), hi = attribute(nc, var, "valid_max", 1);
  if (!range && lo && hi) range = std::vector<double>{(*lo)[0], (*hi)[0]};
  if (!range) range = attribute(nc, var, "actual_range", 2);
  if (range && std::isfinite((*range)[0]) && std::isfinite((*range)[1]) && (*range)[1] > (*range)[0])
    info.value_range = glm::dvec2((*range)[0], (*range)[1]);
  if (attribute(nc, var, "scale_factor", 1) || attribute(nc, var, "add_offset", 1))
    info.warnings.push_back(info.file.string() + ": scale_factor and add_offset of " + info.variable +
                            " are not applied: the transfer function sees stored values");
}

// The coordinate variable of `dim` (a 1D variable of the same name), as doubles; empty without one.
std::vector<double> coordinates(const NcFile& nc, int dim, int& var) {
  std::string name = dim_name(nc, dim);
  std::size_t length = 0;
  if (nc_inq_varid(nc.id(), name.c_str(), &var) != NC_NOERR || nc_inq_dimlen(nc.id(), dim, &length) != NC_NOERR)
    return {};
  std::vector<int> dims = var_dims(nc, var);
  if (dims.size() != 1 || dims[0] != dim || length < 2 || length > 65536) return {};
  std::vector<double> values(length);
  if (nc_get_var_double(nc.id(), var, values.data()) != NC_NOERR) return {};
  return values;
}

// One axis's spacing from its coordinates: the step if even, else the mean step with a warning.
double axis_spacing(VolumeFileInfo& info, const std::string& axis, const std::vector<double>& c) {
  double mean = std::abs(c.back() - c.front()) / double(c.size() - 1);
  for (std::size_t i = 1; i < c.size(); ++i) {
    double step = std::abs(c[i] - c[i - 1]);
    if (std::abs(step - mean) <= 1e-6 * std::max(mean, 1e-300)) continue;
    info.warnings.push_back(info.file.string() + ": the " + axis + " coordinates are unevenly spaced (" +
                            number_text(c.front()) + " to " + number_text(c.back()) +
                            "); Strata renders them with their mean step " + number_text(mean));
    break;
  }
  return mean;
}

void set_geometry(VolumeFileInfo& info, const NcFile& nc, const std::vector<int>& dims) {  // spatial, slowest first
  glm::dvec3 spacing(1.0);
  bool any = false;
  for (std::size_t axis = 0; axis < std::min<std::size_t>(3, dims.size()); ++axis) {
    int dim = dims[dims.size() - 1 - axis], var = -1;
    std::vector<double> c = coordinates(nc, dim, var);
    if (c.empty()) continue;
    std::string label = dim_name(nc, dim);
    spacing[int(axis)] = axis_spacing(info, label, c);
    bool decreasing = c.back() < c.front();
    bool down = axis == 2 && text_attribute(nc, var, "positive") == "down";
    info.flipped[int(axis)] = decreasing != down;
    any = true;
  }
  if (any) set_spacing(info, info.file.string(), spacing);
}

// The variable's grid, slowest first as NetCDF lists them: a leading time dimension (the unlimited
// one, or the first of four), then z, y, x (as many as there are).
struct Grid {
  bool timed = false;
  std::vector<int> spatial;
};

Grid grid_of(const NcFile& nc, int var) {
  std::vector<int> dims = var_dims(nc, var);
  int unlimited = -1;
  nc_inq_unlimdim(nc.id(), &unlimited);
  Grid grid;
  grid.timed = dims.size() == 4 || (dims.size() >= 2 && dims[0] == unlimited);
  grid.spatial.assign(dims.begin() + (grid.timed ? 1 : 0), dims.end());
  return grid;
}

std::int64_t dim_length(const NcFile& nc, int dim) {
  std::size_t length = 0;
  nc.check(nc_inq_dimlen(nc.id(), dim, &length), "dimension length");
  return length > std::size_t(INT64_MAX) ? INT64_MAX : std::int64_t(length);
}

// x, y, z (as many as there are, padded to three so that a 4th is time steps), then time.
std::vector<std::int64_t> sizes(const NcFile& nc, int var) {
  Grid grid = grid_of(nc, var);
  std::vector<std::int64_t> sizes;
  for (auto it = grid.spatial.rbegin(); it != grid.spatial.rend(); ++it) sizes.push_back(dim_length(nc, *it));
  if (!grid.timed) return sizes;
  sizes.resize(3, 1);
  sizes.push_back(dim_length(nc, var_dims(nc, var)[0]));
  return sizes;
}

// A classic file's variable is raw big-endian data at `begin`, a record variable's steps one record
// apart: recorded so that a brick reader can read it by offset.
void set_classic_location(VolumeFileInfo& info, const std::optional<ClassicHeader>& header) {
  if (!header) return;
  for (const ClassicVariable& v : header->variables()) {
    if (v.name != info.variable) continue;
    info.data.offset = v.begin;
    info.data.byte_order = ByteOrder::big;
    info.time_step_bytes = v.record ? header->record_bytes() : info.step_bytes();
  }
}

}  // namespace

VolumeFileInfo read_netcdf_info(const std::filesystem::path& file, const std::string& variable) {
  const std::string name = file.string();
  std::optional<ClassicHeader> classic = check_file(file, name);
  NcFile nc(file, name);
  int var = choose_variable(nc, name, variable);
  VolumeFileInfo info;
  info.format = FileFormat::netcdf;
  info.file = file;
  info.variable = var_name(nc, var);
  set_stored_type(info, name, stored_type(nc, var, name));
  set_dims(info, name, sizes(nc, var));
  set_geometry(info, nc, grid_of(nc, var).spatial);
  set_values(info, nc, var);
  info.data.file = file;
  info.data.encoding = Encoding::netcdf;
  info.time_step_bytes = 0;
  set_classic_location(info, classic);
  return info;
}

std::vector<std::byte> read_netcdf_step(const VolumeFileInfo& info) {
  NcFile nc(info.file, info.file.string());
  int var = -1;
  nc.check(nc_inq_varid(nc.id(), info.variable.c_str(), &var), "variable " + info.variable);
  Grid grid = grid_of(nc, var);
  std::vector<std::size_t> start, count;
  if (grid.timed) start.push_back(std::size_t(info.file_step)), count.push_back(1);
  for (int dim : grid.spatial) start.push_back(0), count.push_back(std::size_t(dim_length(nc, dim)));
  require_host_memory(decode_peak_bytes(info, info.dims), info.file.string(), shape_text(info.dims, info.stored_type));
  std::vector<std::byte> data(std::size_t(info.step_bytes()));
  nc.check(nc_get_vara(nc.id(), var, start.data(), count.data(), data.data()), "cannot read " + info.variable);
  return data;
}

}  // namespace strata
