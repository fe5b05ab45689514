#pragma once
// Per-frame gaze and blinks for the face tracker: the pupil search on the GPU (pupil_pass.h, one
// submission and one 32-byte readback), then on the CPU each eye's gaze (gaze_geometry.h), the two
// eyes combined with weights score × (1 − closure), the blink state (blink.h, which keeps a short
// history: one estimator per video) and, when classes are given, the rig's gaze class.
#include <filesystem>
#include <memory>
#include <optional>
#include <vector>

#include <glm/ext/matrix_double4x4.hpp>

#include "compute/gaze/blink.h"
#include "compute/gaze/gaze_geometry.h"
#include "compute/vbr/groundtruth_params.h"
#include "engine/gpu/context.h"
#include "engine/graph/transient_pool.h"
#include "engine/util/result.h"

namespace headon::gaze {

struct GazeEstimate {
    double yaw_deg = 0, pitch_deg = 0;  // relative to the head (studio convention); 0 when !valid
    bool valid = false;                 // some eye had a pupil with weight > 0
    double closure[2] = {0, 0};         // the subject's [left, right], 0 open .. 1 closed
    double darkness[2] = {0, 0};        // eye_darkness.h, NaN where not measured
    bool closed = false;
    glm::dvec2 pupil_px[2] = {};
    double score[2] = {0, 0};           // ring − disc luma; 0 when not found
    GazeAngles eye[2] = {};             // each eye's own gaze
    int gaze_class = -1;                // with classes: the nearest, or the closed class when closed
};

// A rig's gaze classes (RIGDIR/eyes/eyes.json: classes with id, yaw_deg, pitch_deg, closed).
struct GazeClasses {
    std::vector<vbr::GazeDirection> open;
    int closed_class = -1;
};
// Errors name the file: missing, not JSON, no class array.
Result<GazeClasses> load_gaze_classes(const std::filesystem::path& eyes_json);

class GazeEstimator {
public:
    // Errors: a size that is not positive.
    static Result<std::unique_ptr<GazeEstimator>> create(gpu::Context& context, int width, int height,
                                                         const GazeParams& params = {});
    void set_classes(GazeClasses classes) { m_classes = std::move(classes); }

    // `colour` must be width × height. `head_to_camera`: the head's pose from a face tracker (its
    // rotation turns the pupil offset into the head frame); nullopt: a frontal head.
    Result<GazeEstimate> estimate(const Image<glm::u8vec3>& colour, const landmarks::LandmarkPoints& points,
                                  const std::optional<glm::dmat4>& head_to_camera, const Intrinsics& camera);
    // The CPU half on its own, given the pupil search's results and each eye's darkness
    // (eye_darkness.h; NaN: not measured) — tests, other graphs.
    GazeEstimate combine(const shader::PupilResult (&pupils)[2], const std::array<double, 2>& darkness,
                         const landmarks::LandmarkPoints& points, const std::optional<glm::dmat4>& head_to_camera,
                         const Intrinsics& camera);
    void reset() { m_blinks.reset(); }
    double last_gpu_ms() const { return m_gpu_ms; }

private:
    GazeEstimator(gpu::Context& context, int width, int height, const GazeParams& params)
        : m_context(context), m_pool(context), m_width(width), m_height(height), m_params(params), m_blinks(params) {}

    gpu::Context& m_context;
    graph::TransientPool m_pool;
    int m_width, m_height;
    GazeParams m_params;
    BlinkDetector m_blinks;
    GazeClasses m_classes;
    std::vector<uint32_t> m_words;
    double m_gpu_ms = 0;
};

}  // namespace headon::gaze
