#include "compute/gaze/gaze_conformance.h"

#include <cmath>
#include <random>

#include "compute/common/gpu_run.h"
#include "compute/gaze/gaze_reference.h"
#include "compute/gaze/pupil_pass.h"
#include "engine/util/pixel_packing.h"

namespace headon::gaze {

namespace {

constexpr int k_width = 160, k_height = 120;

struct EyeScene {
    std::vector<uint32_t> rgba;
    landmarks::LandmarkPoints points{};
};

// Two eyes: landmarks placed on an ellipse-like lid outline, the image painted from the same
// polygon (sclera inside, skin outside) with an iris disc clipped to it.
EyeScene make_scene(std::mt19937& rng) {
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    std::normal_distribution<double> noise(0.0, 4.0);
    EyeScene s;
    Image<glm::u8vec3> image(k_width, k_height);
    struct Eye { glm::dvec2 centre; double width, opening, tilt; glm::dvec2 iris; double iris_r; };
    Eye eyes[2];
    for (int e = 0; e < 2; ++e) {
        Eye& y = eyes[e];
        y.width = 22 + 16 * unit(rng);
        y.centre = {e == 0 ? 108 + 8 * unit(rng) : 52 - 8 * unit(rng), 55 + 10 * unit(rng)};
        y.opening = (0.25 + 0.2 * unit(rng)) * y.width;
        y.tilt = 0.15 * (unit(rng) - 0.5);
        y.iris_r = 0.2 * y.width;
        y.iris = y.centre + glm::dvec2((unit(rng) - 0.5) * 0.4 * y.width, (unit(rng) - 0.5) * 0.3 * y.width);
        // iBUG roles: outer, upper0, upper1, inner, lower0, lower1 (eye_landmarks); x runs outward for eye 0.
        const double dir = e == 0 ? 1.0 : -1.0;
        const glm::dvec2 along(std::cos(y.tilt) * dir, std::sin(y.tilt)), up(std::sin(y.tilt), -std::cos(y.tilt));
        const EyeLandmarks l = eye_landmarks(e);
        const double h = 0.5 * y.opening;
        s.points[l.outer] = y.centre + 0.5 * y.width * along;
        s.points[l.upper0] = y.centre + 0.18 * y.width * along + h * up;
        s.points[l.upper1] = y.centre - 0.18 * y.width * along + h * up;
        s.points[l.inner] = y.centre - 0.5 * y.width * along;
        s.points[l.lower0] = y.centre - 0.18 * y.width * along - 0.8 * h * up;
        s.points[l.lower1] = y.centre + 0.18 * y.width * along - 0.8 * h * up;
    }
    const PupilRegions regions = make_pupil_regions(s.points, GazeParams{});
    for (int j = 0; j < k_height; ++j)
        for (int i = 0; i < k_width; ++i) {
            const glm::dvec2 p(i + 0.5, j + 0.5);
            glm::dvec3 c(200, 150, 130);  // skin
            for (int e = 0; e < 2; ++e)
                if (reference::inside_lids(regions.eyes[e], p))
                    c = glm::length(p - eyes[e].iris) < eyes[e].iris_r ? glm::dvec3(60, 45, 35) : glm::dvec3(235, 230, 225);
            for (int k = 0; k < 3; ++k) c[k] = std::clamp(c[k] + 2.0 * noise(rng), 0.0, 255.0);
            image.pixels[size_t(j) * k_width + size_t(i)] = glm::u8vec3(glm::round(c));
        }
    pack_rgba_words(image, s.rgba);
    return s;
}

}  // namespace

std::vector<conformance::Check> check_gaze_kernels(gpu::Context& context, graph::TransientPool& pool, uint32_t seed) {
    conformance::ErrorStats score_err, position_err;
    std::mt19937 rng(seed * 104729u + 11u);
    size_t mismatched = 0, compared = 0;
    for (int scene_index = 0; scene_index < 3; ++scene_index) {
        const EyeScene scene = make_scene(rng);
        const PupilRegions regions = make_pupil_regions(scene.points, GazeParams{});
        std::vector<float> scores;
        std::vector<shader::PupilResult> results;
        auto ran = gpu_run::run_once(context, pool, [&](graph::FrameGraph& graph) {
            const auto words = gpu_run::upload(graph, "gaze.conformance.colour", scene.rgba);
            const PupilSearch search = add_pupil_search(graph, words, k_width, k_height, regions);
            gpu_run::read_into(graph, "gaze.conformance.scores", search.scores, scores);
            gpu_run::read_into(graph, "gaze.conformance.pupils", search.results, results);
        });
        if (!ran || scores.size() != regions.candidates || results.size() != 2) {
            const std::string why = ran ? "the GPU returned the wrong number of values" : ran.error().reason;
            return {{"gaze.pupil_score", INFINITY, INFINITY, 1e-5, false, "luma", why},
                    {"gaze.pupil_select", INFINITY, INFINITY, 2e-3, false, "px", why}};
        }
        const std::vector<double> expected = reference::pupil_scores(scene.rgba, k_width, k_height, regions);
        for (size_t k = 0; k < expected.size(); ++k) {
            const bool valid_cpu = expected[k] > -0.5, valid_gpu = scores[k] > -0.5f;
            if (valid_cpu != valid_gpu) ++mismatched;
            score_err.add(valid_cpu == valid_gpu ? double(scores[k]) - expected[k] : 1.0);
        }
        const auto pupils = reference::select_pupils(expected, regions);
        for (int e = 0; e < 2; ++e) {
            if (!pupils[e].found) {
                position_err.add(results[e].pupil.w > 0 ? 1.0 : 0.0);
                continue;
            }
            if (pupils[e].score - pupils[e].runner_up <= 1e-4) continue;
            ++compared;
            position_err.add(results[e].pupil.w > 0 ? glm::length(glm::dvec2(results[e].pupil.x, results[e].pupil.y) - pupils[e].position)
                                                    : INFINITY);
        }
    }
    return {score_err.check("gaze.pupil_score", 1e-5, "luma",
                            std::to_string(score_err.count()) + " candidates in 3 scenes, " + std::to_string(mismatched) + " valid on one side only"),
            position_err.check("gaze.pupil_select", 2e-3, "px", std::to_string(compared) + " pupils with a clear best candidate")};
}

}  // namespace headon::gaze
