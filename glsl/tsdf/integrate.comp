#version 460
// tsdf.integrate: every voxel of every block the frame touched is projected into the depth image
// (nearest pixel, pixel centres at +0.5); where the projective signed distance sdf = d − z is at
// least −μ, the voxel's tsdf = min(1, sdf/μ) joins its running average, the weight grows by one up
// to the cap, and (with colour) the colour is averaged with the same weights.
// CPU reference: tsdf_reference.cpp (integrate).
//
// A fixed number of workgroups sweeps the touched blocks with a stride (no indirect dispatch and
// no CPU round trip for the count), one block per workgroup at a time; each inner iteration is one
// voxel, so the loop has no inner branch but the update itself.
#include "common/tsdf_interface.h"

layout(local_size_x = 64) in;
layout(constant_id = 0) const bool WITH_COLOR = false;
layout(std430, binding = 0) readonly buffer Counters { TsdfCounters counters; };
layout(std430, binding = 1) readonly buffer Blocks { ivec4 blocks[]; };
layout(std430, binding = 2) readonly buffer Touched { uint touched[]; };
layout(std430, binding = 3) buffer Voxels { vec2 voxels[]; };
layout(std430, binding = 4) buffer Colours { uint colours[]; };
layout(std430, binding = 5) readonly buffer Depth { float depth[]; };
layout(std430, binding = 6) readonly buffer Rgba { uint rgba[]; };
layout(std430, binding = 7) readonly buffer Pose { mat4 reference_from_frame; };
layout(push_constant) uniform PushBlock { TsdfPush pc; };

void main() {
    mat4 world_from_frame = pc.pose * reference_from_frame;
    mat3 rt = transpose(mat3(world_from_frame));
    vec3 t = -(rt * world_from_frame[3].xyz);
    vec2 f = pc.intrinsics.xy, c = pc.intrinsics.zw, size = vec2(pc.width, pc.height);
    // One workgroup sweeps one touched block at a time, so the block and its coordinate are
    // workgroup-uniform: lavapipe loads them once instead of gathering them per lane.
    uint count = min(counters.touched, pc.max_blocks);
    for (uint n = gl_WorkGroupID.x; n < count; n += gl_NumWorkGroups.x) {
        uint block = touched[n];
        ivec3 origin = blocks[block].xyz * HEADON_TSDF_BLOCK;
        for (uint v = gl_LocalInvocationID.x; v < uint(HEADON_TSDF_BLOCK_VOXELS); v += gl_WorkGroupSize.x) {
            ivec3 voxel = origin + ivec3(v & 7u, (v >> 3) & 7u, v >> 6);
            vec3 p = rt * ((vec3(voxel) + 0.5) * pc.voxel_size) + t;
            vec2 uv = f * p.xy / p.z + c;
            bool inside = all(bvec3(p.z > 0.0, all(greaterThanEqual(uv, vec2(0.0))), all(lessThan(uv, size))));
            uvec2 q = uvec2(mix(vec2(0.0), uv, bvec2(inside)));
            uint pixel = q.y * pc.width + q.x;
            float d = depth[pixel];
            float sdf = d - p.z;
            bool update = all(bvec4(inside, d > 0.0, all(bvec2(d >= pc.depth_min, d <= pc.depth_max)),
                                    sdf >= -pc.truncation));
            if (update) {
                uint index = block * uint(HEADON_TSDF_BLOCK_VOXELS) + v;
                vec2 old = voxels[index];
                float tsdf = min(1.0, sdf / pc.truncation);
                float w = old.y;
                voxels[index] = vec2((old.x * w + tsdf) / (w + 1.0), min(w + 1.0, pc.max_weight));
                if (WITH_COLOR) {
                    vec4 before = unpackUnorm4x8(colours[index]);
                    vec4 sample_rgb = unpackUnorm4x8(rgba[pixel]);
                    colours[index] = packUnorm4x8(vec4((before.rgb * w + sample_rgb.rgb) / (w + 1.0), 1.0));
                }
            }
        }
    }
}
