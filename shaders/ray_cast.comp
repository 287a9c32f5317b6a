#version 460
// Emission-absorption ray casting, front to back with early ray termination: one invocation a pixel.
#extension GL_GOOGLE_include_directive : require

#include "optics.h"
#include "rays.h"
#include "ray_cast_params.h"

layout(local_size_x = 16, local_size_y = 16) in;

layout(binding = 0) uniform sampler3D volume;
layout(binding = 1) uniform sampler1D transfer_function;
layout(binding = 2, std140) uniform ParamsBlock { RayCastParams params; };
layout(binding = 3, rgba32f) uniform writeonly image2D radiance_image;
layout(binding = 4, std430) writeonly buffer SampleCounts { uint samples_per_workgroup[]; };

shared uint workgroup_samples;

// The table lookup interpolated by hand from two texel fetches, so its weights are exact floats on
// every driver: Vulkan lets a linear filter quantize them to subTexelPrecisionBits (8 on lavapipe).
// Measured no slower than the sampler's filter on lavapipe.
vec4 transfer_function_at(float value) {
  float x = clamp(value, 0.0, 1.0) * params.transfer.x;
  int i = min(int(x), int(params.transfer.x) - 1);
  return mix(texelFetch(transfer_function, i, 0), texelFetch(transfer_function, i + 1, 0), x - float(i));
}

// Returns (premultiplied radiance, alpha) and counts the samples taken.
vec4 cast_ray(ivec2 pixel, inout uint samples) {
  vec2 uv = pixel_to_image_plane(vec2(pixel) + vec2(0.5), vec2(params.image.xy));
  vec3 o = ray_origin(params.origin.xyz, params.origin_du.xyz, params.origin_dv.xyz, uv);
  vec3 d = ray_direction(params.direction.xyz, params.direction_du.xyz, params.direction_dv.xyz, uv);
  vec3 lo = params.volume_lo.xyz;
  float t_enter, t_exit;
  if (!intersect_box(o, d, lo, params.volume_hi.xyz, t_enter, t_exit)) return vec4(0.0);

  float step = params.lattice.x;
  vec3 radiance = vec3(0.0);
  float depth = 0.0;
  float transmittance = 1.0;
  float k = lattice_index_of(t_enter, step);
  float segment_start = t_enter;
  for (int i = 0; i < params.image.z; ++i) {
    // Rounding can put the first lattice boundary a hair before t_enter: clamp, never a negative length.
    float segment_end = clamp(lattice_segment_end(k, step), segment_start, t_exit);
    vec3 p = o + clamp(k * step, t_enter, t_exit) * d;
    float value = texture(volume, (p - lo) * params.texel_from_world.xyz).r * params.lattice.z + params.lattice.w;
    vec4 optical = transfer_function_at(value);
    accumulate_segment(radiance, depth, transmittance, optical.rgb, optical.a, segment_end - segment_start);
    ++samples;
    if (segment_end >= t_exit || ray_terminated(depth, params.lattice.y)) break;
    segment_start = segment_end;
    k += 1.0;
  }
  return vec4(radiance, step_alpha(depth));
}

void main() {
  if (gl_LocalInvocationIndex == 0) workgroup_samples = 0u;
  barrier();

  ivec2 pixel = ivec2(gl_GlobalInvocationID.xy);
  uint samples = 0u;
  if (all(lessThan(pixel, params.image.xy))) {
    imageStore(radiance_image, pixel, cast_ray(pixel, samples));
  }

  // One global write per workgroup: the host sums them, which no 32-bit counter could hold for large frames.
  atomicAdd(workgroup_samples, samples);
  barrier();
  if (gl_LocalInvocationIndex == 0) {
    samples_per_workgroup[gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x] = workgroup_samples;
  }
}
