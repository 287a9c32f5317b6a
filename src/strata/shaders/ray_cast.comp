#version 460
// Emission-absorption ray casting, front to back with early ray termination: one invocation a pixel.
#extension GL_GOOGLE_include_directive : require

#include "optics.h"
#include "shading.h"
#include "rays.h"
#include "ray_cast_params.h"

layout(local_size_x = 16, local_size_y = 16) in;

// A specialization constant, not a uniform: the single-device pipeline carries no ownership test at
// all (it cost about 10% of the sample rate on lavapipe as a uniform branch).
layout(constant_id = STRATA_CONSTANT_BRICKED) const bool kBricked = true;
// Empty-space skipping (render.skipping): off, the pipeline has no occupancy lookups at all.
layout(constant_id = STRATA_CONSTANT_SKIPPING) const bool kSkipping = false;
// Gradient shading (the scene's "lighting"): off, the pipeline has no gradient fetches or lighting.
layout(constant_id = STRATA_CONSTANT_SHADING) const bool kShading = false;
// Pre-integration (render.preintegration): a segment's optics from the values at its two ends.
layout(constant_id = STRATA_CONSTANT_PREINTEGRATION) const bool kPreintegration = false;
// The tricubic B-spline filter (render.filter "cubic"): eight trilinear fetches a sample instead of one.
layout(constant_id = STRATA_CONSTANT_CUBIC) const bool kCubic = false;
// Adaptive sampling (render.max_level > 0): the nested lattice of optics.h. Off, none of its lookups.
layout(constant_id = STRATA_CONSTANT_ADAPTIVE) const bool kAdaptive = false;
// Clipping (render.crop, render.clip): off, the pipeline has no clipping code at all.
layout(constant_id = STRATA_CONSTANT_CLIPPING) const bool kClipping = false;

layout(binding = STRATA_BINDING_VOLUME) uniform sampler3D volume;
layout(binding = STRATA_BINDING_TRANSFER_FUNCTION) uniform sampler1D transfer_function;
layout(binding = STRATA_BINDING_PARAMS, std140) uniform ParamsBlock { RayCastParams params; };
layout(binding = STRATA_BINDING_RADIANCE, rgba32f) uniform writeonly image2D radiance_image;
layout(binding = STRATA_BINDING_SAMPLE_COUNTS, std430) writeonly buffer SampleCounts { uint samples_per_workgroup[]; };
// Per macro cell: 0 where every segment has sigma 0, 0.5 where only point samples do (macro_cells.hpp).
layout(binding = STRATA_BINDING_OCCUPANCY) uniform sampler3D occupancy;
layout(binding = STRATA_BINDING_PREINTEGRATED) uniform sampler2D preintegrated;  // x: front value, y: back value (preintegration.hpp)
// Per GLOBAL macro cell: (rate, sigma_max) of the level rule (partition/sample_levels.hpp).
layout(binding = STRATA_BINDING_SAMPLE_LEVELS) uniform sampler3D sample_levels;

shared uint workgroup_samples;

// The table lookup interpolated by hand from two texel fetches, so its weights are exact floats on
// every driver: Vulkan lets a linear filter quantize them to subTexelPrecisionBits (8 on lavapipe).
// Measured no slower than the sampler's filter on lavapipe.
vec4 transfer_function_at(float value) {
  float x = clamp(value, 0.0, 1.0) * params.transfer.x;
  int i = min(int(x), int(params.transfer.x) - 1);
  return mix(texelFetch(transfer_function, i, 0), texelFetch(transfer_function, i + 1, 0), x - float(i));
}

// Bilinear by hand from four fetches, for exact weights as in transfer_function_at: a cell of
// zero-valued texels then reads texel (0, 0) alone, which is what lets it be skipped.
vec4 preintegrated_at(float front, float back) {
  vec2 x = clamp(vec2(front, back), 0.0, 1.0) * params.preintegration.x;
  ivec2 i = min(ivec2(x), ivec2(int(params.preintegration.x) - 1));
  vec2 f = x - vec2(i);
  vec4 low = mix(texelFetch(preintegrated, i, 0), texelFetch(preintegrated, i + ivec2(1, 0), 0), f.x);
  vec4 high = mix(texelFetch(preintegrated, i + ivec2(0, 1), 0), texelFetch(preintegrated, i + ivec2(1, 1), 0), f.x);
  return mix(low, high, f.y);
}

