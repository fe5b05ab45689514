// The push–pull reference (compute/vbr/field_extension_reference.h) on cases small enough to work
// out by hand, so that it cannot share a bug with the shaders it checks.
#include <cmath>

#include <gtest/gtest.h>

#include "compute/vbr/field_extension_reference.h"

using namespace headon;
using vbr::FieldExtent;

TEST(FieldExtensionReference, LevelsHalveWithCeilingDownToOnePixel) {
    const auto sizes = vbr::field_levels({640, 480, 3});
    ASSERT_EQ(sizes.size(), 11u);  // 640×480 320×240 … 3×2 2×1 1×1
    EXPECT_EQ(sizes[8], glm::uvec2(3, 2));
    EXPECT_EQ(sizes[9], glm::uvec2(2, 1));
    EXPECT_EQ(sizes[10], glm::uvec2(1, 1));
    const auto odd = vbr::field_levels({37, 23, 1});
    ASSERT_EQ(odd.size(), 7u);  // 37×23 19×12 10×6 5×3 3×2 2×1 1×1
    EXPECT_EQ(odd[1], glm::uvec2(19, 12));
    EXPECT_EQ(odd[4], glm::uvec2(3, 2));
    EXPECT_EQ(vbr::field_levels({1, 1, 1}).size(), 1u);
    EXPECT_EQ(vbr::field_levels({1, 5, 1}).size(), 4u);  // 1×5 1×3 1×2 1×1
}

TEST(FieldExtensionReference, BadExtentsAreRefusedWithTheirSize) {
    EXPECT_FALSE(vbr::check_field({0, 4, 1}, 0).ok());
    EXPECT_FALSE(vbr::check_field({4, 4, 0}, 0).ok());
    auto wrong = vbr::check_field({4, 4, 2}, 31);
    ASSERT_FALSE(wrong.ok());
    EXPECT_NE(wrong.error().reason.find("4×4×2"), std::string::npos) << wrong.error().reason;
    EXPECT_TRUE(vbr::check_field({4, 4, 2}, 32).ok());
}

// 4×1 with its ends known: level 1 = [a, b], level 2 = (a+b)/2. Pixel 1 lies at coarse position
// 1/4 (¾ a + ¼ b), pixel 2 at ¾ (¼ a + ¾ b): linear between the two known pixels.
TEST(FieldExtensionReference, TwoKnownEndsAreJoinedBilinearly) {
    const glm::dvec3 a(1, 2, 3), b(5, -6, 7);
    const std::vector<glm::dvec4> field{{a, 1.0}, {NAN, NAN, NAN, 0.0}, {0, 0, 0, 0.0}, {b, 1.0}};
    const auto pulled = vbr::reference::pull_levels(field, {4, 1, 1});
    ASSERT_EQ(pulled.size(), 3u);
    EXPECT_EQ(pulled[1].values[0], glm::dvec4(a, 1.0));
    EXPECT_EQ(pulled[1].values[1], glm::dvec4(b, 1.0));
    EXPECT_EQ(pulled[2].values[0], glm::dvec4(0.5 * (a + b), 1.0));  // Σw = 2, clamped to 1
    const auto out = vbr::reference::extend_field(field, {4, 1, 1});
    EXPECT_EQ(out[0], glm::dvec4(a, 1.0));
    EXPECT_EQ(out[1], glm::dvec4(0.75 * a + 0.25 * b, 1.0));
    EXPECT_EQ(out[2], glm::dvec4(0.25 * a + 0.75 * b, 1.0));
    EXPECT_EQ(out[3], glm::dvec4(b, 1.0));
}

// A partly known pixel blends its value with what the coarser levels say there:
// pixel 0 = (2, w ½), pixel 1 = (6, w 1). Level 1: v = (½·2 + 6)/1.5 = 14/3, w = 1 (Σw = 1.5).
// Pixel 0: ½·2 + ½·14/3 = 10/3; pixel 1 keeps 6.
TEST(FieldExtensionReference, APartlyKnownPixelBlendsWithTheCoarserLevel) {
    const std::vector<glm::dvec4> field{{2, 0, 0, 0.5}, {6, 0, 0, 1.0}};
    const auto out = vbr::reference::extend_field(field, {2, 1, 1});
    EXPECT_NEAR(out[0].x, 10.0 / 3.0, 1e-12);
    EXPECT_EQ(out[0].w, 1.0);
    EXPECT_EQ(out[1], glm::dvec4(6, 0, 0, 1.0));
}

// Odd border: 3×1 with pixel 2 known. Level 1 is 2×1: [unknown, (v at 2)], pixel 2's parent has one
// child. Everything becomes that value; an empty second layer stays 0.
TEST(FieldExtensionReference, OddBordersAndEmptyLayers) {
    std::vector<glm::dvec4> field(6, glm::dvec4(NAN, NAN, NAN, 0.0));
    field[2] = glm::dvec4(4, 5, 6, 1.0);
    const auto out = vbr::reference::extend_field(field, {3, 1, 2});
    for (int i = 0; i < 3; ++i) EXPECT_EQ(out[size_t(i)], glm::dvec4(4, 5, 6, 1.0)) << i;
    for (int i = 3; i < 6; ++i) EXPECT_EQ(out[size_t(i)], glm::dvec4(0.0)) << i;
}

// A 1 × 1 field is its own coarsest level: known stays, partly known becomes fully known, and
// weights above 1 count as 1.
TEST(FieldExtensionReference, OnePixel) {
    EXPECT_EQ(vbr::reference::extend_field({{1, 2, 3, 0.25}}, {1, 1, 1})[0], glm::dvec4(1, 2, 3, 1.0));
    EXPECT_EQ(vbr::reference::extend_field({{1, 2, 3, 7.0}}, {1, 1, 1})[0], glm::dvec4(1, 2, 3, 1.0));
    EXPECT_EQ(vbr::reference::extend_field({{NAN, 2, 3, 0.0}}, {1, 1, 1})[0], glm::dvec4(0.0));
}
