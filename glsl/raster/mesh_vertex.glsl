// The vertex stage of the mesh raster pass, shared by mesh_vs.vert (headlight grey) and
// textured_vs.vert (HEADON_RASTER_TEXTURED: albedo texture and SH lighting).
//
// One vertex per triangle corner (non-indexed draw of 3 · triangle_count vertices): geometry comes
// from storage buffers through gl_VertexIndex, so any mesh layout draws without vertex input state.
// Each corner reads all three positions so the flat face normal needs no second pass.
//
// Projection: pixel u = fx X/Z + cx (pixel centres at +0.5, as Vulkan samples at i + 0.5), and
// x_ndc = 2u/W − 1; Vulkan's NDC y points down like OpenCV's, so no flip. Clip coordinates are
// those times w = Z. Depth is reversed and infinite: z_ndc = near/Z (1 at the near plane, → 0 far),
// tested with GREATER against a clear of 0. That keeps D32's precision where the depth is.
#include "common/raster_interface.h"

layout(std430, binding = 0) readonly buffer Positions { vec4 positions[]; };  // xyz model metres
layout(std430, binding = 1) readonly buffer Triangles { uvec4 triangles[]; };  // a, b, c, unused
layout(std430, binding = 2) readonly buffer Normals { vec4 normals[]; };        // xyz model, if smooth_normals
#ifdef HEADON_RASTER_TEXTURED
layout(std430, binding = 3) readonly buffer Uvs { vec2 uvs[]; };                // per vertex, origin top left
#endif
layout(push_constant) uniform PushBlock { MeshRasterPush pc; };

layout(location = 0) out vec3 camera_point;
layout(location = 1) out vec2 barycentric;  // weights of corners b and c (a = 1 − x − y)
layout(location = 2) flat out uint triangle_id;
layout(location = 3) flat out vec3 face_normal;
layout(location = 4) out vec3 vertex_normal;  // camera space, interpolated (smooth_normals only)
#ifdef HEADON_RASTER_TEXTURED
layout(location = 5) out vec2 uv;
#endif

vec3 to_camera(uint v) { return (pc.camera_from_model * vec4(positions[v].xyz, 1.0)).xyz; }

void main() {
    const uint t = uint(gl_VertexIndex) / 3u;
    const uint corner = uint(gl_VertexIndex) - 3u * t;
    const uvec4 tri = triangles[t];
    const vec3 a = to_camera(tri.x), b = to_camera(tri.y), c = to_camera(tri.z);
    const vec3 p = corner == 0u ? a : (corner == 1u ? b : c);
    camera_point = p;
    barycentric = vec2(corner == 1u ? 1.0 : 0.0, corner == 2u ? 1.0 : 0.0);
    triangle_id = pc.triangle_offset + t;
    const vec3 n = cross(b - a, c - a);
    const float len = length(n);
    face_normal = len > 0.0 ? n / len : vec3(0.0);  // degenerate triangles: no normal, not NaN
    // The rotation part only: poses are rigid (no scale), so normals transform like directions.
    const uint vertex = corner == 0u ? tri.x : (corner == 1u ? tri.y : tri.z);
    vertex_normal = pc.smooth_normals != 0u ? mat3(pc.camera_from_model) * normals[vertex].xyz : vec3(0.0);
#ifdef HEADON_RASTER_TEXTURED
    uv = uvs[vertex];
#endif
    const float u = pc.intrinsics.x * p.x + pc.intrinsics.z * p.z;  // fx X + cx Z  (= u · Z)
    const float v = pc.intrinsics.y * p.y + pc.intrinsics.w * p.z;
    gl_Position = vec4(pc.ndc_scale.x * u - p.z, pc.ndc_scale.y * v - p.z, pc.near_m, p.z);
}
