#include "cluster_exchange.hpp"

#include <cstdint>
#include <cstring>
#include <stdexcept>


namespace strata::app {

namespace {

// resize and memcpy rather than insert: GCC 12 warns falsely (-Wstringop-overflow) about inserting a
// few bytes into a vector that grows from empty.
void put(std::vector<std::byte>& out, const void* data, std::size_t bytes) {
  const std::size_t at = out.size();
  out.resize(at + bytes);
  std::memcpy(out.data() + at, data, bytes);
}

struct Reader {
  const std::vector<std::byte>& message;
  std::size_t at = 0;
  void get(void* data, std::size_t bytes) {
    if (message.size() - at < bytes) throw std::runtime_error("message: truncated");
    std::memcpy(data, message.data() + at, bytes);
    at += bytes;
  }
  std::int32_t integer() {
    std::int32_t v;
    get(&v, sizeof(v));
    return v;
  }
  double number() {
    double v;
    get(&v, sizeof(v));
    return v;
  }
  std::string text() {
    const std::int32_t size = integer();
    if (size < 0 || std::size_t(size) > message.size() - at) throw std::runtime_error("message: a bad string length");
    std::string t(reinterpret_cast<const char*>(message.data() + at), std::size_t(size));
    at += std::size_t(size);
    return t;
  }
};

void put_integer(std::vector<std::byte>& out, std::int32_t v) { put(out, &v, sizeof(v)); }
void put_number(std::vector<std::byte>& out, double v) { put(out, &v, sizeof(v)); }
void put_text(std::vector<std::byte>& out, const std::string& text) {
  put_integer(out, std::int32_t(text.size()));
  put(out, text.data(), text.size());
}

void add_share(RenderReport& report, const RankShare& share) {
  report.ranks.push_back(share.record);
  report.devices_lost += share.devices_lost;
  for (const std::string& event : share.events)
    report.events.push_back("rank " + std::to_string(share.record.rank) + ": " + event);
}

}  // namespace

void gather_rank_shares(Communicator& communicator, const RankShare& mine, RenderReport& report) {
  if (communicator.rank() != 0) {
    std::vector<std::byte> message;
    const RankRecord& r = mine.record;
    for (double v : {r.render_ms, r.composite_ms, r.bytes_sent, r.bytes_read, r.voxels_held}) put_number(message, v);
    put_integer(message, mine.devices_lost);
    put_integer(message, std::int32_t(mine.events.size()));
    for (const std::string& event : mine.events) put_text(message, event);
    communicator.send(0, std::move(message));
    return;
  }
  report.ranks.clear();
  report.devices_lost = 0;
  report.events.clear();
  add_share(report, mine);
  for (int from = 1; from < communicator.size(); ++from) {
    const std::vector<std::byte> message = communicator.receive(from);
    Reader in{message};
    RankShare share;
    share.record.rank = from;
    for (double* v : {&share.record.render_ms, &share.record.composite_ms, &share.record.bytes_sent,
                      &share.record.bytes_read, &share.record.voxels_held})
      *v = in.number();
    share.devices_lost = in.integer();
    const std::int32_t events = in.integer();
    for (std::int32_t i = 0; i < events; ++i) share.events.push_back(in.text());
    if (in.at != message.size()) throw std::runtime_error("rank share: trailing bytes");
    add_share(report, share);
  }
}

std::vector<std::byte> encode_frames(const std::vector<FrameImages>& frames) {
  std::vector<std::byte> out;
  auto integer = [&](std::int32_t v) { put(out, &v, sizeof(v)); };
  integer(std::int32_t(frames.size()));
  for (const FrameImages& f : frames) {
    integer(f.frame);
    integer(f.step);
    integer(std::int32_t(f.eyes.size()));
    for (const Image& eye : f.eyes) {
      integer(eye.width);
      integer(eye.height);
      put(out, eye.pixels.data(), eye.pixels.size() * sizeof(glm::vec4));
    }
  }
  return out;
}

std::vector<FrameImages> decode_frames(const std::vector<std::byte>& message) {
  Reader in{message};
  std::vector<FrameImages> frames(std::size_t(std::max(0, in.integer())));
  for (FrameImages& f : frames) {
    f.frame = in.integer();
    f.step = in.integer();
    int eyes = in.integer();
    if (eyes < 1 || eyes > 2) throw std::runtime_error("frames message: bad eye count");
    for (int e = 0; e < eyes; ++e) {
      int width = in.integer(), height = in.integer();
      if (width < 1 || height < 1 || width > 16384 || height > 16384)
        throw std::runtime_error("frames message: bad image size");
      Image image(width, height);
      in.get(image.pixels.data(), image.pixels.size() * sizeof(glm::vec4));
      f.eyes.push_back(std::move(image));
    }
  }
  if (in.at != message.size()) throw std::runtime_error("frames message: trailing bytes");
  return frames;
}

}  // namespace strata::app
