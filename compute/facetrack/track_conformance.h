#pragma once
// Conformance of the face tracker's kernels. The new one, facetrack.correspondences, against
// track_reference.h: the model at a seeded identity and expression, posed, splatted into a
// 320×240 depth frame of surface records (depth and normal per pixel, the nearest vertex wins); the
// tracker's start (the mean expression 2° and 5 mm away) matched to it on the GPU and in double
// from the GPU's own posed inputs. Error: |Δ distance to the chosen point| (m); a kept/pruned
// disagreement counts as infinite unless the vertex projects within 1e-3 px of a pixel border
// (float and double may then pick neighbouring pixels; counted in the detail). The tracker's
// Jacobian, normal equations and solve are the face fit's kernels in its narrow layout, checked by
// facefit::check_facefit_kernels with facefit::tracker_fit_layout (facefit.*.track).
#include <vector>

#include "compute/common/conformance.h"
#include "compute/face/face_model.h"
#include "engine/gpu/context.h"
#include "engine/graph/transient_pool.h"

namespace headon::facetrack {

std::vector<conformance::Check> check_facetrack_kernels(gpu::Context& context, graph::TransientPool& pool,
                                                        const face::FaceModel& model, uint32_t seed = 1);

}  // namespace headon::facetrack
