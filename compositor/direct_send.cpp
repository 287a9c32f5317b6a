#include "direct_send.hpp"

#include <stdexcept>
#include <string>
#include <unordered_map>

#include "composite.hpp"
#include "partial_codec.hpp"

namespace strata {
namespace {

std::vector<PartialImage> without_empty(std::vector<PartialImage> partials) {
  std::erase_if(partials, [](const PartialImage& p) { return p.rect.empty(); });
  return partials;
}

// Brick id -> position in the visibility order.
std::unordered_map<int, std::size_t> order_positions(std::span<const int> front_to_back_bricks) {
  std::unordered_map<int, std::size_t> positions;
  for (std::size_t i = 0; i < front_to_back_bricks.size(); ++i)
    if (!positions.emplace(front_to_back_bricks[i], i).second)
      throw std::invalid_argument("direct_send_composite: brick " + std::to_string(front_to_back_bricks[i]) +
                                  " appears twice in the visibility order");
  return positions;
}

// The composite reads every pixel of every rect unchecked: a partial from another rank is checked
// here, before it can reach outside the image or its own pixels.
void check_partial(const PartialImage& p, int width, int height) {
  const Rect& r = p.rect;
  if (r.x < 0 || r.y < 0 || r.width > width - r.x || r.height > height - r.y)
    throw std::runtime_error("direct_send_composite: brick " + std::to_string(p.brick) + "'s rect leaves the " +
                             std::to_string(width) + "x" + std::to_string(height) + " image");
  if (p.pixels.size() != r.area())
    throw std::runtime_error("direct_send_composite: brick " + std::to_string(p.brick) + " has " +
                             std::to_string(p.pixels.size()) + " pixels for " + std::to_string(r.area()));
}

// Places each partial at its brick's position in the order; unused positions stay nullptr (skipped).
std::vector<const PartialImage*> in_visibility_order(const std::vector<PartialImage>& partials,
                                                     std::span<const int> front_to_back_bricks, int width,
                                                     int height) {
  std::unordered_map<int, std::size_t> positions = order_positions(front_to_back_bricks);
  std::vector<const PartialImage*> ordered(front_to_back_bricks.size(), nullptr);
  for (const PartialImage& p : partials) {
    check_partial(p, width, height);
    auto found = positions.find(p.brick);
    if (found == positions.end())
      throw std::runtime_error("direct_send_composite: brick " + std::to_string(p.brick) +
                               " is not in the visibility order");
    if (ordered[found->second] != nullptr)
      throw std::runtime_error("direct_send_composite: brick " + std::to_string(p.brick) + " arrived twice");
    ordered[found->second] = &p;
  }
  return ordered;
}

std::vector<PartialImage> gather(Communicator& communicator, std::vector<PartialImage> local) {
  std::vector<PartialImage> all = std::move(local);
  for (int from = 0; from < communicator.size(); ++from) {
    if (from == communicator.rank()) continue;
    std::vector<std::byte> message = communicator.receive(from);
    if (message.empty()) continue;  // that rank had no active pixels
    for (PartialImage& p : decode_partials(message)) all.push_back(std::move(p));
  }
  return all;
}

}  // namespace

Image direct_send_composite(Communicator& communicator, std::vector<PartialImage> local,
                            std::span<const int> front_to_back_bricks, int width, int height, int root) {
  if (root < 0 || root >= communicator.size())
    throw std::invalid_argument("direct_send_composite: root " + std::to_string(root) + " of " +
                                std::to_string(communicator.size()) + " ranks");
  local = without_empty(std::move(local));
  if (communicator.rank() != root) {
    communicator.send(root, local.empty() ? std::vector<std::byte>{} : encode_partials(local));
    return Image{};
  }
  std::vector<PartialImage> all = gather(communicator, std::move(local));
  return composite_front_to_back(in_visibility_order(all, front_to_back_bricks, width, height), width, height);
}

}  // namespace strata
