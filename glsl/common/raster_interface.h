// The mesh raster pass (compute/raster/raster_passes.h), shared by C++ and GLSL.
#ifndef HEADON_RASTER_INTERFACE_H
#define HEADON_RASTER_INTERFACE_H
#include "common/shared_types.h"

HEADON_SHADER_NAMESPACE_BEGIN

// 112 bytes: within the 128 bytes every device guarantees for push constants. The projection is
// not a matrix: the vertex shader applies the pinhole model to the camera-space point directly
// (see mesh_vs.vert), which keeps the intrinsics exact in float.
struct MeshRasterPush {
    mat4 camera_from_model;  // model metres → OpenCV camera metres
    vec4 intrinsics;         // fx, fy, cx, cy in pixels, pixel centres at +0.5
    vec2 ndc_scale;          // 2 / width, 2 / height
    float near_m;            // nearer points are clipped
    uint triangle_offset;    // added to the triangle index: meshes drawn together get disjoint ids
    uint smooth_normals;     // 1: interpolate the normals buffer (binding 2); 0: face normals
    uint pad0, pad1, pad2;
};
HEADON_CHECK_SIZE(MeshRasterPush, 112);
HEADON_CHECK_OFFSET(MeshRasterPush, intrinsics, 64);
HEADON_CHECK_OFFSET(MeshRasterPush, ndc_scale, 80);
HEADON_CHECK_OFFSET(MeshRasterPush, triangle_offset, 92);
HEADON_CHECK_OFFSET(MeshRasterPush, smooth_normals, 96);

// Second-order spherical-harmonics lighting of the textured colour target (raster_passes.h):
//   colour = albedo(uv) ⊙ Σ_b coefficients[b].rgb · Y_b(n),   n the camera-space unit normal,
// with the 9 real SH basis functions in the order Y00, Y1−1, Y10, Y11, Y2−2, Y2−1, Y20, Y21, Y22
// (constants in glsl/raster/mesh_fragment.glsl and raster_reference.h). The model of the paper
// (and of Face2Face): irradiance from the normal alone, no shadows, albedo times irradiance.
struct ShLighting {
    vec4 coefficients[9];  // rgb used, a = 0
};
HEADON_CHECK_SIZE(ShLighting, 144);

// Push constants of raster/texture_upload.comp: packed RGBA8 texels → an RGBA8 storage image.
struct TextureUploadPush {
    uint width, height, pad0, pad1;
};
HEADON_CHECK_SIZE(TextureUploadPush, 16);

HEADON_SHADER_NAMESPACE_END

#define HEADON_RASTER_EMPTY_TRIANGLE 0xffffffffu
#define HEADON_RASTER_UPLOAD_GROUP 8

#endif
