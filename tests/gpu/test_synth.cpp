// The synthetic actor studio (compute/synth) on the GPU, validation on: determinism for a seed,
// and self-consistency of the ground truth against an independent CPU ray cast of the written
// ground-truth mesh (compute/raster/raster_reference.h): landmarks lie on the mesh and reproject
// onto the rendered face, sensor depth lies on the mesh within the noise model, the foreground
// mask is the mesh's silhouette. Short sequences (3 frames) and quarter-size textures keep each
// test to seconds on lavapipe.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <set>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "../unit/face_model_fixture.h"
#include "../unit/temp_dir.h"
#include "compute/raster/raster_reference.h"
#include "compute/synth/studio.h"
#include "engine/io/mesh_file.h"
#include "engine/io/sequence.h"
#include "gpu_test_context.h"

using namespace headon;
using headon::test::gpu_context;

class Synth : public headon::test::GpuTest {};

namespace {

synth::StudioOptions options(uint64_t seed, synth::Scenario scenario, const std::filesystem::path& out, uint32_t frames) {
    synth::StudioOptions o;
    o.seed = seed;
    o.scenario = scenario;
    o.out = out;
    o.frames = frames;
    o.texture_scale_down = 4;
    return o;
}

// FNV-1a over every file of the folder (sorted relative names and contents).
uint64_t folder_hash(const std::filesystem::path& dir) {
    std::vector<std::filesystem::path> files;
    for (const auto& e : std::filesystem::recursive_directory_iterator(dir))
        if (e.is_regular_file()) files.push_back(std::filesystem::relative(e.path(), dir));
    std::sort(files.begin(), files.end());
    uint64_t h = 1469598103934665603ull;
    auto mix = [&](const std::string& bytes) {
        for (unsigned char c : bytes) h = (h ^ c) * 1099511628211ull;
    };
    for (const auto& f : files) {
        mix(f.string());
        mix(test::read_text(dir / f));
    }
    return h;
}

}  // namespace

TEST_F(Synth, SameSeedSameBytesOtherSeedOtherActor) {
    HEADON_REQUIRE_FACE_MODEL(face);
    test::TempDir tmp("headon_synth");
    for (const char* name : {"a", "b", "c"}) {
        const uint64_t seed = name[0] == 'c' ? 43 : 42;
        auto report = synth::write_synthetic_sequence(gpu_context(), face->model,
                                                      options(seed, synth::Scenario::performance, tmp.path() / name, 2));
        ASSERT_TRUE(report.ok()) << report.error().reason;
    }
    const uint64_t a = folder_hash(tmp.path() / "a"), b = folder_hash(tmp.path() / "b"), c = folder_hash(tmp.path() / "c");
    std::printf("folder hash seed 42: %016llx (twice), seed 43: %016llx\n", (unsigned long long)a, (unsigned long long)c);
    EXPECT_EQ(a, b) << "the same seed must write identical bytes";
    EXPECT_NE(a, c);
    // Another seed is another person: other identity coefficients and other colour images.
    const auto actor_a = nlohmann::json::parse(test::read_text(tmp.path() / "a/groundtruth/actor.json"));
    const auto actor_c = nlohmann::json::parse(test::read_text(tmp.path() / "c/groundtruth/actor.json"));
    EXPECT_NE(actor_a["identity"], actor_c["identity"]);
    EXPECT_NE(test::read_text(tmp.path() / "a/color/000000.png"), test::read_text(tmp.path() / "c/color/000000.png"));
}

