#include "strata/reference/exact_reference.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "strata/core/errors.hpp"
#include "strata/core/ray_cast_setup.hpp"
#include "strata/reference/exact_pieces.hpp"
#include "strata/reference/reference_renderer.hpp"
#include "strata/shaders/rays.h"

namespace strata {
namespace {

using exact::Cubic;
using exact::TfPiece;

constexpr double kEps = std::numeric_limits<double>::epsilon();

// Gauss-Kronrod 7-15 on [-1, 1] (QUADPACK's qk15): the Kronrod nodes, odd ones shared with Gauss.
constexpr double kNodes[8] = {0.991455371120812639206854697526329, 0.949107912342758524526189684047851,
                              0.864864423359769072789712788640926, 0.741531185599394439863864773280788,
                              0.586087235467691130294144845693013, 0.405845151377397166906606412076961,
                              0.207784955007898467600689403773245, 0.0};
constexpr double kKronrod[8] = {0.022935322010529224963732008058970, 0.063092092629978553290700663189204,
                                0.104790010322250183839876322541518, 0.140653259715525918745189590510238,
                                0.169004726639267902826583426598550, 0.190350578064785409913256402421014,
                                0.204432940075298892414161999234649, 0.209482141084727828012999174891714};
constexpr double kGauss[4] = {0.129484966168869693270611432679082, 0.279705391489276667901467771423780,
                              0.381830050505118944950369775488975, 0.417959183673469387755102040816327};

// A ray's running sums. Depth and radiance are compensated (Neumaier, as optics.h's add_compensated):
// a ray crosses thousands of sub-pieces.
struct RayState {
  double depth = 0.0, depth_error = 0.0;
  glm::dvec3 radiance{0.0}, radiance_error{0.0};
  double transmittance = 1.0;
  double quadrature_error = 0.0, rounding = 0.0;
  uint64_t pieces = 0, panels = 0;
  bool stopped = false;

  void add_depth(double tau) {
    double sum = depth + tau;
    depth_error += std::abs(depth) >= std::abs(tau) ? (depth - sum) + tau : (tau - sum) + depth;
    depth = sum;
    transmittance = std::exp(-(depth + depth_error));
  }
  void add_radiance(glm::dvec3 term) {
    for (int c = 0; c < 3; ++c) {
      double sum = radiance[c] + term[c];
      radiance_error[c] += std::abs(radiance[c]) >= std::abs(term[c]) ? (radiance[c] - sum) + term[c]
                                                                       : (term[c] - sum) + radiance[c];
      radiance[c] = sum;
    }
  }
};

// One sub-piece, u in [0, h]: v - v0 = q(u), sigma = s0 + m q(u), colour c0 + mc q(u).
struct SubPiece {
  Cubic q;
  double h;
  const TfPiece* tf;
  double end_transmittance = 0.0;  // exp(-depth(h))
  double depth(double u) const { return tf->sigma * u + tf->sigma_slope * q.integral(u); }
  // The integrand left after integrating by parts: c'(u) (exp(-depth(u)) - exp(-depth(h))). The
  // difference cancels where the two depths are close, but only to an absolute ulp of 1, so the
  // integral loses at most an ulp of the colour's change over the sub-piece (the rounding allowance
  // holds that), and a node needs one exp, not an exp and an expm1.
  glm::dvec3 remainder(double u) const {
    return tf->color_slope * (q.derivative(u) * (std::exp(-depth(u)) - end_transmittance));
  }
};

class ExactIntegrator {
 public:
  ExactIntegrator(const exact::TfPieces& tf, const ExactReferenceOptions& options, double ray_length)
      : tf_(tf), options_(options), color_scale_(std::max(1.0, tf.max_color())),
        budget_per_length_(options.tolerance * color_scale_ / ray_length) {}

