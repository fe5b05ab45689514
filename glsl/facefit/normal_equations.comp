#version 460
// Partial Gram matrices G_s = Σ_{rows of chunk s} rowᵀ·row of the augmented Jacobian rows [J | r]
// (JᵀJ, Jᵀr and rᵀr at once). The 168 columns form 42 blocks of 4; invocation (b, s) sums the 4×4
// block b of the upper triangle (blocks (i, j), i ≤ j, in row order) over the rows of chunk s and
// writes it to partials[(s · HEADON_FIT_UPPER_BLOCKS + b) · 4 + k] (vec4 k = block row k). The
// solve pass adds the chunks up. CPU reference: facefit::reference::normal_equations.
//
// Splitting the rows into chunks gives a GPU enough invocations and keeps each chunk's rows in
// the cache while the blocks that read them run; the upper triangle halves the work.
#define ROW_VEC4S HEADON_FIT_ROW_VEC4S
#include "facefit/normal_equations_body.glsl"
