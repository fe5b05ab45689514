// The eye insertion on the GPU (lavapipe in CI, validation on): the eye warp against its CPU
// reference for three seeds (what `headon conformance` runs for seed 1); a warp whose answer is
// known without the reference (a crop plane carried fronto-parallel at one crop pixel per output
// pixel reads back the texture itself); and, on a real rig (HEADON_TEST_RIG: the e2e test
// e2e.eye_insertion_rig passes the calibrated e2e rig), the rig's textures warped at a calibration
// frame's pose and cropped back by compute/eyes' own crop_eyes (the class's texture again), and the
// whole insertion into a rendered frame. With HEADON_EYES_PICTURE_DIR set, that test also writes
// the rendered frame, two classes and the closed eyes inserted (eyes_class_A_B.png) for a person to look at.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <glm/gtc/matrix_transform.hpp>

#include "../unit/face_model_fixture.h"
#include "compute/common/gpu_run.h"
#include "compute/eyes/eye_crop.h"
#include "compute/face/face_model_file.h"
#include "compute/reenact/eye_conformance.h"
#include "compute/reenact/eye_insertion.h"
#include "compute/reenact/target_face.h"
#include "compute/vbr/renderer.h"
#include "conformance_checks.h"
#include "engine/io/image_write.h"
#include "engine/util/pixel_packing.h"
#include "gpu_test_context.h"

using namespace headon;
using namespace headon::reenact;
using headon::test::gpu_context;

class EyeInsertionGpu : public headon::test::GpuTest {};

TEST_F(EyeInsertionGpu, EyeWarpConformsToTheCpuReference) {
    graph::TransientPool pool(gpu_context());
    for (uint32_t seed : {1u, 2u, 3u}) {
        const auto checks = check_eye_warp(gpu_context(), pool, seed);
        headon::test::expect_all_pass(checks, 1);
        for (const auto& c : checks) std::printf("seed %u %s: max %.3g %s %s\n", seed, c.name.c_str(), c.max_err, c.unit.c_str(), c.detail.c_str());
    }
}

TEST_F(EyeInsertionGpu, FrontoParallelCropReadsBackTheTexture) {
    // As tests/unit/test_eye_insertion.cpp: crop pixel (i, j) lands on output pixel (100 + i, 90 + j).
    const int w = 320, h = 240, cw = 64, ch = 24, ox = 100, oy = 90;
    const Intrinsics k{.fx = 500, .fy = 500, .cx = 160, .cy = 120, .width = w, .height = h};
    glm::dmat4 motion = glm::rotate(glm::dmat4(1.0), -0.5, glm::normalize(glm::dvec3(1.0, 0.3, 0.2)));
    motion[3] = glm::dvec4(-0.01, 0.04, 0.2, 1.0);
    const glm::dmat4 head_from_colour = glm::inverse(motion);
    eyes::EyeCropGeometry crop;
    crop.center = glm::dvec3(head_from_colour * glm::dvec4((ox + cw / 2.0 - k.cx) / 1000.0, (oy + ch / 2.0 - k.cy) / 1000.0, 0.5, 1.0));
    crop.x_axis = glm::dmat3(head_from_colour) * glm::dvec3(1, 0, 0), crop.y_axis = glm::dmat3(head_from_colour) * glm::dvec3(0, 1, 0);
    crop.pixel_m = 0.001, crop.width = cw, crop.height = ch;
    landmarks::LandmarkPoints lids{};
    const double xs[6] = {-10, -4, 4, 10, 4, -4}, ys[6] = {0, -4, -4, 0, 4, 4};
    for (int e = 0; e < 2; ++e)
        for (int i = 0; i < 6; ++i) lids[size_t(36 + 6 * e + i)] = glm::dvec2(116 + 32 * e + xs[i], 102 + ys[i]);
    auto setup = eye_warp_setup(crop, k, motion, lids, 2);
    ASSERT_TRUE(setup.has_value());
    std::vector<uint32_t> textures(size_t(cw) * ch);
    for (size_t i = 0; i < textures.size(); ++i) textures[i] = uint32_t((i * 53) % 256) | uint32_t((i * 29) % 256) << 8 | 99u << 16 | 255u << 24;
    graph::TransientPool pool(gpu_context());
    std::vector<uint32_t> words;
    std::vector<float> mask;
    auto ran = gpu_run::run_once(gpu_context(), pool, [&](graph::FrameGraph& graph) {
        const EyeWarpImages out = add_eye_warp(graph, gpu_run::upload(graph, "textures", textures), *setup);
        gpu_run::read_into(graph, "words", out.words, words);
        gpu_run::read_into(graph, "mask", out.mask, mask);
    });
    ASSERT_TRUE(ran) << ran.error().reason;
    ASSERT_EQ(words.size(), size_t(w) * h);
    // The pass writes the Poisson window only (the lids' band + 2 px): compare the crop inside it.
    const poisson::PoissonWindow& win = setup->window;
    const int y0 = std::max(oy, int(win.y)), y1 = std::min(oy + ch, int(win.y + win.height));
    const int x0 = std::max(ox, int(win.x)), x1 = std::min(ox + cw, int(win.x + win.width));
    size_t compared = 0, exact = 0, core = 0;
    for (int y = y0; y < y1; ++y)
        for (int x = x0; x < x1; ++x) {
            const uint32_t got = words[size_t(y) * w + x], want = textures[size_t(y - oy) * cw + size_t(x - ox)];
            ++compared;
            exact += got == want;
            for (int c = 0; c < 3; ++c) EXPECT_LE(std::abs(int((got >> (8 * c)) & 255u) - int((want >> (8 * c)) & 255u)), 1) << x << "," << y;
            core += mask[size_t(y) * w + x] == 1.0f;
        }
    EXPECT_GT(compared, 1000u);
    // At texel centres the float homography's ~1e-4 px error shifts a value by < 0.1 level.
    EXPECT_GE(double(exact), 0.99 * double(compared));
    EXPECT_GT(core, 200u);
    // Outside the crop rectangle (still in the window): nothing.
    EXPECT_EQ(words[size_t(oy + 5) * w + size_t(ox - 1)] >> 24, 0u);
    EXPECT_EQ(mask[size_t(oy + 5) * w + size_t(ox - 1)], 0.0f);
}

