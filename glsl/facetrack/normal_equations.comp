#version 460
// facefit/normal_equations.comp (its header says what it computes) for the tracker's rows of
// HEADON_TRACK_ROW_VEC4S vec4s. CPU reference: facefit::reference::normal_equations.
#define ROW_VEC4S HEADON_TRACK_ROW_VEC4S
#include "facefit/normal_equations_body.glsl"
