#pragma once
// The blendshape transfer of issue 9 item 4 (paper §4.3, "Automatic Blendshape Transfer"): the face
// model's 53 expression displacements carried onto the fused proxy (its rest shape), inside the
// face region where the fitted model and the proxy agree, feathered toward that region's border;
// and the eye and mouth-interior masks carried over with them. One frame graph, one submission:
// transfer.correspondences and transfer.deltas (transfer_passes.h); then on the CPU the feathering
// along the proxy's edges (feathering.h) and the sparse morph targets. `headon transfer` measures it;
// `headon calibrate` calls transfer_blendshapes.
#include <cstdint>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "compute/face/blendshape_passes.h"
#include "compute/facefit/face_fit.h"
#include "compute/transfer/transfer_params.h"
#include "engine/gpu/context.h"
#include "engine/io/mesh_file.h"
#include "engine/io/rig_types.h"

namespace headon::transfer {

struct TransferResult {
    io::MorphTargets morphs;  // moving proxy vertices only; deltas feathered
    io::VertexMasks masks;    // "face" (the feather weight), "eye_left", "eye_right", "mouth_interior"
    uint32_t proxy_vertices = 0;
    uint32_t kept = 0;     // proxy vertices with a model point within max_distance_m and agreeing normals
    uint32_t region = 0;   // of those, on the transfer region (the face): displacements carried
    uint32_t feathered = 0;  // of those, at a feather weight below 1
    double gpu_ms = 0;
    std::vector<std::pair<std::string, double>> pass_ms;
};

// Errors: a proxy without normals, a fit whose coefficient counts differ from the model's, a fit
// that does not lie on this proxy (fewer than params.min_region_vertices vertices in the region),
// a GPU failure.
Result<TransferResult> transfer_blendshapes(gpu::Context& context, const face::FaceModel& model,
                                            face::FaceModelGpu& model_gpu, const io::TriangleMesh& proxy,
                                            const facefit::FaceFitResult& fit, const TransferParams& params = {});

// The proxy deformed by the morph targets at expression weights `weights` (target_count of them):
// rest + Σ_t (w_t − rest_weights_t) · Δ_t.
std::vector<glm::vec3> deform(std::span<const glm::vec3> rest, const io::MorphTargets& morphs,
                              std::span<const double> weights);

}  // namespace headon::transfer
