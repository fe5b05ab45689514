#pragma once
// Which columns the face fit's Jacobian rows hold, and so which shaders and buffer sizes its
// Jacobian, normal-equation and solve passes use: every target (the face fit: identity and
// expressions), or the tracker's window of HEADON_TRACK_GROUPS target groups over the expressions
// with the identity fixed (compute/facetrack). Rows are [ω τ | r 0 | targets of the window].
#include <cstdint>

#include "common/facefit_interface.h"
#include "compute/face/face_model.h"

namespace headon::facefit {

struct FitLayout {
    uint32_t row_vec4s = HEADON_FIT_ROW_VEC4S;
    uint32_t first_group = 0;             // the window's first target group
    const char* shader_stage = "facefit";  // "<stage>/jacobian", "…/normal_equations", "…/gram_sum", "…/solve"

    uint32_t columns() const { return 4 * row_vec4s; }
    uint32_t groups() const { return (row_vec4s - 2) / 2; }
    uint32_t unknowns() const { return 6 + HEADON_FACE_TARGETS_PER_GROUP * groups(); }
    uint32_t first_target() const { return HEADON_FACE_TARGETS_PER_GROUP * first_group; }
    uint32_t upper_blocks() const { return row_vec4s * (row_vec4s + 1) / 2; }
};

inline FitLayout full_fit_layout() { return {}; }

// The window from the group holding the first expression. Whether every expression fits in it is
// tracker_layout_fits' question.
inline FitLayout tracker_fit_layout(const face::FaceModel& model) {
    return {HEADON_TRACK_ROW_VEC4S, model.identity_count / HEADON_FACE_TARGETS_PER_GROUP, "facetrack"};
}
inline bool tracker_layout_fits(const face::FaceModel& model) {
    const FitLayout layout = tracker_fit_layout(model);
    return model.identity_count + model.expression_count <= layout.first_target() + layout.unknowns() - 6;
}

}  // namespace headon::facefit
