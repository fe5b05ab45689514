#pragma once
// Conformance of the mesh raster pass (raster_passes.h) against the CPU ray caster
// (raster_reference.h) on a synthetic scene of two meshes drawn in one pass: a UV sphere
// (≈9k triangles, rotated off-axis) in front of a tilted quad grid (800 triangles, triangle ids
// offset by the sphere's count), 640×480, fx = fy = 525, off-centre principal point.
//
//   raster.depth         max |z_gpu − z_ray| (m) where both hit the same triangle at a non-grazing
//                        angle (|n·ray| ≥ 0.2). Tolerance 1e-4 m: the rasteriser snaps vertices to
//                        1/256 px (8 sub-pixel bits, the common minimum), which moves the plane
//                        under a pixel by ≤ (Z/f)·tanθ/256 ≈ 33 µm at Z = 0.9 m, tanθ = 4.9; float
//                        camera-space arithmetic adds ~1 µm.
//   raster.triangle_id   1 − agreement fraction on pixels away from edges (the ray-cast id equals
//                        all 8 neighbours'); tolerance 1e-3.
//   raster.coverage      mismatched pixels (one side hit, the other not) as a fraction of the
//                        ray-cast silhouette's boundary pixels; tolerance 0.05: a mismatch needs a
//                        pixel centre within the snap distance (≈ 1/256 px) of the silhouette, so
//                        the expected fraction is ~1%.
//   raster.barycentric   max |Δ(b1, b2)| on the depth pixels; tolerance 2e-3 (the same snap over
//                        triangles ≥ 2 px across).
//   raster.normal        max angle (rad) between normals on the depth pixels (the sphere's
//                        interpolated vertex normals, the grid's face normals); tolerance 1e-3.
//   raster.coverage_only the coverage-only variant (RasterView::coverage_only) against the full
//                        pass on the same scene: pixels whose triangle id or barycentrics differ at
//                        all, as a fraction of all pixels; tolerance 0 (the same vertex stage and
//                        rasteriser, so nothing may differ).
//   raster.colour.textured  the textured, SH-lit colour target (both meshes with planar UVs and a
//                        smooth pattern texture, two directional lights plus ambient in SH) against
//                        reference::shade_textured at the ray-cast hit, max |Δ| over R, G, B in
//                        [0, 1] on interior pixels of the same triangle. Tolerance 3/255: the 8-bit
//                        target rounds (0.5/255), lavapipe's bilinear filter weights are 8-bit fixed
//                        point (≤ ~1/255 on these gradients), sub-pixel snapping moves the UV.
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "compute/common/conformance.h"
#include "compute/raster/raster_passes.h"
#include "compute/raster/raster_reference.h"
#include "engine/gpu/context.h"
#include "engine/graph/transient_pool.h"

namespace headon::raster {

std::vector<conformance::Check> check_raster(gpu::Context& context, graph::TransientPool& pool);

// The targets the checks compare, read back to the host (filled when the graph executes).
struct RasterReadback {
    std::vector<float> depth;
    std::vector<uint32_t> triangle;
    std::vector<glm::vec2> barycentric;
    std::vector<glm::vec4> normal;
    std::vector<uint32_t> colour;  // RGBA8, R in the low byte
    std::vector<uint32_t> coverage_triangle;        // the coverage-only pass's (check_raster's scene)
    std::vector<glm::vec2> coverage_barycentric;
};
void read_back(graph::FrameGraph& graph, const RasterTargets& targets, RasterReadback& out);

// The five checks above for any scene: GPU targets against a ray-cast image of the same meshes,
// named "<prefix>.depth", "<prefix>.triangle_id", … (tests reuse it on the face model).
std::vector<conformance::Check> compare_with_raycast(const RasterReadback& gpu, const reference::RaycastImage& ref,
                                                     const Intrinsics& k, const std::string& prefix);
// The textured colour check alone (part of check_raster()).
conformance::Check check_raster_shading(gpu::Context& context, graph::TransientPool& pool);
// The depth check of check_raster(), passing only if the triangle-id and coverage checks pass too
// (their numbers are in its detail).
conformance::Check check_raster_depth(gpu::Context& context, graph::TransientPool& pool);

}  // namespace headon::raster
