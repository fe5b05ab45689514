#pragma once
// The rig's deformation on the GPU (issue 10 item 1, issue 9 item 5): the proxy's transferred
// blendshapes, then linear blend skinning with the three joints, as two frame-graph passes
//   body.morph   Σ_t (w_t − rest_t) Δ_t for every vertex the morph targets move (sparse)
//   body.skin    rest + displacement, skinned: deformed positions (vec4, w = 1) and normals (vec4,
//                w = 0, rotated by the blended rotation) per proxy vertex
// whose outputs another pass (compute/raster's `raster.mesh`) reads in the same graph. Algorithm:
// deform_reference.h. The rig's constant data lives in persistent buffers (RigGpu), uploaded by
// the first graph that imports them; a frame uploads only its pose (160 bytes) and coefficients.
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "compute/body/deform_reference.h"
#include "engine/gpu/resources.h"
#include "engine/graph/frame_graph.h"
#include "engine/io/mesh_file.h"
#include "engine/io/rig_types.h"

namespace headon::body {

struct DeformedBuffers {
    graph::BufferHandle positions, normals;  // vec4 per proxy vertex
    // The rig's own rest positions (vec4, xyz) and skin weights (vec4: torso, neck, head, then
    // morph.comp's slot bits), for passes that need the undeformed proxy (video-based rendering).
    graph::BufferHandle rest, weights;
};

class RigGpu {
public:
    // Errors: a proxy without normals, weights or morph data whose sizes disagree with the proxy,
    // a failed allocation. `name` prefixes the buffers' names.
    static Result<RigGpu> create(gpu::Context& context, const io::TriangleMesh& proxy, const io::MorphTargets& morph,
                                 const io::SkinWeights& weights, const io::Skeleton& skeleton,
                                 const std::string& name = "body.rig");
    // Adds body.morph and body.skin for `pose` to `graph` (the first call also the rig's uploads).
    DeformedBuffers add_deformation(graph::FrameGraph& graph, const RigPose& pose);
    uint32_t vertex_count() const { return m_vertex_count; }
    uint32_t sparse_count() const { return m_sparse_count; }

private:
    std::string m_name;
    io::Skeleton m_skeleton;
    io::MorphTargets m_morph;  // names and rest weights (its deltas are on the GPU)
    uint32_t m_vertex_count = 0, m_sparse_count = 0, m_target_count = 0;
    gpu::Buffer m_rest, m_normals, m_weights, m_deltas;
    std::vector<glm::vec4> m_rest_data, m_normal_data, m_weight_data, m_delta_data;  // until uploaded
    bool m_uploaded = false;
};

}  // namespace headon::body
