#pragma once
// Conformance of the rig's deformation (deform_passes.h: body.morph + body.skin) against
// deform_reference.h, on a seeded synthetic rig: an upright tube (an upper body without arms) of
// 48 × 32 vertices, skinned by compute_skin_weights to a three-joint chain, with 53 random sparse
// morph targets (±5 mm on every third vertex) and a random pose (joint rotations up to 0.4 rad, a
// rigid root, expression weights in [0, 1]):
//   body.deform.positions  max |Δp| (m)              tolerance 2e-6 m: float arithmetic on ~1 m
//                                                    coordinates through three chained rotations
//   body.deform.normals    max |Δn| (unit vectors)   tolerance 1e-5
//   body.deform.rest       the rest pose (rest weights, no rotation, identity root) against the rest
//                          mesh itself: max |Δp| (m), tolerance 1e-6 m (the rig must not move it)
#include <vector>

#include "compute/common/conformance.h"
#include "compute/body/deform_reference.h"
#include "engine/gpu/context.h"
#include "engine/graph/transient_pool.h"
#include "engine/io/mesh_file.h"
#include "engine/io/rig_types.h"

namespace headon::body {

struct RigScene {
    io::TriangleMesh mesh;
    io::Skeleton skeleton;
    io::SkinWeights weights;
    io::MorphTargets morph;
    RigPose pose;
};
RigScene make_rig_scene(uint32_t seed);

std::vector<conformance::Check> check_body_kernels(gpu::Context& context, graph::TransientPool& pool, uint32_t seed = 1);

}  // namespace headon::body