  // One piece of the ray where v(s) = p(s) for s in [0, length]; value_scale bounds |v| on it.
  void piece(RayState& state, const Cubic& p, double length, double value_scale) const {
    double turns[2];
    int n = exact::turning_points(p, length, turns);
    double ends[4] = {0.0, 0.0, 0.0, 0.0};  // the monotone intervals' ends
    for (int i = 0; i < n; ++i) ends[i + 1] = turns[i];
    ends[n + 1] = length;
    double start = 0.0;
    for (int i = 0; i <= n && !state.stopped; ++i) start = monotone(state, p, ends[i], ends[i + 1], start, value_scale);
  }

 private:
  // Splits the monotone [a, b] at the break values p crosses, integrating each sub-piece from
  // `start` (the end of the previous one). Returns where the last sub-piece ended.
  double monotone(RayState& state, const Cubic& p, double a, double b, double start, double value_scale) const {
    double pa = p(a), pb = p(b);
    const std::vector<double>& breaks = tf_.breaks();
    auto first = std::upper_bound(breaks.begin(), breaks.end(), std::min(pa, pb));
    auto last = std::lower_bound(breaks.begin(), breaks.end(), std::max(pa, pb));
    std::ptrdiff_t count = last - first;
    for (std::ptrdiff_t i = 0; i < count && !state.stopped; ++i) {
      double value = pb > pa ? first[i] : last[-1 - i];
      double s = exact::crossing(p, value, a, b);
      if (s > start) sub_piece(state, p, start, s, value_scale);
      start = std::max(start, s);
    }
    if (b > start && !state.stopped) sub_piece(state, p, start, b, value_scale);
    return std::max(start, b);
  }

  void sub_piece(RayState& state, const Cubic& p, double a, double b, double value_scale) const {
    double h = b - a;
    const TfPiece& tf = tf_.at(p(a + 0.5 * h));
    SubPiece piece{p.shifted(a), h, &tf};
    piece.q.c[0] -= tf.v0;
    double tau = piece.depth(h);
    piece.end_transmittance = std::exp(-tau);
    double before = state.transmittance;
    // Emission after integrating by parts: c(0) (1 - exp(-tau)) in closed form, plus the remainder's
    // integral where the colour varies. A constant colour is exact here.
    glm::dvec3 emission = (tf.color + tf.color_slope * piece.q.c[0]) * -std::expm1(-tau);
    bool value_moves = piece.q.c[1] != 0.0 || piece.q.c[2] != 0.0 || piece.q.c[3] != 0.0;
    bool varies = tf.color_slope != glm::dvec3(0.0) && tau > 0.0 && value_moves;
    if (varies) emission += adaptive(state, piece, 0.0, h, before, 0);
    state.add_radiance(before * emission);
    // Rounding: the field's double rounding (about 8 ulps of its scale) moves the colour by its
    // slope times that, and sigma by its slope times that: a change d sigma(u) changes the radiance
    // from here on by at most the largest colour times the integral of d sigma exp(-depth), and
    // never by more than all of it (before * the largest colour). Each sum adds a few ulps.
    double dv = 8.0 * kEps * value_scale;
    double slope_color = std::max({std::abs(tf.color_slope.r), std::abs(tf.color_slope.g), std::abs(tf.color_slope.b)});
    double sigma_error = std::abs(tf.sigma_slope) * dv;
    double depth_change = sigma_error * (sigma_error * h > 1e-14 ? transmittance_integral(piece, sigma_error) : h);
    state.rounding += before * (color_scale_ * (std::min(1.0, depth_change) + 16.0 * kEps) + slope_color * dv);
    state.add_depth(tau);
    ++state.pieces;
    if (state.transmittance < options_.stop_transmittance) state.stopped = true;
  }

  // An upper bound on the integral of exp(-depth(u)) over the sub-piece, for a sigma so steep that
  // h alone is too loose: exp(-depth) never increases, so on each of the panels [w/2, w], w = h,
  // h/2, ... it is at most its value at the panel's start; the panels shrink towards 0, where a
  // dense sub-piece's transmittance falls.
  // `rate` is what the integral is multiplied by: the panels stop once what is left of [0, h]
  // would add less than 1e-17 to the product.
  static double transmittance_integral(const SubPiece& piece, double rate) {
    double sum = 0.0, width = piece.h;
    for (int level = 0; level < 200 && width * rate > 1e-17; ++level) {
      double start = 0.5 * width;
      sum += (width - start) * std::exp(-piece.depth(start));
      width = start;
    }
    return sum + width;
  }

