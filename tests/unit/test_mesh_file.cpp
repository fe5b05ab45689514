// engine/io/mesh_file: PLY through OpenMesh round-trips a triangle list index for index (also a
// non-manifold one), writes binary little-endian, refuses truncated and corrupt files naming them,
// and a failed write leaves the previous file; glb export reads back.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "engine/io/gltf_model.h"
#include "engine/io/mesh_file.h"
#include "temp_dir.h"

namespace {

namespace fs = std::filesystem;
using headon::io::TriangleMesh;
using headon::test::read_text;
using headon::test::TempDir;
using headon::test::write_text;

// A tetrahedron plus a fin: three triangles share the edge 0–1, which a halfedge mesh refuses.
TriangleMesh test_mesh(bool attributes) {
    TriangleMesh mesh;
    mesh.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0.5f, -1, 0.25f}, {-0.125f, 3.5f, 1e-3f}};
    mesh.triangles = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}, {0, 1, 4}, {5, 4, 3}};
    if (attributes) {
        for (size_t i = 0; i < mesh.positions.size(); ++i) {
            mesh.normals.push_back(glm::normalize(glm::vec3(float(i) + 0.5f, 1.0f, -2.0f)));
            mesh.colors.emplace_back(uint8_t(10 * i), uint8_t(255 - i), uint8_t(i * 40 + 3));
        }
    }
    return mesh;
}

void expect_equal(const TriangleMesh& a, const TriangleMesh& b) {
    EXPECT_EQ(a.positions, b.positions);
    EXPECT_EQ(a.normals, b.normals);
    EXPECT_EQ(a.colors, b.colors);
    EXPECT_EQ(a.triangles, b.triangles);
}

}  // namespace

TEST(MeshFile, PlyRoundTripKeepsIndicesAndAttributes) {
    TempDir tmp;
    for (bool attributes : {false, true}) {
        const TriangleMesh mesh = test_mesh(attributes);
        const fs::path path = tmp.path() / (attributes ? "full.ply" : "plain.ply");
        auto written = headon::io::write_ply(path, mesh);
        ASSERT_TRUE(written.ok()) << written.error().reason;
        EXPECT_FALSE(fs::exists(path.string() + ".tmp"));
        const std::string text = read_text(path);
        EXPECT_NE(text.find("format binary_little_endian 1.0"), std::string::npos) << text.substr(0, 200);
        EXPECT_EQ(text.find("nx") != std::string::npos, attributes);
        auto back = headon::io::read_ply(path);
        ASSERT_TRUE(back.ok()) << back.error().reason;
        expect_equal(*back, mesh);
    }
}

