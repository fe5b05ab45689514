#version 460
// The RGB-only mode's dense photometric term (paper §6.1's E_col): per photometric vertex and colour
// channel, the model's colour — per-vertex albedo under the frame's 2nd-order SH lighting, shaded
// once a frame on the CPU at the frame's starting geometry (photometric_model.h) — against the
// input colour bilinearly sampled where the candidate pose projects the vertex, r = C − I(π(p)).
// Its Jacobian with respect to the vertex position, n = ∂r/∂p = −∇I · ∂π/∂p (the shading's change
// with the normal over the iterations ignored), makes it a scalar point-to-plane constraint in the
// face fit's FitConstraint: normal n/|n| with weight W|n|², target p − (r/|n|²) n, so that the face
// fit's Jacobian rows carry √W (r + n·δp) and the energy is W r². Robust: Cauchy on r. Vertices the
// CPU found facing away or outside the frame carry visibility 0. CPU reference:
// facetrack::reference::photometric_constraints.
#include "common/facefit_interface.h"
#include "common/facetrack_interface.h"

layout(local_size_x = HEADON_FIT_WORKGROUP, local_size_y = 1, local_size_z = 1) in;

layout(std430, binding = 0) readonly buffer State { FaceFitState state; };
layout(std430, binding = 1) readonly buffer Positions { vec4 positions[]; };          // model space
layout(std430, binding = 2) readonly buffer ConstraintVertices { uint vertices[]; };  // render vertex per constraint
layout(std430, binding = 3) readonly buffer Appearance { vec4 appearance[]; };        // model colour rgb, visibility
layout(std430, binding = 4) readonly buffer Frame { vec4 frame[]; };                  // 3 per pixel: I, ∂I/∂x, ∂I/∂y
layout(std430, binding = 5) buffer Constraints { FitConstraint constraints[]; };
layout(push_constant) uniform PushBlock { TrackPhotometricPush pc; };

void main() {
    const uint id = gl_GlobalInvocationID.x;
    if (id >= pc.vertex_count) return;
    const uint v = vertices[pc.first_vertex + 3u * id];
    const vec3 p = (state.candidate_pose * vec4(positions[v].xyz, 1.0)).xyz;
    const vec4 a = appearance[id];
    const uint out_base = pc.first_constraint + 3u * id;
    FitConstraint none;
    none.target = vec4(0.0);
    none.normal = vec4(0.0);
    constraints[out_base] = none;
    constraints[out_base + 1u] = none;
    constraints[out_base + 2u] = none;
    if (!(a.w > 0.0) || p.z < 0.05) return;
    const vec2 pixel = p.xy / p.z * pc.intrinsics.xy + pc.intrinsics.zw;
    // Texel centres at +0.5: the bilinear cell's corner texel and the fractions.
    const vec2 xy = pixel - 0.5;
    const vec2 corner = floor(xy);
    if (corner.x < 0.0 || corner.y < 0.0 || corner.x + 1.0 >= float(pc.width) || corner.y + 1.0 >= float(pc.height)) return;
    const vec2 t = xy - corner;
    const uint i00 = (uint(corner.y) * pc.width + uint(corner.x)) * 3u;
    const uint i01 = i00 + 3u * pc.width;
    const float w00 = (1.0 - t.x) * (1.0 - t.y), w10 = t.x * (1.0 - t.y), w01 = (1.0 - t.x) * t.y, w11 = t.x * t.y;
    const vec3 colour = (w00 * frame[i00] + w10 * frame[i00 + 3u] + w01 * frame[i01] + w11 * frame[i01 + 3u]).rgb;
    const vec3 gx = (w00 * frame[i00 + 1u] + w10 * frame[i00 + 4u] + w01 * frame[i01 + 1u] + w11 * frame[i01 + 4u]).rgb;
    const vec3 gy = (w00 * frame[i00 + 2u] + w10 * frame[i00 + 5u] + w01 * frame[i01 + 2u] + w11 * frame[i01 + 5u]).rgb;
    // ∂π/∂p rows.
    const float iz = 1.0 / p.z;
    const vec3 du = vec3(pc.intrinsics.x * iz, 0.0, -pc.intrinsics.x * p.x * iz * iz);
    const vec3 dv = vec3(0.0, pc.intrinsics.y * iz, -pc.intrinsics.y * p.y * iz * iz);
    for (uint c = 0u; c < 3u; ++c) {
        const float r = a[c] - colour[c];
        const vec3 n = -(gx[c] * du + gy[c] * dv);
        const float nn = dot(n, n);
        if (nn < pc.min_gradient * pc.min_gradient) continue;
        const float robust = pc.robust_scale > 0.0 ? 1.0 / (1.0 + r * r / (pc.robust_scale * pc.robust_scale)) : 1.0;
        const float w = a.w * pc.weight * robust;
        FitConstraint k;
        k.target = vec4(p - (r / nn) * n, 0.0);
        k.normal = vec4(n * inversesqrt(nn), w * nn);
        constraints[out_base + c] = k;
    }
}