  // The remainder's integral over [u0, u1], bisected until the panel's transmittance-weighted
  // estimate |K15 - G7| meets its length's share of the ray's budget.
  glm::dvec3 adaptive(RayState& state, const SubPiece& piece, double u0, double u1, double before, int depth) const {
    double centre = 0.5 * (u0 + u1), half = 0.5 * (u1 - u0);
    glm::dvec3 kronrod = kKronrod[7] * piece.remainder(centre), gauss = kGauss[3] * piece.remainder(centre);
    for (int i = 0; i < 7; ++i) {
      glm::dvec3 sum = piece.remainder(centre - half * kNodes[i]) + piece.remainder(centre + half * kNodes[i]);
      kronrod += kKronrod[i] * sum;
      if (i % 2 == 1) gauss += kGauss[i / 2] * sum;
    }
    kronrod *= half;
    gauss *= half;
    ++state.panels;
    glm::dvec3 difference = glm::abs(kronrod - gauss);
    double error = before * std::max({difference.r, difference.g, difference.b});
    if (error <= budget_per_length_ * (u1 - u0) || depth >= options_.max_depth || !(half > 0.0)) {
      state.quadrature_error += error;
      return kronrod;
    }
    return adaptive(state, piece, u0, centre, before, depth + 1) + adaptive(state, piece, centre, u1, before, depth + 1);
  }

  const exact::TfPieces& tf_;
  const ExactReferenceOptions& options_;
  double color_scale_;
  double budget_per_length_;
};

// The voxels of one type, and the ray's pieces through them.
template <class T>
class ExactRayCaster {
 public:
  ExactRayCaster(const Volume& volume, const exact::TfPieces& tf, const ExactReferenceOptions& options)
      : data_(reinterpret_cast<const T*>(volume.voxels().data())), dims_(volume.dims), map_(volume.value_map()),
        lo_(volume.box_lo()), hi_(volume.box_hi()), spacing_(volume.spacing), tf_(tf), options_(options) {
    if (volume.held_dims() != volume.dims) throw std::invalid_argument("exact reference: the volume must be held whole");
  }

  ExactRay cast(const Ray& ray, std::vector<double>& planes) const {
    double t_enter, t_exit;
    if (!shared::intersect_box(ray.origin, ray.direction, lo_, hi_, t_enter, t_exit)) return {};
    if (options_.clip.active() && !clip_ray(options_.clip, ray.origin, ray.direction, t_enter, t_exit)) return {};
    crossings(ray, t_enter, t_exit, planes);
    ExactIntegrator integrator(tf_, options_, t_exit - t_enter);
    RayState state;
    for (std::size_t i = 0; i + 1 < planes.size() && !state.stopped; ++i) {
      double a = planes[i], b = planes[i + 1];
      if (!(b > a)) continue;
      double value_scale = 0.0;
      Cubic p = value_cubic(ray, a, b, value_scale);
      integrator.piece(state, p, b - a, value_scale);
    }
    return finish(state);
  }

 private:
  // g_a(t) = (o + t d - lo) / spacing - 0.5: voxel i's centre at g = i.
  double grid(const Ray& ray, int a, double t) const {
    return (ray.origin[a] + t * ray.direction[a] - lo_[a]) / spacing_[a] - 0.5;
  }

