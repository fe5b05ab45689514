// The studio's eyes look like eyes (compute/synth): rendered straight ahead, each eye shows white
// sclera either side of the iris, and for gaze turned ±20° the rendered pupil's centre lies on the
// ground truth's pupil (the projected cornea apex), in both eyes, for several actors. The actor is
// rendered directly (no sensor noise), frontal and still, with the studio's own geometry, textures
// and eye posing.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "../unit/face_model_fixture.h"
#include "compute/synth/actor_renderer.h"
#include "compute/synth/studio.h"
#include "compute/synth/textures.h"
#include "gpu_test_context.h"

using namespace headon;
using headon::test::gpu_context;

class SynthEyes : public headon::test::GpuTest {};

namespace {

glm::dvec2 project(const Intrinsics& k, const glm::dvec3& p) { return {k.fx * p.x / p.z + k.cx, k.fy * p.y / p.z + k.cy}; }

struct EyeView {
    const synth::RenderedFrame* frame;
    Intrinsics k;
    uint32_t first, count;  // the eyeball mesh's triangle ids

    bool on_eyeball(int x, int y) const {
        if (x < 0 || y < 0 || x >= k.width || y >= k.height) return false;
        const uint32_t id = frame->triangle[size_t(y) * k.width + x];
        return id >= first && id < first + count;
    }
    double luma(int x, int y) const {
        const uint32_t c = frame->colour[size_t(y) * k.width + x];
        return (0.299 * (c & 255) + 0.587 * ((c >> 8) & 255) + 0.114 * ((c >> 16) & 255)) / 255.0;
    }
    // The pixel under an image point (pixel centres at +0.5).
    glm::ivec2 pixel(const glm::dvec2& p) const { return {int(std::floor(p.x)), int(std::floor(p.y))}; }
};

// A point on the eyeball's shell `angle_deg` from its rest axis, toward the head's +x (sign > 0)
// or −x, at the cornea apex's distance from the centre, posed.
glm::dvec3 shell_point(const synth::EyeRig& eye, const glm::dmat4& pose, double angle_deg, double sign) {
    const glm::dvec3 side = glm::normalize(glm::cross(eye.axis, glm::dvec3(0, 1, 0))) * sign;  // ⟂ axis, horizontal
    const double a = angle_deg * M_PI / 180.0, r = glm::length(eye.pupil_rest - eye.centre);
    return glm::dvec3(pose * glm::dvec4(eye.centre + r * (std::cos(a) * eye.axis + std::sin(a) * side), 1.0));
}

}  // namespace

