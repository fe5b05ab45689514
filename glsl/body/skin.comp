#version 460
// Linear blend skinning of the proxy after its morph displacement (the rig's deformation):
//   p = rest + offset[slot],   p' = Σ_j w_j G_j p,   n' = normalize(Σ_j w_j R(G_j) n)
// with G_torso = root · L_torso, G_neck = G_torso · L_neck, G_head = G_neck · L_head and
// L_j = T(c_j) · R(rotation_j) · T(−c_j) about joint j's rest position c_j.
// CPU reference: body::reference::deform (compute/body/deform_reference.h).
//
// Fast on lavapipe: the pose is the same for every lane (scalar loads; the chain is arithmetic on
// uniform values), and each vertex makes four 16-byte loads: rest position, rest normal, weights
// with the morph slot in w (its bits), and the displacement.
#include "common/body_interface.h"
#include "common/so3.glsl"

layout(local_size_x = HEADON_BODY_WORKGROUP, local_size_y = 1, local_size_z = 1) in;
layout(std430, binding = 0) readonly buffer Rest { vec4 rest[]; };        // xyz metres, proxy space
layout(std430, binding = 1) readonly buffer RestNormals { vec4 rest_normals[]; };
layout(std430, binding = 2) readonly buffer Weights { vec4 weights[]; };  // torso, neck, head, slot bits
layout(std430, binding = 3) readonly buffer Offsets { vec4 offsets[]; };  // morph.comp's
layout(std430, binding = 4) readonly buffer Pose { BodyPose pose; };
layout(std430, binding = 5) writeonly buffer Positions { vec4 positions[]; };
layout(std430, binding = 6) writeonly buffer Normals { vec4 normals[]; };
layout(push_constant) uniform PushBlock { BodySkinPush pc; };

mat4 about(vec3 rotation, vec3 centre) {
    const mat3 r = rodrigues(rotation);
    return mat4(vec4(r[0], 0.0), vec4(r[1], 0.0), vec4(r[2], 0.0), vec4(centre - r * centre, 1.0));
}

void main() {
    const uint id = gl_GlobalInvocationID.x;
    const uint v = min(id, pc.vertex_count - 1u);
    const mat4 g0 = pose.root * about(pose.rotations[0].xyz, pose.joints[0].xyz);
    const mat4 g1 = g0 * about(pose.rotations[1].xyz, pose.joints[1].xyz);
    const mat4 g2 = g1 * about(pose.rotations[2].xyz, pose.joints[2].xyz);
    const vec4 w = weights[v];
    const vec4 p = vec4(rest[v].xyz + offsets[floatBitsToUint(w.w)].xyz, 1.0);
    const vec3 moved = w.x * (g0 * p).xyz + w.y * (g1 * p).xyz + w.z * (g2 * p).xyz;
    const mat3 blended = w.x * mat3(g0) + w.y * mat3(g1) + w.z * mat3(g2);
    const vec3 n = blended * rest_normals[v].xyz;
    const float len = length(n);
    if (id < pc.vertex_count) {
        positions[id] = vec4(moved, 1.0);
        normals[id] = vec4(len > 0.0 ? n / len : vec3(0.0), 0.0);
    }
}