vec3 texture_coordinate(vec3 p) { return (p - params.texture_lo.xyz) * params.texel_from_world.xyz; }
// The cubic B-spline as eight trilinear fetches (Sigg and Hadwiger, GPU Gems 2, ch. 20): along each
// axis the weights of voxels i-1, i and i+1, i+2 are folded into one linear fetch each, placed
// between the pair where the linear filter gives their weighted mean. Clamp-to-edge then clamps the
// voxel indices, as the reference does.
float bspline(vec3 u) {
  vec3 size = vec3(textureSize(volume, 0));
  vec3 x = u * size - 0.5;
  vec3 i = floor(x);
  vec3 f = x - i;
  vec3 f2 = f * f, f3 = f2 * f;
  vec3 w0 = (1.0 - 3.0 * f + 3.0 * f2 - f3) / 6.0, w1 = (4.0 - 6.0 * f2 + 3.0 * f3) / 6.0;
  vec3 w2 = (1.0 + 3.0 * f + 3.0 * f2 - 3.0 * f3) / 6.0, w3 = f3 / 6.0;
  vec3 g0 = w0 + w1, g1 = w2 + w3;
  vec3 h0 = (i - 0.5 + w1 / g0) / size, h1 = (i + 1.5 + w3 / g1) / size;
  float v000 = textureLod(volume, vec3(h0.x, h0.y, h0.z), 0.0).r, v100 = textureLod(volume, vec3(h1.x, h0.y, h0.z), 0.0).r;
  float v010 = textureLod(volume, vec3(h0.x, h1.y, h0.z), 0.0).r, v110 = textureLod(volume, vec3(h1.x, h1.y, h0.z), 0.0).r;
  float v001 = textureLod(volume, vec3(h0.x, h0.y, h1.z), 0.0).r, v101 = textureLod(volume, vec3(h1.x, h0.y, h1.z), 0.0).r;
  float v011 = textureLod(volume, vec3(h0.x, h1.y, h1.z), 0.0).r, v111 = textureLod(volume, vec3(h1.x, h1.y, h1.z), 0.0).r;
  float near_z = g0.y * (g0.x * v000 + g1.x * v100) + g1.y * (g0.x * v010 + g1.x * v110);
  float far_z = g0.y * (g0.x * v001 + g1.x * v101) + g1.y * (g0.x * v011 + g1.x * v111);
  return g0.z * near_z + g1.z * far_z;
}

// The filtered texel value (before the value mapping).
float filtered(vec3 u) { return kCubic ? bspline(u) : textureLod(volume, u, 0.0).r; }
float value_at(vec3 u) { return filtered(u) * params.lattice.z + params.lattice.w; }

// Six more fetches a sample: central differences of the filtered field (shading.h).
vec3 gradient_at(vec3 u) {
  vec3 h = params.gradient_delta.xyz;
  vec3 forward = vec3(filtered(u + vec3(h.x, 0.0, 0.0)), filtered(u + vec3(0.0, h.y, 0.0)), filtered(u + vec3(0.0, 0.0, h.z)));
  vec3 backward = vec3(filtered(u - vec3(h.x, 0.0, 0.0)), filtered(u - vec3(0.0, h.y, 0.0)), filtered(u - vec3(0.0, 0.0, h.z)));
  return central_difference(forward, backward, params.gradient_scale.xyz);
}

bool owned(vec3 p) {
  return all(greaterThanEqual(p, params.owned_lo.xyz)) && all(lessThan(p, params.owned_hi.xyz));
}

// One ray's march in progress.
struct March {
  vec3 radiance;
  vec3 radiance_error;  // the compensated sum's carried error (optics.h, add_compensated)
  float depth;
  float depth_error;
  float transmittance;
  float segment_start;
  float front;  // pre-integration: the value at segment_start
  float k;
  uint samples;
  vec3 cell;    // adaptive: the global macro cell of the last point looked up (-1: none yet),
  float level;  // and its level, fetched again only when the cell changes
};

// A ray being cast: its geometry and the range of lattice samples that can lie in this brick.
struct Ray {
  vec3 o;
  vec3 d;
  float t_enter;
  float t_exit;
  float k_last;
  float k_first;      // the ray's first lattice point in the volume, lattice_index_of(t_enter)
  float k_end;        // the ray's last lattice point in the volume, lattice_index_of(t_exit): a sample
  vec3 cell_origin;   // empty-space skipping: o in macro-cell coordinates,
  vec3 cell_inverse;  // and 1 / d in them (infinite along an axis d is parallel to)
};

