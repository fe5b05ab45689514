// The eye insertion on the CPU (compute/reenact/eye_warp.h, eye_insertion.h): the warp's double
// reference against a closed form (a crop plane seen fronto-parallel at one crop pixel per output
// pixel reproduces the texture, whatever rigid motion carried it there), the lids' minimum opening,
// the class blend schedule, and eyes.json errors that name the file.
#include <gtest/gtest.h>

#include <fstream>

#include <glm/gtc/matrix_transform.hpp>

#include "compute/reenact/eye_insertion.h"
#include "compute/reenact/eye_warp.h"
#include "engine/io/image_write.h"
#include "temp_dir.h"

using namespace headon;
using namespace headon::reenact;

namespace {

constexpr int kW = 320, kH = 240, kCropW = 64, kCropH = 24, kOffsetX = 100, kOffsetY = 90;
const Intrinsics kCamera{.fx = 500, .fy = 500, .cx = 160, .cy = 120, .width = kW, .height = kH};

// Head → camera: a turn of 0.4 rad and a shift; the crop is defined in the head frame so that this
// motion puts it fronto-parallel at 0.5 m, where 1 mm of plane is one pixel (fx / z = 1000 px/m)
// and crop pixel (i, j) lands on output pixel (100 + i, 90 + j).
glm::dmat4 head_motion() {
    glm::dmat4 m = glm::rotate(glm::dmat4(1.0), 0.4, glm::normalize(glm::dvec3(0.2, 1.0, -0.3)));
    m[3] = glm::dvec4(0.03, -0.02, 0.1, 1.0);
    return m;
}

eyes::EyeCropGeometry crop_in_head(const glm::dmat4& colour_from_head) {
    const glm::dmat4 head_from_colour = glm::inverse(colour_from_head);
    const glm::dvec3 centre_c((kOffsetX + kCropW / 2.0 - kCamera.cx) / 1000.0, (kOffsetY + kCropH / 2.0 - kCamera.cy) / 1000.0, 0.5);
    eyes::EyeCropGeometry crop;
    crop.center = glm::dvec3(head_from_colour * glm::dvec4(centre_c, 1.0));
    crop.x_axis = glm::dmat3(head_from_colour) * glm::dvec3(1, 0, 0);
    crop.y_axis = glm::dmat3(head_from_colour) * glm::dvec3(0, 1, 0);
    crop.pixel_m = 0.001, crop.width = kCropW, crop.height = kCropH;
    return crop;
}

// Lid polygons centred on (116, 102) and (148, 102), 20 px wide, `open` px high.
landmarks::LandmarkPoints eye_landmarks(double open) {
    landmarks::LandmarkPoints p{};
    const double xs[6] = {-10, -4, 4, 10, 4, -4}, ys[6] = {0, -0.5, -0.5, 0, 0.5, 0.5};
    for (int e = 0; e < 2; ++e)
        for (int i = 0; i < 6; ++i) p[size_t(36 + 6 * e + i)] = glm::dvec2(116 + 32 * e + xs[i], 102 + open * ys[i]);
    return p;
}

std::vector<uint32_t> two_textures() {
    std::vector<uint32_t> t(size_t(2) * kCropW * kCropH);
    for (size_t i = 0; i < t.size(); ++i) t[i] = uint32_t((i * 37) % 256) | uint32_t((i * 11) % 256) << 8 | uint32_t((i / 7) % 256) << 16 | 255u << 24;
    return t;
}

}  // namespace

