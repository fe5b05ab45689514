#version 460
// The blendshape transfer's correspondences: every proxy vertex finds its nearest vertex of the
// posed model surface in the 27 grid cells around it, then the closest point on that vertex's
// triangles (barycentric, so the carried deltas vary smoothly across the model's triangles rather
// than jumping from vertex to vertex). The match is kept when it lies within max_distance_m and the
// proxy's normal agrees with the triangle's; the model's region masks are interpolated at every
// point found (within the search radius of a model vertex).
// CPU reference: transfer::reference::correspondences (compute/transfer/transfer_reference.h).
#include "common/transfer_interface.h"

layout(local_size_x = HEADON_TRANSFER_WORKGROUP, local_size_y = 1, local_size_z = 1) in;

layout(std430, binding = 0) readonly buffer Grid { ProxyGridInfo grid; };
layout(std430, binding = 1) readonly buffer CellStart { uint cell_start[]; };
layout(std430, binding = 2) readonly buffer CellPoints { uint cell_points[]; };       // search point indices
layout(std430, binding = 3) readonly buffer Points { vec4 points[]; };               // search points, proxy space
layout(std430, binding = 4) readonly buffer FanRanges { uvec2 fan_ranges[]; };       // per point: (first, count)
layout(std430, binding = 5) readonly buffer FanTriangles { uint fan_triangles[]; };  // ascending per point
layout(std430, binding = 6) readonly buffer Positions { vec4 positions[]; };         // render vertices, proxy space
layout(std430, binding = 7) readonly buffer Triangles { uvec4 triangles[]; };        // a, b, c, flags
layout(std430, binding = 8) readonly buffer VertexMasks { vec4 vertex_masks[]; };    // per render vertex
layout(std430, binding = 9) readonly buffer ProxyPoints { vec4 proxy_points[]; };
layout(std430, binding = 10) readonly buffer ProxyNormals { vec4 proxy_normals[]; };  // unit xyz
layout(std430, binding = 11) writeonly buffer Correspondences { TransferCorrespondence correspondences[]; };
layout(std430, binding = 12) writeonly buffer Masks { vec4 masks[]; };
layout(push_constant) uniform PushBlock { TransferCorrespondencePush pc; };

// Barycentric weights of the point of triangle (a, b, c) closest to p, by the Voronoi regions of
// its corners and edges (Ericson, Real-Time Collision Detection, §5.1.5). A degenerate triangle
// answers its first corner.
vec3 closest_barycentric(vec3 p, vec3 a, vec3 b, vec3 c) {
    const vec3 ab = b - a, ac = c - a, ap = p - a;
    const float d1 = dot(ab, ap), d2 = dot(ac, ap);
    if (d1 <= 0.0 && d2 <= 0.0) return vec3(1, 0, 0);
    const vec3 bp = p - b;
    const float d3 = dot(ab, bp), d4 = dot(ac, bp);
    if (d3 >= 0.0 && d4 <= d3) return vec3(0, 1, 0);
    const float vc = d1 * d4 - d3 * d2;
    if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) {
        const float v = d1 / (d1 - d3);
        return vec3(1.0 - v, v, 0);
    }
    const vec3 cp = p - c;
    const float d5 = dot(ab, cp), d6 = dot(ac, cp);
    if (d6 >= 0.0 && d5 <= d6) return vec3(0, 0, 1);
    const float vb = d5 * d2 - d1 * d6;
    if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) {
        const float w = d2 / (d2 - d6);
        return vec3(1.0 - w, 0, w);
    }
    const float va = d3 * d6 - d5 * d4;
    if (va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0) {
        const float w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
        return vec3(0, 1.0 - w, w);
    }
    const float sum = va + vb + vc;
    if (!(sum > 0.0)) return vec3(1, 0, 0);
    const float v = vb / sum, w = vc / sum;
    return vec3(1.0 - v - w, v, w);
}

void main() {
    const uint id = gl_GlobalInvocationID.x;
    if (id >= pc.proxy_count) return;
    const vec3 p = proxy_points[id].xyz;

    // The nearest search point within one cell (the cell size is the search radius).
    const float h = grid.origin.w;
    const ivec3 size = ivec3(grid.size_x, grid.size_y, grid.size_z);
    const ivec3 cell = ivec3(floor((p - grid.origin.xyz) / h));
    float best = h * h;
    uint nearest = 0xffffffffu;
    for (int dz = -1; dz <= 1; ++dz)
        for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx) {
                const ivec3 c = cell + ivec3(dx, dy, dz);
                if (any(lessThan(c, ivec3(0))) || any(greaterThanEqual(c, size))) continue;
                const uint flat_cell = uint((c.z * size.y + c.y) * size.x + c.x);
                const uint end = cell_start[flat_cell + 1u];
                for (uint k = cell_start[flat_cell]; k < end; ++k) {
                    const uint q = cell_points[k];
                    const vec3 d = points[q].xyz - p;
                    const float d2 = dot(d, d);
                    // Ties go to the lower index, as in the reference.
                    if (d2 < best || (d2 == best && q < nearest)) {
                        best = d2;
                        nearest = q;
                    }
                }
            }

    TransferCorrespondence result;
    result.barycentric = vec4(0.0);
    result.triangle = 0xffffffffu;
    result.status = 0u;
    result.pad0 = 0u;
    result.pad1 = 0u;
    vec4 mask = vec4(0.0);
    if (nearest != 0xffffffffu) {
        // The closest point on the nearest vertex's triangles; ties (HEADON_TRANSFER_TIE_M) go to
        // the earlier triangle.
        const uvec2 fan = fan_ranges[nearest];
        float best_point = 1e30;
        for (uint k = fan.x; k < fan.x + fan.y; ++k) {
            const uint t = fan_triangles[k];
            const uvec4 tri = triangles[t];
            const vec3 a = positions[tri.x].xyz, b = positions[tri.y].xyz, c = positions[tri.z].xyz;
            const vec3 w = closest_barycentric(p, a, b, c);
            const vec3 d = w.x * a + w.y * b + w.z * c - p;
            const float distance = length(d);
            if (distance < best_point - HEADON_TRANSFER_TIE_M) {
                best_point = distance;
                result.triangle = t;
                result.barycentric = vec4(w, distance);
            }
        }
        if (result.triangle != 0xffffffffu) {
            result.status = HEADON_TRANSFER_FOUND;
            const uvec4 tri = triangles[result.triangle];
            const vec3 a = positions[tri.x].xyz, b = positions[tri.y].xyz, c = positions[tri.z].xyz;
            const vec3 n = normalize(cross(b - a, c - a));
            if (result.barycentric.w <= pc.max_distance_m && dot(n, proxy_normals[id].xyz) >= pc.min_normal_cos) {
                result.status |= HEADON_TRANSFER_KEPT;
                if ((tri.w & HEADON_TRANSFER_TRIANGLE_IN_REGION) != 0u) result.status |= HEADON_TRANSFER_REGION;
            }
            // The masks wherever a model point was found: the eyes and the mouth are where the proxy
            // departs most from the model (the sockets, the lashes, the lip crease fused over).
            const vec3 w = result.barycentric.xyz;
            mask = w.x * vertex_masks[tri.x] + w.y * vertex_masks[tri.y] + w.z * vertex_masks[tri.z];
        }
    }
    correspondences[id] = result;
    masks[id] = mask;
}
