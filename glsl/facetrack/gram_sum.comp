#version 460
// facefit/gram_sum.comp (its header says what it computes) for the tracker's rows of
// HEADON_TRACK_ROW_VEC4S vec4s. CPU reference: facefit::reference::normal_equations.
#define ROW_VEC4S HEADON_TRACK_ROW_VEC4S
#include "facefit/gram_sum_body.glsl"