TEST(EyeWarpReference, FrontoParallelCropReproducesTheTexture) {
    const glm::dmat4 motion = head_motion();
    // Factors stated here (not the defaults), so the region's size below is this test's own.
    const EyeWarpParams params{.core_enlarge = 1.15, .band_enlarge = 1.6, .min_open = 0.3};
    auto setup = eye_warp_setup(crop_in_head(motion), kCamera, motion, eye_landmarks(8), 2, params);
    ASSERT_TRUE(setup.has_value());
    setup->class_current = setup->class_previous = 1;
    const std::vector<uint32_t> textures = two_textures();
    std::vector<uint32_t> words;
    std::vector<float> mask;
    reference::eye_warp(textures, *setup, words, mask);
    size_t compared = 0, in_core = 0, in_band = 0;
    for (uint32_t y = setup->window.y; y < setup->window.y + setup->window.height; ++y)
        for (uint32_t x = setup->window.x; x < setup->window.x + setup->window.width; ++x) {
            const int i = int(x) - kOffsetX, j = int(y) - kOffsetY;
            const uint32_t got = words[size_t(y) * kW + x];
            if (i < 0 || j < 0 || i >= kCropW || j >= kCropH) {
                EXPECT_EQ(got, 0u) << x << "," << y << " lies outside the crop";
                continue;
            }
            ++compared;
            EXPECT_EQ(got, textures[size_t(kCropW) * kCropH + size_t(j) * kCropW + size_t(i)]) << "pixel " << x << ", " << y;
            in_core += mask[size_t(y) * kW + x] == 1.0f, in_band += mask[size_t(y) * kW + x] == 0.5f;
        }
    EXPECT_GT(compared, 1000u);
    // Two hexagons of 112 px² each: a core of 2 · 1.15² · 112 = 296 px², a band of
    // 2 · (1.6² − 1.15²) · 112 = 277 px²; pixel centres of a 2–3 px wide band count within ~15 %.
    EXPECT_NEAR(double(in_core), 296.0, 0.15 * 296.0);
    EXPECT_NEAR(double(in_band), 277.0, 0.15 * 277.0);
}

TEST(EyeWarpReference, BlendWeightMixesTheTwoClasses) {
    const glm::dmat4 motion = head_motion();
    auto setup = eye_warp_setup(crop_in_head(motion), kCamera, motion, eye_landmarks(8), 2);
    ASSERT_TRUE(setup.has_value());
    setup->class_current = 1, setup->class_previous = 0, setup->weight_current = 0.25;
    const std::vector<uint32_t> t = two_textures();
    std::vector<uint32_t> words;
    std::vector<float> mask;
    reference::eye_warp(t, *setup, words, mask);
    const size_t i = 10, j = 7, pixel = size_t(kOffsetY + j) * kW + kOffsetX + i;
    for (int ch = 0; ch < 3; ++ch) {
        const double a = (t[j * kCropW + i] >> (8 * ch)) & 255u, b = (t[size_t(kCropW) * kCropH + j * kCropW + i] >> (8 * ch)) & 255u;
        EXPECT_NEAR(double((words[pixel] >> (8 * ch)) & 255u), 0.75 * a + 0.25 * b, 0.5 + 1e-9) << "channel " << ch;
    }
}

TEST(EyeWarpReference, ShutLidsAreOpenedToTheMinimum) {
    const glm::dmat4 motion = head_motion();
    auto setup = eye_warp_setup(crop_in_head(motion), kCamera, motion, eye_landmarks(0.0), 2);
    ASSERT_TRUE(setup.has_value());
    // 20 px wide → the upper and lower lid points at least 0.3 · 20 = 6 px apart.
    for (int e = 0; e < 2; ++e) {
        EXPECT_NEAR(setup->eyes[size_t(6 * e + 5)].y - setup->eyes[size_t(6 * e + 1)].y, 6.0, 1e-9);
        EXPECT_NEAR(setup->eyes[size_t(6 * e + 4)].y - setup->eyes[size_t(6 * e + 2)].y, 6.0, 1e-9);
        EXPECT_LT(setup->eyes[size_t(6 * e + 1)].y, setup->eyes[size_t(6 * e + 5)].y) << "the upper lid stays above";
    }
    // Wide open lids are left as they are.
    auto open = eye_warp_setup(crop_in_head(motion), kCamera, motion, eye_landmarks(8), 2);
    EXPECT_DOUBLE_EQ(open->eyes[1].y, 98.0);
}

TEST(EyeWarpReference, EyesOutsideTheFrameGiveNothing) {
    const glm::dmat4 motion = head_motion();
    landmarks::LandmarkPoints far = eye_landmarks(8);
    for (auto& p : far) p += glm::dvec2(1000, 0);
    EXPECT_FALSE(eye_warp_setup(crop_in_head(motion), kCamera, motion, far, 2).has_value());
}

