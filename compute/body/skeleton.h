#pragma once
// Skeleton placement (issue 9 item 5): the rest positions of the torso, neck and head joints in
// proxy space, from the face fit and the proxy's geometry alone — no markers, no template body.
//
// Everything is measured in the fitted head's frame (model_to_proxy: x right, y down, z forward),
// whose y axis is the body's vertical at rest:
//   head joint   the head's pivot on the spine (the atlas and axis, C1–C2, which carry the head's
//                turn) lies at the level of the mouth, on the cervical spine's line through the
//                neck's narrowest section below the jaw;
//   neck joint   the base of the neck (C7–T1), where the neck starts to widen into the shoulders'
//                slope: the first level below the narrowest section whose width exceeds the neck's
//                by half (neck_widening);
//   torso joint  the chest, by the classical canon (the nipple line lies one head height below the
//                chin; head height = chin to the top of the fitted skull), below the neck joint
//                (an upright sitter's spine runs down the head's vertical from C7 to mid-chest), in x
//                at the middle of the torso's section.
// In a section, x is the middle of its extent (the body is left–right symmetric; the centroid is
// not robust to one shoulder being fused further than the other), and the cervical spine lies
// spine_depth of the way from the neck's front to its back (behind the airway and the larynx).
// Depth is the weak measurement: the body calibration turns the person by ±90°, so the back is
// never seen and the proxy's back falls short (by up to ~15 mm at the neck against the fitted
// model's closed neck, seeds 1–8), which pulls the joints forward; the torso's own section is
// worse there, hence the torso joint takes the neck joint's depth. The fitted model's neck is no
// better a reference: the fit constrains the face, and the model's neck varies with identity by
// ±15 mm (tried; docs/accuracy.md "Skeleton and skinning").
#include <vector>

#include <glm/glm.hpp>

#include "compute/body/proxy_sections.h"
#include "compute/face/face_model.h"
#include "engine/io/mesh_file.h"
#include "engine/io/rig_types.h"
#include "engine/util/result.h"

namespace headon::body {

struct SkeletonParams {
    double section_step_m = 0.0025;   // between horizontal sections
    double below_chin_m = 0.01;       // the neck's narrowest section is searched from here below the chin …
    double neck_search_m = 0.10;      // … over this far down
    double shoulder_search_m = 0.30;  // the shoulders' width: the widest section this far below the chin
    double neck_widening = 1.5;       // the neck's base: width / narrowest neck width
    double spine_depth = 0.6;         // the cervical spine in the neck's section: front = 0, back = 1
};

// The measurements behind the placement, in the head frame (y levels in metres), for reports.
struct SkeletonMeasures {
    double crown = 0, chin = 0, mouth = 0;  // from the fitted model
    double neck_level = 0, neck_width = 0;  // the narrowest section below the jaw
    double shoulder_level = 0, shoulder_width = 0;
    double neck_base_level = 0;             // where the neck has widened by neck_widening
    double torso_level = 0;                 // one head height below the chin
    std::vector<Section> sections;
};

struct SkeletonPlacement {
    io::Skeleton skeleton;  // proxy space
    SkeletonMeasures measures;
};

// Errors: a pose that is not rigid, a proxy that does not reach below the neck into the shoulders
// or down to the chest level (say which), a model without the landmarks or head region.
Result<SkeletonPlacement> place_skeleton(const io::TriangleMesh& proxy, const face::FaceModel& model,
                                         const std::vector<double>& identity, const std::vector<double>& expression,
                                         const glm::dmat4& model_to_proxy, const SkeletonParams& params = {});

}  // namespace headon::body
