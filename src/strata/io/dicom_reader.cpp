#include "strata/io/dicom_reader.hpp"

#include <algorithm>
#include <bit>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>
#include <string>

#include <gdcmAttribute.h>
#include <gdcmImage.h>
#include <gdcmImageHelper.h>
#include <gdcmImageReader.h>
#include <gdcmReader.h>
#include <gdcmScanner.h>
#include <gdcmTag.h>
#include <gdcmTrace.h>

#include "strata/core/errors.hpp"
#include "strata/core/host_memory.hpp"
#include "strata/core/number_text.hpp"
#include "strata/io/input_file.hpp"
#include "strata/io/reader_support.hpp"
#include "strata/io/voxel_stream.hpp"

namespace strata {

namespace {

namespace fs = std::filesystem;

const gdcm::Tag kSeriesUid(0x0020, 0x000e), kPosition(0x0020, 0x0032), kOrientation(0x0020, 0x0037),
    kRows(0x0028, 0x0010), kColumns(0x0028, 0x0011), kPixelSpacing(0x0028, 0x0030), kSamples(0x0028, 0x0002),
    kBitsAllocated(0x0028, 0x0100), kPixelRepresentation(0x0028, 0x0103), kIntercept(0x0028, 0x1052),
    kSlope(0x0028, 0x1053), kModality(0x0008, 0x0060), kFrames(0x0028, 0x0008);

// Positions and directions agree within this, in millimetres or direction cosines: scanners write
// them as decimal strings of up to 16 characters, rounded.
constexpr double kPositionTolerance = 1e-3;
constexpr double kDirectionTolerance = 1e-4;

void quiet_gdcm() {
  static const bool once = [] {
    gdcm::Trace::SetWarning(false);  // engine/ prints nothing; every problem is an InputError
    gdcm::Trace::SetDebug(false);
    gdcm::Trace::SetError(false);
    return true;
  }();
  (void)once;
}

// Every element's length checked against the file before GDCM sees it: Debian's GDCM keeps its
// asserts (one aborts on a file meta element cut short) and allocates an element's declared length
// before reading it (a 16 KiB file can ask for 4 GiB). This walks the element headers only, in the
// file's transfer syntax, entering sequences and items; it does not interpret a value.
// A file's bytes read where they are asked for, a block at a time: the walk below reads element
// headers and skips values, so a series' pixel data is never read for it.
class FileBytes {
 public:
  explicit FileBytes(const fs::path& file) : in_(file, std::ios::binary) {
    std::error_code error;
    size_ = std::size_t(fs::file_size(file, error));
    if (error || !in_) throw InputError(file.string() + ": cannot read the DICOM file");
  }
  std::size_t size() const { return size_; }
  unsigned char operator[](std::size_t at) {
    if (at < block_at_ || at >= block_at_ + block_.size()) load(at - at % kBlock);
    return block_[at - block_at_];
  }
  std::string text(std::size_t at, std::size_t n) {
    std::string out;
    for (std::size_t i = 0; i < n; ++i) out.push_back(char((*this)[at + i]));
    return out;
  }

 private:
  static constexpr std::size_t kBlock = 65536;
  void load(std::size_t at) {
    block_.resize(std::min(kBlock, size_ - at));
    in_.seekg(std::streamoff(at));
    in_.read(reinterpret_cast<char*>(block_.data()), std::streamsize(block_.size()));
    block_at_ = at;
  }
  std::ifstream in_;
  std::size_t size_ = 0, block_at_ = 0;
  std::vector<unsigned char> block_;
};

class ElementBounds {
 public:
  explicit ElementBounds(const fs::path& file) : file_(file), d_(file) {}