TEST(EyeTransition, FadesOverTheFramesAndRestartsFromTheDominantClass) {
    EyeTransition t(3);
    auto b = t.next(4);
    EXPECT_EQ(b->current, 4);
    EXPECT_EQ(b->previous, 4);
    EXPECT_DOUBLE_EQ(b->weight, 1.0);
    b = t.next(7);
    EXPECT_EQ(b->current, 7);
    EXPECT_EQ(b->previous, 4);
    EXPECT_NEAR(b->weight, 1.0 / 3, 1e-12);
    b = t.next(7);
    EXPECT_NEAR(b->weight, 2.0 / 3, 1e-12);
    // A change while 7 dominates (2/3): fade from 7.
    b = t.next(2);
    EXPECT_EQ(b->current, 2);
    EXPECT_EQ(b->previous, 7);
    EXPECT_NEAR(b->weight, 1.0 / 3, 1e-12);
    // A change while 2 is still faint (1/3): fade from 7 again, not from the barely shown 2.
    b = t.next(9);
    EXPECT_EQ(b->current, 9);
    EXPECT_EQ(b->previous, 7);
    t.next(9);
    b = t.next(9);
    EXPECT_EQ(b->previous, 9);
    EXPECT_DOUBLE_EQ(b->weight, 1.0);
    EXPECT_FALSE(t.next(-1).has_value());
    b = t.next(3);  // after none: at once
    EXPECT_EQ(b->previous, 3);
    EXPECT_DOUBLE_EQ(b->weight, 1.0);
    EyeTransition at_once(1);
    at_once.next(1);
    EXPECT_DOUBLE_EQ(at_once.next(2)->weight, 1.0);
}

TEST(EyeTextures, ErrorsNameTheFile) {
    test::TempDir dir("headon_eyes");
    auto missing = load_eye_textures(dir.path());
    ASSERT_FALSE(missing);
    EXPECT_NE(missing.error().reason.find("eyes.json"), std::string::npos) << missing.error().reason;

    const nlohmann::json index = {
        {"crop", {{"center", {0, 0, 0.5}}, {"x_axis", {1, 0, 0}}, {"y_axis", {0, 1, 0}}, {"right_eye", {-0.03, 0, 0.5}}, {"left_eye", {0.03, 0, 0.5}}, {"pixel_m", 0.001}, {"width", 8}, {"height", 4}}},
        {"closed_class", 1},
        {"classes", {{{"id", 0}, {"texture", "class_00.png"}}, {{"id", 1}, {"texture", "class_01_closed.png"}}}}};
    std::ofstream(dir.path() / "eyes.json") << index.dump();
    Image<glm::u8vec3> right(8, 4, glm::u8vec3(10, 20, 30)), wrong(9, 4, glm::u8vec3(0));
    ASSERT_TRUE(io::write_png_rgb(dir.path() / "class_00.png", right));
    auto no_texture = load_eye_textures(dir.path());
    ASSERT_FALSE(no_texture);
    EXPECT_NE(no_texture.error().reason.find("class_01_closed.png"), std::string::npos) << no_texture.error().reason;
    ASSERT_TRUE(io::write_png_rgb(dir.path() / "class_01_closed.png", wrong));
    auto wrong_size = load_eye_textures(dir.path());
    ASSERT_FALSE(wrong_size);
    EXPECT_NE(wrong_size.error().reason.find("9×4"), std::string::npos) << wrong_size.error().reason;
    ASSERT_TRUE(io::write_png_rgb(dir.path() / "class_01_closed.png", right));
    auto ok = load_eye_textures(dir.path());
    ASSERT_TRUE(ok) << ok.error().reason;
    EXPECT_EQ(ok->closed_class, 1);
    EXPECT_EQ(ok->words.size(), 64u);
    EXPECT_EQ(ok->words[40], 10u | 20u << 8 | 30u << 16 | 255u << 24);
}
