#include "icet_compositor.hpp"

#define OMPI_SKIP_MPICXX 1  // IceTMPI.h includes mpi.h; only its C API is used
#define MPICH_SKIP_MPICXX 1
#include <IceTMPI.h>

#include <cstdlib>
#include <stdexcept>
#include <string>

namespace strata::icet {
namespace {

// IceT reports errors by state, like OpenGL: read it after each call so a failure names its call.
void check(const char* call) {
  const IceTEnum error = icetGetError();
  if (error != ICET_NO_ERROR)
    throw std::runtime_error(std::string("IceT: ") + call + " failed, error " + std::to_string(error));
}

}  // namespace

std::vector<Method> methods() {
  std::vector<Method> all;
  for (auto [strategy, outer] : {std::pair{ICET_STRATEGY_REDUCE, "reduce"}, {ICET_STRATEGY_SEQUENTIAL, "sequential"}})
    for (auto [single, inner] : {std::pair{ICET_SINGLE_IMAGE_STRATEGY_BSWAP, "bswap"},
                                 {ICET_SINGLE_IMAGE_STRATEGY_RADIXK, "radixk"},
                                 {ICET_SINGLE_IMAGE_STRATEGY_TREE, "tree"}})
      all.push_back({strategy, single, std::string(outer) + "/" + inner});
  return all;
}

Compositor::Compositor(int radix_k) {
  // IceT takes k only from the environment, when a context is created.
  setenv("ICET_MAGIC_K", std::to_string(radix_k).c_str(), 1);
  communicator_ = icetCreateMPICommunicator(MPI_COMM_WORLD);
  context_ = icetCreateContext(communicator_);
  check("icetCreateContext");
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  icetDiagnostics(ICET_DIAG_ERRORS | ICET_DIAG_ALL_NODES);
}

Compositor::~Compositor() {
  icetDestroyContext(context_);
  icetDestroyMPICommunicator(communicator_);
}

void Compositor::configure(int width, int height, std::span<const int> front_to_back) {
  icetResetTiles();
  icetAddTile(0, 0, width, height, 0);
  icetPhysicalRenderSize(width, height);
  icetSetColorFormat(ICET_IMAGE_COLOR_RGBA_FLOAT);
  icetSetDepthFormat(ICET_IMAGE_DEPTH_NONE);
  icetCompositeMode(ICET_COMPOSITE_MODE_BLEND);
  icetEnable(ICET_ORDERED_COMPOSITE);
  icetCompositeOrder(front_to_back.data());
  icetEnable(ICET_COLLECT_IMAGES);
  // No bounds: every rank may cover every pixel, as with Strata's layers; the valid viewport and
  // IceT's own run-length coding of transparent pixels do the culling.
  icetBoundingVertices(0, ICET_VOID, 0, 0, nullptr);
  check("configure");
}

void Compositor::use(const Method& method) {
  icetStrategy(method.strategy);
  icetSingleImageStrategy(method.single_image);
  check(method.name.c_str());
  IceTBoolean ordered = ICET_FALSE;
  icetGetBooleanv(ICET_STRATEGY_SUPPORTS_ORDERING, &ordered);
  if (!ordered) throw std::runtime_error("IceT: " + method.name + " cannot keep the composite order");
}

const float* Compositor::composite(std::span<const glm::vec4> buffer, Rect valid) {
  const IceTInt viewport[4] = {valid.x, valid.y, valid.width, valid.height};
  const IceTFloat black[4] = {0.0f, 0.0f, 0.0f, 0.0f};  // blending needs a transparent background
  IceTImage image = icetCompositeImage(buffer.data(), nullptr, viewport, nullptr, nullptr, black);
  check("icetCompositeImage");
  return rank_ == 0 ? icetImageGetColorcf(image) : nullptr;
}

bool Compositor::interlaced() const { return icetIsEnabled(ICET_INTERLACE_IMAGES) == ICET_TRUE; }

}  // namespace strata::icet
