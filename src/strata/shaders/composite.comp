#version 460
// Front-to-back "over" of partial images (the GPU twin of compositor/composite.cpp): one invocation
// per output pixel blends, in visibility order, every partial whose rectangle covers the pixel.
// 64x1 workgroups over storage buffers were the fastest shape on lavapipe (shared/perf-notes.md).
#extension GL_GOOGLE_include_directive : require

#include "compositing.h"

layout(local_size_x = 64, local_size_y = 1) in;

// All partials' pixels, concatenated: each its rect's width * height, row-major.
layout(binding = 0, std430) readonly buffer Pixels { vec4 pixels[]; };
// Two entries per partial, nearest first: ivec4(x, y, width, height), ivec4(first pixel, 0, 0, 0).
layout(binding = 1, std430) readonly buffer Partials { ivec4 partials[]; };
layout(binding = 2, std430) writeonly buffer Output { vec4 result[]; };

layout(push_constant) uniform Push {
  int width;
  int height;
  int count;
};

void main() {
  ivec2 pixel = ivec2(gl_GlobalInvocationID.xy);
  if (pixel.x >= width || pixel.y >= height) return;
  vec4 accumulated = vec4(0.0);
  for (int i = 0; i < count; ++i) {
    ivec4 rect = partials[2 * i];
    ivec2 local = pixel - rect.xy;
    if (any(lessThan(local, ivec2(0))) || any(greaterThanEqual(local, rect.zw))) continue;
    int offset = partials[2 * i + 1].x;
    // The accumulated colour is in front of the partial, as on the host.
    accumulated = over(accumulated, pixels[offset + local.y * rect.z + local.x]);
  }
  result[pixel.y * width + pixel.x] = accumulated;
}
