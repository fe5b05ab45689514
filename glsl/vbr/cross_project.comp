#version 460
// Cross-projection (paper §5.2): per output pixel the deformed proxy covers, the same surface point
// in each part's retrieved keyframe, as a displacement from the output pixel to the keyframe pixel,
// with the part's feathering mask there. Writes HEADON_VBR_PARTS layers of
//   field[p](x, y) = (d.x, d.y, mask_p, 1)   where covered (and in front of the keyframe's camera)
//                    (0, 0, 0, 0)             elsewhere: the field extension fills it
// The surface point is the rest-proxy point under the output pixel (triangle id and barycentrics
// of the raster pass over the deformed proxy); in keyframe k it lies at
// Σ_j s_j · keyframe_from_rest[3p + j] · x_rest (s = its skin weights): the calibration frames hold
// the rest expression, so no morph displacement enters the source side.
// CPU reference: vbr::reference::cross_project (compute/vbr/vbr_reference.h).
//
// Fast on lavapipe: one invocation per pixel, the 9 poses are uniform (scalar) loads; a covered
// pixel makes 3 index + 3 × 3 vertex loads.
#include "common/raster_interface.h"
#include "common/vbr_interface.h"

layout(local_size_x = HEADON_VBR_GROUP, local_size_y = HEADON_VBR_GROUP, local_size_z = 1) in;
layout(r32ui, binding = 0) readonly uniform uimage2D triangle_ids;
layout(rg32f, binding = 1) readonly uniform image2D barycentrics;  // weights of corners b and c
layout(std430, binding = 2) readonly buffer Triangles { uvec4 triangles[]; };
layout(std430, binding = 3) readonly buffer Rest { vec4 rest[]; };        // proxy space, metres
layout(std430, binding = 4) readonly buffer Weights { vec4 weights[]; };  // torso, neck, head, (unused)
layout(std430, binding = 5) readonly buffer Masks { vec4 masks[]; };      // body, neck, head, (unused)
layout(std430, binding = 6) readonly buffer Poses { VbrKeyframePoses poses; };
layout(std430, binding = 7) writeonly buffer Field { vec4 field[]; };     // layer-major, row-major
layout(push_constant) uniform PushBlock { VbrImagePush pc; };

vec4 layer(uint p, vec3 x, vec3 s, float mask, vec2 pixel) {
    const uint o = 3u * p;
    const vec3 q = s.x * (poses.keyframe_from_rest[o] * vec4(x, 1.0)).xyz +
                   s.y * (poses.keyframe_from_rest[o + 1u] * vec4(x, 1.0)).xyz +
                   s.z * (poses.keyframe_from_rest[o + 2u] * vec4(x, 1.0)).xyz;
    if (q.z <= 0.0) return vec4(0.0);
    const vec2 source = poses.intrinsics.xy * q.xy / q.z + poses.intrinsics.zw;
    return vec4(source - pixel, mask, 1.0);
}

void main() {
    const uvec2 xy = gl_GlobalInvocationID.xy;
    if (xy.x >= pc.width || xy.y >= pc.height) return;
    const uint pixel = xy.y * pc.width + xy.x;
    const uint plane = pc.width * pc.height;
    const uint id = imageLoad(triangle_ids, ivec2(xy)).r;
    if (id == HEADON_RASTER_EMPTY_TRIANGLE) {
        for (uint p = 0u; p < HEADON_VBR_PARTS; ++p) field[p * plane + pixel] = vec4(0.0);
        return;
    }
    const uvec4 t = triangles[id];
    const vec2 b = imageLoad(barycentrics, ivec2(xy)).xy;
    const float a = 1.0 - b.x - b.y;
    const vec3 x = a * rest[t.x].xyz + b.x * rest[t.y].xyz + b.y * rest[t.z].xyz;
    const vec3 s = a * weights[t.x].xyz + b.x * weights[t.y].xyz + b.y * weights[t.z].xyz;
    const vec3 m = a * masks[t.x].xyz + b.x * masks[t.y].xyz + b.y * masks[t.z].xyz;
    const vec2 centre = vec2(xy) + 0.5;
    field[pixel] = layer(0u, x, s, m.x, centre);
    field[plane + pixel] = layer(1u, x, s, m.y, centre);
    field[2u * plane + pixel] = layer(2u, x, s, m.z, centre);
}
