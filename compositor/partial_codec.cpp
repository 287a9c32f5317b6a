#include "partial_codec.hpp"

#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>

namespace strata {
namespace {

// Tags the format, so bytes of another kind (or another version) are rejected, not misread.
constexpr uint32_t kMagic = 0x31504453;  // "SDP1" little-endian
constexpr std::size_t kPartialHeaderInts = 5;  // brick, x, y, width, height

void put(std::vector<std::byte>& out, const void* data, std::size_t bytes) {
  const auto* p = static_cast<const std::byte*>(data);
  out.insert(out.end(), p, p + bytes);
}

// Reads from the front of a message; throws rather than reading past its end.
class Reader {
 public:
  explicit Reader(std::span<const std::byte> bytes) : bytes_(bytes) {}
  std::size_t remaining() const { return bytes_.size(); }
  void take(void* data, std::size_t bytes) {
    if (bytes > bytes_.size())
      throw std::runtime_error("partial message truncated: " + std::to_string(bytes) + " bytes wanted, " +
                               std::to_string(bytes_.size()) + " left");
    if (bytes > 0) std::memcpy(data, bytes_.data(), bytes);  // memcpy with a null pointer is undefined, even for 0 bytes
    bytes_ = bytes_.subspan(bytes);
  }
  template <class T>
  T take() {
    T value;
    take(&value, sizeof(T));
    return value;
  }

 private:
  std::span<const std::byte> bytes_;
};

void check_encodable(const PartialImage& p) {
  if (p.rect.width < 0 || p.rect.height < 0 || p.pixels.size() != p.rect.area())
    throw std::invalid_argument("encode_partials: brick " + std::to_string(p.brick) + " has " +
                                std::to_string(p.pixels.size()) + " pixels for a " + std::to_string(p.rect.width) +
                                "x" + std::to_string(p.rect.height) + " rect");
}

PartialImage decode_one(Reader& in) {
  int32_t header[kPartialHeaderInts];
  in.take(header, sizeof(header));
  PartialImage p{header[0], Rect{header[1], header[2], header[3], header[4]}, {}};
  if (p.rect.width < 0 || p.rect.height < 0)
    throw std::runtime_error("partial message: brick " + std::to_string(p.brick) + " has a negative rect size");
  // Checked before allocating, so a corrupt size cannot ask for gigabytes.
  std::size_t area = p.rect.area();
  if (area > in.remaining() / sizeof(glm::vec4))
    throw std::runtime_error("partial message truncated: brick " + std::to_string(p.brick) + " promises " +
                             std::to_string(area) + " pixels, " + std::to_string(in.remaining()) + " bytes left");
  p.pixels.resize(area);
  in.take(p.pixels.data(), area * sizeof(glm::vec4));
  return p;
}

}  // namespace

std::vector<std::byte> encode_partials(std::span<const PartialImage> partials) {
  std::size_t bytes = 2 * sizeof(uint32_t);
  for (const PartialImage& p : partials) {
    check_encodable(p);
    bytes += kPartialHeaderInts * sizeof(int32_t) + p.rect.area() * sizeof(glm::vec4);
  }
  std::vector<std::byte> out;
  out.reserve(bytes);
  uint32_t header[] = {kMagic, uint32_t(partials.size())};
  put(out, header, sizeof(header));
  for (const PartialImage& p : partials) {
    int32_t ints[] = {p.brick, p.rect.x, p.rect.y, p.rect.width, p.rect.height};
    put(out, ints, sizeof(ints));
    put(out, p.pixels.data(), p.rect.area() * sizeof(glm::vec4));
  }
  return out;
}

std::vector<PartialImage> decode_partials(std::span<const std::byte> message) {
  Reader in(message);
  if (in.take<uint32_t>() != kMagic) throw std::runtime_error("partial message: not a partial-image message");
  uint32_t count = in.take<uint32_t>();
  // Each partial needs at least its header: bounds the reservation by the message's size.
  if (count > in.remaining() / (kPartialHeaderInts * sizeof(int32_t)))
    throw std::runtime_error("partial message truncated: " + std::to_string(count) + " partials promised in " +
                             std::to_string(message.size()) + " bytes");
  std::vector<PartialImage> partials;
  partials.reserve(count);
  for (uint32_t i = 0; i < count; ++i) partials.push_back(decode_one(in));
  if (in.remaining() != 0)
    throw std::runtime_error("partial message: " + std::to_string(in.remaining()) + " bytes after the last partial");
  return partials;
}

}  // namespace strata
