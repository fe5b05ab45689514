#version 460
// One Levenberg–Marquardt step of the face fit, on the GPU so the iterations never wait for the CPU.
// The candidate just evaluated (its Gram matrix from facefit/gram_sum) is accepted when its
// energy E = rᵀr + identity_weight Σα² + expression_weight Σδ² is below the accepted one (or when a
// stage starts): its Gram matrix becomes the accepted one and λ falls; otherwise λ rises and the step
// is retried from the accepted parameters. The step solves (A + λ·diag A) x = −b, A = JᵀJ + the
// regulariser's diagonal, b = Jᵀr + its gradient, scaled to a unit diagonal (Jacobi) for a float
// Cholesky factorisation in a scratch buffer (too big for shared memory), then
//   R ← exp(ω)·R, t ← t + τ, coefficients ← coefficients + x, expressions clamped to [0, 1].
// CPU reference: facefit::reference::lm_step (compute/facefit/facefit_reference.h).
#define ROW_VEC4S HEADON_FIT_ROW_VEC4S
#define UNKNOWNS HEADON_FIT_UNKNOWNS
#include "facefit/solve_body.glsl"