// Adaptive sampling: the global macro cell of lattice point k (optics.h, sample_levels.hpp). The same
// float operations in every brick, so every brick puts a point in the same cell.
vec3 level_cell(Ray ray, float k) {
  vec3 p = ray.o + lattice_sample_t(k, params.lattice.x, ray.t_enter, ray.t_exit) * ray.d;
  return clamp(floor((p - params.volume_lo.xyz) * params.level_from_world.xyz), vec3(0.0), params.level_cells.xyz - 1.0);
}

float level_of_cell(vec3 cell) {
  vec2 rates = texelFetch(sample_levels, ivec3(cell), 0).rg;
  return adaptive_level(rates.x, rates.y, params.lattice.x, params.adaptive.x, params.adaptive.y);
}

// The next candidate after lattice point k of `level` in `cell`: the farthest jump target whose
// point before still lies in the cell (optics.h, adaptive_jump_target), else k + 1. Written out for
// levels 1 to 3: no loop (llvmpipe counts every loop's trips against one limit).
float next_candidate(Ray ray, float k, float level, vec3 cell) {
  float next = k + 1.0;
  if (level < 1.0) return next;  // a branch: where no lane is coarse, none pays for the cell tests
  float c1 = adaptive_jump_target(k, 2.0, ray.k_end);
  float c2 = adaptive_jump_target(k, 4.0, ray.k_end);
  float c3 = adaptive_jump_target(k, 8.0, ray.k_end);
  if (level >= 1.0 && all(equal(level_cell(ray, c1 - 1.0), cell))) next = max(next, c1);
  if (level >= 2.0 && all(equal(level_cell(ray, c2 - 1.0), cell))) next = max(next, c2);
  if (level >= 3.0 && all(equal(level_cell(ray, c3 - 1.0), cell))) next = max(next, c3);
  return next;
}

// Takes sample k and advances; false once the ray is done (past its last sample, or terminated).
// Adaptive: m.k is a candidate of the walk (optics.h); a candidate that is no sample weighs nothing and
// leaves the segment start, like a sample of another brick.
bool march_sample(inout March m, Ray ray) {
  if (m.k > ray.k_last) return false;
  vec3 o = ray.o, d = ray.d;
  float t_enter = ray.t_enter, t_exit = ray.t_exit;
  float step = params.lattice.x;
  float level = 0.0;
  vec3 cell = vec3(0.0);
  bool member = true;
  float own_end = lattice_segment_end(m.k, step);
  if (kAdaptive) {
    cell = level_cell(ray, m.k);
    // A cell's level is a function of the cell: fetched once per cell crossed.
    if (any(notEqual(cell, m.cell))) {
      m.cell = cell;
      m.level = level_of_cell(cell);
    }
    level = m.level;
    member = adaptive_member(m.k, level, ray.k_end);
    own_end = adaptive_segment_end(m.k, level, step);
  }
  // Carrying the start gives the same values as lattice_segment (see optics.h), one product cheaper.
  float segment_end = member ? clamp(own_end, m.segment_start, t_exit) : m.segment_start;
  vec3 p = o + lattice_sample_t(m.k, step, t_enter, t_exit) * d;
  // A sample of another brick weighs nothing. Branch-free: lavapipe runs a divergent branch around a
  // texture fetch slower than the fetch itself.
  bool mine = (!kBricked || owned(p)) && member;
  // Pre-integration reads the field at the segment's end (its start is the previous end): still one
  // fetch a sample, and the same points in every brick. The ownership stays with the lattice point.
  vec3 u = texture_coordinate(kPreintegration ? o + segment_end * d : p);
  float value = value_at(u);
  vec4 optical = kPreintegration ? preintegrated_at(m.front, value) : transfer_function_at(value);
  m.front = value;
  // A sample of sigma 0 adds nothing, shaded or not: its six gradient fetches are skipped.
  if (kShading && optical.a > 0.0)
    optical.rgb = shade_blinn_phong(optical.rgb, gradient_at(u), d, params.lighting);
  float segment_length = mine ? segment_end - m.segment_start : 0.0;
  // Adaptive: a segment of optical depth exactly 0 (sigma 0, or length 0: another brick's sample, a
  // point that is no sample) leaves the march exactly as it is, so a skip needs no updates at all and
  // the march's state does not depend on how many such points it passed (optics.h).
  if (!kAdaptive || optical.a * segment_length != 0.0)
    accumulate_segment(m.radiance, m.radiance_error, m.depth, m.depth_error, m.transmittance, optical.rgb, optical.a,
                       segment_length);
  m.samples += mine ? 1u : 0u;
  m.segment_start = segment_end;
  m.k = kAdaptive ? next_candidate(ray, m.k, level, cell) : m.k + 1.0;
  return !ray_terminated(m.depth, params.lattice.y);
}

