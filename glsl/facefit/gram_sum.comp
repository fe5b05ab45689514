#version 460
// The Gram matrix from the chunks of facefit/normal_equations: entry (r, c) of the upper triangle
// summed over the chunks, written to both halves of the full 168×168 matrix (row-major), one
// entry of a 4×4 block per invocation. CPU reference: facefit::reference::normal_equations.
#define ROW_VEC4S HEADON_FIT_ROW_VEC4S
#include "facefit/gram_sum_body.glsl"
