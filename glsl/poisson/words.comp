#version 460
// poisson.words: the level-0 iterate as RGBA8 words of the window (rounded, clamped to 0…255,
// alpha 255), what a caller pastes into its frame (poisson.paste) or reads back.
#include "common/poisson_interface.h"

layout(local_size_x = 8, local_size_y = 8, local_size_z = 1) in;
layout(std430, binding = 0) readonly buffer Iterate { vec4 u[]; };
layout(std430, binding = 1) writeonly buffer Words { uint words[]; };
layout(push_constant) uniform PushBlock { PoissonLevelPush pc; };

void main() {
    const uvec2 id = gl_GlobalInvocationID.xy;
    if (id.x >= pc.width || id.y >= pc.height) return;
    const uint i = id.y * pc.width + id.x;
    const uvec3 c = uvec3(clamp(floor(u[i].xyz + 0.5), 0.0, 255.0));
    words[i] = c.r | (c.g << 8) | (c.b << 16) | 0xFF000000u;
}
