// strata_icet_compare: Strata's compositing strategies beside IceT's on the same synthetic rank
// layers as `strata bench composite-ranks`, under mpirun. Prints ms per frame (rank 0's wall time
// from a barrier to the gathered image; median and range over interleaved repetitions) and each
// image's max abs difference from Strata's direct send; exits 1 when any differs beyond the
// tolerance or IceT's blend is not premultiplied "over" in the given order.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <functional>
#include <iomanip>
#include <iostream>
#include <memory>
#include <numeric>
#include <sstream>
#include <thread>

#include <CLI/CLI.hpp>

#include "blend_convention.hpp"
#include <strata/composite/composite.hpp>
#include "icet_compositor.hpp"
#include <strata/mpi/mpi_communicator.hpp>
#include <strata/composite/strategies/strategy.hpp>
#include <strata/composite/synthetic_layer.hpp>

namespace strata {
namespace {

struct Options {
  std::vector<int> sizes = {1024, 2048};
  int repetitions = 9;
  int radix_k = 4;
  float tolerance = 1e-5f;
};

struct Timed {
  double ms = 0.0;
  Image image;  // rank 0 only
};

struct Case {
  std::string library, strategy;
  std::function<Timed()> run;
  std::vector<double> ms;
  float max_diff = 0.0f;
};

double ms_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

float max_abs_diff(const Image& a, const Image& b) {
  if (a.pixels.size() != b.pixels.size()) return INFINITY;
  float d = 0.0f;
  for (std::size_t i = 0; i < a.pixels.size(); ++i) {
    const glm::vec4 e = glm::abs(a.pixels[i] - b.pixels[i]);
    d = std::max({d, e.x, e.y, e.z, e.w});
  }
  return d;
}

// The rank's layer as a renderer hands it to IceT: a full frame, transparent outside the layer.
std::vector<glm::vec4> full_frame(const PartialImage& layer, int size) {
  std::vector<glm::vec4> frame(std::size_t(size) * std::size_t(size), glm::vec4(0.0f));
  for (int j = 0; j < layer.rect.height; ++j)
    std::copy_n(layer.pixels.begin() + std::ptrdiff_t(j) * layer.rect.width, layer.rect.width,
                frame.begin() + std::ptrdiff_t(layer.rect.y + j) * size + layer.rect.x);
  return frame;
}

// Single-process composite of every rank's layer on rank 0: the answer both libraries should give.
Image serial_reference(int ranks, int size) {
  std::vector<PartialImage> layers;
  for (int r = 0; r < ranks; ++r) layers.push_back(synthetic_layer(r, ranks, size));
  std::vector<const PartialImage*> order;
  for (const PartialImage& p : layers) order.push_back(&p);
  return composite_front_to_back(order, size, size);
}

Case strata_case(StrategyKind kind, int k, MpiCommunicator& mpi, const PartialImage& layer,
                 const CompositeOrder& order, int size) {
  ReusingStrategy strategy = make_reusing_strategy(kind, k);
  std::string name = to_string(kind) + (kind == StrategyKind::radix_k ? " k=" + std::to_string(k) : "");
  // Kept across frames, as a renderer keeps them (and as IceT keeps its own buffers).
  auto buffers = std::make_shared<CompositeBuffers>();
  auto out = std::make_shared<Image>();
  return {"Strata", name, [strategy, buffers, out, &mpi, &layer, &order, size] {
            // Copied before the clock: a renderer moves its partials into the strategy.
            std::vector<PartialImage> local{layer};
            mpi.barrier();
            const auto start = std::chrono::steady_clock::now();
            strategy(mpi, std::move(local), order, size, size, *buffers, *out);
            return Timed{ms_since(start), mpi.rank() == 0 ? *out : Image{}};
          }};
}

Case icet_case(const icet::Method& method, icet::Compositor& icet, MpiCommunicator& mpi,
               const std::vector<glm::vec4>& frame, Rect valid, int size) {
  return {"IceT", method.name, [method, &icet, &mpi, &frame, valid, size] {
            icet.use(method);
            mpi.barrier();
            const auto start = std::chrono::steady_clock::now();
            const float* out = icet.composite(frame, valid);
            Timed timed{ms_since(start), Image{}};
            if (out) {
              timed.image = Image(size, size);
              std::memcpy(timed.image.pixels.data(), out, timed.image.pixels.size() * sizeof(glm::vec4));
            }
            return timed;
          }};
}

std::vector<Case> make_cases(const Options& o, MpiCommunicator& mpi, icet::Compositor& icet, const PartialImage& layer,
                             const std::vector<glm::vec4>& frame, const CompositeOrder& order, int size) {
  std::vector<Case> cases;
  for (StrategyKind kind : {StrategyKind::direct, StrategyKind::binary_swap, StrategyKind::radix_k, StrategyKind::tree})
    cases.push_back(strata_case(kind, o.radix_k, mpi, layer, order, size));
  for (const icet::Method& method : icet::methods())
    cases.push_back(icet_case(method, icet, mpi, frame, layer.rect, size));
  return cases;
}

void print_row(int ranks, int size, const Case& c) {
  std::vector<double> ms = c.ms;
  std::sort(ms.begin(), ms.end());
  const double median = ms.size() % 2 ? ms[ms.size() / 2] : 0.5 * (ms[ms.size() / 2 - 1] + ms[ms.size() / 2]);
  std::cout << "| " << ranks << " | " << size << "^2 | " << c.library << " | " << c.strategy << " | " << std::fixed
            << std::setprecision(1) << median << " | " << ms.front() << "-" << ms.back() << " | "
            << std::scientific << std::setprecision(1) << c.max_diff << " |\n";
}

// Runs every case once untimed (warm caches, IceT's buffers, the reference image), then interleaves
// the timed repetitions, starting each round at the next case so no case always follows the same one.
bool measure_size(const Options& o, MpiCommunicator& mpi, icet::Compositor& icet, int size) {
  const int rank = mpi.rank(), ranks = mpi.size();
  const PartialImage layer = synthetic_layer(rank, ranks, size);
  const std::vector<glm::vec4> frame = full_frame(layer, size);
  const CompositeOrder order = identity_order(ranks);
  std::vector<int> front_to_back(static_cast<std::size_t>(ranks));
  std::iota(front_to_back.begin(), front_to_back.end(), 0);
  icet.configure(size, size, front_to_back);
  std::vector<Case> cases = make_cases(o, mpi, icet, layer, frame, order, size);

  Image reference;
  float serial_diff = 0.0f;
  for (int pass = 0; pass <= o.repetitions; ++pass)
    for (std::size_t i = 0; i < cases.size(); ++i) {
      Case& c = cases[pass == 0 ? i : (i + std::size_t(pass)) % cases.size()];
      Timed t = c.run();
      if (pass > 0) c.ms.push_back(t.ms);
      if (rank != 0) continue;
      if (reference.pixels.empty()) {
        reference = std::move(t.image);  // Strata's direct send, the first case
        serial_diff = max_abs_diff(reference, serial_reference(ranks, size));
      } else {
        c.max_diff = std::max(c.max_diff, max_abs_diff(reference, t.image));
      }
    }
  if (rank != 0) return true;
  for (const Case& c : cases) print_row(ranks, size, c);
  std::cout << std::scientific << std::setprecision(1) << "  (Strata direct vs single-process composite: "
            << serial_diff << ")\n";
  bool same = serial_diff <= o.tolerance;
  for (const Case& c : cases) same = same && c.max_diff <= o.tolerance;
  return same;
}

bool check_convention(icet::Compositor& icet, int rank, int ranks, float tolerance) {
  if (ranks < 2) return true;
  const icet::BlendConvention c = icet::check_blend_convention(icet, rank, ranks);
  if (rank != 0) return true;
  auto text = [](glm::vec4 v) {
    std::ostringstream s;
    s << std::fixed << std::setprecision(4) << "(" << v.x << ", " << v.y << ", " << v.z << ", " << v.w << ")";
    return s.str();
  };
  std::cout << "IceT blend, rank 1 in front of rank 0: " << text(c.icet) << "; premultiplied over "
            << text(c.premultiplied_over) << ", straight-alpha over " << text(c.straight_over) << ", reversed order "
            << text(c.reversed) << (c.premultiplied(tolerance) ? ": premultiplied over, in order\n" : ": MISMATCH\n");
  return c.premultiplied(tolerance);
}

int run(const Options& o, MpiCommunicator& mpi) {
  icet::Compositor icet(o.radix_k);
  const int rank = mpi.rank(), ranks = mpi.size();
  bool ok = check_convention(icet, rank, ranks, o.tolerance);
  if (rank == 0)
    std::cout << ranks << " MPI ranks on " << std::thread::hardware_concurrency() << " cores; IceT " << ICET_VERSION
              << (icet.interlaced() ? " (interlaced images)" : "") << ", k = " << o.radix_k << " for both; median of "
              << o.repetitions << " interleaved runs\n"
              << "| R | size | library | strategy | median ms | range ms | max abs diff vs Strata direct |\n"
              << "| --- | --- | --- | --- | --- | --- | --- |\n";
  for (int size : o.sizes) ok = measure_size(o, mpi, icet, size) && ok;
  if (rank == 0 && !ok) std::cerr << "strata_icet_compare: images differ beyond " << o.tolerance << "\n";
  return ok ? 0 : 1;
}

}  // namespace
}  // namespace strata

int main(int argc, char** argv) {
  strata::Options options;
  CLI::App app("Strata's compositing strategies beside IceT's, on the same synthetic layers (run under mpirun)");
  app.add_option("--sizes", options.sizes, "Square image sizes")->check(CLI::Range(16, 8192));
  app.add_option("--repetitions", options.repetitions, "Timed runs per case")->check(CLI::Range(1, 1000));
  app.add_option("--radix-k", options.radix_k, "k of Strata's radix-k and IceT's ICET_MAGIC_K")
      ->check(CLI::Range(2, 64));
  app.add_option("--tolerance", options.tolerance, "Largest max abs difference that passes");
  CLI11_PARSE(app, argc, argv);
  strata::MpiSession session(&argc, &argv);
  try {
    strata::MpiCommunicator mpi;
    return strata::run(options, mpi);
  } catch (const std::exception& e) {
    // The other ranks may be waiting on this one: end them all rather than hang.
    std::cerr << "strata_icet_compare: " << e.what() << "\n";
    strata::MpiSession::abort(2);
  }
}