  void check() {
    std::size_t at = 132;
    // The file meta information is explicit VR little endian whatever the data set's syntax.
    std::string syntax;
    bool any = false;
    while (at + 4 <= d_.size() && u16(at, false) == 0x0002) {
      const std::size_t value = header(at, true, false);
      const std::uint64_t length = last_length_;
      if (length == kUndefined) fail("its file meta information has an element of undefined length");
      // The meta group's elements are of these VRs only, and GDCM asserts on others (a sequence).
      const std::string vr = d_.text(at + 4, 2);
      if (vr != "UL" && vr != "OB" && vr != "UI" && vr != "SH" && vr != "AE" && vr != "UR")
        fail("its file meta information has an element of VR " + vr + " at byte " + std::to_string(at));
      if (u16(at + 2, false) == 0x0010) syntax = d_.text(value, std::size_t(std::min<std::uint64_t>(length, 64)));
      at = value + std::size_t(length);
      any = true;
    }
    if (!any) fail("its file meta information is missing (no group 0002 after \"DICM\")");
    // GDCM asserts when the file ends with its meta information.
    if (at + 8 > d_.size()) fail("it holds file meta information and no data set");
    while (!syntax.empty() && (syntax.back() == '\0' || syntax.back() == ' ')) syntax.pop_back();
    const bool implicit = syntax == "1.2.840.10008.1.2";
    const bool big = syntax == "1.2.840.10008.1.2.2";
    if (syntax == "1.2.840.10008.1.2.1.99") return;  // deflated: GDCM inflates it; nothing to walk here
    walk_data_set(at, implicit, big);
  }

 private:
  static constexpr std::uint64_t kUndefined = 0xffffffffu;
  static constexpr std::size_t kOpen = std::size_t(-1);  // a container of undefined length
  static constexpr std::uint32_t kItem = 0xfffee000u, kItemEnd = 0xfffee00du, kSequenceEnd = 0xfffee0ddu;

  // Sequences hold items, items hold elements, and GDCM asserts on anything else (an item outside a
  // sequence, say), so the walk keeps the nesting. Implicit VR does not name sequences: an element
  // whose value starts with an item is one.
  void walk_data_set(std::size_t at, bool implicit, bool big) {
    struct Container {
      bool sequence;
      std::size_t end;
    };
    std::vector<Container> open;
    bool fragments = false;  // inside encapsulated pixel data: items are compressed bytes, not elements
    for (;;) {
      while (!open.empty() && open.back().end != kOpen && at >= open.back().end) {
        if (at > open.back().end) fail("an element at byte " + std::to_string(at) + " runs past its sequence or item");
        open.pop_back();
      }
      if (at >= d_.size()) break;
      if (open.size() > 64) fail("its sequences nest deeper than 64");
      const std::size_t value = header(at, !implicit, big);
      const std::uint64_t length = last_length_;
      const std::size_t end = length == kUndefined ? kOpen : value + std::size_t(length);
      const bool in_sequence = !open.empty() && open.back().sequence;
      const std::string where = " at byte " + std::to_string(at);
      if (fragments) {
        if (last_tag_ == kSequenceEnd) fragments = false;
        else if (last_tag_ != kItem || end == kOpen) fail("its encapsulated pixel data holds a bad fragment" + where);
        at = end == kOpen ? value : end;
        continue;
      }
      if (last_tag_ == kItem) {
        if (!in_sequence) fail("an item outside a sequence" + where);
        open.push_back({false, end});
        at = value;
        continue;
      }
      if (last_tag_ == kItemEnd || last_tag_ == kSequenceEnd) {
        const bool closes_item = last_tag_ == kItemEnd;
        if (open.empty() || open.back().sequence == closes_item || open.back().end != kOpen)
          fail("a delimiter outside a container of undefined length" + where);
        open.pop_back();
        at = value;
        continue;
      }
      if ((last_tag_ >> 16) == 0xfffe || in_sequence) fail("a sequence holds something other than items" + where);
      const bool starts_with_item = value + 4 <= d_.size() && u16(value, big) == 0xfffe && u16(value + 2, big) == 0xe000;
      const bool sequence = last_is_container_ || (implicit && starts_with_item && length != 0);
      if (sequence) {
        open.push_back({true, end});
        at = value;
      } else if (end == kOpen) {
        // Encapsulated pixel data (GDCM checks the fragments' contents as it decodes them); an
        // undefined-length UN holds implicit-VR elements, which this walk does not follow.
        if (last_tag_ != 0x7fe00010u) return;
        fragments = true;
        at = value;
      } else {
        at = end;
      }
    }
    if (fragments || !open.empty()) fail("it ends inside a sequence, an item or its pixel data");
  }

