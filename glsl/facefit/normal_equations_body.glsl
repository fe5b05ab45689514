// The body of facefit/normal_equations.comp and facetrack/normal_equations.comp, for rows of ROW_VEC4S vec4s
// (the includer defines it; see facefit/normal_equations.comp's header).
#include "common/facefit_interface.h"
#include "facefit/upper_blocks.glsl"

layout(local_size_x = HEADON_FIT_WORKGROUP, local_size_y = 1, local_size_z = 1) in;

layout(std430, binding = 0) readonly buffer Rows { vec4 rows[]; };
layout(std430, binding = 1) writeonly buffer Partials { vec4 partials[]; };
layout(push_constant) uniform PushBlock { NormalEquationsPush pc; };

void main() {
    const uint b = min(gl_GlobalInvocationID.x, UPPER_BLOCKS - 1u);
    const uint s = gl_WorkGroupID.y;
    const uvec2 block = upper_block(b);
    const uint i = block.x, j = block.y;
    const uint begin = s * pc.rows_per_chunk;
    const uint end = min(begin + pc.rows_per_chunk, pc.row_count);
    vec4 g0 = vec4(0.0), g1 = vec4(0.0), g2 = vec4(0.0), g3 = vec4(0.0);
    for (uint r = begin; r < end; ++r) {
        const vec4 a = rows[r * ROW_VEC4S + i];
        const vec4 c = rows[r * ROW_VEC4S + j];
        g0 += a.x * c;
        g1 += a.y * c;
        g2 += a.z * c;
        g3 += a.w * c;
    }
    if (gl_GlobalInvocationID.x >= UPPER_BLOCKS) return;
    const uint base = (s * UPPER_BLOCKS + b) * 4u;
    partials[base] = g0;
    partials[base + 1u] = g1;
    partials[base + 2u] = g2;
    partials[base + 3u] = g3;
}
