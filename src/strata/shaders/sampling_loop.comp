#version 460
// The bare sampling loop the ray caster is measured against: the same rays, the same lattice and the
// same 3D-texture fetches, but no transfer function, no blending and no early termination. Its rate
// is what lavapipe's texture path allows; docs/performance.md compares the two.
#extension GL_GOOGLE_include_directive : require

#include "optics.h"
#include "rays.h"
#include "ray_cast_params.h"

layout(local_size_x = 16, local_size_y = 16) in;

layout(binding = STRATA_BINDING_VOLUME) uniform sampler3D volume;
layout(binding = STRATA_BINDING_TRANSFER_FUNCTION) uniform sampler1D transfer_function;
layout(binding = STRATA_BINDING_PARAMS, std140) uniform ParamsBlock { RayCastParams params; };
layout(binding = STRATA_BINDING_RADIANCE, rgba32f) uniform writeonly image2D radiance_image;
layout(binding = STRATA_BINDING_SAMPLE_COUNTS, std430) writeonly buffer SampleCounts { uint samples_per_workgroup[]; };

shared uint workgroup_samples;

void main() {
  if (gl_LocalInvocationIndex == 0) workgroup_samples = 0u;
  barrier();
  ivec2 pixel = ivec2(gl_GlobalInvocationID.xy);
  uint samples = 0u;
  if (all(lessThan(pixel, params.image.xy))) {
    vec2 uv = pixel_to_image_plane(vec2(pixel) + vec2(0.5), vec2(params.image.xy));
    EyeRays rays = params.eye[0];
    vec3 o = ray_origin(rays.origin.xyz, rays.origin_du.xyz, rays.origin_dv.xyz, uv);
    vec3 d = ray_direction(rays.direction.xyz, rays.direction_du.xyz, rays.direction_dv.xyz, uv);
    vec3 lo = params.volume_lo.xyz;
    vec3 texture_lo = params.texture_lo.xyz;
    float t_enter, t_exit, sum = 0.0;
    if (intersect_box(o, d, lo, params.volume_hi.xyz, t_enter, t_exit)) {
      float step = params.lattice.x;
      for (float k = lattice_index_of(t_enter, step); k * step < t_exit; k += 1.0) {
        vec3 p = o + clamp(k * step, t_enter, t_exit) * d;
        sum += textureLod(volume, (p - texture_lo) * params.texel_from_world.xyz, 0.0).r;
        ++samples;
      }
    }
    imageStore(radiance_image, pixel, vec4(sum));
  }
  atomicAdd(workgroup_samples, samples);
  barrier();
  if (gl_LocalInvocationIndex == 0) {
    samples_per_workgroup[gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x] = workgroup_samples;
  }
}
