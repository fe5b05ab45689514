#version 460
// The face fit's Levenberg–Marquardt step (facefit/solve.comp, whose header says how) for the
// tracker's rows: HEADON_TRACK_UNKNOWNS unknowns, the pose and the targets from pc.first_target on.
// CPU reference: facefit::reference::lm_step with the tracker's FitLayout.
#define ROW_VEC4S HEADON_TRACK_ROW_VEC4S
#define UNKNOWNS HEADON_TRACK_UNKNOWNS
#include "facefit/solve_body.glsl"
