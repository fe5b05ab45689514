// compute/body without a GPU: horizontal sections of a known mesh, the placement rules on the face
// model's head, skinning weights on a tube, and the deformation reference in closed form.
#include <cmath>

#include <gtest/gtest.h>

#include "../unit/face_model_fixture.h"
#include "compute/body/body_conformance.h"
#include "compute/body/deform_reference.h"
#include "compute/body/proxy_sections.h"
#include "compute/body/skeleton.h"
#include "compute/body/skin_weights.h"
#include "compute/facefit/face_fit.h"

using namespace headon;

namespace {

// An upright tube of radius r around (cx, ·, cz), y from y0 to y1.
io::TriangleMesh tube(double r, double cx, double cz, double y0, double y1, uint32_t around = 64, uint32_t levels = 20) {
    io::TriangleMesh m;
    for (uint32_t l = 0; l < levels; ++l)
        for (uint32_t a = 0; a < around; ++a) {
            const double angle = 2.0 * M_PI * double(a) / double(around);
            m.positions.emplace_back(cx + r * std::cos(angle), y0 + (y1 - y0) * double(l) / double(levels - 1),
                                     cz + r * std::sin(angle));
        }
    for (uint32_t l = 0; l + 1 < levels; ++l)
        for (uint32_t a = 0; a < around; ++a) {
            const uint32_t i = l * around + a, j = l * around + (a + 1) % around;
            m.triangles.emplace_back(i, j, j + around);
            m.triangles.emplace_back(i, j + around, i + around);
        }
    return m;
}

}  // namespace

TEST(BodySections, ATubeCutsIntoItsCircle) {
    const io::TriangleMesh m = tube(0.1, 0.02, -0.03, 0.0, 0.5);
    // The frame shifts y by 0.1: the tube spans 0.1 … 0.6 there; levels outside cut nothing.
    const glm::dmat4 frame = glm::translate(glm::dmat4(1.0), glm::dvec3(0.0, 0.1, 0.0));
    const auto sections = body::cut_sections(m, frame, 0.0, 0.7, 0.05);
    ASSERT_EQ(sections.size(), 15u);
    EXPECT_EQ(sections[0].perimeter, 0.0);  // y = 0: below the tube
    EXPECT_EQ(sections[14].perimeter, 0.0);  // y = 0.7: above
    const body::Section& s = sections[6];  // y = 0.3
    EXPECT_NEAR(s.level, 0.3, 1e-12);
    EXPECT_NEAR(s.perimeter, 2 * M_PI * 0.1, 2 * M_PI * 0.1 * 0.002);  // a 64-gon's perimeter
    EXPECT_NEAR(s.width(), 0.2, 1e-7);  // float vertex positions
    EXPECT_NEAR(s.centroid.x, 0.02, 1e-7);
    EXPECT_NEAR(s.centroid.y, -0.03, 1e-7);
}

TEST(BodySkinning, WeightsFollowTheChainAndSumToOne) {
    const body::RigScene scene = body::make_rig_scene(1);  // a tube y −0.2 … 0.4, joints at 0.25 / 0.11 / 0.02
    auto skinning = body::compute_skin_weights(scene.mesh, scene.skeleton);
    ASSERT_TRUE(skinning.ok()) << skinning.error().reason;
    ASSERT_EQ(skinning->weights.size(), scene.mesh.positions.size());
    size_t top = 0, bottom = 0;
    for (size_t v = 0; v < scene.mesh.positions.size(); ++v) {
        const glm::vec3 w = skinning->weights[v];
        EXPECT_NEAR(w.x + w.y + w.z, 1.0f, 1e-5f);
        EXPECT_GE(std::min({w.x, w.y, w.z}), 0.0f);
        const float y = scene.mesh.positions[v].y;
        // The skull follows the head, everything below the torso joint the torso: their weight is
        // the largest there (heat diffusion leaks a little of the others over ~ the bone distance).
        if (y < -0.1f) {
            EXPECT_GT(w.z, std::max(w.x, w.y)) << "vertex " << v;
            ++top;
        }
        if (y > 0.3f) {
            EXPECT_GT(w.x, std::max(w.y, w.z)) << "vertex " << v;
            ++bottom;
        }
        const float masks = skinning->masks.at("body")[v] + skinning->masks.at("neck")[v] + skinning->masks.at("head")[v];
        EXPECT_NEAR(masks, 1.0f, 1e-5f);
    }
    ASSERT_GT(top, 0u);
    ASSERT_GT(bottom, 0u);
    // Feathered: somewhere between the parts a mask is neither 0 nor 1.
    const auto& neck = skinning->masks.at("neck");
    EXPECT_TRUE(std::any_of(neck.begin(), neck.end(), [](float m) { return m > 0.2f && m < 0.8f; }));
}