namespace {

const char* test_rig() { return std::getenv("HEADON_TEST_RIG"); }

struct CalibrationFrame {
    int cls = -1;
    glm::dmat4 camera_from_proxy{1.0};
};

std::vector<CalibrationFrame> calibration_frames(const std::filesystem::path& eyes_dir) {
    std::ifstream in(eyes_dir / "eyes.json");
    const nlohmann::json index = nlohmann::json::parse(in, nullptr, false);
    std::vector<CalibrationFrame> out;
    if (index.is_discarded()) return out;
    for (const auto& f : index["frames"]) {
        if (!f["class"].is_number_integer()) continue;
        CalibrationFrame c;
        c.cls = f["class"].get<int>();
        for (int r = 0; r < 4; ++r)
            for (int col = 0; col < 4; ++col) c.camera_from_proxy[col][r] = f["camera_from_proxy"][r][col].get<double>();
        out.push_back(c);
    }
    return out;
}

// Lid-like hexagons on the crop plane around its two eye centres, projected: a region that does not
// need the face model.
landmarks::LandmarkPoints plane_lids(const eyes::EyeCropGeometry& crop, const Intrinsics& k, const glm::dmat4& colour_from_head) {
    const double eye = glm::length(crop.left_eye - crop.right_eye);
    const double xs[6] = {-0.25, -0.1, 0.1, 0.25, 0.1, -0.1}, ys[6] = {0, -0.09, -0.09, 0, 0.09, 0.09};
    landmarks::LandmarkPoints p{};
    for (int e = 0; e < 2; ++e)
        for (int i = 0; i < 6; ++i) {
            const glm::dvec3 q = (e == 0 ? crop.right_eye : crop.left_eye) + eye * (xs[i] * crop.x_axis + ys[i] * crop.y_axis);
            const glm::dvec3 c(colour_from_head * glm::dvec4(q, 1.0));
            p[size_t(36 + 6 * e + i)] = glm::dvec2(k.fx * c.x / c.z + k.cx, k.fy * c.y / c.z + k.cy);
        }
    return p;
}

double rms_levels(const Image<glm::vec3>& crop, const std::vector<uint32_t>& words, size_t first, int border) {
    double sum = 0;
    size_t n = 0;
    for (int y = border; y < crop.height - border; ++y)
        for (int x = border; x < crop.width - border; ++x) {
            const glm::dvec3 d = glm::dvec3(crop.at(x, y)) * 255.0 - glm::dvec3(unpack_rgb(words[first + size_t(y) * crop.width + x]));
            sum += glm::dot(d, d) / 3.0, ++n;
        }
    return std::sqrt(sum / double(std::max<size_t>(n, 1)));
}

}  // namespace

