// All targets of the mesh raster pass in one draw (compute/raster/raster_passes.h), shared by
// mesh_fs.frag (headlight grey) and textured_fs.frag (HEADON_RASTER_TEXTURED). Varyings are
// perspective-correct, so the interpolated camera point lies on the triangle's plane: its z at the
// pixel centre is the exact ray-cast depth up to the rasteriser's sub-pixel vertex snapping.
#include "common/raster_interface.h"

layout(push_constant) uniform PushBlock { MeshRasterPush pc; };
#ifdef HEADON_RASTER_TEXTURED
layout(std430, binding = 4) readonly buffer Lighting { ShLighting lighting; };
layout(binding = 5) uniform sampler2D albedo;  // RGBA8 UNORM, linear filter, clamp to edge, one level
#endif

layout(location = 0) in vec3 camera_point;
layout(location = 1) in vec2 barycentric;
layout(location = 2) flat in uint triangle_id;
layout(location = 3) flat in vec3 face_normal;
layout(location = 4) in vec3 vertex_normal;
#ifdef HEADON_RASTER_TEXTURED
layout(location = 5) in vec2 uv;
#endif

layout(location = 0) out vec4 out_colour;       // RGBA8: shaded albedo, or headlight grey
layout(location = 1) out float out_depth;       // R32F: camera z in metres
layout(location = 2) out vec4 out_normal;       // RGBA32F: camera-space unit normal, w = 0
layout(location = 3) out uint out_triangle;     // R32UI
layout(location = 4) out vec2 out_barycentric;  // RG32F

#ifdef HEADON_RASTER_TEXTURED
// Σ_b c_b Y_b(n): the real SH basis up to band 2 (raster_interface.h, ShLighting), unrolled into
// named terms (no local arrays: on lavapipe they become memory, docs/performance.md).
vec3 sh_irradiance(vec3 n) {
    const vec4 c0 = lighting.coefficients[0], c1 = lighting.coefficients[1], c2 = lighting.coefficients[2];
    const vec4 c3 = lighting.coefficients[3], c4 = lighting.coefficients[4], c5 = lighting.coefficients[5];
    const vec4 c6 = lighting.coefficients[6], c7 = lighting.coefficients[7], c8 = lighting.coefficients[8];
    return c0.rgb * 0.282095 + c1.rgb * (0.488603 * n.y) + c2.rgb * (0.488603 * n.z) + c3.rgb * (0.488603 * n.x) +
           c4.rgb * (1.092548 * n.x * n.y) + c5.rgb * (1.092548 * n.y * n.z) +
           c6.rgb * (0.315392 * (3.0 * n.z * n.z - 1.0)) + c7.rgb * (1.092548 * n.x * n.z) +
           c8.rgb * (0.546274 * (n.x * n.x - n.y * n.y));
}
#endif

void main() {
    const float len = length(vertex_normal);
    const vec3 normal = pc.smooth_normals != 0u && len > 0.0 ? vertex_normal / len : face_normal;
#ifdef HEADON_RASTER_TEXTURED
    const vec3 base = textureLod(albedo, uv, 0.0).rgb;
    out_colour = vec4(clamp(base * sh_irradiance(normal), 0.0, 1.0), 1.0);
#else
    const float shade = abs(dot(normal, normalize(camera_point)));
    out_colour = vec4(vec3(0.15 + 0.85 * shade), 1.0);
#endif
    out_depth = camera_point.z;
    out_normal = vec4(normal, 0.0);
    out_triangle = triangle_id;
    out_barycentric = barycentric;
}
