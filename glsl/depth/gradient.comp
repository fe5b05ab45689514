#version 460
// Intensity and its Sobel gradient / 8 (clamped borders) of a pixel and of its right neighbour as
// one photometric record (common/photometric_record.h): the hybrid ICP's bilinear sample then
// gathers two records (rows y0, y0 + 1) instead of 4 intensities and 4 gradients. The last
// column's record has no right neighbour and repeats its pixel; ICP never reads that half.
// CPU reference: intensity_gradient.
//
// Fast on lavapipe (docs/performance.md, as depth/filter.comp): each invocation does 8 neighbouring pixels
// of a row and reads each of its three input rows as four 16-byte chunks (12 loads for 8 pixels
// instead of 64), with no branch. Needs width % 8 == 0 (checked on the host).
#include "common/depth_interface.h"
#include "common/photometric_record.h"

layout(local_size_x = 64, local_size_y = 1, local_size_z = 1) in;
layout(std430, binding = 0) readonly buffer In { vec4 intensity[]; };  // 4 pixels per element
layout(std430, binding = 1) writeonly buffer Out { uvec4 records[]; };
layout(push_constant) uniform PushBlock { ImagePush pc; };

void main() {
    const uint chunks = pc.in_width / 8u;
    const uint id = gl_GlobalInvocationID.x;
    if (id >= chunks * pc.in_height) return;
    const uint c = id % chunks;
    const uint y = id / chunks;
    const bool has_left = c > 0u, has_right = c + 1u < chunks;

    // Window columns −1…9 relative to the chunk's first pixel, rows y−1, y, y+1, clamped.
    float w[3][11];
    for (int r = 0; r < 3; ++r) {
        uint row = uint(clamp(int(y) + r - 1, 0, int(pc.in_height) - 1)) * (pc.in_width / 4u) + 2u * c;
        vec4 left = intensity[row - uint(has_left)];
        vec4 m0 = intensity[row], m1 = intensity[row + 1u];
        vec4 right = intensity[row + 1u + uint(has_right)];
        w[r][0] = mix(m0.x, left.w, has_left);  // mix() with a bool selects without a branch
        for (int i = 0; i < 4; ++i) {
            w[r][1 + i] = m0[i];
            w[r][5 + i] = m1[i];
        }
        w[r][9] = mix(m1.w, right.x, has_right);
        w[r][10] = mix(m1.w, right.y, has_right);
    }
    // Pixels 0…8 of the run (8 is the next run's first, the right neighbour of 7).
    vec2 gradient[9];
    for (int j = 0; j < 9; ++j) {
        float tl = w[0][j], t = w[0][j + 1], tr = w[0][j + 2];
        float l = w[1][j], r = w[1][j + 2];
        float bl = w[2][j], b = w[2][j + 1], br = w[2][j + 2];
        float gx = ((tr + 2.0 * r + br) - (tl + 2.0 * l + bl)) / 8.0;
        float gy = ((bl + 2.0 * b + br) - (tl + 2.0 * t + tr)) / 8.0;
        gradient[j] = vec2(gx, gy);
    }
    // At the right border pixel 8 lies outside: repeat pixel 7 (w[1][9] already does).
    gradient[8] = mix(gradient[7], gradient[8], bvec2(has_right));
    const uint out_index = y * pc.in_width + 8u * c;
    for (int j = 0; j < 8; ++j)
        records[out_index + uint(j)] = pack_photometric(w[1][j + 1], w[1][j + 2], gradient[j], gradient[j + 1]);
}
