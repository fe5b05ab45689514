#pragma once
// The mesh raster pass (issue 4 item 3): draws meshes at given intrinsics and poses into one set
// of targets, in one frame-graph raster pass. Tracking (analysis-by-synthesis) and video-based
// rendering reuse it, hence several meshes per pass and several outputs per draw.
//
// Conventions: intrinsics in the engine's convention (engine/util/camera.h: OpenCV axes, metres,
// pixel centres at +0.5); pixel (i, j) is the sample at framebuffer (i + 0.5, j + 0.5), i.e. the
// ray through ((i + 0.5 − cx)/fx, (j + 0.5 − cy)/fy, 1). Depth testing is reversed and infinite
// (D32, z_ndc = near/Z, GREATER, cleared to 0): see glsl/raster/mesh_vs.vert. No face culling:
// mesh winding is not assumed, so closed meshes and open ones (the face mask) both render.
//
// Targets (all width × height of the intrinsics):
//   colour        RGBA8     meshes with `uvs` and `albedo`: albedo(uv) ⊙ SH irradiance(normal), the
//                           2nd-order spherical-harmonics model of glsl/common/raster_interface.h
//                           (ShLighting, RasterView::lighting), clamped to [0, 1]; other meshes:
//                           a headlight-shaded grey preview
//   depth         R32F      camera z in metres of the nearest surface, 0 where nothing was drawn
//   normal        RGBA32F   camera-space unit normal: interpolated vertex normals where the mesh has
//                           them, else the face normal by winding (cross(b − a, c − a)); 0 where empty
//   triangle_id   R32UI     triangle_offset + triangle index, HEADON_RASTER_EMPTY_TRIANGLE (~0u) where empty
//   barycentric   RG32F     perspective-correct weights of corners b and c (a = 1 − x − y)
//   depth_buffer  D32       the z-buffer itself (reversed: near/Z), for tests and later passes
#include <cstdint>
#include <span>

#include <glm/glm.hpp>

#include "engine/graph/frame_graph.h"
#include "engine/util/camera.h"

namespace headon::raster {

struct MeshRasterInput {
    graph::BufferHandle positions;  // vec4 per vertex: xyz model metres (w ignored)
    graph::BufferHandle triangles;  // uvec4 per triangle: vertex indices a, b, c, unused
    uint32_t triangle_count = 0;
    glm::mat4 camera_from_model{1.0f};
    // Added to every triangle index in the id target, so meshes drawn together stay apart.
    uint32_t triangle_offset = 0;
    // Optional vec4 per vertex (xyz model-space normal, e.g. face::FaceMesh::normals): the normal
    // target interpolates it (normalised per pixel); without it the normal is the face's, by
    // winding. The pose must be rigid (no scale) for normals to rotate with it.
    graph::BufferHandle normals;
    // Optional, together: vec2 per vertex (glTF convention, origin top left) and an RGBA8 UNORM
    // image sampled with linear filtering, clamp to edge, level 0 (add_texture_upload). With both,
    // the colour target is the textured, SH-lit albedo; the other targets are unchanged.
    graph::BufferHandle uvs;
    graph::ImageHandle albedo;
};

struct RasterView {
    Intrinsics intrinsics;
    float near_m = 0.05f;  // nearer geometry is clipped
    // shader::ShLighting (144 bytes); required when a mesh is textured.
    graph::BufferHandle lighting;
    // Only triangle_id, barycentric and depth_buffer (the others stay invalid handles; textures and
    // normals are ignored): the ids and barycentrics are the full pass's, bit for bit, at a fraction
    // of the cost.
    bool coverage_only = false;
};

struct RasterTargets {
    graph::ImageHandle colour, depth, normal, triangle_id, barycentric, depth_buffer;
};

// Draws every mesh into fresh targets (cleared), or into `into` (loaded: more meshes on top of an
// earlier raster pass, with the depth test across both). Returns the written versions.
RasterTargets add_mesh_raster(graph::FrameGraph& graph, const RasterView& view,
                              std::span<const MeshRasterInput> meshes, const RasterTargets* into = nullptr);
inline RasterTargets add_mesh_raster(graph::FrameGraph& graph, const RasterView& view, const MeshRasterInput& mesh) {
    return add_mesh_raster(graph, view, std::span<const MeshRasterInput>(&mesh, 1));
}

// Writes RGBA8 texels (R in the low byte, row-major, width × height) into `image`, an RGBA8
// UNORM image with storage and sampled usage (e.g. a persistent texture, once); returns its
// next version, ready to be sampled as MeshRasterInput::albedo.
graph::ImageHandle add_texture_upload(graph::FrameGraph& graph, graph::ImageHandle image, uint32_t width,
                                      uint32_t height, std::span<const uint32_t> texels);

}  // namespace headon::raster