TEST(MeshFile, ReadsAsciiPly) {
    TempDir tmp;
    write_text(tmp.path() / "ascii.ply",
               "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
               "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
    auto mesh = headon::io::read_ply(tmp.path() / "ascii.ply");
    ASSERT_TRUE(mesh.ok()) << mesh.error().reason;
    ASSERT_EQ(mesh->positions.size(), 3u);
    EXPECT_EQ(mesh->positions[1], glm::vec3(1, 0, 0));
    ASSERT_EQ(mesh->triangles.size(), 1u);
    EXPECT_EQ(mesh->triangles[0], glm::uvec3(0, 1, 2));
    EXPECT_TRUE(mesh->normals.empty());
    EXPECT_TRUE(mesh->colors.empty());
}

TEST(MeshFile, TruncatedAndCorruptFilesNameTheFile) {
    TempDir tmp;
    const fs::path good = tmp.path() / "good.ply";
    ASSERT_TRUE(headon::io::write_ply(good, test_mesh(true)).ok());
    const std::string bytes = read_text(good);
    const size_t header_end = bytes.find("end_header\n") + 11;
    // Cut inside the vertices, inside the faces, and one byte short of the end.
    for (size_t cut : {header_end + 5, bytes.size() - 20, bytes.size() - 1}) {
        const fs::path path = tmp.path() / ("cut_" + std::to_string(cut) + ".ply");
        write_text(path, bytes.substr(0, cut));
        auto mesh = headon::io::read_ply(path);
        ASSERT_FALSE(mesh.ok()) << "cut at " << cut << " of " << bytes.size() << " was accepted";
        EXPECT_NE(mesh.error().reason.find(path.filename().string()), std::string::npos) << mesh.error().reason;
    }
    // A truncated ASCII file (OpenMesh's ASCII reader stops silently at the end).
    write_text(tmp.path() / "short_ascii.ply",
               "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
               "element face 2\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
    auto short_ascii = headon::io::read_ply(tmp.path() / "short_ascii.ply");
    ASSERT_FALSE(short_ascii.ok());
    EXPECT_NE(short_ascii.error().reason.find("short_ascii.ply"), std::string::npos) << short_ascii.error().reason;
    // Not a PLY file, a missing file, a face naming a vertex that does not exist, a quad.
    write_text(tmp.path() / "garbage.ply", "this is not a mesh\n");
    write_text(tmp.path() / "bad_index.ply",
               "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
               "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n");
    write_text(tmp.path() / "quad.ply",
               "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
               "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n"
               "4 0 1 2 3\n");
    for (const char* name : {"garbage.ply", "missing.ply", "bad_index.ply", "quad.ply"}) {
        auto mesh = headon::io::read_ply(tmp.path() / name);
        ASSERT_FALSE(mesh.ok()) << name << " was accepted";
        EXPECT_NE(mesh.error().reason.find(name), std::string::npos) << mesh.error().reason;
    }
}

TEST(MeshFile, InvalidMeshIsRefusedAndTheOldFileSurvives) {
    TempDir tmp;
    const fs::path path = tmp.path() / "keep.ply";
    write_text(path, "the old file");
    TriangleMesh bad = test_mesh(false);
    bad.triangles.push_back({0, 1, 99});
    auto written = headon::io::write_ply(path, bad);
    ASSERT_FALSE(written.ok());
    EXPECT_NE(written.error().reason.find("keep.ply"), std::string::npos) << written.error().reason;
    EXPECT_EQ(read_text(path), "the old file");
    TriangleMesh short_normals = test_mesh(true);
    short_normals.normals.pop_back();
    EXPECT_FALSE(headon::io::write_ply(path, short_normals).ok());
    EXPECT_EQ(read_text(path), "the old file");
}

TEST(MeshFile, GlbReadsBack) {
    TempDir tmp;
    const TriangleMesh mesh = test_mesh(true);
    const fs::path path = tmp.path() / "mesh.glb";
    auto written = headon::io::write_glb(path, mesh);
    ASSERT_TRUE(written.ok()) << written.error().reason;
    auto model = headon::io::gltf::read_glb(path);
    ASSERT_TRUE(model.ok()) << model.error().reason;
    ASSERT_EQ(model->meshes.size(), 1u);
    const auto& primitive = model->meshes[0].primitives.at(0);
    namespace gltf = headon::io::gltf;
    auto positions = gltf::read_accessor<glm::vec3>(*model, primitive.attributes.at("POSITION"), gltf::ComponentType::f32,
                                                    gltf::ElementType::vec3, "positions");
    ASSERT_TRUE(positions.ok()) << positions.error().reason;
    EXPECT_EQ(*positions, mesh.positions);
    auto indices = gltf::read_accessor<uint32_t>(*model, primitive.indices, gltf::ComponentType::u32,
                                                 gltf::ElementType::scalar, "indices");
    ASSERT_TRUE(indices.ok()) << indices.error().reason;
    ASSERT_EQ(indices->size(), mesh.triangles.size() * 3);
    EXPECT_EQ((*indices)[4], mesh.triangles[1].y);
    EXPECT_EQ(primitive.attributes.count("NORMAL"), 1u);
    EXPECT_EQ(primitive.attributes.count("COLOR_0"), 1u);
}