// How many samples from m.k on can be skipped: those before the ray leaves the macro cell of sample
// m.k's point when that cell is empty (engine/macro_cells.hpp), else 0. The count is exact up to the
// float rounding of the cell's exit, which the cells' half-voxel margin absorbs.
// With pre-integration a segment is skipped when both its ends lie in the empty cell: the cell of the
// segment's start, up to the last segment ending before the ray leaves it.
float empty_run(March m, Ray ray) {
  float step = params.lattice.x;
  float t = kPreintegration ? m.segment_start : lattice_sample_t(m.k, step, ray.t_enter, ray.t_exit);
  vec3 d = ray.d * params.cell_from_world.xyz;
  vec3 cell = clamp(floor(ray.cell_origin + t * d), vec3(0.0), params.cells.xyz - 1.0);
  if (texelFetch(occupancy, ivec3(cell), 0).r > (kPreintegration ? 0.25 : 0.75)) return 0.0;
  vec3 far_plane = cell + vec3(greaterThan(d, vec3(0.0)));
  vec3 t_planes = mix((far_plane - ray.cell_origin) * ray.cell_inverse, vec3(3.0e38), equal(d, vec3(0.0)));
  float t_cell_exit = min(t_planes.x, min(t_planes.y, t_planes.z));
  float last = kPreintegration ? floor(t_cell_exit / step - 0.5) : floor(t_cell_exit / step);
  return max(min(last, ray.k_last) - m.k + 1.0, 0.0);
}

// Adaptive: passes the points from m.k to `last` (all of sigma 0: inside an empty cell), where
// `last` is a multiple of P = 2^max_level (a sample). Its segment ends after every earlier sample's:
// a sample d < P points before it is a multiple of at most 2^v (2^v the largest power of 2 dividing
// d), so it ends at most 2^(v-1) <= d/2 points past itself, before `last`; one P or more points
// before ends at most P/2 past itself. So the start it leaves, clamp(its end, start, t_exit), is the
// one taking every point up to it leaves, whatever the march took before. The march goes on from the walk's next candidate after it.
// A depth-0 segment leaves the march untouched (march_sample), so no depth update is due.
bool skip_to_sample(inout March m, Ray ray, float last, float level, vec3 cell) {
  m.segment_start = clamp(adaptive_segment_end(last, level, params.lattice.x), m.segment_start, ray.t_exit);
  m.k = next_candidate(ray, last, level, cell);
  m.cell = cell;
  m.level = level;
  return m.k <= ray.k_last && !ray_terminated(m.depth, params.lattice.y);
}

// Adaptive: passes the points from m.k to `last` (all of sigma 0), which lie in one level cell (cells
// are monotone along the ray): its samples are the multiples of 2^L there (and k_end), and the last
// of them ends after the others, so the start they leave is clamp(its end, start, t_exit), exactly.
bool skip_run(inout March m, Ray ray, float last, vec3 cell) {
  if (any(notEqual(cell, m.cell))) {
    m.cell = cell;
    m.level = level_of_cell(cell);
  }
  float stride = adaptive_stride(m.level);
  float sample_k = last == ray.k_end ? last : stride * floor(last / stride);
  if (sample_k >= m.k)
    m.segment_start = clamp(adaptive_segment_end(sample_k, m.level, params.lattice.x), m.segment_start, ray.t_exit);
  m.k = last + 1.0;
  return m.k <= ray.k_last && !ray_terminated(m.depth, params.lattice.y);
}

