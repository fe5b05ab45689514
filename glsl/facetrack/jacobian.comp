#version 460
// The face fit's Jacobian rows (facefit/jacobian.comp, whose header says how they are formed) in the
// tracker's narrower layout: only the HEADON_TRACK_GROUPS target groups from pc.first_group on.
// CPU reference: facefit::reference::jacobian_rows with the tracker's FitLayout.
#define ROW_VEC4S HEADON_TRACK_ROW_VEC4S
#define GROUPS HEADON_TRACK_GROUPS
#include "facefit/jacobian_body.glsl"