  [[noreturn]] void fail(const std::string& what) const { throw InputError(file_.string() + ": " + what); }
  unsigned u16(std::size_t at, bool big) {
    return big ? unsigned(d_[at]) << 8 | d_[at + 1] : unsigned(d_[at]) | unsigned(d_[at + 1]) << 8;
  }
  std::uint64_t u32(std::size_t at, bool big) {
    return big ? std::uint64_t(u16(at, true)) << 16 | u16(at + 2, true)
               : std::uint64_t(u16(at, false)) | std::uint64_t(u16(at + 2, false)) << 16;
  }
  // The element header at `at`: where its value starts; its length and whether it holds elements.
  std::size_t header(std::size_t at, bool explicit_vr, bool big) {
    if (at + 8 > d_.size()) fail("an element header is cut short at byte " + std::to_string(at));
    const unsigned group = u16(at, big), element = u16(at + 2, big);
    last_tag_ = std::uint32_t(group) << 16 | element;
    std::size_t value = at + 8;
    last_is_container_ = false;
    if (group == 0xfffe) {  // items and delimiters: no VR, a 4-byte length
      last_length_ = u32(at + 4, big);
      last_is_container_ = element == 0xe000;
    } else if (explicit_vr) {
      const std::string vr = d_.text(at + 4, 2);
      // GDCM asserts on a value representation it does not know.
      static const std::string known = "AE AS AT CS DA DS DT FL FD IS LO LT OB OD OF OL OV OW PN SH SL SQ SS ST SV TM "
                                       "UC UI UL UN UR US UT UV";
      if (vr.find(' ') != std::string::npos || known.find(vr) == std::string::npos || known.find(vr) % 3 != 0)
        fail("element (" + hex(group) + "," + hex(element) + ") at byte " + std::to_string(at) +
             " has no known value representation");
      const bool long_length = vr == "OB" || vr == "OW" || vr == "OF" || vr == "SQ" || vr == "UT" || vr == "UN" ||
                               vr == "OD" || vr == "OL" || vr == "OV" || vr == "UC" || vr == "UR" || vr == "SV" ||
                               vr == "UV";
      if (long_length) {
        if (at + 12 > d_.size()) fail("an element header is cut short at byte " + std::to_string(at));
        last_length_ = u32(at + 8, big);
        value = at + 12;
      } else {
        last_length_ = u16(at + 6, big);
      }
      last_is_container_ = vr == "SQ";
      // GDCM asserts on an undefined length anywhere else.
      const bool may_be_undefined = vr == "SQ" || vr == "UN" || (last_tag_ == 0x7fe00010u && (vr == "OB" || vr == "OW"));
      if (last_length_ == kUndefined && !may_be_undefined)
        fail("element (" + hex(group) + "," + hex(element) + ") at byte " + std::to_string(at) + " of VR " + vr +
             " has an undefined length, which only sequences and pixel data may have");
    } else {
      last_length_ = u32(at + 4, big);
    }
    if (last_length_ != kUndefined && value + last_length_ > d_.size())
      fail("element (" + hex(group) + "," + hex(element) + ") at byte " + std::to_string(at) + " declares " +
           std::to_string(last_length_) + " bytes, more than the file holds: it is cut short or lies");
    return value;
  }
  static std::string hex(unsigned x) {
    char text[8];
    std::snprintf(text, sizeof text, "%04X", x);
    return text;
  }

