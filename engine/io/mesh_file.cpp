#include "engine/io/mesh_file.h"

#include <cmath>
#include <fstream>
#include <mutex>
#include <sstream>
#include <string>
#include <system_error>

#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/IO/exporter/BaseExporter.hh>
#include <OpenMesh/Core/IO/importer/BaseImporter.hh>
#include <OpenMesh/Core/Mesh/BaseKernel.hh>
#include <OpenMesh/Core/System/omstream.hh>

#include "engine/io/atomic_file.h"
#include "engine/io/gltf_model.h"

namespace headon::io {

namespace {

namespace om = OpenMesh;
using om::IO::Options;

std::mutex& openmesh_mutex() {
    static std::mutex mutex;
    return mutex;
}

// OpenMesh reports through global streams; a library must not print, so they are off while it works.
class QuietOpenMesh {
public:
    QuietOpenMesh() {
        ::omerr().disable();
        ::omlog().disable();
        ::omout().disable();
    }
    ~QuietOpenMesh() {
        ::omerr().enable();
        ::omlog().enable();
        ::omout().enable();
    }
};

// OpenMesh's PLY writer asks the exporter for a kernel to list custom properties; an empty one has none.
class EmptyKernel : public om::BaseKernel {};

// A flat triangle list seen through OpenMesh's exporter interface; only what the PLY writer asks
// for carries data.
class TriangleExporter final : public om::IO::BaseExporter {
public:
    explicit TriangleExporter(const TriangleMesh& mesh) : m_mesh(mesh) {}

    om::Vec3f point(om::VertexHandle v) const override {
        const glm::vec3& p = m_mesh.positions[size_t(v.idx())];
        return {p.x, p.y, p.z};
    }
    om::Vec3d pointd(om::VertexHandle v) const override { return om::Vec3d(point(v)); }
    bool is_point_double() const override { return false; }
    om::Vec3f normal(om::VertexHandle v) const override {
        if (m_mesh.normals.empty()) return {0, 0, 0};
        const glm::vec3& n = m_mesh.normals[size_t(v.idx())];
        return {n.x, n.y, n.z};
    }
    om::Vec3d normald(om::VertexHandle v) const override { return om::Vec3d(normal(v)); }
    bool is_normal_double() const override { return false; }
    om::Vec3uc color(om::VertexHandle v) const override {
        if (m_mesh.colors.empty()) return {0, 0, 0};
        const glm::u8vec3& c = m_mesh.colors[size_t(v.idx())];
        return {c.r, c.g, c.b};
    }
    om::Vec4uc colorA(om::VertexHandle v) const override {
        const om::Vec3uc c = color(v);
        return {c[0], c[1], c[2], 255};
    }
    om::Vec3ui colori(om::VertexHandle v) const override {
        const om::Vec3uc c = color(v);
        return {c[0], c[1], c[2]};
    }
    om::Vec4ui colorAi(om::VertexHandle v) const override {
        const om::Vec3uc c = color(v);
        return {c[0], c[1], c[2], 255u};
    }
    om::Vec3f colorf(om::VertexHandle v) const override {
        const om::Vec3uc c = color(v);
        return {c[0] / 255.0f, c[1] / 255.0f, c[2] / 255.0f};
    }
    om::Vec4f colorAf(om::VertexHandle v) const override {
        const om::Vec3f c = colorf(v);
        return {c[0], c[1], c[2], 1.0f};
    }
    om::Vec2f texcoord(om::VertexHandle) const override { return {0, 0}; }
    om::Vec2f texcoord(om::HalfedgeHandle) const override { return {0, 0}; }
    om::Attributes::StatusInfo status(om::VertexHandle) const override { return {}; }

    unsigned int get_vhandles(om::FaceHandle f, std::vector<om::VertexHandle>& out) const override {
        const glm::uvec3& t = m_mesh.triangles[size_t(f.idx())];
        out = {om::VertexHandle(int(t.x)), om::VertexHandle(int(t.y)), om::VertexHandle(int(t.z))};
        return 3;
    }
    om::HalfedgeHandle getHeh(om::FaceHandle, om::VertexHandle) const override { return om::HalfedgeHandle(); }
    unsigned int get_face_texcoords(std::vector<om::Vec2f>&) const override { return 0; }
    om::Vec3f normal(om::FaceHandle) const override { return {0, 0, 0}; }
    om::Vec3d normald(om::FaceHandle) const override { return {0, 0, 0}; }
    om::Vec3uc color(om::FaceHandle) const override { return {0, 0, 0}; }
    om::Vec4uc colorA(om::FaceHandle) const override { return {0, 0, 0, 255}; }
    om::Vec3ui colori(om::FaceHandle) const override { return {0, 0, 0}; }
    om::Vec4ui colorAi(om::FaceHandle) const override { return {0, 0, 0, 255}; }
    om::Vec3f colorf(om::FaceHandle) const override { return {0, 0, 0}; }
    om::Vec4f colorAf(om::FaceHandle) const override { return {0, 0, 0, 1}; }
    om::Attributes::StatusInfo status(om::FaceHandle) const override { return {}; }

