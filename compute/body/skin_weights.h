#pragma once
// Skinning weights and body-part masks on the proxy (issue 9 item 5, paper §4.3), with no template
// body to transfer from (SMPL is not available, design §8):
//   bones     torso: from below the body up to the neck joint (a ray: everything under the torso
//             joint follows the torso); neck: neck joint → head joint; head: from the head joint up
//             along the neck → head direction (a ray);
//   weights   heat diffusion from the bones (Baran & Popović 2007, "Pinocchio"): for each bone j,
//             (L + H) w_j = H p_j, where L is the proxy's 1-ring graph Laplacian (edge weights
//             1/h², h the mean edge length), H_ii = heat_scale / d_i² with d_i the distance of vertex i to its nearest
//             bone, and p_j(i) = 1 where bone j is that nearest bone; solved by conjugate gradients;
//             then smoothing_rounds rounds of 1-ring filtering with OpenMesh (the paper's "Gaussian
//             smoothing (5 iterations of 1-ring filtering)"), clamped ≥ 0 and normalised to sum 1;
//   masks     "body", "neck", "head": each vertex's part is its largest weight; each part's indicator
//             then gets mask_feather_rounds rounds of 1-ring filtering, so the masks stay a
//             partition of unity and ramp over a band of a few centimetres at the borders.
// Triangles OpenMesh refuses (non-manifold ones, a few in marching-cubes output) give no
// neighbours; their vertices keep the neighbours of their other triangles.
#include <cstdint>

#include "engine/io/mesh_file.h"
#include "engine/io/rig_types.h"
#include "engine/util/result.h"

namespace headon::body {

struct SkinningParams {
    double heat_scale = 1.0;          // Pinocchio's c
    uint32_t smoothing_rounds = 5;    // the paper's
    uint32_t mask_feather_rounds = 10;
    uint32_t max_iterations = 2000;   // conjugate gradients, per bone
    double tolerance = 1e-4;          // on the residual relative to the right-hand side (weights are smoothed after)
};

struct Skinning {
    io::SkinWeights weights;  // per proxy vertex (torso, neck, head)
    io::VertexMasks masks;    // "body", "neck", "head"
    uint32_t iterations = 0;  // conjugate-gradient iterations, the most of the three bones
    uint32_t refused_triangles = 0;
};

// Distance from a point to bone j of `skeleton` (the bones above).
double bone_distance(const io::Skeleton& skeleton, uint32_t bone, const glm::dvec3& point);

// Errors: an empty proxy, joints that coincide (no bone direction), a solve that does not converge.
Result<Skinning> compute_skin_weights(const io::TriangleMesh& proxy, const io::Skeleton& skeleton,
                                      const SkinningParams& params = {});

}  // namespace headon::body