  fs::path file_;
  FileBytes d_;
  std::uint64_t last_length_ = 0;
  std::uint32_t last_tag_ = 0;
  bool last_is_container_ = false;
};

void require_bounded_elements(const fs::path& file) { ElementBounds(file).check(); }

// The numbers of a DICOM multi-valued decimal or integer string ("0.5\0.5").
std::vector<double> numbers(const std::string& text) {
  std::vector<double> out;
  std::stringstream in(text);
  std::string part;
  while (std::getline(in, part, '\\')) {
    char* end = nullptr;
    const double x = std::strtod(part.c_str(), &end);
    if (end == part.c_str() || !std::isfinite(x)) return {};
    out.push_back(x);
  }
  return out;
}

// One slice's header, as the Scanner read it (only the tags above, not the pixels).
struct Slice {
  fs::path file;
  std::string series, modality;
  glm::dvec3 position{0.0}, row{0.0}, column{0.0};
  glm::dvec2 pixel_spacing{0.0};  // between rows (y), between columns (x): DICOM's order
  int rows = 0, columns = 0, samples = 1, bits = 0, representation = 0, frames = 1;
  Rescale rescale;
  double along = 0.0;  // the position along the slice normal
};

std::string required(const gdcm::Scanner& scanner, const fs::path& file, const gdcm::Tag& tag, const char* name) {
  const char* value = scanner.GetValue(file.c_str(), tag);
  if (value == nullptr || *value == '\0') throw InputError(file.string() + ": DICOM " + name + " is missing");
  return value;
}

std::vector<double> required_numbers(const gdcm::Scanner& scanner, const fs::path& file, const gdcm::Tag& tag,
                                     const char* name, std::size_t count) {
  std::vector<double> x = numbers(required(scanner, file, tag, name));
  if (x.size() != count)
    throw InputError(file.string() + ": DICOM " + name + " \"" + required(scanner, file, tag, name) + "\" is not " +
                     std::to_string(count) + " numbers");
  return x;
}

Slice slice_header(const gdcm::Scanner& scanner, const fs::path& file) {
  Slice s;
  s.file = file;
  auto optional_text = [&](const gdcm::Tag& tag) {
    const char* value = scanner.GetValue(file.c_str(), tag);
    return value ? std::string(value) : std::string();
  };
  auto integer = [&](const gdcm::Tag& tag, const char* name) {
    return int(required_numbers(scanner, file, tag, name, 1)[0]);
  };
  s.series = optional_text(kSeriesUid);
  s.modality = optional_text(kModality);
  const std::vector<double> p = required_numbers(scanner, file, kPosition, "ImagePositionPatient", 3);
  const std::vector<double> o = required_numbers(scanner, file, kOrientation, "ImageOrientationPatient", 6);
  const std::vector<double> spacing = required_numbers(scanner, file, kPixelSpacing, "PixelSpacing", 2);
  s.position = {p[0], p[1], p[2]};
  s.row = {o[0], o[1], o[2]};
  s.column = {o[3], o[4], o[5]};
  s.pixel_spacing = {spacing[0], spacing[1]};
  s.rows = integer(kRows, "Rows");
  s.columns = integer(kColumns, "Columns");
  s.bits = integer(kBitsAllocated, "BitsAllocated");
  s.representation = integer(kPixelRepresentation, "PixelRepresentation");
  if (!optional_text(kSamples).empty()) s.samples = integer(kSamples, "SamplesPerPixel");
  if (!optional_text(kFrames).empty()) s.frames = integer(kFrames, "NumberOfFrames");
  const std::vector<double> slope = numbers(optional_text(kSlope)), intercept = numbers(optional_text(kIntercept));
  if (slope.size() == 1) s.rescale.slope = slope[0];
  if (intercept.size() == 1) s.rescale.intercept = intercept[0];
  return s;
}

StoredType stored_type(const std::string& name, int bits, int representation, int samples) {
  if (samples != 1)
    throw InputError(name + ": " + std::to_string(samples) + " samples per pixel (colour); Strata renders one");
  const bool is_signed = representation == 1;
  switch (bits) {
    case 8: return is_signed ? StoredType::int8 : StoredType::uint8;
    case 16: return is_signed ? StoredType::int16 : StoredType::uint16;
    case 32: return is_signed ? StoredType::int32 : StoredType::uint32;
    default: break;
  }
  throw InputError(name + ": BitsAllocated " + std::to_string(bits) + " is not supported; Strata reads 8, 16 and 32");
}

// The unit row and column directions, checked orthonormal, and the normal that orders the slices.
glm::dmat3 directions(const std::string& name, glm::dvec3 row, glm::dvec3 column) {
  if (std::abs(glm::length(row) - 1.0) > kDirectionTolerance || std::abs(glm::length(column) - 1.0) > kDirectionTolerance ||
      std::abs(glm::dot(row, column)) > kDirectionTolerance)
    throw InputError(name + ": ImageOrientationPatient " + vector_text(row) + ", " + vector_text(column) +
                     " is not two orthogonal unit vectors");
  return glm::dmat3(row, column, glm::cross(row, column));
}

bool same_direction(glm::dvec3 a, glm::dvec3 b) { return glm::length(a - b) <= kDirectionTolerance; }

// Every slice like the first in everything but its position.
void check_alike(const Slice& first, const Slice& s) {
  auto differ = [&](const std::string& what) {
    throw InputError(s.file.string() + ": its " + what + " differs from " + first.file.filename().string() +
                     "'s; a series' slices must agree");
  };
  if (s.rows != first.rows || s.columns != first.columns) differ("size (Rows, Columns)");
  if (s.bits != first.bits || s.representation != first.representation || s.samples != first.samples)
    differ("pixel type");
  if (!same_direction(s.row, first.row) || !same_direction(s.column, first.column)) differ("ImageOrientationPatient");
  if (glm::length(s.pixel_spacing - first.pixel_spacing) > kPositionTolerance) differ("PixelSpacing");
  if (s.rescale.slope != first.rescale.slope || s.rescale.intercept != first.rescale.intercept)
    differ("rescale (RescaleSlope, RescaleIntercept)");
  if (s.frames != 1) throw InputError(s.file.string() + ": a multi-frame file in a series of slices");
}

// Sorted along the normal; the z spacing from the positions, which must be even and in line.
double order_slices(const std::string& name, std::vector<Slice>& slices, glm::dvec3 normal) {
  for (Slice& s : slices) s.along = glm::dot(s.position, normal);
  std::sort(slices.begin(), slices.end(), [](const Slice& a, const Slice& b) { return a.along < b.along; });
  for (std::size_t i = 1; i < slices.size(); ++i)
    if (slices[i].along - slices[i - 1].along <= kPositionTolerance)
      throw InputError(name + ": " + slices[i - 1].file.filename().string() + " and " + slices[i].file.filename().string() +
                       " lie at the same position along the slice normal");
  const double spacing = (slices.back().along - slices.front().along) / double(slices.size() - 1);
  for (std::size_t i = 1; i < slices.size(); ++i) {
    const double gap = slices[i].along - slices[i - 1].along;
    if (std::abs(gap - spacing) > kPositionTolerance + 1e-3 * spacing)
      throw InputError(name + ": uneven slice spacing: " + number_text(gap) + " mm between " +
                       slices[i - 1].file.filename().string() + " and " + slices[i].file.filename().string() +
                       ", but " + number_text(spacing) + " mm on average (a missing slice?); Strata does not resample");
    // A gantry tilt moves each slice within its plane: positions off the normal through the first.
    const glm::dvec3 step = slices[i].position - slices[i - 1].position;
    const double offset = glm::length(step - gap * normal);
    if (offset > kPositionTolerance + 1e-3 * gap)
      throw InputError(name + ": slice " + slices[i].file.filename().string() + " is offset " + number_text(offset) +
                       " mm within its plane from the one before (a gantry tilt of " +
                       number_text(std::atan2(offset, gap) * 180.0 / 3.14159265358979323846) +
                       " degrees); Strata does not resample tilted series");
  }
  return spacing;
}

// The folder's DICOM files grouped by series; refused unless there is exactly one.
std::vector<Slice> one_series(const fs::path& folder, const std::vector<fs::path>& files) {
  for (const fs::path& f : files) require_bounded_elements(f);
  gdcm::Scanner scanner;
  for (const gdcm::Tag& tag : {kSeriesUid, kPosition, kOrientation, kRows, kColumns, kPixelSpacing, kSamples,
                               kBitsAllocated, kPixelRepresentation, kIntercept, kSlope, kModality, kFrames})
    scanner.AddTag(tag);
  std::vector<std::string> names;
  for (const fs::path& f : files) names.push_back(f.string());
  if (!scanner.Scan(names)) throw InputError(folder.string() + ": GDCM cannot scan the folder's DICOM files");
  std::map<std::string, std::vector<fs::path>> by_series;
  for (const fs::path& f : files) {
    if (!scanner.IsKey(f.c_str())) throw InputError(f.string() + ": GDCM cannot read this DICOM file");
    const char* uid = scanner.GetValue(f.c_str(), kSeriesUid);
    by_series[uid ? uid : ""].push_back(f);
  }
  if (by_series.size() > 1) {
    std::string list;
    for (const auto& [uid, members] : by_series)
      list += (list.empty() ? "" : "; ") + (uid.empty() ? std::string("(no SeriesInstanceUID)") : uid) + ": " +
              std::to_string(members.size()) + " file(s), " + members.front().filename().string() + ", ...";
    throw InputError(folder.string() + ": " + std::to_string(by_series.size()) +
                     " DICOM series in one folder; give a folder of one series. Series: " + list);
  }
  std::vector<Slice> slices;
  for (const fs::path& f : files) slices.push_back(slice_header(scanner, f));
  return slices;
}

std::vector<fs::path> dicom_files_in(const fs::path& folder) {
  std::vector<fs::path> files;
  std::error_code error;
  for (const fs::directory_entry& entry : fs::directory_iterator(folder, error))
    if (entry.is_regular_file() && is_dicom_file(entry.path())) files.push_back(entry.path());
  if (error) throw InputError(folder.string() + ": cannot list the folder: " + error.message());
  std::sort(files.begin(), files.end());  // for a deterministic scan; the order comes from the positions
  return files;
}

void describe(VolumeFileInfo& info, const std::string& name, const Slice& first, int slices, double z_spacing,
              glm::dmat3 axes) {
  info.format = FileFormat::dicom;
  set_stored_type(info, name, stored_type(name, first.bits, first.representation, first.samples));
  set_dims(info, name, {first.columns, first.rows, slices});
  set_spacing(info, name, {first.pixel_spacing.y, first.pixel_spacing.x, z_spacing});
  set_rescale(info, name, first.rescale, "RescaleSlope", "RescaleIntercept");
  if (first.modality == "CT") info.units = "HU";
  info.patient = PatientPose{first.position, axes};
  info.data.encoding = Encoding::dicom;
  info.data.byte_order = std::endian::native == std::endian::big ? ByteOrder::big : ByteOrder::little;
}

VolumeFileInfo series_info(const fs::path& folder) {
  const std::string name = folder.string();
  std::vector<fs::path> files = dicom_files_in(folder);
  std::vector<Slice> slices = one_series(folder, files);
  if (slices.size() == 1 && slices[0].frames > 1) {
    VolumeFileInfo info = read_dicom_info(slices[0].file);
    info.file = folder;
    return info;
  }
  if (slices.size() < 2)
    throw InputError(name + ": a DICOM series of one slice is an image, not a volume; Strata needs at least 2 slices");
  const Slice& first = slices.front();
  for (const Slice& s : slices) check_alike(first, s);
  const glm::dmat3 axes = directions(first.file.string(), first.row, first.column);
  const double z = order_slices(name, slices, axes[2]);
  VolumeFileInfo info;
  info.file = folder;
  describe(info, name, slices.front(), int(slices.size()), z, axes);
  for (const Slice& s : slices) info.data.slices.push_back(s.file);
  info.data.file = info.data.slices.front();
  return info;
}

// One enhanced (multi-frame) file: GDCM's ImageHelper reads its functional groups into one 3-D
// image's geometry, from the elements before the pixel data (read_dicom_voxels reads those).
VolumeFileInfo multi_frame_info(const fs::path& file) {
  const std::string name = file.string();
  gdcm::Reader reader;
  reader.SetFileName(file.c_str());
  if (!reader.ReadUpToTag(gdcm::Tag(0x7fe0, 0x0010))) throw InputError(name + ": GDCM cannot read this DICOM file");
  const gdcm::File& header = reader.GetFile();
  const std::vector<unsigned int> d = gdcm::ImageHelper::GetDimensionsValue(header);
  const int frames = d.size() >= 3 ? int(d[2]) : 1;
  if (frames < 2)
    throw InputError(name + ": a DICOM image of one frame is not a volume; give the folder of its series");
  const gdcm::PixelFormat format = gdcm::ImageHelper::GetPixelFormatValue(header);
  const std::vector<double> spacing = gdcm::ImageHelper::GetSpacingValue(header);
  const std::vector<double> origin = gdcm::ImageHelper::GetOriginValue(header);
  const std::vector<double> c = gdcm::ImageHelper::GetDirectionCosinesValue(header);
  const std::vector<double> rescale = gdcm::ImageHelper::GetRescaleInterceptSlopeValue(header);  // intercept, slope
  if (spacing.size() < 3 || origin.size() < 3 || c.size() < 6 || rescale.size() < 2)
    throw InputError(name + ": GDCM finds no geometry (spacing, position, orientation) in this DICOM file");
  Slice first;
  first.file = file;
  first.columns = int(d[0]);
  first.rows = int(d[1]);
  first.bits = format.GetBitsAllocated();
  first.representation = format.GetPixelRepresentation();
  first.samples = format.GetSamplesPerPixel();
  first.pixel_spacing = {spacing[1], spacing[0]};
  first.rescale = {rescale[1], rescale[0]};
  first.position = {origin[0], origin[1], origin[2]};
  gdcm::Attribute<0x0008, 0x0060> modality;
  if (header.GetDataSet().FindDataElement(modality.GetTag())) {
    modality.SetFromDataElement(header.GetDataSet().GetDataElement(modality.GetTag()));
    first.modality = modality.GetValue().Trim();
  }
  glm::dmat3 axes = directions(name, {c[0], c[1], c[2]}, {c[3], c[4], c[5]});
  // GDCM gives frames that step against the normal a negative z spacing: the third axis points back.
  if (spacing[2] < 0.0) axes[2] = -axes[2];
  VolumeFileInfo info;
  info.file = file;
  describe(info, name, first, frames, std::abs(spacing[2]), axes);
  info.data.slices = {file};
  info.data.file = file;
  return info;
}

}  // namespace

bool is_dicom_file(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  char bytes[132] = {};
  in.read(bytes, sizeof bytes);
  return in.gcount() == 132 && std::memcmp(bytes + 128, "DICM", 4) == 0;
}

bool is_dicom_folder(const fs::path& folder) {
  std::error_code error;
  if (!fs::is_directory(folder, error)) return false;
  for (const fs::directory_entry& entry : fs::directory_iterator(folder, error))
    if (entry.is_regular_file() && is_dicom_file(entry.path())) return true;
  return false;
}

VolumeFileInfo read_dicom_info(const fs::path& path) {
  quiet_gdcm();
  if (fs::is_directory(path)) return series_info(path);
  require_input_file(path, path.string(), "volume file");
  if (!is_dicom_file(path)) throw InputError(path.string() + ": not a DICOM file (no \"DICM\" after the 128-byte preamble)");
  require_bounded_elements(path);
  return multi_frame_info(path);
}

std::vector<std::byte> read_dicom_voxels(const VolumeFileInfo& info) {
  quiet_gdcm();
  const std::uint64_t total = info.step_bytes();
  require_host_memory(total, info.file.string(), shape_text(info.dims, info.stored_type));
  std::vector<std::byte> bytes(total);
  const std::uint64_t per_file = total / info.data.slices.size();
  std::uint64_t at = 0;
  for (const fs::path& file : info.data.slices) {
    gdcm::ImageReader reader;
    reader.SetFileName(file.c_str());
    if (!reader.Read()) throw InputError(file.string() + ": GDCM cannot read this DICOM file");
    const gdcm::Image& image = reader.GetImage();
    if (image.GetBufferLength() != per_file)
      throw InputError(file.string() + ": its pixel data is " + std::to_string(image.GetBufferLength()) +
                       " bytes, but the series' header needs " + std::to_string(per_file));
    if (!image.GetBuffer(reinterpret_cast<char*>(bytes.data() + at)))
      throw InputError(file.string() + ": GDCM cannot decode its pixel data");
    at += per_file;
  }
  return bytes;
}

}  // namespace strata
