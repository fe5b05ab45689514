// The body of facefit/gram_sum.comp and facetrack/gram_sum.comp, for rows of ROW_VEC4S vec4s
// (the includer defines it; see facefit/gram_sum.comp's header).
#include "common/facefit_interface.h"
#include "facefit/upper_blocks.glsl"

layout(local_size_x = HEADON_FIT_WORKGROUP, local_size_y = 1, local_size_z = 1) in;

layout(std430, binding = 0) readonly buffer Partials { float partials[]; };
layout(std430, binding = 1) writeonly buffer Gram { float gram[]; };
layout(push_constant) uniform PushBlock { NormalEquationsPush pc; };

void main() {
    const uint id = gl_GlobalInvocationID.x;
    if (id >= UPPER_BLOCKS * 16u) return;
    const uint b = id / 16u, k = (id / 4u) % 4u, m = id % 4u;
    const uvec2 block = upper_block(b);
    const uint i = block.x, j = block.y;
    const uint chunks = (pc.row_count + pc.rows_per_chunk - 1u) / pc.rows_per_chunk;
    float sum = 0.0;
    for (uint s = 0u; s < max(chunks, 1u); ++s) sum += partials[(s * UPPER_BLOCKS + b) * 16u + id % 16u];
    const uint r = 4u * i + k, c = 4u * j + m;
    gram[r * (4u * ROW_VEC4S) + c] = sum;
    gram[c * (4u * ROW_VEC4S) + r] = sum;
}
