#pragma once
// The gaze stage's parameters. Lengths of the eye are in units of its width W (the distance between
// its corner landmarks), so they hold at any image scale.
//
// The eye model (eyeball_radius, pupil_rest) is a property of the face model the tracker uses, ICT
// (the studio renders it): measured once on the held-out studio actors 7 and 8 — never on the seeds
// 1–5 the figures are reported for — from groundtruth/actor.json's eyeball spheres and pupils at rest
// against landmarks_3d's corners in the head frame (docs/accuracy.md "Gaze and blinks"):
// radius 0.58–0.62 W, rest pupil 0.01–0.03 W toward the temple, 0.08–0.11 W above and 0.27–0.31 W
// in front of the corners' midpoint (means 0.022, 0.094, 0.296 over the four eyes); open eyes
// 0.34–0.37 W between the lids. (Re-measured after the studio's eye fix, which draws the eyeball's
// outer shell and puts the rest pupil on its cornea apex; before it: 0.060, 0.110, 0.238.)
#include <glm/ext/vector_double3.hpp>

namespace headon::gaze {

struct GazeParams {
    // Pupil search (pupil_score.comp).
    double iris_radius = 0.2;       // × W (a human iris: 5.9 mm radius in a 28–30 mm wide eye)
    double ring_outer = 1.5;        // × iris radius: the sclera ring the disc is compared with
    double min_disc_visible = 0.35; // fraction of the disc's area that must lie inside the lids
    double min_ring_visible = 0.1;  // and of the ring's (a ring of nothing compares with nothing)
    double step_px = 0.25;          // candidate spacing; grown when the eye box would exceed max_grid
    int max_grid = 96;              // candidates per eye along each axis, at most
    double min_score = 0.02;        // ring − disc luma below this: no pupil found (weight 0)
    // Eye model (head frame, × W).
    double eyeball_radius = 0.60;
    glm::dvec3 pupil_rest{0.022, -0.094, -0.296};  // x toward the temple (mirrored per eye), y down, z forward is −
    // Blinks.
    double open_ratio_prior = 0.35;  // lid distance / W of an open eye until the window has frames
    double open_darkness_prior = 0.35;  // iris disc luma / skin around of an open eye, until the window has frames
    int open_window = 60;            // frames whose 90th percentile of lid distance is "open"
    double closed_threshold = 0.5;   // mean closure of the two eyes above this: closed
};

}  // namespace headon::gaze