// Passes n >= 4 samples of sigma 0 without taking them, leaving the march exactly as taking them
// would: the segment start is the same clamp chain (lattice_segment_end is monotonic in k, so the
// chain collapses to one clamp), and the depth gets the zero-depth updates the samples would make.
// Those are not no-ops while the compensated sum carries an error term, but they reach a fixed point
// within two updates (the first leaves the exact rounding error of the sum, which the second cannot
// change by more than one tie), so four updates are as good as n; test_optics.cpp checks this. The
// compensated radiance sum needs none: adding 0 changes neither of its parts (optics.h).
// Returns false once the ray is done.
bool skip_samples(inout March m, Ray ray, float n) {
  vec3 o = ray.o, d = ray.d;
  float t_exit = ray.t_exit, k_last = ray.k_last;
  m.segment_start = clamp(lattice_segment_end(m.k + n - 1.0, params.lattice.x), m.segment_start, t_exit);
  m.k += n;
  // The value the last skipped segment would have left: fetched at the same float position.
  if (kPreintegration) m.front = value_at(texture_coordinate(o + m.segment_start * d));
  // Each zero update would leave the transmittance at exp(-depth): one exp after the four is the same.
  float termination = params.lattice.y;
  if (!ray_terminated(m.depth, termination)) accumulate_empty_segment(m.depth, m.depth_error);
  if (!ray_terminated(m.depth, termination)) accumulate_empty_segment(m.depth, m.depth_error);
  if (!ray_terminated(m.depth, termination)) accumulate_empty_segment(m.depth, m.depth_error);
  if (!ray_terminated(m.depth, termination)) accumulate_empty_segment(m.depth, m.depth_error);
  m.transmittance = exp(-m.depth);
  return m.k <= k_last && !ray_terminated(m.depth, termination);
}

// The crop box and the planes narrow the ray's interval in the volume (rays.h): the same float
// operations on the same parameters in every brick, so every brick clips each ray alike. Written out
// per plane, not as a loop (llvmpipe's loop-trip limit, rays.h).
bool clip_ray(inout Ray ray) {
  bool crop = clip_to_crop(ray.o, ray.d, params.crop_lo.xyz, params.crop_hi.xyz, ray.t_enter, ray.t_exit);
  bool p0 = clip_to_half_space(ray.o, ray.d, params.clip_plane[0].xyz, params.clip_plane[0].w, ray.t_enter, ray.t_exit);
  bool p1 = clip_to_half_space(ray.o, ray.d, params.clip_plane[1].xyz, params.clip_plane[1].w, ray.t_enter, ray.t_exit);
  bool p2 = clip_to_half_space(ray.o, ray.d, params.clip_plane[2].xyz, params.clip_plane[2].w, ray.t_enter, ray.t_exit);
  bool p3 = clip_to_half_space(ray.o, ray.d, params.clip_plane[3].xyz, params.clip_plane[3].w, ray.t_enter, ray.t_exit);
  bool p4 = clip_to_half_space(ray.o, ray.d, params.clip_plane[4].xyz, params.clip_plane[4].w, ray.t_enter, ray.t_exit);
  bool p5 = clip_to_half_space(ray.o, ray.d, params.clip_plane[5].xyz, params.clip_plane[5].w, ray.t_enter, ray.t_exit);
  return crop && p0 && p1 && p2 && p3 && p4 && p5 && ray.t_enter < ray.t_exit;
}

// Sets up the ray of `pixel` of `eye` and its march; false when it misses the brick's march box.
bool begin_ray(uint eye, ivec2 pixel, out Ray ray, out March m) {
  vec2 uv = pixel_to_image_plane(vec2(pixel) + vec2(0.5), vec2(params.image.xy));
  EyeRays rays = params.eye[eye];
  ray.o = ray_origin(rays.origin.xyz, rays.origin_du.xyz, rays.origin_dv.xyz, uv);
  ray.d = ray_direction(rays.direction.xyz, rays.direction_du.xyz, rays.direction_dv.xyz, uv);
  float march_enter, march_exit;
  ray.cell_origin = (ray.o - params.texture_lo.xyz) * params.cell_from_world.xyz;
  ray.cell_inverse = 1.0 / (ray.d * params.cell_from_world.xyz);
  if (!intersect_box(ray.o, ray.d, params.volume_lo.xyz, params.volume_hi.xyz, ray.t_enter, ray.t_exit)) return false;
  if (kClipping && !clip_ray(ray)) return false;
  if (!intersect_box(ray.o, ray.d, params.march_lo.xyz, params.march_hi.xyz, march_enter, march_exit)) return false;
  float step = params.lattice.x;
  float k_first = lattice_index_of(ray.t_enter, step);
  ray.k_first = k_first;
  ray.k_end = lattice_index_of(ray.t_exit, step);
  // The samples that can lie in the brick: from one before the march box's entry to one after its
  // exit (the ownership test is exact; this range only bounds the work). Adaptive: from
  // STRATA_ADAPTIVE_BACKOFF points earlier, starting at t_enter: the multiple of 8 (a sample) the walk
  // meets before the brick's first sample ends after every sample before the march began, so from
  // there on the carried start is the single-device start, bit for bit (docs/optics.md).
  float k = max(k_first, lattice_index_of(max(march_enter, ray.t_enter), step) - 1.0 -
                             (kAdaptive && kBricked ? float(STRATA_ADAPTIVE_BACKOFF) : 0.0));
  ray.k_last = min(ray.k_end, lattice_index_of(march_exit, step) + 1.0);
  float start = kAdaptive ? ray.t_enter : lattice_segment(k, k_first, step, ray.t_enter, ray.t_exit).x;
  float front = kPreintegration ? value_at(texture_coordinate(ray.o + start * ray.d)) : 0.0;
  m = March(vec3(0.0), vec3(0.0), 0.0, 0.0, 1.0, start, front, k, 0u, vec3(-1.0), 0.0);
  return true;
}

