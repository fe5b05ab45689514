// Records shared by compute/facefit and glsl/facefit: the Levenberg–Marquardt fit of the face model
// (rigid pose, identity and expression coefficients) to a static proxy mesh and lifted landmarks.
#ifndef HEADON_FACEFIT_INTERFACE_H
#define HEADON_FACEFIT_INTERFACE_H
#include "common/face_interface.h"
#include "common/shared_types.h"

// One Jacobian row is HEADON_FIT_COLUMNS floats, HEADON_FIT_ROW_VEC4S vec4s:
//   vec4 0 = (ω.x, ω.y, ω.z, τ.x), vec4 1 = (τ.y, τ.z, residual, 0),
//   vec4 2 + 2g, 3 + 2g = morph targets 8g … 8g + 7 (identity modes, then expressions).
// The residual sits in a column of its own, so the Gram matrix of the rows holds JᵀJ, Jᵀr and
// rᵀr at once, and targets stay aligned with the blendshape kernel's groups of 8.
#define HEADON_FIT_ROW_VEC4S (2 + 2 * HEADON_FACE_GROUPS)
#define HEADON_FIT_COLUMNS (4 * HEADON_FIT_ROW_VEC4S)
#define HEADON_FIT_RESIDUAL_COLUMN 6
#define HEADON_FIT_FIRST_TARGET_COLUMN 8
// 4×4 blocks of the Gram matrix's upper triangle (row i holds blocks i … 41).
#define HEADON_FIT_UPPER_BLOCKS (HEADON_FIT_ROW_VEC4S * (HEADON_FIT_ROW_VEC4S + 1) / 2)
// The normal equations sum the rows in chunks of this many (facefit/normal_equations.comp).
#define HEADON_FIT_ROWS_PER_CHUNK 1024
// Unknowns of the normal equations: 6 pose + every target slot (unused slots get a unit diagonal).
#define HEADON_FIT_UNKNOWNS (6 + HEADON_FACE_MAX_TARGETS)
// Rows written per constraint (three: a point constraint is a 3-vector residual).
#define HEADON_FIT_ROWS_PER_CONSTRAINT 3
#define HEADON_FIT_WORKGROUP 64
// The face tracker's narrower rows (compute/facetrack): the pose, the residual, then only
// HEADON_TRACK_GROUPS groups of targets from JacobianPush::first_group on — the groups holding the
// expressions, the identity being fixed — so its Gram matrix has 18² instead of 42² blocks.
#define HEADON_TRACK_GROUPS HEADON_FACE_WINDOW_GROUPS
#define HEADON_TRACK_ROW_VEC4S (2 + 2 * HEADON_TRACK_GROUPS)
#define HEADON_TRACK_UNKNOWNS (6 + HEADON_FACE_TARGETS_PER_GROUP * HEADON_TRACK_GROUPS)
// A Cholesky pivot at or below this fraction of the largest diagonal entry: no step.
#define HEADON_FIT_PIVOT_FLOOR 1e-7

HEADON_SHADER_NAMESPACE_BEGIN

// The grid over the proxy's vertices for the closest-point search: cells of `cell_m`, the
// vertices of cell c are cell_vertices[cell_start[c] … cell_start[c + 1]).
struct ProxyGridInfo {
    vec4 origin;  // xyz: corner of cell (0, 0, 0) in proxy coordinates; w: cell size in metres
    uint size_x, size_y, size_z;
    uint vertex_count;
};
HEADON_CHECK_SIZE(ProxyGridInfo, 32);

// One point constraint: the posed model vertex should lie at `target` (point-to-point weight
// target.w) and on the plane through it with normal `normal.xyz` (point-to-plane weight normal.w).
// Weight 0 in both: pruned.
struct FitConstraint {
    vec4 target;
    vec4 normal;
};
HEADON_CHECK_SIZE(FitConstraint, 32);

// Lives in a storage buffer that each solve step updates on the GPU.
struct FaceFitState {
    mat4 accepted_pose;   // model → proxy of the best evaluated parameters
    mat4 candidate_pose;  // the pose being evaluated this iteration
    float accepted_energy;
    float candidate_energy;
    float lambda;            // Marquardt damping, relative to the diagonal
    float pad0;
    uint accepted_steps;
    uint rejected_steps;     // evaluations whose energy rose (λ raised, step retried)
    uint failed_solves;      // singular systems (λ raised, no step)
    uint iterations;
    float accepted[HEADON_FACE_MAX_TARGETS];  // coefficients of the best evaluated parameters
};
HEADON_CHECK_OFFSET(FaceFitState, accepted_energy, 128);
HEADON_CHECK_OFFSET(FaceFitState, accepted, 160);
HEADON_CHECK_SIZE(FaceFitState, 160 + 4 * HEADON_FACE_MAX_TARGETS);

struct ClosestPointPush {
    uint dense_count;      // constraints 0 … dense_count − 1 search the proxy
    uint landmark_count;   // the next landmark_count copy their fixed targets
    float max_distance_m;  // farther closest points are pruned (≤ the grid's cell size)
    float min_normal_cos;  // model and proxy normals at a larger angle are pruned
    float point_weight;    // weights of a kept dense constraint
    float plane_weight;
    float robust_scale_m;  // Cauchy weight 1 / (1 + (d / scale)²) of a match at distance d; 0: off
    uint pad0;
};
HEADON_CHECK_SIZE(ClosestPointPush, 32);

struct JacobianPush {
    uint constraint_count;
    uint vertex_count;  // render vertices of the model (the delta planes' stride)
    uint first_group;   // the target group of the rows' first target columns (0: every target)
    uint pad0;
};
HEADON_CHECK_SIZE(JacobianPush, 16);

struct NormalEquationsPush {
    uint row_count;
    uint rows_per_chunk;
    uint pad0, pad1;
};
HEADON_CHECK_SIZE(NormalEquationsPush, 16);

struct FitSolvePush {
    uint identity_count;
    uint expression_count;
    float identity_weight;    // E_reg = identity_weight Σ α² + expression_weight Σ δ²
    float expression_weight;
    uint first_iteration;     // accept the evaluation whatever its energy (a new stage starts)
    float lambda_initial;
    uint last_iteration;      // only accept or reject: the candidate becomes the accepted parameters
    uint frozen_targets;      // targets 0 … frozen_targets − 1 keep their values (a tracker's fixed identity)
    uint first_target;        // the target of the rows' first target column (8 · JacobianPush::first_group)
    uint pad0, pad1, pad2;
};
HEADON_CHECK_SIZE(FitSolvePush, 48);

HEADON_SHADER_NAMESPACE_END

#endif
