// The blendshape transfer on the GPU (lavapipe in CI), validation on: the conformance checks `headon
// conformance` prints (compute/transfer/transfer_conformance.h), and the whole transfer on a proxy
// that is the fitted model's own surface, where the answer is known exactly.
#include <cstdio>

#include <glm/gtc/matrix_transform.hpp>

#include "../unit/face_model_fixture.h"
#include "compute/face/blendshape_reference.h"
#include "compute/face/face_conformance.h"
#include "compute/transfer/transfer.h"
#include "compute/transfer/transfer_conformance.h"
#include "gpu_test_context.h"

using namespace headon;
using headon::test::gpu_context;

class TransferKernels : public headon::test::GpuTest {};

TEST_F(TransferKernels, ConformanceAgainstCpuReference) {
    HEADON_REQUIRE_FACE_MODEL(f);
    graph::TransientPool pool(gpu_context());
    const auto checks = transfer::check_transfer_kernels(gpu_context(), pool, f->model, 1);
    ASSERT_EQ(checks.size(), 3u);
    for (const auto& c : checks) {
        EXPECT_TRUE(c.passed) << c.name << ": max " << c.max_err << " rms " << c.rms_err << " tol " << c.tolerance << " "
                              << c.detail;
        std::printf("%-34s max %.3g rms %.3g (tolerance %.3g %s) %s\n", c.name.c_str(), c.max_err, c.rms_err,
                    c.tolerance, c.unit.c_str(), c.detail.c_str());
    }
}

namespace {

// The model's face, head and neck at `coefficients`, posed, as a proxy mesh: one vertex per model
// vertex (seam copies merged, so the mesh is connected), with the model's vertex normals.
io::TriangleMesh model_as_proxy(const face::FaceModel& model, const std::vector<double>& coefficients, const glm::dmat4& pose,
                                uint32_t& vertex_end) {
    vertex_end = model.region("head_and_neck")->vertex_end;
    std::vector<glm::dvec3> p = face::reference::evaluate(model, coefficients);
    const std::vector<glm::dvec3> n = face::reference::vertex_normals(model, p);
    io::TriangleMesh mesh;
    for (uint32_t v = 0; v < vertex_end; ++v) {
        mesh.positions.emplace_back(glm::dvec3(pose * glm::dvec4(p[v], 1.0)));
        mesh.normals.emplace_back(glm::normalize(glm::dmat3(pose) * n[v]));
    }
    for (const glm::uvec3& t : model.triangles) {
        const glm::uvec3 s(model.source_vertex[t.x], model.source_vertex[t.y], model.source_vertex[t.z]);
        if (s.x < vertex_end && s.y < vertex_end && s.z < vertex_end) mesh.triangles.push_back(s);
    }
    return mesh;
}

}  // namespace

// Fitted model and proxy coincide: every proxy vertex of the face region is its own closest point,
// so at full feather weight it must carry exactly the model's rotated displacement of that vertex;
// the feathering must bring the weight below 1 toward the face region's border; the left-eye mask
// must sit on the left eyeball; and the same fit moved 0.5 m away must be refused.
TEST_F(TransferKernels, RecoversTheModelsOwnDisplacements) {
    HEADON_REQUIRE_FACE_MODEL(f);
    const face::FaceModel& model = f->model;
    std::vector<double> c = face::random_coefficients(model, 3);
    for (uint32_t j = model.identity_count; j < model.target_count(); ++j) c[j] = 0.0;
    facefit::FaceFitResult fit;
    fit.model_to_proxy = glm::translate(glm::dmat4(1.0), glm::dvec3(0.01, -0.03, 0.7)) *
                         glm::rotate(glm::dmat4(1.0), glm::radians(20.0), glm::normalize(glm::dvec3(0.2, 1, 0)));
    fit.identity.assign(c.begin(), c.begin() + model.identity_count);
    fit.expression.assign(model.expression_count, 0.0);
    uint32_t vertex_end = 0;
    const io::TriangleMesh proxy = model_as_proxy(model, c, fit.model_to_proxy, vertex_end);
    auto model_gpu = face::FaceModelGpu::create(gpu_context(), model);
    ASSERT_TRUE(model_gpu.ok());
    auto result = transfer::transfer_blendshapes(gpu_context(), model, *model_gpu, proxy, fit);
    ASSERT_TRUE(result.ok()) << result.error().reason;
    const io::MorphTargets& m = result->morphs;
    ASSERT_EQ(m.target_count(), model.expression_count);
    EXPECT_EQ(m.names.front(), model.target_names[model.identity_count]);

    const std::vector<float>& weight = result->masks.at("face");
    const face::FaceRegion* face_region = model.region("face");
    const glm::dmat3 rotation(fit.model_to_proxy);
    double worst = 0;
    size_t interior = 0, feathered = 0;
    for (size_t i = 0; i < m.vertices.size(); ++i) {
        const uint32_t v = m.vertices[i];
        ASSERT_LT(v, face_region->vertex_end) << "a morph outside the face region";
        if (weight[v] < 1.0f) {
            ++feathered;
            continue;
        }
        ++interior;
        for (uint32_t j = 0; j < model.expression_count; ++j) {
            const glm::dvec3 expected = rotation * model.delta(model.identity_count + j, v);
            worst = std::max(worst, glm::length(glm::dvec3(m.deltas[j * m.vertices.size() + i]) - expected));
        }
    }
    std::printf("%zu morphed (%zu at full weight, %zu feathered), worst delta error %.3g m\n", m.vertices.size(),
                interior, feathered, worst);
    EXPECT_GT(interior, 5000u);
    EXPECT_GT(feathered, 100u);
    EXPECT_LT(worst, 1e-6);

    // The left-eye mask's weighted centre lies nearer ICT's left eyeball than its right.
    auto centre = [&](const std::vector<float>& mask) {
        glm::dvec3 sum(0.0);
        double total = 0;
        for (size_t v = 0; v < mask.size(); ++v) sum += double(mask[v]) * glm::dvec3(proxy.positions[v]), total += mask[v];
        return total > 0 ? sum / total : sum;
    };
    auto eyeball = [&](const char* name) {
        const std::vector<double> none(model.target_count(), 0.0);
        glm::dvec3 sum(0.0);
        const std::vector<uint32_t> vertices = model.region_vertices(name);
        const std::vector<glm::dvec3> p = face::reference::evaluate(model, c);
        for (uint32_t v : vertices) sum += glm::dvec3(fit.model_to_proxy * glm::dvec4(p[v], 1.0));
        return sum / double(vertices.size());
    };
    const glm::dvec3 left = centre(result->masks.at("eye_left")), right = centre(result->masks.at("eye_right"));
    EXPECT_LT(glm::length(left - eyeball("eyeball_left")), glm::length(left - eyeball("eyeball_right")));
    EXPECT_LT(glm::length(right - eyeball("eyeball_right")), glm::length(right - eyeball("eyeball_left")));
    EXPECT_LT(glm::length(left - eyeball("eyeball_left")), 0.02);

    facefit::FaceFitResult elsewhere = fit;
    elsewhere.model_to_proxy = glm::translate(glm::dmat4(1.0), glm::dvec3(0, 0, 0.5)) * fit.model_to_proxy;
    auto refused = transfer::transfer_blendshapes(gpu_context(), model, *model_gpu, proxy, elsewhere);
    ASSERT_FALSE(refused.ok());
    EXPECT_NE(refused.error().reason.find("another"), std::string::npos) << refused.error().reason;
}
