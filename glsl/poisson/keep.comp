#version 460
// poisson.keep: the next frame's warm start, written for every pixel of the window: the correction
// u − source with this frame's serial where the pixel was solved, serial −1 (never matched) where
// it was fixed. Pixels outside the window keep older serials, which the next setup ignores.
#include "common/poisson_interface.h"

layout(local_size_x = 8, local_size_y = 8, local_size_z = 1) in;
layout(std430, binding = 0) readonly buffer Iterate { vec4 u[]; };
layout(std430, binding = 1) readonly buffer System { vec4 system_in[]; };
layout(std430, binding = 2) readonly buffer Source { uint source[]; };
layout(std430, binding = 3) buffer Warm { vec4 warm[]; };  // read_write: only the window is written
layout(push_constant) uniform PushBlock { PoissonFramePush pc; };

void main() {
    const uvec2 w = gl_GlobalInvocationID.xy;
    if (w.x >= pc.window_width || w.y >= pc.window_height) return;
    const uint i = w.y * pc.window_width + w.x;
    const uint p = (pc.window_y + w.y) * pc.frame_width + pc.window_x + w.x;
    const uint s = source[p];
    const vec3 sp = vec3(float(s & 0xFFu), float((s >> 8) & 0xFFu), float((s >> 16) & 0xFFu));
    warm[p] = system_in[i].w > 0.0 ? vec4(u[i].xyz - sp, pc.warm_serial) : vec4(0.0, 0.0, 0.0, -1.0);
}
