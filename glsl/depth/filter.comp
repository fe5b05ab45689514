#version 460
// uint16 depth → metres (0 = invalid), then an edge-preserving bilateral filter in one pass:
// converting on the fly saves a full-resolution round trip through memory.
// CPU reference: compute/depth/depth_reference.cpp (convert + bilateral).
//
// Fast on lavapipe (docs/performance.md): a tap is dominated by its load, not its exp, so each invocation
// filters 8 neighbouring pixels of a row and reads each input row as three 16-byte chunks (24
// pixels) instead of one load per tap — 15 vector loads for 8 outputs instead of 200 scalar
// ones. The radius is a specialisation constant so every loop unrolls and the window stays in
// registers; pixels outside the image read as 0 (invalid) and so get weight 0 with no branch.
// Needs width % 8 == 0 (checked on the host) and RADIUS ≤ 8.
#include "common/depth_interface.h"

layout(local_size_x = 64, local_size_y = 1, local_size_z = 1) in;
layout(constant_id = 0) const int RADIUS = 2;
layout(std430, binding = 0) readonly buffer Raw { uvec4 raw_chunks[]; };  // 8 uint16 per chunk
layout(std430, binding = 1) writeonly buffer Out { vec4 filtered[]; };
layout(push_constant) uniform PushBlock { DepthFilterPush pc; };

float metres(uint raw) {
    float d = float(raw) * pc.depth_scale;
    return (raw == 0u || d < pc.depth_min || d > pc.depth_max) ? 0.0 : d;
}

// Pixels 2k and 2k+1 of a chunk live in its word k (little-endian halves).
float chunk_pixel(uvec4 chunk, int i) {
    uint word = chunk[i >> 1];
    return metres((i & 1) == 0 ? (word & 0xFFFFu) : (word >> 16));
}

void main() {
    const uint chunks_per_row = pc.width / 8u;
    const uint id = gl_GlobalInvocationID.x;
    if (id >= chunks_per_row * pc.height) return;
    const uint c = id % chunks_per_row;
    const int y = int(id / chunks_per_row);

    float centre[8];
    float sum[8];
    float weights[8];
    uvec4 own = raw_chunks[uint(y) * chunks_per_row + c];
    for (int j = 0; j < 8; ++j) {
        centre[j] = chunk_pixel(own, j);
        sum[j] = 0.0;
        weights[j] = 0.0;
    }

    for (int dy = -RADIUS; dy <= RADIUS; ++dy) {
        int yy = y + dy;
        bool row_inside = yy >= 0 && yy < int(pc.height);
        uint row = uint(clamp(yy, 0, int(pc.height) - 1)) * chunks_per_row;
        uvec4 left = raw_chunks[row + max(c, 1u) - 1u];
        uvec4 middle = raw_chunks[row + c];
        uvec4 right = raw_chunks[row + min(c + 1u, chunks_per_row - 1u)];
        left = (row_inside && c > 0u) ? left : uvec4(0u);
        middle = row_inside ? middle : uvec4(0u);
        right = (row_inside && c + 1u < chunks_per_row) ? right : uvec4(0u);
        // Window columns −8…15 relative to the chunk's first pixel.
        float window[24];
        for (int i = 0; i < 8; ++i) {
            window[i] = chunk_pixel(left, i);
            window[8 + i] = chunk_pixel(middle, i);
            window[16 + i] = chunk_pixel(right, i);
        }
        for (int j = 0; j < 8; ++j) {
            for (int dx = -RADIUS; dx <= RADIUS; ++dx) {
                float d = window[8 + j + dx];
                float diff = d - centre[j];
                float w = exp(-float(dx * dx + dy * dy) * pc.inv_two_sigma_space_sq -
                              diff * diff * pc.inv_two_sigma_depth_sq);
                w = (d > 0.0 && abs(diff) <= pc.max_depth_difference) ? w : 0.0;
                sum[j] += w * d;
                weights[j] += w;
            }
        }
    }
    float result[8];
    for (int j = 0; j < 8; ++j) result[j] = centre[j] > 0.0 ? sum[j] / weights[j] : 0.0;
    uint out_index = (uint(y) * pc.width) / 4u + 2u * c;
    filtered[out_index] = vec4(result[0], result[1], result[2], result[3]);
    filtered[out_index + 1u] = vec4(result[4], result[5], result[6], result[7]);
}