    om::Vec3uc color(om::EdgeHandle) const override { return {0, 0, 0}; }
    om::Vec4uc colorA(om::EdgeHandle) const override { return {0, 0, 0, 255}; }
    om::Vec3ui colori(om::EdgeHandle) const override { return {0, 0, 0}; }
    om::Vec4ui colorAi(om::EdgeHandle) const override { return {0, 0, 0, 255}; }
    om::Vec3f colorf(om::EdgeHandle) const override { return {0, 0, 0}; }
    om::Vec4f colorAf(om::EdgeHandle) const override { return {0, 0, 0, 1}; }
    om::Attributes::StatusInfo status(om::EdgeHandle) const override { return {}; }

    int get_halfedge_id(om::VertexHandle) override { return -1; }
    int get_halfedge_id(om::FaceHandle) override { return -1; }
    int get_next_halfedge_id(om::HalfedgeHandle) override { return -1; }
    int get_to_vertex_id(om::HalfedgeHandle) override { return -1; }
    int get_face_id(om::HalfedgeHandle) override { return -1; }
    om::Attributes::StatusInfo status(om::HalfedgeHandle) const override { return {}; }

    const om::BaseKernel* kernel() override { return &m_kernel; }
    size_t n_vertices() const override { return m_mesh.positions.size(); }
    size_t n_faces() const override { return m_mesh.triangles.size(); }
    size_t n_edges() const override { return 0; }
    bool is_triangle_mesh() const override { return true; }
    bool has_vertex_normals() const override { return !m_mesh.normals.empty(); }
    bool has_vertex_colors() const override { return !m_mesh.colors.empty(); }

private:
    const TriangleMesh& m_mesh;
    EmptyKernel m_kernel;
};

// Collects what OpenMesh's PLY reader parses into a flat triangle list, keeping file order, and
// remembers the first face it had to refuse (OpenMesh only counts those).
class TriangleImporter final : public om::IO::BaseImporter {
public:
    TriangleMesh mesh;
    bool has_normals = false, has_colors = false;
    std::string face_error;

