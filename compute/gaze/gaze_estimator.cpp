#include "compute/gaze/gaze_estimator.h"

#include <cstring>
#include <fstream>

#include <nlohmann/json.hpp>

#include "compute/gaze/eye_darkness.h"
#include "compute/gaze/pupil_pass.h"
#include "engine/util/pixel_packing.h"
#include "engine/util/quoted.h"

namespace headon::gaze {

Result<GazeClasses> load_gaze_classes(const std::filesystem::path& eyes_json) {
    std::ifstream in(eyes_json);
    if (!in) return make_error("cannot read " + quoted(eyes_json));
    const nlohmann::json eyes = nlohmann::json::parse(in, nullptr, false);
    if (!eyes.is_object() || !eyes.contains("classes") || !eyes["classes"].is_array())
        return make_error(quoted(eyes_json) + " is not an eyes.json with a 'classes' array");
    GazeClasses out;
    for (const nlohmann::json& c : eyes["classes"]) {
        if (!c.is_object() || !c.contains("id") || !c["id"].is_number_integer())
            return make_error(quoted(eyes_json) + ": a class without an integer 'id'");
        if (c.value("closed", false)) out.closed_class = c["id"].get<int>();
        else if (c.contains("yaw_deg") && c.contains("pitch_deg") && c["yaw_deg"].is_number() && c["pitch_deg"].is_number())
            out.open.push_back({c["id"].get<int>(), c["yaw_deg"].get<double>(), c["pitch_deg"].get<double>()});
        else
            return make_error(quoted(eyes_json) + ": class " + c["id"].dump() + " has no yaw_deg / pitch_deg");
    }
    return out;
}

Result<std::unique_ptr<GazeEstimator>> GazeEstimator::create(gpu::Context& context, int width, int height,
                                                             const GazeParams& params) {
    if (width <= 0 || height <= 0)
        return make_error("gaze: image size " + std::to_string(width) + " x " + std::to_string(height) + " is not positive");
    return std::unique_ptr<GazeEstimator>(new GazeEstimator(context, width, height, params));
}

Result<GazeEstimate> GazeEstimator::estimate(const Image<glm::u8vec3>& colour, const landmarks::LandmarkPoints& points,
                                             const std::optional<glm::dmat4>& head_to_camera, const Intrinsics& camera) {
    if (colour.width != m_width || colour.height != m_height)
        return make_error("gaze: the colour image is " + std::to_string(colour.width) + " x " + std::to_string(colour.height) +
                          ", the estimator was made for " + std::to_string(m_width) + " x " + std::to_string(m_height));
    pack_rgba_words(colour, m_words);
    const PupilRegions regions = make_pupil_regions(points, m_params);
    shader::PupilResult pupils[2] = {};
    graph::FrameGraph graph(&m_context, &m_pool);
    const graph::BufferHandle words = graph.upload_new_buffer("gaze.colour", m_words.data(), m_words.size() * 4);
    const PupilSearch search = add_pupil_search(graph, words, uint32_t(m_width), uint32_t(m_height), regions);
    graph.add_readback("gaze.pupils", search.results, [&pupils](const std::byte* data, size_t size) {
        std::memcpy(pupils, data, std::min(size, sizeof(pupils)));
    });
    if (auto ok = graph.compile(); !ok) return ok.error();
    if (auto ok = graph.execute(); !ok) return ok.error();
    m_gpu_ms = graph.profile().stage_ms("gaze.");
    std::array<double, 2> darkness{};
    for (int e = 0; e < kEyes; ++e) {
        const EyeCorners corners = eye_corners(points, e);
        const glm::dvec2 pupil = pupils[e].pupil.w > 0 ? glm::dvec2(pupils[e].pupil.x, pupils[e].pupil.y)
                                                        : 0.5 * (corners.outer + corners.inner);
        darkness[e] = eye_darkness(colour, regions.eyes[e], pupil, regions.eyes[e].disc.x, glm::length(corners.outer - corners.inner));
    }
    return combine(pupils, darkness, points, head_to_camera, camera);
}

GazeEstimate GazeEstimator::combine(const shader::PupilResult (&pupils)[2], const std::array<double, 2>& darkness,
                                    const landmarks::LandmarkPoints& points, const std::optional<glm::dmat4>& head_to_camera,
                                    const Intrinsics& camera) {
    const glm::dmat3 head = head_to_camera ? glm::dmat3(*head_to_camera) : glm::dmat3(1.0);
    GazeEstimate out;
    std::array<double, 2> opening{};
    for (int e = 0; e < kEyes; ++e) {
        const EyeCorners corners = eye_corners(points, e);
        const glm::dmat3 rotation = view_rotation(camera, 0.5 * (corners.outer + corners.inner)) * head;
        opening[e] = lid_opening(points, e, rotation);
        out.pupil_px[e] = glm::dvec2(pupils[e].pupil.x, pupils[e].pupil.y);
        out.score[e] = pupils[e].pupil.w > 0 ? double(pupils[e].pupil.z) : 0.0;
        out.eye[e] = eye_gaze(e, out.pupil_px[e], corners, rotation, m_params);
    }
    const BlinkState blink = m_blinks.update(opening, darkness);
    out.darkness[0] = darkness[0], out.darkness[1] = darkness[1];
    out.closure[0] = blink.closure[0], out.closure[1] = blink.closure[1];
    out.closed = blink.closed;
    double weight_sum = 0;
    for (int e = 0; e < kEyes; ++e) {
        const double w = out.score[e] >= m_params.min_score ? out.score[e] * (1.0 - out.closure[e]) : 0.0;
        out.yaw_deg += w * out.eye[e].yaw_deg, out.pitch_deg += w * out.eye[e].pitch_deg;
        weight_sum += w;
    }
    out.valid = weight_sum > 0;
    if (out.valid) out.yaw_deg /= weight_sum, out.pitch_deg /= weight_sum;
    else out.yaw_deg = out.pitch_deg = 0;
    if (out.closed && m_classes.closed_class >= 0) out.gaze_class = m_classes.closed_class;
    else if (out.valid) out.gaze_class = vbr::nearest_gaze_class(m_classes.open, out.yaw_deg, out.pitch_deg);
    return out;
}

}  // namespace headon::gaze