// Four samples. False once the ray is done.
bool march_run(inout March m, Ray ray) {
  return march_sample(m, ray) && march_sample(m, ray) && march_sample(m, ray) && march_sample(m, ray);
}

// One trip of the march loop: a skip past an empty macro cell, or four samples; either way at least
// STRATA_SAMPLES_PER_TRIP samples (ray_cast_params.h). False once the ray is done.
bool march_trip(inout March m, Ray ray) {
  if (kSkipping) {
    float n = empty_run(m, ray);
    if (!kAdaptive && n >= float(STRATA_SAMPLES_PER_TRIP)) return skip_samples(m, ray, n);
    // Adaptive: the whole run when it lies in one level cell (skip_run), else to its last multiple of
    // 2^max_level when that passes four points or more (skip_to_sample), else the trip samples.
    if (kAdaptive && n >= float(STRATA_SAMPLES_PER_TRIP)) {
      float last_point = m.k + n - 1.0;
      vec3 first_cell = level_cell(ray, m.k);
      if (all(equal(level_cell(ray, last_point), first_cell))) return skip_run(m, ray, last_point, first_cell);
      float stride = adaptive_stride(params.adaptive.x);
      float last = stride * floor(last_point / stride);
      if (last >= m.k + float(STRATA_SAMPLES_PER_TRIP - 1)) {
        vec3 cell = level_cell(ray, last);
        return skip_to_sample(m, ray, last, level_of_cell(cell), cell);
      }
    }
  }
  return march_run(m, ray);
}

// Returns (premultiplied radiance, alpha) of the samples this dispatch owns, and counts them.
vec4 cast_ray(uint eye, ivec2 pixel, inout uint samples) {
  Ray ray;
  March m;
  if (!begin_ray(eye, pixel, ray, m)) return vec4(0.0);
  // llvmpipe ends a shader's loops after 65535 trips in all (its guard against runaway shaders), so
  // a trip takes at least STRATA_SAMPLES_PER_TRIP samples and ray_cast_setup.cpp refuses steps that
  // need more trips than this loop allows.
  for (int trip = 0; trip < STRATA_MAX_MARCH_ITERATIONS; ++trip)
    if (!march_trip(m, ray)) break;
  samples += m.samples;
  return vec4(total_radiance(m.radiance, m.radiance_error), step_alpha(m.depth));
}

void main() {
  if (gl_LocalInvocationIndex == 0) workgroup_samples = 0u;
  barrier();

  // z is the eye: both eyes of a stereo pair share the dispatch, the resident brick and its upload.
  uint eye = gl_GlobalInvocationID.z;
  ivec2 local = ivec2(gl_GlobalInvocationID.xy);
  ivec4 footprint = params.footprint[eye];
  uint samples = 0u;
  if (all(lessThan(local, footprint.zw))) {
    ivec2 stored = local + ivec2(0, eye == 0u ? 0 : params.image.w);
    imageStore(radiance_image, stored, cast_ray(eye, footprint.xy + local, samples));
  }

  // One global write per workgroup: the host sums them, which no 32-bit counter could hold for large frames.
  atomicAdd(workgroup_samples, samples);
  barrier();
  if (gl_LocalInvocationIndex == 0) {
    uint group = (gl_WorkGroupID.z * gl_NumWorkGroups.y + gl_WorkGroupID.y) * gl_NumWorkGroups.x + gl_WorkGroupID.x;
    samples_per_workgroup[group] = workgroup_samples;
  }
}