    om::VertexHandle add_vertex(const om::Vec3f& p) override {
        mesh.positions.emplace_back(p[0], p[1], p[2]);
        mesh.normals.emplace_back(0.0f);
        mesh.colors.emplace_back(0);
        return om::VertexHandle(int(mesh.positions.size() - 1));
    }
    om::VertexHandle add_vertex() override { return add_vertex(om::Vec3f(0, 0, 0)); }
    om::HalfedgeHandle add_edge(om::VertexHandle, om::VertexHandle) override { return om::HalfedgeHandle(); }
    om::FaceHandle add_face(const VHandles& corners) override {
        const size_t face = m_faces_seen++;
        if (corners.size() != 3) {
            note_face_error("face " + std::to_string(face) + " has " + std::to_string(corners.size()) +
                            " corners (only triangles are read)");
            return om::FaceHandle();
        }
        for (const om::VertexHandle& v : corners) {
            if (v.idx() < 0 || size_t(v.idx()) >= mesh.positions.size()) {
                note_face_error("face " + std::to_string(face) + " names vertex " + std::to_string(v.idx()) +
                                " of " + std::to_string(mesh.positions.size()));
                return om::FaceHandle();
            }
        }
        mesh.triangles.emplace_back(uint32_t(corners[0].idx()), uint32_t(corners[1].idx()), uint32_t(corners[2].idx()));
        return om::FaceHandle(int(mesh.triangles.size() - 1));
    }
    om::FaceHandle add_face(om::HalfedgeHandle) override { return om::FaceHandle(); }
    void add_face_texcoords(om::FaceHandle, om::VertexHandle, const std::vector<om::Vec2f>&) override {}
    void add_face_texcoords(om::FaceHandle, om::VertexHandle, const std::vector<om::Vec3f>&) override {}
    void set_face_texindex(om::FaceHandle, int) override {}
    void set_point(om::VertexHandle v, const om::Vec3f& p) override {
        if (valid(v)) mesh.positions[size_t(v.idx())] = {p[0], p[1], p[2]};
    }
    void set_halfedge(om::VertexHandle, om::HalfedgeHandle) override {}
    void set_normal(om::VertexHandle v, const om::Vec3f& n) override {
        has_normals = true;
        if (valid(v)) mesh.normals[size_t(v.idx())] = {n[0], n[1], n[2]};
    }
    void set_normal(om::VertexHandle v, const om::Vec3d& n) override { set_normal(v, om::Vec3f(n)); }
    void set_color(om::VertexHandle v, const om::Vec3uc& c) override {
        has_colors = true;
        if (valid(v)) mesh.colors[size_t(v.idx())] = {c[0], c[1], c[2]};
    }
    void set_color(om::VertexHandle v, const om::Vec4uc& c) override { set_color(v, om::Vec3uc(c[0], c[1], c[2])); }
    void set_color(om::VertexHandle v, const om::Vec3f& c) override {
        set_color(v, om::Vec3uc(to_byte(c[0]), to_byte(c[1]), to_byte(c[2])));
    }
    void set_color(om::VertexHandle v, const om::Vec4f& c) override { set_color(v, om::Vec3f(c[0], c[1], c[2])); }
    void set_texcoord(om::VertexHandle, const om::Vec2f&) override {}
    void set_status(om::VertexHandle, const om::Attributes::StatusInfo&) override {}
    void set_next(om::HalfedgeHandle, om::HalfedgeHandle) override {}
    void set_face(om::HalfedgeHandle, om::FaceHandle) override {}
    void request_face_texcoords2D() override {}
    void set_texcoord(om::HalfedgeHandle, const om::Vec2f&) override {}
    void set_texcoord(om::VertexHandle, const om::Vec3f&) override {}
    void set_texcoord(om::HalfedgeHandle, const om::Vec3f&) override {}
    void set_status(om::HalfedgeHandle, const om::Attributes::StatusInfo&) override {}
    void set_color(om::EdgeHandle, const om::Vec3uc&) override {}
    void set_color(om::EdgeHandle, const om::Vec4uc&) override {}
    void set_color(om::EdgeHandle, const om::Vec3f&) override {}
    void set_color(om::EdgeHandle, const om::Vec4f&) override {}
    void set_status(om::EdgeHandle, const om::Attributes::StatusInfo&) override {}
    void set_normal(om::FaceHandle, const om::Vec3f&) override {}
    void set_normal(om::FaceHandle, const om::Vec3d&) override {}
    void set_color(om::FaceHandle, const om::Vec3uc&) override {}
    void set_color(om::FaceHandle, const om::Vec4uc&) override {}
    void set_color(om::FaceHandle, const om::Vec3f&) override {}
    void set_color(om::FaceHandle, const om::Vec4f&) override {}
    void set_status(om::FaceHandle, const om::Attributes::StatusInfo&) override {}
    void add_texture_information(int, std::string) override {}
    om::BaseKernel* kernel() override { return &m_kernel; }
    bool is_triangle_mesh() const override { return true; }
    void reserve(unsigned int vertices, unsigned int, unsigned int faces) override {
        mesh.positions.reserve(vertices);
        mesh.normals.reserve(vertices);
        mesh.colors.reserve(vertices);
        mesh.triangles.reserve(faces);
    }
    size_t n_vertices() const override { return mesh.positions.size(); }
    size_t n_faces() const override { return mesh.triangles.size(); }
    size_t n_edges() const override { return 0; }