TEST_F(SynthEyes, WhiteScleraBesideTheIrisAndThePupilWhereTheTruthSays) {
    HEADON_REQUIRE_FACE_MODEL(face);
    const face::FaceModel& model = face->model;
    const Intrinsics k = synth::sensor_preset("xtion")->intrinsics;
    const std::vector<std::string> names(model.target_names.begin() + model.identity_count, model.target_names.end());
    double worst_offset = 0, worst_ratio = 1e9;
    for (uint64_t seed = 1; seed <= 5; ++seed) {
        const synth::Actor actor = synth::make_actor(seed, model.identity_count);
        const synth::PosedFace posed(model, actor.identity);
        const synth::ActorGeometry g = synth::build_actor_geometry(actor, posed, k);
        const synth::ActorTextures textures = synth::paint_textures(actor, g, posed, 2);
        auto renderer = synth::ActorRenderer::create(gpu_context(), model, actor, g, textures, k);
        ASSERT_TRUE(renderer.ok()) << renderer.error().reason;
        // A frontal, still actor with a neutral face (the eye-calibration scenario's first frame
        // has the eyes open: no blink starts before 5 % of the sequence).
        synth::FrameState state = synth::animate(synth::Scenario::eye_calibration, seed, 0, 300, 30.0, names, g.skeleton);
        ASSERT_EQ(state.eye_closure[0], 0.0);
        for (const double yaw : {0.0, -20.0, 20.0}) {
            state.gaze_yaw_deg = yaw, state.gaze_pitch_deg = 0;
            synth::FrameGeometry frame;
            frame.bones = synth::bone_poses(state, g.skeleton);
            const glm::dmat3 gaze = synth::gaze_rotation(yaw, 0.0);
            for (size_t e = 0; e < 2; ++e) frame.eye_poses[e] = synth::eye_pose(g.eyes[e], frame.bones.head, gaze);
            synth::pose_hair(g.hair, posed, state.expression, frame.bones.head, frame.hair_positions, frame.hair_normals);
            synth::pose_body(g.body, posed, state.expression, frame.bones, frame.body_positions, frame.body_normals);
            synth::RenderedFrame rendered;
            ASSERT_TRUE(renderer.value()->render(state, frame, false, rendered).ok());
            for (size_t e = 0; e < 2; ++e) {
                const synth::Mesh mesh = e == 0 ? synth::Mesh::eye_left : synth::Mesh::eye_right;
                const EyeView view{&rendered, k, renderer.value()->offset(mesh), renderer.value()->triangle_count(mesh)};
                const synth::EyeRig& eye = g.eyes[e];
                const glm::dmat4& pose = frame.eye_poses[e];
                const glm::dvec2 truth = project(k, glm::dvec3(pose * glm::dvec4(eye.pupil_rest, 1.0)));
                const double iris_deg = actor.eyes.iris_radius_deg;
                // The iris between pupil and limbus, either side (where the lids leave it visible),
                // as the reference for "dark".
                double iris_luma = 0;
                int iris_samples = 0;
                for (const double sign : {-1.0, 1.0}) {
                    const glm::ivec2 q = view.pixel(project(k, shell_point(eye, pose, 0.65 * iris_deg, sign)));
                    if (view.on_eyeball(q.x, q.y)) iris_luma += view.luma(q.x, q.y), ++iris_samples;
                }
                ASSERT_GT(iris_samples, 0) << "seed " << seed << " eye " << e << " yaw " << yaw << ": the iris is covered";
                iris_luma /= iris_samples;
                // The rendered pupil's centre: pixels on the eyeball within a pixel and a half of the
                // pupil's rim around the truth, weighted by how much darker than the iris they are
                // (not wider: the limbus is dark too, and the lids hide its top).
                const double reach = glm::length(project(k, shell_point(eye, pose, actor.eyes.pupil_radius_deg, 1.0)) - truth) + 1.5;
                glm::dvec2 sum(0.0);
                double weight = 0;
                for (int y = int(truth.y - reach) - 1; y <= int(truth.y + reach) + 1; ++y)
                    for (int x = int(truth.x - reach) - 1; x <= int(truth.x + reach) + 1; ++x) {
                        if (!view.on_eyeball(x, y) || glm::length(glm::dvec2(x + 0.5, y + 0.5) - truth) > reach) continue;
                        const double w = std::max(0.0, 0.5 * iris_luma - view.luma(x, y));
                        sum += w * glm::dvec2(x + 0.5, y + 0.5);
                        weight += w;
                    }
                ASSERT_GT(weight, 0.0) << "seed " << seed << " eye " << e << " yaw " << yaw << ": no pupil darker than the iris";
                const glm::ivec2 at = view.pixel(truth);
                EXPECT_LT(view.luma(at.x, at.y), 0.5 * iris_luma) << "seed " << seed << " eye " << e << " yaw " << yaw << ": the truth's pupil is not dark";
                const glm::dvec2 centre = sum / weight;
                const double offset = glm::length(centre - truth);
                std::printf("seed %llu eye %zu yaw %+5.1f: truth (%.2f, %.2f), rendered pupil centre offset (%+.2f, %+.2f) px; iris luma %.3f\n",
                            (unsigned long long)seed, e, yaw, truth.x, truth.y, centre.x - truth.x, centre.y - truth.y, iris_luma);
                EXPECT_LT(offset, 0.5) << "seed " << seed << " eye " << e << " yaw " << yaw;
                worst_offset = std::max(worst_offset, offset);
                if (yaw != 0.0) continue;
                // Looking ahead: white sclera either side of the iris, in the lid opening (the
                // brightest eyeball pixel 4–14° outside the limbus; the nasal side shows less).
                for (const double sign : {-1.0, 1.0}) {
                    double sclera = -1;
                    for (double a = iris_deg + 4.0; a <= iris_deg + 14.0; a += 1.0) {
                        const glm::ivec2 q = view.pixel(project(k, shell_point(eye, pose, a, sign)));
                        if (view.on_eyeball(q.x, q.y)) sclera = std::max(sclera, view.luma(q.x, q.y));
                    }
                    ASSERT_GE(sclera, 0.0) << "seed " << seed << " eye " << e << ": the lids cover the sclera";
                    const double ratio = sclera / std::max(iris_luma, 1e-3);
                    std::printf("  sclera toward %sx: luma %.3f, %.1f× the iris\n", sign > 0 ? "+" : "-", sclera, ratio);
                    EXPECT_GT(ratio, 1.6) << "seed " << seed << " eye " << e << ": no white beside the iris";
                    worst_ratio = std::min(worst_ratio, ratio);
                }
            }
        }
    }
    std::printf("worst pupil offset %.2f px, darkest sclera %.1f× the iris\n", worst_offset, worst_ratio);
}
