#include "strata/render/tolerance.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include "strata/core/errors.hpp"
#include "strata/core/image_difference.hpp"
#include "strata/core/number_text.hpp"
#include "strata/reference/converged_reference.hpp"
#include "strata/render/renderer.hpp"

namespace strata {
namespace {

// Base steps tried, in units of the smallest voxel spacing, coarse to fine: from well past the
// Nyquist rate of the voxels (a smooth field in a thin medium needs little) to an eighth, where the
// converged reference itself samples.
constexpr double kStepsInVoxels[] = {4.0, 3.0, 2.0, 1.5, 1.0, 0.7, 0.5, 0.35, 0.25, 0.18, 0.125};
constexpr double kTerminations[] = {1e-2, 1e-3, 1e-4};

// What one sample costs relative to a plain trilinear sample, measured on lavapipe (docs/accuracy.md):
// pre-integration reads a 2D table with four fetches instead of a 1D one with two, and one more value
// per segment (ml256 at 384^2, 2-voxel step, three interleaved pairs: 1.3x to 1.8x); adaptive
// sampling walks the nested lattice point by point: 1.7x per sample on ml256 (docs/optics.md), and
// 3.3x on sparse, where the points it walks past are many and uncounted (bench sweep --quick: at the
// same step it took 12.1 ms for 6.3 ms with fewer samples). The larger is used: a wrong choice of
// adaptive sampling costs the frame, a missed one only what it would have saved.
constexpr double kPreintegratedSampleCost = 1.5;
constexpr double kAdaptiveSampleCost = 3.3;
// Adaptive sampling's family: the coarsest levels, with a threshold that coarsens where the rates
// allow (at the default 0.01 ml256 barely coarsens; the pilot measures what 1 costs in error).
constexpr int kAdaptiveLevels = 3;
constexpr double kAdaptiveLevelTolerance = 1.0;

struct Family {
  double ert;
  bool preintegration;
  int max_level;  // adaptive sampling (not combinable with pre-integration)
};

std::vector<Family> families() {
  std::vector<Family> all;
  for (double ert : kTerminations) {
    all.push_back({ert, false, 0});
    all.push_back({ert, true, 0});
    all.push_back({ert, false, kAdaptiveLevels});
  }
  return all;
}

double sample_cost(const RenderSettings& settings) {
  if (settings.max_level > 0) return kAdaptiveSampleCost;
  return settings.preintegration ? kPreintegratedSampleCost : 1.0;
}

// The view rendered small: one eye (the left of a pair), the same field of view.
View pilot_view(const View& view) {
  View pilot = view;
  pilot.camera = eye_views(view).front().camera;
  pilot.stereo = StereoSettings{};
  double scale = double(kPilotSize) / std::max(view.width, view.height);
  if (scale < 1.0) {
    pilot.width = std::max(1, int(std::lround(view.width * scale)));
    pilot.height = std::max(1, int(std::lround(view.height * scale)));
  }
  return pilot;
}

std::string describe(const RenderSettings& s) {
  std::ostringstream text;
  text << "step " << number_text(s.step) << ", ert " << number_text(s.ert_transmittance)
       << (s.preintegration ? ", pre-integrated" : "")
       << (s.max_level > 0 ? ", adaptive to level " + std::to_string(s.max_level) : "");
  return text.str();
}

// One pilot frame of `settings`, recorded in choice.tried; nullptr when the eyes cannot take it (a step
// below the lattice's range).
// Returns its index in choice.tried.
int try_candidate(Renderer& renderer, View pilot, const RenderSettings& settings, const Image& reference,
                  ToleranceChoice& choice) {
  pilot.settings = settings;
  Frame frame;
  try {
    frame = renderer.render(pilot);
  } catch (const InputError&) {
    return -1;
  }
  ToleranceCandidate candidate{settings, image_difference(frame.eyes.front(), reference).rmse, frame.stats.samples,
                               0.0};
  candidate.cost = double(candidate.samples) * sample_cost(settings);
  choice.tried.push_back(candidate);
  return int(choice.tried.size()) - 1;
}

// Renders every family from its coarsest step down, until a step meets the target (a finer one only
// costs more), costs more than the best so far, or stops paying: below a voxel, a step that gains
// less than 10% on the coarser one means the error is the termination's or the model's, not the
// step's. Between the step that met the target and the coarser one that did not, the step halfway
// (geometrically) is tried once more.
void search(Renderer& renderer, const View& pilot, const Image& reference, double target,
            const WorkControl& control, ToleranceChoice& choice, int& best) {
  const glm::dvec3 spacing = renderer.volume().spacing;
  const double voxel = std::min({spacing.x, spacing.y, spacing.z});
  const std::vector<Family> all = families();
  int done = 0;
  const int total = int(all.size() * std::size(kStepsInVoxels));
  for (const Family& family : all) {
    RenderSettings settings = pilot.settings;
    settings.ert_transmittance = family.ert;
    settings.preintegration = family.preintegration;
    settings.max_level = family.max_level;
    settings.level_tolerance = family.max_level > 0 ? kAdaptiveLevelTolerance : pilot.settings.level_tolerance;
    auto& tried = choice.tried;
    int coarser = -1;
    for (double steps : kStepsInVoxels) {
      if (control.cancelled()) throw Cancelled();
      if (control.progress) control.progress({"tolerance pilot", ++done, total});
      settings.step = steps * voxel;
      const int candidate = try_candidate(renderer, pilot, settings, reference, choice);
      if (candidate < 0) continue;
      if (best >= 0 && tried[candidate].cost >= tried[best].cost) break;
      if (tried[candidate].rmse <= target) {
        best = candidate;
        if (coarser >= 0) {
          settings.step = std::sqrt(tried[coarser].settings.step * tried[candidate].settings.step);
          const int between = try_candidate(renderer, pilot, settings, reference, choice);
          if (between >= 0 && tried[between].rmse <= target && tried[between].cost < tried[best].cost)
            best = between;
        }
        break;
      }
      if (coarser >= 0 && steps <= 1.0 && tried[candidate].rmse >= 0.9 * tried[coarser].rmse) break;
      coarser = candidate;
    }
  }
}

}  // namespace

ToleranceChoice choose_for_tolerance(const vk::Instance& instance, const Volume& volume,
                                     const TransferFunction& transfer_function, const View& view, double tolerance,
                                     const WorkControl& control) {
  if (!(tolerance > 0.0)) throw std::invalid_argument("tolerance must be > 0");
  auto start = std::chrono::steady_clock::now();
  ToleranceChoice choice;
  choice.tolerance = tolerance;
  const View pilot = pilot_view(view);
  choice.pilot_width = pilot.width;
  choice.pilot_height = pilot.height;

  RenderSettings model = pilot.settings;
  model.preintegration = false;  // an integration rule, not the model: the lattice reference converges either way
  ConvergedReference reference = render_converged_reference(volume, transfer_function, eye_views(pilot).front().rays,
                                                            pilot.width, pilot.height, model, control);
  choice.reference = reference.kind;
  choice.reference_bound = reference.rms_bound;

  RendererOptions options;
  options.settings = view.settings;
  Renderer renderer(instance, volume, transfer_function, options);
  int best = -1;
  search(renderer, pilot, reference.image, kPilotMargin * tolerance, control, choice, best);
  if (best < 0) {
    auto most_accurate = std::min_element(choice.tried.begin(), choice.tried.end(),
                                          [](const auto& a, const auto& b) { return a.rmse < b.rmse; });
    std::string reached = most_accurate == choice.tried.end()
                              ? "no setting could be rendered"
                              : "the most accurate setting tried (" + describe(most_accurate->settings) +
                                    ") is estimated at RMSE " + number_text(most_accurate->rmse);
    throw InputError(number_text(tolerance) + " is not reached on this view: " + reached);
  }
  choice.settings = choice.tried[std::size_t(best)].settings;
  choice.estimated_rmse = choice.tried[std::size_t(best)].rmse + choice.reference_bound;
  choice.choose_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return choice;
}

}  // namespace strata