    size_t faces_seen() const { return m_faces_seen; }

private:
    bool valid(om::VertexHandle v) const { return v.idx() >= 0 && size_t(v.idx()) < mesh.positions.size(); }
    static unsigned char to_byte(float c) { return (unsigned char)std::lround(std::fmin(std::fmax(c, 0.0f), 1.0f) * 255.0f); }
    void note_face_error(std::string reason) {
        if (face_error.empty()) face_error = std::move(reason);
    }
    EmptyKernel m_kernel;
    size_t m_faces_seen = 0;
};

struct PlyHeader {
    bool ok = false;
    bool ascii = false;
    long long vertices = -1, faces = 0;
    long long data_lines = 0;  // non-empty lines after end_header (ASCII files)
};

// The element counts the header promises, read independently of OpenMesh: its ASCII reader runs
// past the end of a truncated file without saying so (a failed extraction leaves the previous
// face's indices in place, so it even adds faces), hence the counts and, for ASCII, the lines
// (one element per line, as every PLY writer does) expose truncation.
PlyHeader parse_header(const std::string& text) {
    PlyHeader header;
    if (text.rfind("ply", 0) != 0) return header;
    std::istringstream in(text);
    std::string line;
    while (std::getline(in, line)) {
        if (!line.empty() && line.back() == '\r') line.pop_back();
        std::istringstream words(line);
        std::string keyword, element;
        long long count = 0;
        words >> keyword;
        if (keyword == "end_header") {
            header.ok = header.vertices >= 0;
            break;
        }
        if (keyword == "format" && (words >> element)) header.ascii = element == "ascii";
        if (keyword == "element" && (words >> element >> count)) {
            if (element == "vertex") header.vertices = count;
            if (element == "face") header.faces = count;
        }
    }
    if (header.ok && header.ascii)
        while (std::getline(in, line))
            header.data_lines += line.find_first_not_of(" \t\r") != std::string::npos;
    return header;
}

}  // namespace

Result<void> validate_mesh(const TriangleMesh& mesh) {
    const size_t n = mesh.positions.size();
    if (!mesh.normals.empty() && mesh.normals.size() != n)
        return make_error("mesh has " + std::to_string(mesh.normals.size()) + " normals for " + std::to_string(n) +
                          " vertices");
    if (!mesh.colors.empty() && mesh.colors.size() != n)
        return make_error("mesh has " + std::to_string(mesh.colors.size()) + " colours for " + std::to_string(n) +
                          " vertices");
    for (size_t t = 0; t < mesh.triangles.size(); ++t) {
        const glm::uvec3& tri = mesh.triangles[t];
        if (tri.x >= n || tri.y >= n || tri.z >= n)
            return make_error("mesh triangle " + std::to_string(t) + " names a vertex beyond its " + std::to_string(n));
    }
    return {};
}

Result<void> write_ply(const std::filesystem::path& path, const TriangleMesh& mesh) {
    if (auto ok = validate_mesh(mesh); !ok) return make_error("cannot write '" + path.string() + "': " + ok.error().reason);
    Options options = Options::Binary;  // little-endian unless Options::MSB is set
    if (!mesh.normals.empty()) options += Options::VertexNormal;
    if (!mesh.colors.empty()) options += Options::VertexColor;
    std::ostringstream bytes(std::ios::binary);
    bool written = false;
    {
        std::lock_guard lock(openmesh_mutex());
        QuietOpenMesh quiet;
        TriangleExporter exporter(mesh);
        written = om::IO::IOManager().write(bytes, ".ply", exporter, options);
    }
    if (!written) return make_error("cannot write '" + path.string() + "': OpenMesh's PLY writer refused the mesh");
    return write_file_atomic(path, bytes.str());
}

Result<TriangleMesh> read_ply(const std::filesystem::path& path) {
    const std::string name = "'" + path.string() + "'";
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) return make_error("PLY file " + name + " does not exist");
    std::string text;
    {
        std::ifstream in(path, std::ios::binary);
        if (!in) return make_error("cannot open PLY file " + name);
        std::ostringstream buffer;
        buffer << in.rdbuf();
        text = std::move(buffer).str();
    }
    const PlyHeader header = parse_header(text);
    if (!header.ok) return make_error("PLY file " + name + " has no valid PLY header (not a PLY file, or truncated)");

    TriangleImporter importer;
    Options options = Options::VertexNormal;
    options += Options::VertexColor;
    bool read = false;
    {
        std::lock_guard lock(openmesh_mutex());
        QuietOpenMesh quiet;
        std::istringstream stream(text, std::ios::binary);
        read = om::IO::IOManager().read(stream, ".ply", importer, options);
    }
    if (!read) return make_error("OpenMesh could not read PLY file " + name + " (corrupt or truncated)");
    if (!importer.face_error.empty()) return make_error("PLY file " + name + ": " + importer.face_error);
    if (header.ascii && header.data_lines < header.vertices + header.faces)
        return make_error("PLY file " + name + " promises " + std::to_string(header.vertices) + " vertices and " +
                          std::to_string(header.faces) + " faces but has only " + std::to_string(header.data_lines) +
                          " lines of data (truncated)");
    if ((long long)importer.mesh.positions.size() != header.vertices ||
        (long long)importer.faces_seen() != header.faces)
        return make_error("PLY file " + name + " promises " + std::to_string(header.vertices) + " vertices and " +
                          std::to_string(header.faces) + " faces but holds " +
                          std::to_string(importer.mesh.positions.size()) + " and " +
                          std::to_string(importer.faces_seen()) + " (truncated)");
    TriangleMesh mesh = std::move(importer.mesh);
    if (!importer.has_normals) mesh.normals.clear();
    if (!importer.has_colors) mesh.colors.clear();
    return mesh;
}