TEST_F(EyeInsertionGpu, RigTexturesWarpedAtACalibrationPoseCropBackToThemselves) {
    if (!test_rig()) GTEST_SKIP() << "HEADON_TEST_RIG is not set (the e2e test e2e.eye_insertion_rig sets it to the calibrated e2e rig)";
    auto rig = io::open_rig_bundle(test_rig());
    ASSERT_TRUE(rig) << rig.error().reason;
    auto insertion = EyeInsertion::create(gpu_context(), *rig);
    ASSERT_TRUE(insertion) << insertion.error().reason;
    const EyeTextureSet& set = (*insertion)->textures();
    const std::vector<CalibrationFrame> frames = calibration_frames(rig->eyes_dir);
    ASSERT_FALSE(frames.empty());
    const Intrinsics& k = rig->colour;
    graph::TransientPool pool(gpu_context());
    const size_t texture_pixels = size_t(set.crop.width) * set.crop.height;
    int tried = 0;
    for (size_t f = 0; f < frames.size() && tried < 3; f += frames.size() / 3 + 1, ++tried) {
        const CalibrationFrame& frame = frames[f];
        auto setup = eye_warp_setup(set.crop, k, frame.camera_from_proxy, plane_lids(set.crop, k, frame.camera_from_proxy), 2);
        ASSERT_TRUE(setup.has_value());
        // The whole crop's box, not just the lids' window: crop_eyes reads every crop pixel's place.
        setup->window = {0, 0, uint32_t(k.width), uint32_t(k.height)};
        setup->class_current = setup->class_previous = uint32_t(frame.cls);
        std::vector<uint32_t> words;
        auto ran = gpu_run::run_once(gpu_context(), pool, [&](graph::FrameGraph& graph) {
            gpu_run::read_into(graph, "words", add_eye_warp(graph, gpu_run::upload(graph, "textures", set.words), *setup).words, words);
        });
        ASSERT_TRUE(ran) << ran.error().reason;
        Image<glm::u8vec3> warped(k.width, k.height);
        for (size_t i = 0; i < words.size(); ++i) warped.pixels[i] = unpack_rgb(words[i]);
        const Image<glm::vec3> back = eyes::crop_eyes(warped, k, set.crop, frame.camera_from_proxy);
        const double own = rms_levels(back, set.words, size_t(frame.cls) * texture_pixels, 2);
        const int other = set.closed_class >= 0 && set.closed_class != frame.cls ? set.closed_class : (frame.cls + 1) % int(set.present.size());
        const double against_other = rms_levels(back, set.words, size_t(other) * texture_pixels, 2);
        std::printf("frame %zu class %d: RMS %.2f levels against its texture, %.2f against class %d\n", f, frame.cls, own, against_other, other);
        // Two bilinear resamplings at ~1 output pixel per crop pixel blur an edge by about half a
        // pixel; the textures' iris and lid edges then differ by a few levels RMS, not tens.
        EXPECT_LT(own, 4.0) << "frame " << f;
        EXPECT_GT(against_other, 2.0 * own) << "frame " << f;
    }
}

