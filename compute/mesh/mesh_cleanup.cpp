#include "compute/mesh/mesh_cleanup.h"

#include <vector>

#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>

namespace headon::mesh {

namespace {

struct Traits : OpenMesh::DefaultTraits {
    using Point = OpenMesh::Vec3d;
    using Normal = OpenMesh::Vec3d;
    VertexAttributes(OpenMesh::Attributes::Normal | OpenMesh::Attributes::Status);
    FaceAttributes(OpenMesh::Attributes::Normal | OpenMesh::Attributes::Status);
    EdgeAttributes(OpenMesh::Attributes::Status);
    HalfedgeAttributes(OpenMesh::Attributes::PrevHalfedge | OpenMesh::Attributes::Status);
};
using Mesh = OpenMesh::TriMesh_ArrayKernelT<Traits>;

// Fills each boundary loop of at most max_edges edges with a fan around a new vertex at its
// centroid (its colour the loop's mean).
uint32_t fill_holes(Mesh& m, OpenMesh::VPropHandleT<OpenMesh::Vec3d>& colour, bool has_colour, uint32_t max_edges) {
    std::vector<std::vector<Mesh::VertexHandle>> loops;
    std::vector<uint8_t> visited(m.n_halfedges(), 0);
    for (auto start : m.halfedges()) {
        if (!m.is_boundary(start) || visited[size_t(start.idx())]) continue;
        std::vector<Mesh::VertexHandle> loop;
        auto h = start;
        do {  // a boundary loop of a halfedge mesh always closes
            visited[size_t(h.idx())] = 1;
            loop.push_back(m.from_vertex_handle(h));
            h = m.next_halfedge_handle(h);
        } while (h != start);
        if (loop.size() >= 3 && loop.size() <= max_edges) loops.push_back(std::move(loop));
    }
    uint32_t filled = 0;
    for (const auto& loop : loops) {
        OpenMesh::Vec3d centre(0, 0, 0), c(0, 0, 0);
        for (auto v : loop) {
            centre += m.point(v);
            if (has_colour) c += m.property(colour, v);
        }
        const auto mid = m.add_vertex(centre / double(loop.size()));
        if (has_colour) m.property(colour, mid) = c / double(loop.size());
        // A boundary halfedge is the free side of its edge: each fan triangle uses it as it runs.
        for (size_t i = 0; i < loop.size(); ++i) m.add_face(loop[i], loop[(i + 1) % loop.size()], mid);
        ++filled;
    }
    return filled;
}

}  // namespace

Result<MeshCleanupStats> cleanup_mesh(io::TriangleMesh& mesh, const MeshCleanupParams& params) {
    if (auto ok = io::validate_mesh(mesh); !ok) return ok.error();
    MeshCleanupStats stats;
    Mesh m;
    const bool has_colour = !mesh.colors.empty();
    OpenMesh::VPropHandleT<OpenMesh::Vec3d> colour;
    if (has_colour) m.add_property(colour);
    std::vector<Mesh::VertexHandle> handles;
    handles.reserve(mesh.positions.size());
    for (size_t i = 0; i < mesh.positions.size(); ++i) {
        const glm::vec3 p = mesh.positions[i];
        handles.push_back(m.add_vertex({p.x, p.y, p.z}));
        if (has_colour) m.property(colour, handles.back()) = OpenMesh::Vec3d(mesh.colors[i].x, mesh.colors[i].y, mesh.colors[i].z);
    }
    for (const auto& t : mesh.triangles) {
        if (m.add_face(handles[t.x], handles[t.y], handles[t.z]).is_valid()) continue;
        ++stats.non_manifold;
        Mesh::VertexHandle copy[3];
        for (int k = 0; k < 3; ++k) {
            copy[k] = m.add_vertex(m.point(handles[t[k]]));
            if (has_colour) m.property(colour, copy[k]) = m.property(colour, handles[t[k]]);
        }
        m.add_face(copy[0], copy[1], copy[2]);
    }

    // Components by flood fill over faces that share a vertex.
    std::vector<int> component(m.n_faces(), -1);
    std::vector<uint32_t> sizes;
    std::vector<Mesh::FaceHandle> stack;
    for (auto seed : m.faces()) {
        if (component[size_t(seed.idx())] >= 0) continue;
        const int id = int(sizes.size());
        sizes.push_back(0);
        component[size_t(seed.idx())] = id;
        stack.assign(1, seed);
        while (!stack.empty()) {
            const auto f = stack.back();
            stack.pop_back();
            ++sizes[size_t(id)];
            for (auto v : m.fv_range(f))
                for (auto g : m.vf_range(v))
                    if (component[size_t(g.idx())] < 0) {
                        component[size_t(g.idx())] = id;
                        stack.push_back(g);
                    }
        }
    }
    stats.components = uint32_t(sizes.size());
    for (uint32_t s : sizes)
        if (s < params.min_component_triangles) {
            ++stats.components_dropped;
            stats.triangles_dropped += s;
        }
    for (auto f : m.faces())
        if (sizes[size_t(component[size_t(f.idx())])] < params.min_component_triangles) m.delete_face(f, true);
    for (auto v : m.vertices())
        if (m.is_isolated(v)) m.delete_vertex(v, false);
    m.garbage_collection();

    if (params.max_hole_edges >= 3) stats.holes_filled = fill_holes(m, colour, has_colour, params.max_hole_edges);
    if (params.normals) m.update_normals();

    io::TriangleMesh out;
    out.positions.reserve(m.n_vertices());
    for (auto v : m.vertices()) {
        const auto p = m.point(v);
        out.positions.emplace_back(float(p[0]), float(p[1]), float(p[2]));
        if (params.normals) {
            const auto n = m.normal(v);
            out.normals.emplace_back(float(n[0]), float(n[1]), float(n[2]));
        }
        if (has_colour) {
            const auto c = m.property(colour, v);
            out.colors.emplace_back(uint8_t(c[0] + 0.5), uint8_t(c[1] + 0.5), uint8_t(c[2] + 0.5));
        }
    }
    for (auto f : m.faces()) {
        glm::uvec3 t;
        int k = 0;
        for (auto v : m.fv_range(f)) t[k++] = uint32_t(v.idx());
        out.triangles.push_back(t);
    }
    mesh = std::move(out);
    return stats;
}

}  // namespace headon::mesh