Result<void> write_glb(const std::filesystem::path& path, const TriangleMesh& mesh) {
    if (auto ok = validate_mesh(mesh); !ok) return make_error("cannot write '" + path.string() + "': " + ok.error().reason);
    if (mesh.positions.empty() || mesh.triangles.empty())
        return make_error("cannot write '" + path.string() + "': the mesh is empty");
    tinygltf::Model model;
    model.asset.version = "2.0";
    model.asset.generator = "HeadOn";
    gltf::GlbBuilder builder(model);
    glm::vec3 lo = mesh.positions[0], hi = mesh.positions[0];
    for (const glm::vec3& p : mesh.positions) {
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
    }
    tinygltf::Primitive primitive;
    primitive.mode = TINYGLTF_MODE_TRIANGLES;
    const int positions = builder.add_view(mesh.positions, 0, gltf::ViewTarget::vertices, "positions");
    primitive.attributes["POSITION"] = builder.add_accessor(
        positions, {.component = gltf::ComponentType::f32, .element = gltf::ElementType::vec3,
                    .count = mesh.positions.size(), .min = {lo.x, lo.y, lo.z}, .max = {hi.x, hi.y, hi.z}});
    if (!mesh.normals.empty()) {
        const int normals = builder.add_view(mesh.normals, 0, gltf::ViewTarget::vertices, "normals");
        primitive.attributes["NORMAL"] = builder.add_accessor(
            normals, {.component = gltf::ComponentType::f32, .element = gltf::ElementType::vec3, .count = mesh.normals.size()});
    }
    if (!mesh.colors.empty()) {
        // glTF allows normalised u8 colours only as vec3/vec4 with 4-byte aligned elements: pad to RGBA.
        std::vector<glm::u8vec4> rgba;
        rgba.reserve(mesh.colors.size());
        for (const glm::u8vec3& c : mesh.colors) rgba.emplace_back(c, 255);
        const int colors = builder.add_view(rgba, 0, gltf::ViewTarget::vertices, "colors");
        primitive.attributes["COLOR_0"] =
            builder.add_accessor(colors, {.component = gltf::ComponentType::u8, .element = gltf::ElementType::vec4,
                                          .count = rgba.size(), .normalized = true});
    }
    const int indices = builder.add_view(mesh.triangles, 0, gltf::ViewTarget::indices, "indices");
    primitive.indices = builder.add_accessor(
        indices, {.component = gltf::ComponentType::u32, .element = gltf::ElementType::scalar, .count = mesh.triangles.size() * 3});
    tinygltf::Mesh gltf_mesh;
    gltf_mesh.name = path.stem().string();
    gltf_mesh.primitives.push_back(std::move(primitive));
    model.meshes.push_back(std::move(gltf_mesh));
    tinygltf::Node node;
    node.mesh = 0;
    model.nodes.push_back(std::move(node));
    tinygltf::Scene scene;
    scene.nodes = {0};
    model.scenes.push_back(std::move(scene));
    model.defaultScene = 0;

    auto size = gltf::write_glb_verified(model, path, [&](const std::filesystem::path& written) -> Result<void> {
        auto back = gltf::read_glb(written);
        if (!back) return back.error();
        auto read_positions = gltf::read_accessor<glm::vec3>(*back, back->meshes.at(0).primitives.at(0).attributes.at("POSITION"),
                                                        gltf::ComponentType::f32, gltf::ElementType::vec3, "positions");
        if (!read_positions) return read_positions.error();
        if (read_positions->size() != mesh.positions.size())
            return make_error("'" + path.string() + "' did not read back with its " + std::to_string(mesh.positions.size()) +
                              " vertices");
        return {};
    });
    if (!size) return size.error();
    return {};
}

}  // namespace headon::io
