#version 460
// Correspondences of the face fit: every dense constraint's model vertex, posed by the candidate
// pose, finds its closest proxy vertex in the 27 grid cells around it; the match is pruned when it
// lies farther than max_distance_m or when the proxy's normal turns away from the model's, and
// weighted down with its distance (robust_scale_m). The
// landmark constraints that follow copy their lifted targets. CPU reference:
// facefit::reference::closest_points (compute/facefit/facefit_reference.h).
//
// The cell size is at least max_distance_m (ProxyGrid::build), so the 27 cells hold every vertex
// within reach: the result is the exact nearest vertex, not an approximation of it.
#include "common/facefit_interface.h"

layout(local_size_x = HEADON_FIT_WORKGROUP, local_size_y = 1, local_size_z = 1) in;

layout(std430, binding = 0) readonly buffer State { FaceFitState state; };
layout(std430, binding = 1) readonly buffer Positions { vec4 positions[]; };        // model space
layout(std430, binding = 2) readonly buffer Normals { vec4 normals[]; };            // model space
layout(std430, binding = 3) readonly buffer ConstraintVertices { uint vertices[]; };  // render vertex per constraint
layout(std430, binding = 4) readonly buffer Grid { ProxyGridInfo grid; };
layout(std430, binding = 5) readonly buffer CellStart { uint cell_start[]; };
layout(std430, binding = 6) readonly buffer CellVertices { uint cell_vertices[]; };
layout(std430, binding = 7) readonly buffer ProxyPoints { vec4 proxy_points[]; };   // xyz, w unused
layout(std430, binding = 8) readonly buffer ProxyNormals { vec4 proxy_normals[]; }; // unit xyz
layout(std430, binding = 9) readonly buffer Landmarks { FitConstraint landmarks[]; };
layout(std430, binding = 10) writeonly buffer Constraints { FitConstraint constraints[]; };
layout(push_constant) uniform PushBlock { ClosestPointPush pc; };

void main() {
    const uint id = gl_GlobalInvocationID.x;
    if (id >= pc.dense_count + pc.landmark_count) return;
    if (id >= pc.dense_count) {
        constraints[id] = landmarks[id - pc.dense_count];
        return;
    }
    const mat4 pose = state.candidate_pose;
    const uint v = vertices[id];
    const vec3 p = (pose * vec4(positions[v].xyz, 1.0)).xyz;
    const vec3 n = normalize(mat3(pose) * normals[v].xyz);

    const float h = grid.origin.w;
    const ivec3 size = ivec3(grid.size_x, grid.size_y, grid.size_z);
    const ivec3 cell = ivec3(floor((p - grid.origin.xyz) / h));
    float best = pc.max_distance_m * pc.max_distance_m;
    uint best_vertex = 0xffffffffu;
    for (int dz = -1; dz <= 1; ++dz)
        for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx) {
                const ivec3 c = cell + ivec3(dx, dy, dz);
                if (any(lessThan(c, ivec3(0))) || any(greaterThanEqual(c, size))) continue;
                const uint flat_cell = uint((c.z * size.y + c.y) * size.x + c.x);
                const uint end = cell_start[flat_cell + 1u];
                for (uint k = cell_start[flat_cell]; k < end; ++k) {
                    const uint q = cell_vertices[k];
                    const vec3 d = proxy_points[q].xyz - p;
                    const float d2 = dot(d, d);
                    // Ties go to the lower index, as in the reference.
                    if (d2 < best || (d2 == best && q < best_vertex)) {
                        best = d2;
                        best_vertex = q;
                    }
                }
            }
    FitConstraint c;
    c.target = vec4(p, 0.0);
    c.normal = vec4(n, 0.0);
    if (best_vertex != 0xffffffffu) {
        const vec3 nq = proxy_normals[best_vertex].xyz;
        if (dot(nq, n) >= pc.min_normal_cos) {
            // A Cauchy weight: matches farther off (hair, clothing, the proxy's holes) count less.
            const float robust = pc.robust_scale_m > 0.0 ? 1.0 / (1.0 + best / (pc.robust_scale_m * pc.robust_scale_m)) : 1.0;
            c.target = vec4(proxy_points[best_vertex].xyz, pc.point_weight * robust);
            c.normal = vec4(nq, pc.plane_weight * robust);
        }
    }
    constraints[id] = c;
}
