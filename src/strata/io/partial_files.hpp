#pragma once
// Partial images as EXR files, so compositing can cross process boundaries: each file holds one
// brick's pixels over its footprint plus what is needed to blend it with the others in visibility
// order (its kd-tree path and the camera), as string attributes named strata.*.
#include <filesystem>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "strata/core/camera.hpp"
#include "strata/core/image.hpp"
#include "strata/core/partial_image.hpp"
#include "strata/partition/visibility_order.hpp"

namespace strata {

// Which render and view a set of partial files belongs to: the partials of one set, and only they,
// composite together. `render` is drawn at random for each run that writes partials, so two runs of
// the same scene are two sets too.
struct PartialSet {
  std::string render;        // 32 hex digits
  std::string view;          // "" (mono), "left" or "right"
  int bricks = 0;            // bricks in the partition
  std::vector<int> written;  // the bricks of this set that have a file, ascending (others were empty)
  bool operator==(const PartialSet&) const = default;
};

// A fresh random render id for PartialSet::render.
std::string new_render_id();

struct PartialMetadata {
  glm::dvec3 brick_lo{0.0}, brick_hi{0.0};  // world box of the brick
  int image_width = 0, image_height = 0;    // the whole image the footprint lies in
  KdPath kd_path;
  Camera camera;                            // projection, eye and target decide the order
  glm::dvec4 background{0.0};               // the scene's, for PNG output of the composite
  PartialSet set;
};

struct PartialFile {
  std::filesystem::path path;  // where it was read from, for messages
  PartialImage partial;
  PartialMetadata metadata;
};

// The pixels are stored as an image of the footprint's size; the footprint's place in the whole
// image is an attribute. Numbers are written so they read back to the same double.
void write_partial_exr(const PartialImage& partial, const PartialMetadata& metadata,
                       const std::filesystem::path& path);
// Throws InputError naming the file when it is not a Strata partial, its attributes are broken or not
// finite, or a pixel is NaN or Inf.
PartialFile read_partial_exr(const std::filesystem::path& path);

// Composites partial files front to back: checks they are exactly one set (one render and view,
// each written brick once, none missing) for one image and one camera, orders them by their kd-tree
// paths. Throws InputError naming the file that does not fit, or the missing brick.
Image composite_partial_files(const std::vector<PartialFile>& files);

}  // namespace strata
