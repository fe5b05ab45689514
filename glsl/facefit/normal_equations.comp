#version 460
// Partial Gram matrices G_s = Σ_{rows of chunk s} rowᵀ·row of the augmented Jacobian rows [J | r]
// (JᵀJ, Jᵀr and rᵀr at once). The 168 columns form 42 blocks of 4; invocation (b, s) sums the 4×4
// block b of the upper triangle (blocks (i, j), i ≤ j, in row order) over the rows of chunk s and
// writes it to partials[(s · HEADON_FIT_UPPER_BLOCKS + b) · 4 + k] (vec4 k = block row k). The
// solve pass adds the chunks up. CPU reference: facefit::reference::normal_equations.
//
// Splitting the rows into chunks gives a GPU enough invocations and keeps each chunk's rows in
// the cache while the blocks that read them run; the upper triangle halves the work.
#include "common/facefit_interface.h"
#include "facefit/upper_blocks.glsl"

layout(local_size_x = HEADON_FIT_WORKGROUP, local_size_y = 1, local_size_z = 1) in;

layout(std430, binding = 0) readonly buffer Rows { vec4 rows[]; };
layout(std430, binding = 1) writeonly buffer Partials { vec4 partials[]; };
layout(push_constant) uniform PushBlock { NormalEquationsPush pc; };

void main() {
    const uint b = min(gl_GlobalInvocationID.x, HEADON_FIT_UPPER_BLOCKS - 1u);
    const uint s = gl_WorkGroupID.y;
    const uvec2 block = upper_block(b);
    const uint i = block.x, j = block.y;
    const uint begin = s * pc.rows_per_chunk;
    const uint end = min(begin + pc.rows_per_chunk, pc.row_count);
    vec4 g0 = vec4(0.0), g1 = vec4(0.0), g2 = vec4(0.0), g3 = vec4(0.0);
    for (uint r = begin; r < end; ++r) {
        const vec4 a = rows[r * HEADON_FIT_ROW_VEC4S + i];
        const vec4 c = rows[r * HEADON_FIT_ROW_VEC4S + j];
        g0 += a.x * c;
        g1 += a.y * c;
        g2 += a.z * c;
        g3 += a.w * c;
    }
    if (gl_GlobalInvocationID.x >= HEADON_FIT_UPPER_BLOCKS) return;
    const uint base = (s * HEADON_FIT_UPPER_BLOCKS + b) * 4u;
    partials[base] = g0;
    partials[base + 1u] = g1;
    partials[base + 2u] = g2;
    partials[base + 3u] = g3;
}