  // [t_enter, every t where some g_a crosses an integer in [0, dims_a - 1], t_exit], sorted. A ray
  // parallel to an axis's planes crosses none of them.
  void crossings(const Ray& ray, double t_enter, double t_exit, std::vector<double>& planes) const {
    planes.clear();
    planes.push_back(t_enter);
    for (int a = 0; a < 3; ++a) {
      double d = ray.direction[a];
      if (d == 0.0) continue;
      double g0 = grid(ray, a, t_enter), g1 = grid(ray, a, t_exit);
      double first = std::max(0.0, std::ceil(std::min(g0, g1)));
      double last = std::min(double(dims_[a] - 1), std::floor(std::max(g0, g1)));
      for (double k = first; k <= last; k += 1.0) {
        double t = ((k + 0.5) * spacing_[a] + lo_[a] - ray.origin[a]) / d;
        if (t > t_enter && t < t_exit) planes.push_back(t);
      }
    }
    planes.push_back(t_exit);
    std::sort(planes.begin(), planes.end());
  }

  double at(int x, int y, int z) const {
    std::size_t index = (std::size_t(z) * std::size_t(dims_.y) + std::size_t(y)) * std::size_t(dims_.x) + std::size_t(x);
    return map_(double(data_[index]));
  }

  // v on [a, b] as a cubic in s = t - a. The cell is the one holding the piece's midpoint, so a
  // plane's rounded t only moves the seam between two cells' formulas, which agree there (the
  // trilinear field is continuous). An axis clamped on the piece (outside [0, dims - 1]) or that the
  // ray runs parallel to contributes a constant fraction.
  Cubic value_cubic(const Ray& ray, double a, double b, double& value_scale) const {
    int i[3], j[3];
    double alpha[3], beta[3];
    double middle = 0.5 * (a + b);
    for (int axis = 0; axis < 3; ++axis) {
      double g = grid(ray, axis, middle), top = double(dims_[axis] - 1);
      double c = std::clamp(g, 0.0, top);
      i[axis] = std::min(int(c), std::max(dims_[axis] - 2, 0));
      j[axis] = std::min(i[axis] + 1, dims_[axis] - 1);
      bool linear = ray.direction[axis] != 0.0 && g > 0.0 && g < top;
      alpha[axis] = linear ? grid(ray, axis, a) - i[axis] : c - i[axis];
      beta[axis] = linear ? ray.direction[axis] / spacing_[axis] : 0.0;
    }
    auto corner = [&](int x, int y, int z) {
      double v = at(x, y, z);
      value_scale = std::max(value_scale, std::abs(v));
      return Cubic{{v, 0.0, 0.0, 0.0}};
    };
    Cubic c00 = exact::lerp(corner(i[0], i[1], i[2]), corner(j[0], i[1], i[2]), alpha[0], beta[0]);
    Cubic c10 = exact::lerp(corner(i[0], j[1], i[2]), corner(j[0], j[1], i[2]), alpha[0], beta[0]);
    Cubic c01 = exact::lerp(corner(i[0], i[1], j[2]), corner(j[0], i[1], j[2]), alpha[0], beta[0]);
    Cubic c11 = exact::lerp(corner(i[0], j[1], j[2]), corner(j[0], j[1], j[2]), alpha[0], beta[0]);
    Cubic c0 = exact::lerp(c00, c10, alpha[1], beta[1]), c1 = exact::lerp(c01, c11, alpha[1], beta[1]);
    return exact::lerp(c0, c1, alpha[2], beta[2]);
  }

  ExactRay finish(const RayState& state) const {
    ExactRay out;
    glm::dvec3 radiance = state.radiance + state.radiance_error;
    double depth = state.depth + state.depth_error;
    out.rgba = glm::dvec4(radiance, -std::expm1(-depth));
    double tail = state.stopped ? state.transmittance * std::max(1.0, tf_.max_color()) : 0.0;
    out.bound = state.quadrature_error + tail + state.rounding + 8.0 * kEps;
    out.pieces = state.pieces;
    out.panels = state.panels;
    return out;
  }

