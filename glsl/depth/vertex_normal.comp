#version 460
// Surface record of one pyramid level: (depth, normal.xyz) where the pixel has a normal (central
// differences of back-projected neighbours), 0 elsewhere. ICP rebuilds the vertex from the depth
// (common/camera.glsl), so one vec4 per pixel carries what a vertex map and a normal map did.
// CPU reference: vertex_map, normal_map.
//
// Fast on lavapipe (docs/performance.md, as depth/filter.comp): each invocation does 8 neighbouring pixels
// of a row and reads its rows as 16-byte chunks — 8 loads for 8 pixels instead of 40 — with no
// branch: 2.7 → 1.5 ms at 640×480 (one vertex and one normal vec4 per pixel before: 2.9 ms).
// Needs width % 8 == 0 (checked on the host).
#include "common/camera.glsl"
#include "common/depth_interface.h"

layout(local_size_x = 64, local_size_y = 1, local_size_z = 1) in;
layout(std430, binding = 0) readonly buffer Depth { vec4 depth[]; };  // 4 pixels per element
layout(std430, binding = 1) writeonly buffer Surface { vec4 surface[]; };
layout(push_constant) uniform PushBlock { VertexNormalPush pc; };

vec3 vertex(int x, int y, float d) { return back_project(vec2(x, y), d, pc.intrinsics); }

void main() {
    const uint chunks = pc.width / 8u;
    const uint id = gl_GlobalInvocationID.x;
    if (id >= chunks * pc.height) return;
    const uint c = id % chunks;
    const int y = int(id / chunks);
    const int x0 = int(8u * c);
    const uint row4 = pc.width / 4u;

    // Row y at columns −1…8 relative to x0, rows y ∓ 1 at columns 0…7; reads outside the image
    // are clamped to it and never used, as only interior pixels get normals.
    float centre[10], above[8], below[8];
    {
        uint row = uint(y) * row4 + 2u * c;
        vec4 left = depth[row - uint(c > 0u)], m0 = depth[row], m1 = depth[row + 1u];
        vec4 right = depth[row + 1u + uint(c + 1u < chunks)];
        uint up = uint(max(y - 1, 0)) * row4 + 2u * c;
        uint down = uint(min(y + 1, int(pc.height) - 1)) * row4 + 2u * c;
        vec4 u0 = depth[up], u1 = depth[up + 1u], d0 = depth[down], d1 = depth[down + 1u];
        centre[0] = left.w;
        centre[9] = right.x;
        for (int i = 0; i < 4; ++i) {
            centre[1 + i] = m0[i];
            centre[5 + i] = m1[i];
            above[i] = u0[i];
            above[4 + i] = u1[i];
            below[i] = d0[i];
            below[4 + i] = d1[i];
        }
    }

    const uint out_index = uint(y) * pc.width + uint(x0);
    for (int j = 0; j < 8; ++j) {
        const int x = x0 + j;
        float d = centre[j + 1];
        float dl = centre[j], dr = centre[j + 2], du = above[j], dd = below[j];
        // all() of vectors rather than && chains, which compile to branches.
        vec4 neighbours = vec4(dl, dr, du, dd);
        bool interior = all(bvec4(x > 0, y > 0, x + 1 < int(pc.width), y + 1 < int(pc.height)));
        bool valid = all(bvec4(interior, d > 0.0, all(greaterThan(neighbours, vec4(0.0))),
                               all(lessThanEqual(abs(neighbours - d), vec4(pc.normal_max_jump)))));
        vec3 along_y = vertex(x, y + 1, dd) - vertex(x, y - 1, du);
        vec3 along_x = vertex(x + 1, y, dr) - vertex(x - 1, y, dl);
        vec3 n = cross(along_y, along_x);
        float len = length(n);
        n /= len;
        n = mix(n, -n, bvec3(dot(n, vertex(x, y, d)) > 0.0));  // normals face the camera
        surface[out_index + uint(j)] = mix(vec4(0.0), vec4(d, n), bvec4(all(bvec2(valid, len > 0.0))));
    }
}
