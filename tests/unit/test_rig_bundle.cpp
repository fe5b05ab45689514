// The rig bundle (engine/io/rig_bundle.h, rig_glb.h): a small rig written and read back exactly
// (positions to float rounding after the rest-expression shift), refused when broken, and written
// atomically (a failed write leaves the previous folder).
#include <gtest/gtest.h>

#include <fstream>

#include "engine/io/rig_bundle.h"
#include "engine/io/sequence_json.h"
#include "tests/unit/temp_dir.h"

namespace headon {
namespace {

io::RigMesh small_rig() {
    io::RigMesh rig;
    for (int i = 0; i < 6; ++i) {
        rig.proxy.positions.emplace_back(0.01f * float(i), 0.02f * float(i % 3), 0.8f);
        rig.proxy.normals.emplace_back(0.0f, 0.0f, -1.0f);
        rig.proxy.colors.emplace_back(uint8_t(10 * i), 20, 30);
        rig.skin.emplace_back(i < 2 ? glm::vec3(1, 0, 0) : i < 4 ? glm::vec3(0.25f, 0.75f, 0) : glm::vec3(0, 0.5f, 0.5f));
    }
    rig.proxy.triangles = {{0, 1, 2}, {2, 3, 4}, {3, 4, 5}};
    rig.morphs.names = {"jawOpen", "eyeBlink_L"};
    rig.morphs.rest_weights = {0.1, 0.0};
    rig.morphs.vertices = {3, 5};
    rig.morphs.deltas = {{0, 0.01f, 0}, {0, 0.02f, 0}, {0.001f, 0, 0}, {0, 0, 0.003f}};
    rig.skeleton.rest_positions = {glm::dvec3(0, 0.3, 0.8), glm::dvec3(0, 0.13, 0.81), glm::dvec3(0, 0.03, 0.8)};
    rig.masks["face"] = {0, 0, 0.5f, 1, 1, 1};
    rig.masks["head"] = {0, 0, 0, 0.25f, 1, 1};
    return rig;
}

TEST(RigBundle, GlbRoundTripsEveryPart) {
    test::TempDir dir;
    const io::RigMesh rig = small_rig();
    ASSERT_TRUE(io::write_rig_glb(dir.path() / "rig.glb", rig));
    auto back = io::read_rig_glb(dir.path() / "rig.glb");
    ASSERT_TRUE(back) << back.error().reason;
    ASSERT_EQ(back->proxy.positions.size(), rig.proxy.positions.size());
    for (size_t v = 0; v < rig.proxy.positions.size(); ++v) {
        EXPECT_NEAR(glm::distance(back->proxy.positions[v], rig.proxy.positions[v]), 0.0f, 1e-6f) << v;
        EXPECT_EQ(back->skin[v], rig.skin[v]);
        EXPECT_EQ(back->proxy.colors[v], rig.proxy.colors[v]);
    }
    EXPECT_EQ(back->proxy.triangles, rig.proxy.triangles);
    EXPECT_EQ(back->morphs.names, rig.morphs.names);
    EXPECT_EQ(back->morphs.rest_weights, rig.morphs.rest_weights);
    EXPECT_EQ(back->morphs.vertices, rig.morphs.vertices);
    EXPECT_EQ(back->morphs.deltas, rig.morphs.deltas);
    EXPECT_EQ(back->masks, rig.masks);
    for (size_t j = 0; j < io::joint_count; ++j)
        EXPECT_NEAR(glm::distance(back->skeleton.rest_positions[j], rig.skeleton.rest_positions[j]), 0.0, 1e-12);
}

TEST(RigBundle, GlbRefusesBrokenRigs) {
    test::TempDir dir;
    io::RigMesh rig = small_rig();
    rig.skin[2] = glm::vec3(0.5f, 0.0f, 0.0f);
    auto written = io::write_rig_glb(dir.path() / "rig.glb", rig);
    ASSERT_FALSE(written);
    EXPECT_NE(written.error().reason.find("vertex 2"), std::string::npos) << written.error().reason;
    EXPECT_FALSE(std::filesystem::exists(dir.path() / "rig.glb"));
    rig = small_rig();
    rig.morphs.vertices = {5, 3};
    EXPECT_FALSE(io::write_rig_glb(dir.path() / "rig.glb", rig));
    // A truncated file is refused with its name.
    ASSERT_TRUE(io::write_rig_glb(dir.path() / "rig.glb", small_rig()));
    const auto size = std::filesystem::file_size(dir.path() / "rig.glb");
    std::filesystem::resize_file(dir.path() / "rig.glb", size / 2);
    auto back = io::read_rig_glb(dir.path() / "rig.glb");
    ASSERT_FALSE(back);
    EXPECT_NE(back.error().reason.find("rig.glb"), std::string::npos) << back.error().reason;
}

TEST(RigBundle, FolderIsWrittenWholeAndReplacedOnlyWhenItIsARig) {
    test::TempDir dir;
    const std::filesystem::path frame = dir.path() / "000007.png";
    { std::ofstream(frame) << "not really a png, copied byte for byte"; }
    Image<uint8_t> alpha(4, 3, 255);
    Image<glm::u8vec3> background(4, 3, glm::u8vec3(10, 20, 30));
    io::RigBundleWrite bundle{.mesh = small_rig()};
    bundle.background = &background;
    io::RigKeyframe key;
    key.frame = 7;
    key.timestamp_us = 233333;
    key.color = frame;
    key.camera_from_part[2][3] = glm::dvec4(0.01, 0, 0, 1);
    bundle.keyframes = {key};
    bundle.alphas = {&alpha};
    const nlohmann::json camera = {{"width", 4}, {"height", 3}, {"fx", 5.0}, {"fy", 5.0}, {"cx", 2.0}, {"cy", 1.5}};
    bundle.info = {{"provenance", {{"body", "somewhere"}}},
                   {"color_camera", camera},
                   {"depth_camera", camera},
                   {"depth_to_color", io::rigid_rows_json(glm::dmat4(1.0))}};
    const std::filesystem::path rig_dir = dir.path() / "rig";
    ASSERT_TRUE(io::write_rig_bundle(rig_dir, bundle));
    auto rig = io::open_rig_bundle(rig_dir);
    ASSERT_TRUE(rig) << rig.error().reason;
    ASSERT_EQ(rig->keyframes.size(), 1u);
    EXPECT_EQ(rig->keyframes[0].frame, 7u);
    EXPECT_EQ(rig->keyframes[0].camera_from_part[2][3].x, 0.01);
    EXPECT_EQ(rig->info["provenance"]["body"], "somewhere");
    EXPECT_TRUE(std::filesystem::exists(rig->keyframes[0].alpha));
    EXPECT_TRUE(std::filesystem::exists(rig->background));
    EXPECT_EQ(rig->colour.width, 4);
    EXPECT_EQ(rig->colour.cy, 1.5);

    // A failing write (the keyframe's colour is missing) leaves the old rig as it was, and nothing partial.
    bundle.keyframes[0].color = dir.path() / "missing.png";
    auto failed = io::write_rig_bundle(rig_dir, bundle);
    ASSERT_FALSE(failed);
    EXPECT_NE(failed.error().reason.find("missing.png"), std::string::npos) << failed.error().reason;
    EXPECT_TRUE(io::open_rig_bundle(rig_dir));
    size_t entries = 0;
    for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir.path())) ++entries;
    EXPECT_EQ(entries, 2u);  // the frame and the rig

    // A folder that is not a rig is never replaced.
    const std::filesystem::path other = dir.path() / "photos";
    std::filesystem::create_directories(other);
    { std::ofstream(other / "holiday.jpg") << "x"; }
    bundle.keyframes[0].color = frame;
    EXPECT_FALSE(io::write_rig_bundle(other, bundle));
    EXPECT_TRUE(std::filesystem::exists(other / "holiday.jpg"));
}

}  // namespace
}  // namespace headon
