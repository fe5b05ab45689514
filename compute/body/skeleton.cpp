#include "compute/body/skeleton.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "compute/facefit/face_fit.h"

namespace headon::body {

namespace {

bool is_rigid(const glm::dmat4& m) {
    const glm::dmat3 r(m);
    const glm::dmat3 e = glm::transpose(r) * r - glm::dmat3(1.0);
    double worst = 0;
    for (int c = 0; c < 3; ++c)
        for (int k = 0; k < 3; ++k) worst = std::max(worst, std::abs(e[c][k]));
    return worst < 1e-4 && glm::determinant(r) > 0 && m[0][3] == 0 && m[1][3] == 0 && m[2][3] == 0 && m[3][3] == 1;
}

std::string mm(double m) { return std::to_string(int(std::lround(m * 1000))) + " mm"; }

// The section at `level`, linearly interpolated between the two cut levels around it.
Section section_at(const std::vector<Section>& sections, double level) {
    if (sections.empty()) return {};
    const double step = sections.size() > 1 ? sections[1].level - sections[0].level : 1.0;
    const double f = std::clamp((level - sections.front().level) / step, 0.0, double(sections.size() - 1));
    const size_t i = std::min(size_t(f), sections.size() - 1), j = std::min(i + 1, sections.size() - 1);
    const double t = f - double(i);
    const Section &a = sections[i], &b = sections[j];
    if (a.perimeter == 0 || b.perimeter == 0) return a.perimeter > 0 ? a : b;
    Section s;
    s.level = level;
    s.perimeter = a.perimeter + t * (b.perimeter - a.perimeter);
    s.min = a.min + t * (b.min - a.min);
    s.max = a.max + t * (b.max - a.max);
    s.centroid = a.centroid + t * (b.centroid - a.centroid);
    return s;
}

}  // namespace

Result<SkeletonPlacement> place_skeleton(const io::TriangleMesh& proxy, const face::FaceModel& model,
                                         const std::vector<double>& identity, const std::vector<double>& expression,
                                         const glm::dmat4& model_to_proxy, const SkeletonParams& params) {
    if (!is_rigid(model_to_proxy)) return make_error("skeleton: the fit's model_to_proxy is not a rigid transform");
    if (proxy.triangles.empty()) return make_error("skeleton: the proxy has no triangles");
    if (model.landmarks.multi_pie_68.size() != 68) return make_error("skeleton: the face model has no 68 landmarks");
    std::vector<uint32_t> head = model.region_vertices("head_and_neck");
    const std::vector<uint32_t> face = model.region_vertices("face");
    head.insert(head.end(), face.begin(), face.end());
    if (head.empty()) return make_error("skeleton: the face model has no face or head_and_neck region");

    // Head anatomy in the model's own frame (the head frame).
    const std::vector<glm::dvec3> fitted = facefit::posed_model(model, identity, expression, glm::dmat4(1.0));
    SkeletonPlacement out;
    SkeletonMeasures& m = out.measures;
    m.crown = std::numeric_limits<double>::max();
    for (uint32_t v : head) m.crown = std::min(m.crown, fitted[v].y);
    const auto& lm = model.landmarks.multi_pie_68;
    m.chin = fitted[lm[8]].y;
    m.mouth = 0.5 * (fitted[lm[48]].y + fitted[lm[54]].y);  // the mouth's corners
    const double head_height = m.chin - m.crown;

    const glm::dmat4 head_from_proxy = glm::inverse(model_to_proxy);
    const double first = m.chin + params.below_chin_m;
    m.torso_level = m.chin + head_height;
    const double last = std::max(m.chin + params.shoulder_search_m, m.torso_level + params.section_step_m);
    m.sections = cut_sections(proxy, head_from_proxy, first, last, params.section_step_m);
    const std::vector<Section>& sections = m.sections;

    // The neck: the narrowest section below the jaw.
    size_t neck = sections.size();
    for (size_t s = 0; s < sections.size() && sections[s].level <= first + params.neck_search_m; ++s)
        if (sections[s].perimeter > 0 && (neck == sections.size() || sections[s].width() < sections[neck].width()))
            neck = s;
    if (neck == sections.size())
        return make_error("skeleton: the proxy has no neck: nothing of it lies " + mm(params.below_chin_m) + " to " +
                          mm(params.below_chin_m + params.neck_search_m) + " below the fitted chin");
    m.neck_level = sections[neck].level;
    m.neck_width = sections[neck].width();
    // The shoulders: the widest section below the neck.
    size_t shoulder = neck;
    for (size_t s = neck; s < sections.size() && sections[s].level <= m.chin + params.shoulder_search_m; ++s)
        if (sections[s].width() > sections[shoulder].width()) shoulder = s;
    m.shoulder_level = sections[shoulder].level;
    m.shoulder_width = sections[shoulder].width();
    if (m.shoulder_width < params.neck_widening * m.neck_width)
        return make_error("skeleton: the proxy does not widen into shoulders below the neck (widest " +
                          mm(m.shoulder_width) + " against the neck's " + mm(m.neck_width) + ")");
    // The neck's base: where the width has grown by neck_widening.
    const double widened = params.neck_widening * m.neck_width;
    m.neck_base_level = m.shoulder_level;
    for (size_t s = neck + 1; s <= shoulder; ++s)
        if (sections[s].width() >= widened) {
            const double w0 = sections[s - 1].width(), w1 = sections[s].width();
            const double t = w1 > w0 ? (widened - w0) / (w1 - w0) : 0.0;
            m.neck_base_level = sections[s - 1].level + t * (sections[s].level - sections[s - 1].level);
            break;
        }
    const Section torso = section_at(sections, m.torso_level);
    if (torso.perimeter == 0 || m.torso_level > sections.back().level)
        return make_error("skeleton: the proxy does not reach the chest, " + mm(head_height) +
                          " (one head height) below the fitted chin");

    const Section neck_base = section_at(sections, m.neck_base_level);
    // x: the middle of a section; z: the spine, spine_depth of the way from the neck's front to its back.
    auto spine_z = [&](const Section& s) { return s.min.y + params.spine_depth * s.depth(); };
    auto joint = [&](const Section& s, double y, double z) {
        return glm::dvec3(model_to_proxy * glm::dvec4(0.5 * (s.min.x + s.max.x), y, z, 1.0));
    };
    const double neck_z = spine_z(neck_base);
    out.skeleton.rest_positions[size_t(io::JointId::head)] = joint(sections[neck], m.mouth, spine_z(sections[neck]));
    out.skeleton.rest_positions[size_t(io::JointId::neck)] = joint(neck_base, m.neck_base_level, neck_z);
    out.skeleton.rest_positions[size_t(io::JointId::torso)] = joint(torso, m.torso_level, neck_z);
    return out;
}

}  // namespace headon::body