TEST_F(EyeInsertionGpu, InsertsTwoClassesIntoARenderedFrame) {
    if (!test_rig()) GTEST_SKIP() << "HEADON_TEST_RIG is not set (the e2e test e2e.eye_insertion_rig sets it to the calibrated e2e rig)";
    std::string why;
    const auto* model_files = headon::test::converted_face_model(&why);
    if (!model_files) GTEST_SKIP() << "no face model: " << why;
    auto model = face::load_face_model(model_files->glb);
    ASSERT_TRUE(model) << model.error().reason;
    auto rig = io::open_rig_bundle(test_rig());
    ASSERT_TRUE(rig) << rig.error().reason;
    auto target = TargetFace::create(*model, *rig);
    ASSERT_TRUE(target) << target.error().reason;
    auto renderer = vbr::Renderer::create(gpu_context(), *rig);
    ASSERT_TRUE(renderer) << renderer.error().reason;
    EyeInsertionParams params;
    params.transition_frames = 2;
    auto insertion = EyeInsertion::create(gpu_context(), *rig, params);
    ASSERT_TRUE(insertion) << insertion.error().reason;
    graph::TransientPool pool(gpu_context());

    // The rig's frontal keyframe (rig.json stages.face_fit.frontal_frame, as motion_transfer.cpp
    // picks it): the whole proxy carried to where that keyframe saw the head, so the face looks at
    // the camera (the proxy's rest is the first body frame, which may see the actor from the side).
    ASSERT_TRUE(rig->info["stages"]["face_fit"].contains("frontal_frame"));
    const long frontal = rig->info["stages"]["face_fit"]["frontal_frame"].get<long>();
    const io::RigKeyframe* best = &rig->keyframes.front();
    for (const io::RigKeyframe& k : rig->keyframes)
        if (std::labs(long(k.frame) - frontal) < std::labs(long(best->frame) - frontal)) best = &k;
    body::RigPose pose;
    pose.root = glm::inverse(rig->depth_to_colour) * best->camera_from_part[size_t(io::JointId::head)];
    auto rendered = (*renderer)->render(pool, pose, vbr::RenderMode::video);
    ASSERT_TRUE(rendered) << rendered.error().reason;
    const glm::dmat4 colour_from_head =
        rig->depth_to_colour * body::reference::joint_transforms(rig->mesh.skeleton, pose)[size_t(io::JointId::head)];
    // No joint rotation: the face, like every part, moves by the root.
    const landmarks::LandmarkPoints lids = target->landmarks(pose.root, pose.expression);
    // How far the face fit's eyes (the landmarks' polygon centres) lie from the eye crop's own eye
    // centres, both in the output: what the mixed band has to hide (printed, a property of the rig).
    for (int e = 0; e < 2; ++e) {
        const glm::dvec3 c(colour_from_head * glm::dvec4(e == 0 ? (*insertion)->textures().crop.right_eye : (*insertion)->textures().crop.left_eye, 1.0));
        glm::dvec2 centre(0.0);
        for (int i = 0; i < 6; ++i) centre += lids[size_t(36 + 6 * e + i)] / 6.0;
        const glm::dvec2 crop_eye(rig->colour.fx * c.x / c.z + rig->colour.cx, rig->colour.fy * c.y / c.z + rig->colour.cy);
        std::printf("eye %d: landmarks' centre (%.1f, %.1f), the crop's eye (%.1f, %.1f): %.1f px apart\n", e, centre.x, centre.y,
                    crop_eye.x, crop_eye.y, glm::length(centre - crop_eye));
    }
    std::vector<uint32_t> frame_words;
    pack_rgba_words(rendered->colour, frame_words);

    // Class A, then B (a fade of 2 frames: B at 1/2, then whole), then the closed eyes (half, whole).
    const int a = 2, b = 12;
    const int classes[5] = {a, b, b, -1, -1};
    std::vector<std::vector<uint32_t>> outputs;
    std::vector<graph::Profile> profiles;
    for (int step = 0; step < 5; ++step) {
        graph::FrameGraph graph(&gpu_context(), &pool);
        const graph::BufferHandle in = gpu_run::upload(graph, "frame", frame_words);
        const graph::BufferHandle out = (*insertion)->add(graph, in, colour_from_head, classes[step], step >= 3, lids);
        std::vector<uint32_t> result;
        gpu_run::read_into(graph, "inserted", out, result);
        ASSERT_TRUE(graph.compile());
        ASSERT_TRUE(graph.execute());
        profiles.push_back(graph.profile());
        ASSERT_TRUE((*insertion)->last_blend().has_value()) << "step " << step;
        EXPECT_EQ((*insertion)->last_warm(), step > 0) << "step " << step;
        if (step == 1) {  // half-way from A to B
            EXPECT_EQ((*insertion)->last_blend()->current, b);
            EXPECT_EQ((*insertion)->last_blend()->previous, a);
            EXPECT_DOUBLE_EQ((*insertion)->last_blend()->weight, 0.5);
        }
        outputs.push_back(std::move(result));
    }
    EXPECT_EQ((*insertion)->last_blend()->current, (*insertion)->textures().closed_class);
    EXPECT_DOUBLE_EQ((*insertion)->last_blend()->weight, 1.0);
    const poisson::PoissonWindow window = (*insertion)->last_setup()->window;
    // Outside the window the frame is the rendered one, bit for bit; inside, A and B differ.
    size_t changed = 0, a_vs_b = 0, outside_changed = 0;
    for (int y = 0; y < rig->colour.height; ++y)
        for (int x = 0; x < rig->colour.width; ++x) {
            const size_t i = size_t(y) * rig->colour.width + x;
            const bool in = uint32_t(x) >= window.x && uint32_t(x) < window.x + window.width && uint32_t(y) >= window.y &&
                            uint32_t(y) < window.y + window.height;
            if (!in) {
                outside_changed += outputs[0][i] != frame_words[i] || outputs[2][i] != frame_words[i];
                continue;
            }
            changed += outputs[0][i] != frame_words[i];
            const glm::ivec3 d = glm::ivec3(unpack_rgb(outputs[0][i])) - glm::ivec3(unpack_rgb(outputs[2][i]));
            a_vs_b += std::max({std::abs(d.x), std::abs(d.y), std::abs(d.z)}) > 20;
        }
    std::printf("window %u×%u at (%u, %u): %zu pixels changed by class %d, %zu differ by > 20 levels between classes %d and %d\n",
                window.width, window.height, window.x, window.y, changed, a, a_vs_b, a, b);
    // The closed eyes, inside the copied core: the result's gradients are the warped closed texture's
    // (source guidance, paper §6.2), which the rendered open eyes' are not. The double reference
    // gives the warped texture; only pairs whose two pixels lie in the core and off its edge count.
    {
        const EyeWarpSetup& setup = *(*insertion)->last_setup();
        std::vector<uint32_t> warped;
        std::vector<float> mask;
        reference::eye_warp((*insertion)->textures().words, setup, warped, mask);
        const int w = rig->colour.width;
        auto core = [&](int x, int y) {
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx)
                    if (mask[size_t(y + dy) * w + size_t(x + dx)] < 1.0f) return false;
            return true;
        };
        double inserted = 0, rendered = 0;
        size_t pairs = 0;
        for (uint32_t y = window.y + 1; y + 1 < window.y + window.height; ++y)
            for (uint32_t x = window.x + 1; x + 2 < window.x + window.width; ++x) {
                if (!core(int(x), int(y)) || !core(int(x) + 1, int(y))) continue;
                const size_t p = size_t(y) * w + x, q = p + 1;
                const glm::dvec3 source = glm::dvec3(unpack_rgb(warped[p])) - glm::dvec3(unpack_rgb(warped[q]));
                const glm::dvec3 out = glm::dvec3(unpack_rgb(outputs[4][p])) - glm::dvec3(unpack_rgb(outputs[4][q]));
                const glm::dvec3 before = glm::dvec3(unpack_rgb(frame_words[p])) - glm::dvec3(unpack_rgb(frame_words[q]));
                inserted += glm::length(out - source), rendered += glm::length(before - source), ++pairs;
            }
        inserted /= double(std::max<size_t>(pairs, 1)), rendered /= double(std::max<size_t>(pairs, 1));
        std::printf("closed eyes, %zu core pairs: mean |grad - texture grad| %.2f levels inserted, %.2f rendered\n", pairs,
                    inserted, rendered);
        EXPECT_GT(pairs, 50u);
        // Not 0: the result is the texture plus a harmonic correction that fits it to the frame
        // around the region, whose gradient is the boundary mismatch spread over the region (and
        // 8-bit rounding). Measured 1.4–2.8 levels against 41–53 for the rendered eyes on rig1–3
        // of /work/data and a fresh actor-4 rig: the bar is a fifth of the rendered eyes'.
        EXPECT_LT(inserted, 0.2 * rendered);
    }
    EXPECT_EQ(outside_changed, 0u);
    EXPECT_GT(changed, 100u);
    EXPECT_GT(a_vs_b, 20u);  // the irises moved
    // GPU timestamps of the insertion's passes (the frame upload and readback left out).
    for (size_t step = 0; step < profiles.size(); ++step)
        std::printf("step %zu: reenact.eye_warp %.3f ms, eyes.poisson.* %.3f ms (%zu passes), graph total %.3f ms\n", step,
                    profiles[step].stage_ms("reenact.eye_warp"), profiles[step].stage_ms("eyes.poisson."),
                    size_t(std::count_if(profiles[step].passes.begin(), profiles[step].passes.end(),
                                         [](const graph::PassTiming& t) { return t.name.rfind("eyes.poisson.", 0) == 0; })),
                    profiles[step].total_ms());

    if (const char* dir = std::getenv("HEADON_EYES_PICTURE_DIR")) {
        const int w = rig->colour.width, h = rig->colour.height;
        Image<glm::u8vec3> sheet(4 * w, h);
        const std::vector<uint32_t>* panels[4] = {&frame_words, &outputs[0], &outputs[2], &outputs[4]};
        for (int p = 0; p < 4; ++p)
            for (int y = 0; y < h; ++y)
                for (int x = 0; x < w; ++x) sheet.at(p * w + x, y) = unpack_rgb((*panels[p])[size_t(y) * w + x]);
        const std::filesystem::path file = std::filesystem::path(dir) / ("eyes_class_" + std::to_string(a) + "_" + std::to_string(b) + ".png");
        ASSERT_TRUE(io::write_png_rgb(file, sheet));
        std::printf("wrote %s (rendered | class %d | class %d | closed)\n", file.c_str(), a, b);
    }
}
