#include "compute/face/face_model.h"

namespace headon::face {

glm::dvec3 FaceModel::delta(uint32_t target, uint32_t vertex) const {
    const glm::i16vec3& q = deltas[size_t(target) * vertex_count() + vertex];
    const float s = target_scales[target];
    return {dequantise(q.x, s), dequantise(q.y, s), dequantise(q.z, s)};
}

std::vector<uint32_t> FaceModel::region_vertices(std::string_view name) const {
    std::vector<uint32_t> out;
    if (const FaceRegion* r = region(name))
        for (uint32_t v = r->vertex_begin; v < r->vertex_end; ++v) out.push_back(v);
    return out;
}

const FaceRegion* FaceModel::region(std::string_view name) const {
    for (const FaceRegion& r : regions)
        if (r.name == name) return &r;
    return nullptr;
}

int FaceModel::target_index(std::string_view name) const {
    for (size_t i = 0; i < target_names.size(); ++i)
        if (target_names[i] == name) return int(i);
    return -1;
}

VertexTriangles build_vertex_triangles(const FaceModel& model) {
    const uint32_t models = model.model_vertex_count;
    // Counting sort by model vertex: triangles come out in ascending order per vertex.
    std::vector<uint32_t> first(size_t(models) + 1, 0);
    for (const glm::uvec3& t : model.triangles)
        for (int c = 0; c < 3; ++c) ++first[model.source_vertex[t[c]] + 1];
    for (uint32_t m = 0; m < models; ++m) first[m + 1] += first[m];
    VertexTriangles out;
    out.triangles.resize(first[models]);
    std::vector<uint32_t> cursor(first.begin(), first.end() - 1);
    for (uint32_t i = 0; i < model.triangles.size(); ++i)
        for (int c = 0; c < 3; ++c) out.triangles[cursor[model.source_vertex[model.triangles[i][c]]]++] = i;
    out.ranges.resize(model.vertex_count());
    for (uint32_t r = 0; r < model.vertex_count(); ++r) {
        const uint32_t m = model.source_vertex[r];
        out.ranges[r] = {first[m], first[m + 1] - first[m]};
    }
    return out;
}

}  // namespace headon::face