TEST_F(Synth, GroundTruthAgreesWithTheMeshAndTheImages) {
    HEADON_REQUIRE_FACE_MODEL(face);
    test::TempDir tmp("headon_synth");
    const auto dir = tmp.path() / "seq";
    auto o = options(5, synth::Scenario::body_calibration, dir, 3);
    o.all_meshes = true;
    auto report = synth::write_synthetic_sequence(gpu_context(), face->model, o);
    ASSERT_TRUE(report.ok()) << report.error().reason;

    auto sequence = io::open_sequence(dir);
    ASSERT_TRUE(sequence.ok()) << sequence.error().reason;
    ASSERT_EQ(sequence->frames.size(), 3u);
    ASSERT_EQ(sequence->groundtruth.size(), 3u);
    const Intrinsics k = o.sensor.intrinsics;
    EXPECT_EQ(sequence->info.depth->calibration->pinhole.fx, k.fx);

    // Frame 0 is the profile (−90°): depth and mask; frame 1 of 3 is frontal (the turn's middle):
    // landmarks.
    const io::FrameGroundTruth& gt0 = sequence->groundtruth[0];
    ASSERT_TRUE(gt0.extra.contains("mesh"));
    auto mesh = io::read_ply(dir / gt0.extra["mesh"].get<std::string>());
    ASSERT_TRUE(mesh.ok()) << mesh.error().reason;
    ASSERT_EQ(mesh->normals.size(), mesh->positions.size());
    ASSERT_EQ(mesh->colors.size(), mesh->positions.size());

    std::vector<glm::dvec3> positions(mesh->positions.begin(), mesh->positions.end());
    auto ray = raster::reference::RaycastImage::empty(k);
    raster::reference::raycast_mesh(ray, k, positions, mesh->triangles, glm::dmat4(1.0), 0.05);

    auto frame = io::read_frame(*sequence, 0);
    ASSERT_TRUE(frame.ok()) << frame.error().reason;
    const cv::Mat mask = cv::imread((dir / gt0.extra["masks"]["foreground"].get<std::string>()).string(), cv::IMREAD_UNCHANGED);
    ASSERT_EQ(mask.type(), CV_8UC1);
    ASSERT_EQ(mask.cols, k.width);

    // Depth pixels on the mesh, within the noise model, away from the silhouette (whose pixels
    // the sensor model turns into holes or may see the wall behind).
    size_t inside = 0, valid = 0, within_3sigma = 0, mismatched = 0, boundary = 0;
    double worst = 0;
    for (int y = 1; y + 1 < k.height; ++y)
        for (int x = 1; x + 1 < k.width; ++x) {
            const size_t px = size_t(y) * k.width + x;
            const bool hit = ray.triangle[px] != ~0u;
            const bool fg = mask.at<uint8_t>(y, x) == 255;
            mismatched += hit != fg;
            bool edge = false;
            for (int d = 0; d < 4; ++d) {
                const size_t q = px + (d == 0) - (d == 1) + (d == 2 ? k.width : 0) - (d == 3 ? k.width : 0);
                edge = edge || (ray.triangle[q] == ~0u) != !hit || std::abs(ray.depth[q] - ray.depth[px]) > 0.02;
            }
            boundary += hit && edge;
            if (!hit || edge) continue;
            ++inside;
            const uint16_t mm = frame->depth_raw.at(x, y);
            if (!mm) continue;
            ++valid;
            const double z = ray.depth[px], err = std::abs(mm * 0.001 - z);
            const double sigma = o.sensor.depth_sigma_m(z), step = o.sensor.depth_step_m(z);
            within_3sigma += err <= 3 * sigma + step / 2 + 0.0005;
            worst = std::max(worst, (err - step / 2 - 0.0005) / sigma);
        }
    std::printf("frame 0: %zu actor pixels off the silhouette, %zu with depth; %.4f within 3 sigma + half a step; worst %.2f sigma; "
                "mask vs ray-cast silhouette: %zu mismatched, %zu boundary pixels\n",
                inside, valid, double(within_3sigma) / double(valid), worst, mismatched, boundary);
    ASSERT_GT(inside, 5000u);
    EXPECT_GT(double(valid) / double(inside), 0.8) << "too many holes on the actor";
    EXPECT_GE(double(within_3sigma) / double(valid), 0.99);
    EXPECT_LT(worst, 5.5);
    // The rasteriser and the ray cast differ only where a pixel centre lies within sub-pixel
    // snapping of the silhouette.
    EXPECT_LE(double(mismatched) / double(boundary), 0.05);

    // Landmarks of the frontal frame: on the model (projected exactly), and where the face is.
    const io::FrameGroundTruth& gt1 = sequence->groundtruth[1];
    const auto& l3 = gt1.extra["landmarks_3d"];
    const auto& l2 = gt1.extra["landmarks_2d"];
    const auto& visible = gt1.extra["landmarks_visible"];
    ASSERT_EQ(l3.size(), 68u);
    ASSERT_EQ(l2.size(), 68u);
    size_t seen = 0;
    for (size_t i = 0; i < 68; ++i) {
        const glm::dvec3 p(l3[i][0].get<double>(), l3[i][1].get<double>(), l3[i][2].get<double>());
        const glm::dvec2 q(l2[i][0].get<double>(), l2[i][1].get<double>());
        EXPECT_NEAR(q.x, k.fx * p.x / p.z + k.cx, 1e-6);
        EXPECT_NEAR(q.y, k.fy * p.y / p.z + k.cy, 1e-6);
        seen += visible[i].get<bool>();
    }
    EXPECT_GE(seen, 60u) << "a frontal face shows nearly all 68 landmarks";

    // The frontal frame's mesh (written with --meshes all) against its landmarks: every landmark is
    // a vertex of the mesh, and the ray cast at its pixel hits the head within the pixel's footprint.
    auto mesh1 = io::read_ply(dir / gt1.extra["mesh"].get<std::string>());
    ASSERT_TRUE(mesh1.ok()) << mesh1.error().reason;
    const auto actor = nlohmann::json::parse(test::read_text(dir / "groundtruth/actor.json"));
    const uint32_t head_triangles = actor["mesh_parts"]["skin"].get<uint32_t>() + actor["mesh_parts"]["mouth"].get<uint32_t>() +
                                    actor["mesh_parts"]["eye_left"].get<uint32_t>() + actor["mesh_parts"]["eye_right"].get<uint32_t>() +
                                    actor["mesh_parts"]["lashes"].get<uint32_t>();
    std::vector<glm::dvec3> p1(mesh1->positions.begin(), mesh1->positions.end());
    auto ray1 = raster::reference::RaycastImage::empty(k);
    raster::reference::raycast_mesh(ray1, k, p1, mesh1->triangles, glm::dmat4(1.0), 0.05);
    size_t on_mesh = 0, reprojected = 0, close = 0, checked = 0;
    for (size_t i = 0; i < 68; ++i) {
        const glm::dvec3 p(l3[i][0].get<double>(), l3[i][1].get<double>(), l3[i][2].get<double>());
        double nearest = 1e9;
        for (const auto& v : mesh1->positions) nearest = std::min(nearest, glm::length(glm::dvec3(v) - p));
        on_mesh += nearest < 1e-4;
        if (!visible[i].get<bool>()) continue;
        ++checked;
        const int x = int(std::floor(l2[i][0].get<double>())), y = int(std::floor(l2[i][1].get<double>()));
        const size_t px = size_t(y) * k.width + x;
        // "Visible" means: the rendered head is within 1 cm of the landmark at its pixel. The CPU
        // ray cast of the written mesh must agree. Most are much closer: within the pixel the
        // surface moves by ~1 px · z/f · tan(slope), 4 mm at slopes to ~75°; the rest are jawline
        // points seen at grazing angles, eyelid points behind a lash, inner-lip points whose ray
        // passes the lips' gap to the teeth.
        const bool head = ray1.triangle[px] < head_triangles;
        const double dz = std::abs(ray1.depth[px] - p.z);
        if (!(head && dz < 0.004))
            std::printf("  landmark %zu: ray-cast triangle %u (head < %u), depth %.4f vs %.4f\n", i, ray1.triangle[px],
                        head_triangles, ray1.depth[px], p.z);
        reprojected += head && dz < 0.01;
        close += head && dz < 0.004;
    }
    std::printf("frontal frame: %zu/68 landmarks are mesh vertices; of %zu visible, %zu hit the head within 1 cm, %zu within 4 mm\n",
                on_mesh, checked, reprojected, close);
    EXPECT_EQ(on_mesh, 68u);
    EXPECT_EQ(reprojected, checked);
    EXPECT_GE(double(close), 0.85 * double(checked));
}
