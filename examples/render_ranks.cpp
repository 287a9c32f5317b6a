// One frame across MPI ranks: every rank renders its subtree of the kd bricks on its own logical
// device, the ranks composite in visibility order with binary swap, and rank 0 writes the image.
//   mpirun -np 2 render_ranks [out.exr]
#include <cstdio>

#include <strata/mpi.hpp>
#include <strata/strata.hpp>

int main(int argc, char** argv) {
  strata::MpiSession session(&argc, &argv);
  strata::MpiCommunicator ranks;
  const char* out = argc > 1 ? argv[1] : "render_ranks.exr";
  try {
    // Every rank builds the same scene in code: the Marschner-Lobb test signal, 64^3 voxels.
    strata::VolumeSource source;
    source.generator = strata::Generator::marschner_lobb;
    source.dims = {64, 64, 64};
    const strata::Volume volume = strata::generate_volume(source, glm::dvec3(1.0 / 32.0));
    const strata::TransferFunction transfer_function({{0.0, {0.1, 0.2, 0.9}, 0.0},
                                                      {0.5, {0.9, 0.9, 0.2}, 6.0},
                                                      {1.0, {1.0, 0.3, 0.1}, 12.0}});
    strata::View view;
    view.width = view.height = 256;
    view.settings.step = 1.0 / 64.0;

    strata::vk::Instance instance;
    strata::RendererOptions options;
    options.settings = view.settings;
    options.communicator = &ranks;  // one kd tree over all ranks, one device each
    options.strategy = {strata::StrategyKind::binary_swap, 4};
    strata::Renderer renderer(instance, volume, transfer_function, options);
    const strata::Frame frame = renderer.render(view);
    std::printf("rank %d of %d: %.1f ms rendering, %.1f ms compositing, %llu bytes sent\n", ranks.rank(),
                ranks.size(), frame.stats.render_ms, frame.stats.composite_ms,
                static_cast<unsigned long long>(frame.stats.bytes_sent));
    if (ranks.rank() == 0) {
      strata::write_exr(frame.eyes[0], out);
      std::printf("wrote %s\n", out);
    }
    return 0;
  } catch (const std::exception& e) {
    // A rank that fails alone would leave the others waiting in the exchange: end them all.
    std::fprintf(stderr, "render_ranks: rank %d: %s\n", ranks.rank(), e.what());
    strata::MpiSession::abort(1);
  }
}
