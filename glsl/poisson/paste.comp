#version 460
// poisson.paste: the blended window's solved pixels written into a frame of RGBA8 words in place;
// every other pixel of the frame (the window's fixed ones included) is left as it was.
#include "common/poisson_interface.h"

layout(local_size_x = 8, local_size_y = 8, local_size_z = 1) in;
layout(std430, binding = 0) readonly buffer Words { uint words[]; };
layout(std430, binding = 1) readonly buffer System { vec4 system_in[]; };
layout(std430, binding = 2) buffer Frame { uint frame[]; };
layout(push_constant) uniform PushBlock { PoissonFramePush pc; };

void main() {
    const uvec2 w = gl_GlobalInvocationID.xy;
    if (w.x >= pc.window_width || w.y >= pc.window_height) return;
    const uint i = w.y * pc.window_width + w.x;
    const uint p = (pc.window_y + w.y) * pc.frame_width + pc.window_x + w.x;
    if (system_in[i].w > 0.0) frame[p] = words[i];
}
