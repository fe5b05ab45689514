#include "compute/transfer/model_masks.h"

#include <algorithm>
#include <array>

#include <opencv2/imgproc.hpp>

namespace headon::transfer {

namespace {

// Outline of landmarks [first, last] in the frontal view, in millimetres (pointPolygonTest works in
// float, and millimetres keep the distances well above its rounding).
std::vector<cv::Point2f> outline(const face::FaceModel& model, const std::vector<glm::dvec3>& neutral, int first, int last) {
    std::vector<cv::Point2f> out;
    for (int l = first; l <= last; ++l) {
        const glm::dvec3 p = neutral[model.landmarks.multi_pie_68[size_t(l)]];
        out.emplace_back(float(p.x * 1000.0), float(p.y * 1000.0));
    }
    return out;
}

glm::dvec3 region_centroid(const face::FaceModel& model, const std::vector<glm::dvec3>& neutral, const char* name) {
    glm::dvec3 sum(0.0);
    const std::vector<uint32_t> vertices = model.region_vertices(name);
    for (uint32_t v : vertices) sum += neutral[v];
    return vertices.empty() ? sum : sum / double(vertices.size());
}

glm::dvec2 outline_centroid(const std::vector<cv::Point2f>& points) {
    glm::dvec2 sum(0.0);
    for (const cv::Point2f& p : points) sum += glm::dvec2(p.x, p.y) / 1000.0;
    return sum / double(points.size());
}

}  // namespace

Result<std::vector<glm::vec4>> model_region_masks(const face::FaceModel& model, const std::vector<glm::dvec3>& neutral,
                                                  const TransferParams& params) {
    if (model.landmarks.multi_pie_68.size() != 68) return make_error("transfer: the face model has no 68 landmarks");
    if (neutral.size() != model.vertex_count()) return make_error("transfer: the neutral face has the wrong vertex count");
    if (model.region_vertices("eyeball_left").empty() || model.region_vertices("eyeball_right").empty())
        return make_error("transfer: the face model has no eyeball_left / eyeball_right regions");
    std::array<std::vector<cv::Point2f>, 3> outlines = {outline(model, neutral, 42, 47), outline(model, neutral, 36, 41),
                                                        outline(model, neutral, 60, 67)};
    // iBUG 36–41 is the eye on the image's left, the actor's right; decided from the model, not assumed.
    const glm::dvec3 left_eyeball = region_centroid(model, neutral, "eyeball_left");
    const glm::dvec2 left2(left_eyeball.x, left_eyeball.y);
    if (glm::length(outline_centroid(outlines[1]) - left2) < glm::length(outline_centroid(outlines[0]) - left2))
        std::swap(outlines[0], outlines[1]);
    const std::array<float, 3> margins_mm = {params.eye_margin_m * 1000.0f, params.eye_margin_m * 1000.0f,
                                             params.mouth_margin_m * 1000.0f};

    // Only the front of the head: the frontal view would put the back of the head, the teeth and the
    // sockets inside the outlines too.
    std::vector<bool> front(model.model_vertex_count, false);
    for (const char* region : {"face", "eyeball_left", "eyeball_right"})
        for (uint32_t v : model.region_vertices(region)) front[v] = true;
    std::vector<glm::vec4> masks(model.vertex_count(), glm::vec4(0.0f));
    for (uint32_t v = 0; v < model.vertex_count(); ++v) {
        if (!front[model.source_vertex[v]]) continue;
        const cv::Point2f p(float(neutral[v].x * 1000.0), float(neutral[v].y * 1000.0));
        for (int c = 0; c < 3; ++c) {
            const double inside_mm = cv::pointPolygonTest(outlines[size_t(c)], p, true);  // > 0 inside
            // 1 inside and up to one margin outside (a closed mouth's inner-lip outline is a line), then
            // falling to 0 over a second margin.
            const double m = margins_mm[size_t(c)] > 0 ? 2.0 + inside_mm / margins_mm[size_t(c)] : (inside_mm >= 0 ? 1.0 : 0.0);
            masks[v][c] = float(std::clamp(m, 0.0, 1.0));
        }
    }
    return masks;
}

}  // namespace headon::transfer