TEST(BodySkinning, CoincidentJointsAreRefused) {
    body::RigScene scene = body::make_rig_scene(1);
    scene.skeleton.rest_positions[1] = scene.skeleton.rest_positions[2];
    auto skinning = body::compute_skin_weights(scene.mesh, scene.skeleton);
    ASSERT_FALSE(skinning.ok());
    EXPECT_NE(skinning.error().reason.find("coincide"), std::string::npos);
}

TEST(BodyDeformReference, ClosedForms) {
    const body::RigScene scene = body::make_rig_scene(2);
    // The rest pose reproduces the mesh (to the float weights' sum, 1 ± 2.4e-7, times coordinates below 1 m).
    body::RigPose rest;
    rest.expression = scene.morph.rest_weights;
    auto same = body::reference::deform(scene.mesh.positions, scene.mesh.normals, scene.morph, scene.weights,
                                        scene.skeleton, rest);
    for (size_t v = 0; v < scene.mesh.positions.size(); ++v)
        ASSERT_LT(glm::length(same.positions[v] - glm::dvec3(scene.mesh.positions[v])), 1e-6);
    // A root translation moves every vertex by it; normals stay.
    body::RigPose moved = rest;
    moved.root = glm::translate(glm::dmat4(1.0), glm::dvec3(0.1, -0.2, 0.3));
    auto shifted = body::reference::deform(scene.mesh.positions, scene.mesh.normals, scene.morph, scene.weights,
                                           scene.skeleton, moved);
    for (size_t v = 0; v < scene.mesh.positions.size(); ++v) {
        ASSERT_LT(glm::length(shifted.positions[v] - glm::dvec3(scene.mesh.positions[v]) - glm::dvec3(0.1, -0.2, 0.3)), 1e-6);
        ASSERT_LT(glm::length(shifted.normals[v] - glm::dvec3(scene.mesh.normals[v])), 1e-7);
    }
    // Each joint's rotation turns about its own rest position: the chain keeps the head joint where
    // the neck's rotation takes it, and a torso rotation of 90° about y maps the neck joint exactly.
    body::RigPose turned = rest;
    turned.rotations[0] = glm::dvec3(0.0, M_PI / 2, 0.0);
    turned.rotations[2] = glm::dvec3(0.3, 0.0, 0.0);
    const auto g = body::reference::joint_transforms(scene.skeleton, turned);
    const glm::dvec3 torso = scene.skeleton.rest_positions[0], neck = scene.skeleton.rest_positions[1],
                     head = scene.skeleton.rest_positions[2];
    EXPECT_LT(glm::length(glm::dvec3(g[0] * glm::dvec4(torso, 1.0)) - torso), 1e-12);
    const glm::dvec3 d = neck - torso;  // rotated by 90° about y: (x, y, z) → (z, y, −x)
    EXPECT_LT(glm::length(glm::dvec3(g[1] * glm::dvec4(neck, 1.0)) - (torso + glm::dvec3(d.z, d.y, -d.x))), 1e-12);
    EXPECT_LT(glm::length(glm::dvec3(g[2] * glm::dvec4(head, 1.0)) - glm::dvec3(g[1] * glm::dvec4(head, 1.0))), 1e-12);
    // Morph: one target at weight rest + 1 adds its delta exactly.
    body::RigPose morphed = rest;
    morphed.expression[5] += 1.0;
    auto m = body::reference::deform(scene.mesh.positions, scene.mesh.normals, scene.morph, scene.weights,
                                     scene.skeleton, morphed);
    const size_t k_count = scene.morph.vertices.size();
    for (size_t k = 0; k < k_count; ++k) {
        const uint32_t v = scene.morph.vertices[k];
        ASSERT_LT(glm::length(m.positions[v] - glm::dvec3(scene.mesh.positions[v]) - glm::dvec3(scene.morph.deltas[5 * k_count + k])), 1e-6);
    }
}

