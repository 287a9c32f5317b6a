#pragma once
// IceT (the copy ParaView ships, linked, not vendored) driven the way ParaView drives it for volume
// rendering: icetCompositeImage on pre-rendered RGBA32F buffers, colour blending in a given
// visibility order, one tile shown on rank 0, the image collected there. Owns one IceT context on
// MPI_COMM_WORLD; MPI must be initialised before and finalised after it. Call from the MPI thread.
#include <span>
#include <string>
#include <vector>

#include <IceT.h>
#include <glm/glm.hpp>

#include <strata/core/partial_image.hpp>

namespace strata::icet {

struct Method {
  IceTEnum strategy = ICET_STRATEGY_REDUCE;
  IceTEnum single_image = ICET_SINGLE_IMAGE_STRATEGY_BSWAP;
  std::string name;  // "reduce/bswap"
};

// ICET_STRATEGY_REDUCE and ICET_STRATEGY_SEQUENTIAL, each with the BSWAP, RADIXK and TREE
// single-image strategies: the ones that keep a composite order on one tile.
std::vector<Method> methods();

class Compositor {
 public:
  // radix_k becomes IceT's ICET_MAGIC_K, read once when the context is made.
  explicit Compositor(int radix_k);
  ~Compositor();
  Compositor(const Compositor&) = delete;
  Compositor& operator=(const Compositor&) = delete;

  // A width x height tile on rank 0; `front_to_back` lists every rank, nearest first.
  void configure(int width, int height, std::span<const int> front_to_back);
  void use(const Method& method);  // throws std::runtime_error if it cannot keep the order
  // Composites this rank's full-frame buffer (row-major, width * height), of which only `valid`
  // holds pixels. On rank 0 returns the composited image (width * height RGBA floats), owned by
  // IceT until the next call; elsewhere nullptr.
  const float* composite(std::span<const glm::vec4> buffer, Rect valid);
  bool interlaced() const;  // ICET_INTERLACE_IMAGES, on by default

 private:
  IceTCommunicator communicator_ = nullptr;
  IceTContext context_ = nullptr;
  int rank_ = 0;
};

}  // namespace strata::icet
