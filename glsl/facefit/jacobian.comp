#version 460
// The three weighted Jacobian rows of every point constraint (layout: glsl/common/facefit_interface.h).
// For the posed vertex p = R·m + t (m the model-space vertex at the candidate coefficients) and a
// constraint (q, n, w_point, w_plane), the residual is W·(p − q) with W = √w_point·I + (√(w_point +
// w_plane) − √w_point)·n nᵀ, so that |W(p − q)|² = w_point |p − q|² + w_plane (n·(p − q))².
// Derivatives of row k (w_k = row k of W): the pose increment rotates about the model's origin,
// p' = exp(ω)·(p − t) + t + τ, so ∂/∂ω = (R m) × w_k and ∂/∂τ = w_k; a morph target's column is
// w_k·(R Δ) = (Rᵀ w_k)·Δ, dotted in model space straight from the quantised deltas.
// CPU reference: facefit::reference::jacobian_rows.
//
// One constraint per invocation; the deltas are read as the blendshape kernel reads them (three
// uvec4 per group of 8 targets), the coefficients not at all.
#define ROW_VEC4S HEADON_FIT_ROW_VEC4S
#define GROUPS HEADON_FACE_GROUPS
#include "facefit/jacobian_body.glsl"
