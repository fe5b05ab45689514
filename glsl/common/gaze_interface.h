// Pupil search (compute/gaze): the per-eye region a frame's landmarks give, the push constants of
// the two passes and the result record read back once per frame. Shared by C++ and GLSL.
#ifndef HEADON_GAZE_INTERFACE_H
#define HEADON_GAZE_INTERFACE_H

#include "common/shared_types.h"

HEADON_SHADER_NAMESPACE_BEGIN

// One eye: the six lid landmarks (iBUG order around the eye, pixels, centres at +0.5) as the
// polygon the pupil must lie in, and the candidate grid: candidate (gx, gy) is the point
// origin + step · (gx, gy), gx < grid_w, gy < grid_h; `first` is its first index in the score map.
struct PupilEyeRegion {
    vec4 lid01;    // xy: vertex 0, zw: vertex 1
    vec4 lid23;
    vec4 lid45;
    vec4 grid;     // xy: origin, z: step (px), w: unused
    vec4 disc;     // x: disc radius (px), y: outer ring radius (px), z, w: min. visible disc and ring weight
    uint grid_w;
    uint grid_h;
    uint first;
    uint pad0;
};
HEADON_CHECK_SIZE(PupilEyeRegion, 96);
HEADON_CHECK_OFFSET(PupilEyeRegion, grid_w, 80);

struct PupilScorePush {
    uint width;       // the colour image's size (RGBA8 words)
    uint height;
    uint candidates;  // both eyes' grids together
    uint pad0;
};
HEADON_CHECK_SIZE(PupilScorePush, 16);

// Per eye: xy the pupil (px), z its score (ring mean − disc mean luma, 0..1), w 1 when found.
struct PupilResult {
    vec4 pupil;
};
HEADON_CHECK_SIZE(PupilResult, 16);

HEADON_SHADER_NAMESPACE_END

#endif
