#include "cluster_exchange.hpp"

#include <cstdint>
#include <cstring>
#include <stdexcept>

#include "screen_footprint.hpp"
#include "visibility_order.hpp"

namespace strata::app {

// The same on every rank: computed from the partition and the camera, never from pixels, so every
// rank agrees on who takes part without a message. Per eye: a split plane between the eyes orders
// the bricks differently for each.
CompositeOrder composite_order(const MultiDeviceRenderer& renderer, const MultiDeviceOptions& options,
                               const Volume& volume, const Scene& scene, const EyeView& view) {
  const BrickPartition& partition = renderer.partition();
  CompositeOrder order;
  order.front_to_back_bricks = visibility_order(partition, volume, view.camera);
  const int per_rank = rank_bricks(options, 0).second;
  for (const Brick& brick : partition.bricks()) {
    order.brick_rank.push_back(brick.id / per_rank);
    auto [lo, hi] = partition.world_bounds(brick.id, volume);
    order.brick_active.push_back(!brick.empty &&
                                 !screen_footprint(view.rays, scene.width, scene.height, lo, hi).empty());
  }
  return order;
}

std::vector<PartialImage> own_partials(std::vector<PartialImage>& partials, const MultiDeviceOptions& options) {
  auto [first, last] = rank_bricks(options, options.rank);
  std::vector<PartialImage> local;
  for (int id = first; id < last; ++id) local.push_back(std::move(partials[std::size_t(id)]));
  return local;
}

// Every rank's medians to rank 0, as doubles; rank 0 returns all of them.
std::vector<RankRecord> gather_rank_records(Communicator& communicator, const RankRecord& mine) {
  constexpr std::size_t fields = 5;
  if (communicator.rank() != 0) {
    const double values[fields] = {mine.render_ms, mine.composite_ms, mine.bytes_sent, mine.bytes_read,
                                   mine.voxels_held};
    std::vector<std::byte> message(sizeof(values));
    std::memcpy(message.data(), values, sizeof(values));
    communicator.send(0, std::move(message));
    return {};
  }
  std::vector<RankRecord> records{mine};
  for (int r = 1; r < communicator.size(); ++r) {
    std::vector<std::byte> message = communicator.receive(r);
    double values[fields];
    if (message.size() != sizeof(values)) throw std::runtime_error("rank records: a malformed message");
    std::memcpy(values, message.data(), sizeof(values));
    records.push_back({r, values[0], values[1], values[2], values[3], values[4]});
  }
  return records;
}

namespace {

void put(std::vector<std::byte>& out, const void* data, std::size_t bytes) {
  const auto* p = static_cast<const std::byte*>(data);
  out.insert(out.end(), p, p + bytes);
}

struct Reader {
  const std::vector<std::byte>& message;
  std::size_t at = 0;
  void get(void* data, std::size_t bytes) {
    if (message.size() - at < bytes) throw std::runtime_error("frames message: truncated");
    std::memcpy(data, message.data() + at, bytes);
    at += bytes;
  }
  std::int32_t integer() {
    std::int32_t v;
    get(&v, sizeof(v));
    return v;
  }
};

}  // namespace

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