  const T* data_;
  glm::ivec3 dims_;
  ValueMap map_;
  glm::dvec3 lo_, hi_, spacing_;
  const exact::TfPieces& tf_;
  const ExactReferenceOptions& options_;
};

template <class F>
decltype(auto) with_caster(const Volume& volume, const exact::TfPieces& tf, const ExactReferenceOptions& options, F&& f) {
  switch (volume.type) {
    case VoxelType::uint8: return f(ExactRayCaster<uint8_t>(volume, tf, options));
    case VoxelType::int8: return f(ExactRayCaster<int8_t>(volume, tf, options));
    case VoxelType::uint16: return f(ExactRayCaster<uint16_t>(volume, tf, options));
    case VoxelType::int16: return f(ExactRayCaster<int16_t>(volume, tf, options));
    case VoxelType::float32: break;
  }
  return f(ExactRayCaster<float>(volume, tf, options));
}

// The float pixel's own rounding: half an ulp of its largest channel.
double float_rounding(glm::dvec4 rgba) {
  double largest = std::max({std::abs(rgba.r), std::abs(rgba.g), std::abs(rgba.b), std::abs(rgba.a)});
  return largest * std::ldexp(1.0, -24);
}

}  // namespace

bool exact_reference_supports(const RenderSettings& settings) {
  return settings.filter == Filter::linear && !settings.shading;
}

ExactRay integrate_exact_ray(const Volume& volume, const TransferFunction& transfer_function, const Ray& ray,
                             const ExactReferenceOptions& options) {
  exact::TfPieces tf(transfer_function);
  std::vector<double> planes;
  return with_caster(volume, tf, options, [&](const auto& caster) { return caster.cast(ray, planes); });
}

ExactReference render_exact_reference(const Volume& volume, const TransferFunction& transfer_function,
                                      const CameraRays& rays, int width, int height, const RenderSettings& settings,
                                      const ExactReferenceOptions& given, const WorkControl& control) {
  ExactReferenceOptions options = given;
  options.clip = settings.clip;
  if (!exact_reference_supports(settings))
    throw std::invalid_argument("exact reference: only the linear filter without shading is supported");
  // Refuses what the point-sampled reference refuses (the GPU's value mapping, its converged
  // lattice's range), so a scene's --reference is accepted or refused whichever kind renders it.
  make_ray_cast_params(volume, whole_volume_region(volume), rays, width, height, Rect{0, 0, width, height},
                       converged_settings(volume, settings));
  auto start = std::chrono::steady_clock::now();
  exact::TfPieces tf(transfer_function);
  ExactReference out;
  out.image = Image(width, height);
  out.bound.assign(std::size_t(width) * std::size_t(height), 0.0);
  std::atomic<int> next_row{0};
  std::atomic<uint64_t> pieces{0}, panels{0};
  std::mutex progress_mutex;  // one call of control.progress at a time
  int rows_done = 0;
  with_caster(volume, tf, options, [&](const auto& caster) {
    auto worker = [&] {
      std::vector<double> planes;
      uint64_t local_pieces = 0, local_panels = 0;
      for (int y = next_row++; y < height && !control.cancelled(); y = next_row++) {
        for (int x = 0; x < width; ++x) {
          ExactRay result = caster.cast(pixel_ray(rays, x, y, width, height), planes);
          out.image.at(x, y) = glm::vec4(result.rgba);
          out.bound[std::size_t(y) * std::size_t(width) + std::size_t(x)] = result.bound + float_rounding(result.rgba);
          local_pieces += result.pieces;
          local_panels += result.panels;
        }
        if (control.progress) {
          std::lock_guard lock(progress_mutex);
          control.progress({"exact reference rows", ++rows_done, height});
        }
      }
      pieces += local_pieces;
      panels += local_panels;
    };
    std::vector<std::jthread> threads(std::max(1u, std::thread::hardware_concurrency()));
    for (auto& thread : threads) thread = std::jthread(worker);
    return 0;
  });
  if (control.cancelled()) throw Cancelled();
  double sum_squares = 0.0;
  for (double b : out.bound) {
    out.stats.max_bound = std::max(out.stats.max_bound, b);
    sum_squares += b * b;
  }
  out.stats.rms_bound = out.bound.empty() ? 0.0 : std::sqrt(sum_squares / double(out.bound.size()));
  out.stats.pieces = pieces;
  out.stats.panels = panels;
  out.stats.render_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace strata