// The placement rules on the face model's own head (posed by a known transform) standing on an
// elliptic torso; and a head alone (a head-only proxy such as Biwi's) is refused with the reason.
TEST(BodySkeleton, JointsFollowTheRulesAndAHeadAloneIsRefused) {
    HEADON_REQUIRE_FACE_MODEL(f);
    const face::FaceModel& model = f->model;
    const glm::dmat4 pose = glm::translate(glm::dmat4(1.0), glm::dvec3(0.02, -0.05, 0.8)) *
                            glm::rotate(glm::dmat4(1.0), 0.4, glm::dvec3(0.0, 1.0, 0.0));
    const std::vector<glm::dvec3> head = facefit::posed_model(model, {}, {}, pose);
    io::TriangleMesh proxy;
    for (const glm::dvec3& p : head) proxy.positions.push_back(glm::vec3(p));
    for (const char* name : {"face", "head_and_neck"}) {
        const face::FaceRegion* r = model.region(name);
        ASSERT_NE(r, nullptr);
        for (uint32_t t = r->triangle_begin; t < r->triangle_end; ++t) proxy.triangles.push_back(model.triangles[t]);
    }
    auto alone = body::place_skeleton(proxy, model, {}, {}, pose);
    ASSERT_FALSE(alone.ok());
    EXPECT_NE(alone.error().reason.find("does not reach the chest"), std::string::npos) << alone.error().reason;

    // A torso: an elliptic tube 44 × 22 cm from 17 to 45 cm below the head frame's origin.
    const uint32_t base = uint32_t(proxy.positions.size()), around = 64, levels = 40;
    for (uint32_t l = 0; l < levels; ++l)
        for (uint32_t a = 0; a < around; ++a) {
            const double angle = 2.0 * M_PI * double(a) / double(around);
            const glm::dvec3 p(0.22 * std::cos(angle), 0.17 + 0.28 * double(l) / double(levels - 1), 0.01 + 0.11 * std::sin(angle));
            proxy.positions.push_back(glm::vec3(pose * glm::dvec4(p, 1.0)));
        }
    for (uint32_t l = 0; l + 1 < levels; ++l)
        for (uint32_t a = 0; a < around; ++a) {
            const uint32_t i = base + l * around + a, j = base + l * around + (a + 1) % around;
            proxy.triangles.emplace_back(i, j, j + around);
            proxy.triangles.emplace_back(i, j + around, i + around);
        }
    auto placed = body::place_skeleton(proxy, model, {}, {}, pose);
    ASSERT_TRUE(placed.ok()) << placed.error().reason;
    const body::SkeletonMeasures& m = placed->measures;
    const glm::dmat4 head_from_proxy = glm::inverse(pose);
    auto local = [&](io::JointId j) {
        return glm::dvec3(head_from_proxy * glm::dvec4(placed->skeleton.rest_positions[size_t(j)], 1.0));
    };
    const glm::dvec3 h = local(io::JointId::head), n = local(io::JointId::neck), t = local(io::JointId::torso);
    EXPECT_NEAR(h.y, m.mouth, 1e-6);  // the mouth's level
    EXPECT_NEAR(t.y, m.chin + (m.chin - m.crown), 1e-6);  // one head height below the chin
    EXPECT_NEAR(m.shoulder_width, 0.44, 0.002);
    EXPECT_GT(n.y, m.neck_level);  // below the narrowest section, above the torso
    EXPECT_LT(n.y, 0.17);
    EXPECT_LT(h.y, n.y);
    EXPECT_LT(n.y, t.y);
    for (const glm::dvec3& p : {h, n, t}) EXPECT_NEAR(p.x, 0.0, 0.005);  // the model is near-symmetric
    EXPECT_NEAR(t.z, n.z, 1e-9);  // the torso under the neck joint
}
