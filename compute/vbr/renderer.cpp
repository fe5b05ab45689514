#include "compute/vbr/renderer.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "compute/raster/raster_passes.h"
#include "compute/vbr/field_extension.h"
#include "compute/vbr/vbr_passes.h"
#include "engine/io/image_io.h"
#include "engine/util/pixel_packing.h"
#include "engine/util/quoted.h"

namespace headon::vbr {

namespace fs = std::filesystem;

namespace {

constexpr std::array<const char*, part_count> k_part_masks{"body", "neck", "head"};  // io::JointId order

std::string size_text(int width, int height) { return std::to_string(width) + "×" + std::to_string(height); }

template <class T>
Result<passes::PersistentBuffer> persistent(gpu::Context& context, const std::vector<T>& values, const std::string& name) {
    auto buffer = passes::PersistentBuffer::create(context, std::max<size_t>(1, values.size()) * sizeof(T), name);
    if (!buffer) return buffer.error();
    buffer->set(values);
    return buffer;
}

// A keyframe's colour with its alpha matte in A, as the composite pass reads it. Errors name the
// file: unreadable, truncated, or of another size than `camera`.
Result<std::vector<uint32_t>> load_keyframe_words(const io::RigKeyframe& key, const Intrinsics& camera) {
    auto colour = io::read_color(key.color);
    if (!colour) return colour.error();
    auto alpha = io::read_grey_png(key.alpha);
    if (!alpha) return alpha.error();
    for (const auto& [file, w, h] : {std::tuple{key.color, colour->width, colour->height}, {key.alpha, alpha->width, alpha->height}})
        if (w != camera.width || h != camera.height)
            return make_error(quoted(file) + " is " + size_text(w, h) + ", the rig's colour camera " +
                              size_text(camera.width, camera.height));
    std::vector<uint32_t> words(colour->pixels.size());
    for (size_t i = 0; i < words.size(); ++i)
        words[i] = (pack_rgba_word(colour->pixels[i]) & 0x00FFFFFFu) | uint32_t(alpha->pixels[i]) << 24;
    return words;
}

}  // namespace

Renderer::Renderer(gpu::Context& context, const io::RigBundle& rig, body::RigGpu deform, const RendererParams& params)
    : m_context(&context), m_rig(rig), m_deform(std::move(deform)), m_retrieval([&] {
          std::vector<PartRotations> orientations;
          for (const io::RigKeyframe& key : rig.keyframes) {
              PartRotations r;
              for (uint32_t p = 0; p < part_count; ++p) r[p] = glm::dmat3(key.camera_from_part[p]);
              orientations.push_back(r);
          }
          return orientations;
      }(), params.retrieval) {}

Result<std::unique_ptr<Renderer>> Renderer::create(gpu::Context& context, const io::RigBundle& rig, const RendererParams& params) {
    const fs::path glb = rig.dir / "rig.glb";
    if (rig.keyframes.empty()) return make_error(quoted(rig.dir / "keyframes" / "keyframes.json") + " lists no keyframe");
    const io::TriangleMesh& proxy = rig.mesh.proxy;
    const size_t n = proxy.positions.size();
    std::vector<glm::vec4> masks(n, glm::vec4(0.0f));
    for (uint32_t p = 0; p < part_count; ++p) {
        auto found = rig.mesh.masks.find(k_part_masks[p]);
        if (found == rig.mesh.masks.end() || found->second.size() != n)
            return make_error(quoted(glb) + " has no \"" + k_part_masks[p] + "\" mask for every vertex");
        for (size_t v = 0; v < n; ++v) masks[v][p] = found->second[v];
    }
    std::vector<uint32_t> colours(proxy.colors.size() == n ? n : 0);  // none: no mesh baseline
    for (size_t v = 0; v < colours.size(); ++v) colours[v] = pack_rgba_word(proxy.colors[v]);
    std::vector<glm::uvec4> triangles;
    for (const glm::uvec3& t : proxy.triangles) triangles.emplace_back(t, 0u);
    auto plate = io::read_color(rig.background);
    if (!plate) return plate.error();
    if (plate->width != rig.colour.width || plate->height != rig.colour.height)
        return make_error(quoted(rig.background) + " is " + size_text(plate->width, plate->height) + ", the rig's colour camera " +
                          size_text(rig.colour.width, rig.colour.height));
    std::vector<uint32_t> background;
    pack_rgba_words(*plate, background);

    auto deform = body::RigGpu::create(context, proxy, rig.mesh.morphs, rig.mesh.skin, rig.mesh.skeleton, "vbr.rig");
    if (!deform) return make_error(quoted(glb) + ": " + deform.error().reason);
    std::unique_ptr<Renderer> out(new Renderer(context, rig, std::move(*deform), params));
    auto made = [&](std::optional<passes::PersistentBuffer>& slot, auto result) -> Result<void> {
        if (!result) return result.error();
        slot = std::move(*result);
        return {};
    };
    if (auto ok = made(out->m_triangles, persistent(context, triangles, "vbr.triangles")); !ok) return ok.error();
    if (auto ok = made(out->m_masks, persistent(context, masks, "vbr.masks")); !ok) return ok.error();
    if (auto ok = made(out->m_colours, persistent(context, colours, "vbr.colours")); !ok) return ok.error();
    if (auto ok = made(out->m_background, persistent(context, background, "vbr.background")); !ok) return ok.error();
    const size_t image_bytes = background.size() * sizeof(uint32_t);
    for (uint32_t p = 0; p < part_count; ++p)
        if (auto ok = made(out->m_slots[p], passes::PersistentBuffer::create(context, image_bytes, "vbr.keyframe" + std::to_string(p))); !ok)
            return ok.error();
    return out;
}

Result<std::array<graph::BufferHandle, part_count>> Renderer::import_keyframes(graph::FrameGraph& graph,
                                                                                const std::array<size_t, part_count>& wanted) {
    // A part whose keyframe is already in some slot reads that slot; the others load theirs into a
    // slot no part needs this frame (there are as many slots as parts).
    std::array<int, part_count> slot_of{-1, -1, -1};
    std::array<bool, part_count> needed{};
    for (uint32_t p = 0; p < part_count; ++p)
        for (uint32_t s = 0; s < part_count; ++s)
            if (m_slot_keyframe[s] == long(wanted[p])) slot_of[p] = int(s), needed[s] = true;
    for (uint32_t p = 0; p < part_count; ++p) {
        if (slot_of[p] >= 0) continue;
        uint32_t s = 0;
        while (needed[s]) ++s;
        auto words = load_keyframe_words(m_rig.keyframes[wanted[p]], m_rig.colour);
        if (!words) return words.error();
        m_slots[s]->set(*words);
        m_slot_keyframe[s] = long(wanted[p]);
        needed[s] = true;
        for (uint32_t q = p; q < part_count; ++q)
            if (wanted[q] == wanted[p]) slot_of[q] = int(s);
    }
    std::array<graph::BufferHandle, part_count> by_slot{}, imported{};
    for (uint32_t s = 0; s < part_count; ++s)
        if (needed[s]) by_slot[s] = m_slots[s]->import(graph);
    for (uint32_t p = 0; p < part_count; ++p) imported[p] = by_slot[size_t(slot_of[p])];
    return imported;
}

Result<RenderedFrame> Renderer::render(graph::TransientPool& pool, const body::RigPose& pose, RenderMode mode,
                                       bool with_field, bool with_depth, const FramePasses& post) {
    const ImageSize size{uint32_t(m_rig.colour.width), uint32_t(m_rig.colour.height)};
    graph::FrameGraph graph(m_context, &pool);
    const body::DeformedBuffers deformed = m_deform.add_deformation(graph, pose);
    ProxyData proxy{.triangles = m_triangles->import(graph), .rest = deformed.rest, .weights = deformed.weights,
                    .masks = m_masks->import(graph)};
    const raster::MeshRasterInput mesh{.positions = deformed.positions,
                                       .triangles = proxy.triangles,
                                       .triangle_count = uint32_t(m_rig.mesh.proxy.triangles.size()),
                                       .camera_from_model = glm::mat4(m_rig.depth_to_colour)};
    const raster::RasterTargets targets = raster::add_mesh_raster(graph, {.intrinsics = m_rig.colour, .coverage_only = true}, mesh);
    const ProxyCoverage coverage{targets.triangle_id, targets.barycentric};
    const graph::BufferHandle background = m_background->import(graph);

    RenderedFrame frame;
    graph::BufferHandle image;
    if (mode == RenderMode::mesh) {
        if (m_rig.mesh.proxy.colors.empty())
            return make_error(quoted(m_rig.dir / "rig.glb") + ": the proxy has no vertex colours (colour and depth were not one camera), so no mesh baseline");
        proxy.colours = m_colours->import(graph);
        image = add_baseline(graph, coverage, proxy, background, size);
    } else {
        // Retrieval: each part's orientation in the output camera against the keyframes'.
        const auto joints = body::reference::joint_transforms(m_rig.mesh.skeleton, pose);
        PartRotations wanted;
        for (uint32_t p = 0; p < part_count; ++p) wanted[p] = glm::dmat3(m_rig.depth_to_colour * joints[p]);
        frame.keyframes = m_retrieval.choose(wanted);
        shader::VbrKeyframePoses poses{};
        for (uint32_t p = 0; p < part_count; ++p)
            for (uint32_t j = 0; j < part_count; ++j)
                poses.keyframe_from_rest[3 * p + j] = glm::mat4(m_rig.keyframes[frame.keyframes[p]].camera_from_part[j]);
        poses.intrinsics = glm::vec4(float(m_rig.colour.fx), float(m_rig.colour.fy), float(m_rig.colour.cx), float(m_rig.colour.cy));
        auto keyframes = import_keyframes(graph, frame.keyframes);
        if (!keyframes) return keyframes.error();
        const graph::BufferHandle field = add_cross_projection(graph, coverage, proxy, poses, size);
        if (with_field) {
            graph.add_readback("vbr.field.readback", field, [&frame](const std::byte* data, size_t bytes) {
                frame.field.resize(bytes / sizeof(glm::vec4));
                std::memcpy(frame.field.data(), data, frame.field.size() * sizeof(glm::vec4));
            });
            for (uint32_t p = 0; p < part_count; ++p)
                for (uint32_t s = 0; s < part_count; ++s)
                    if (m_slot_keyframe[s] == long(frame.keyframes[p])) frame.keyframe_words[p] = m_slots[s]->contents<uint32_t>();
        }
        const graph::BufferHandle extended = add_field_extension(graph, field, {size.width, size.height, part_count}, "vbr.extend");
        image = add_composite(graph, extended, *keyframes, background, size);
    }
    if (post) image = post(graph, image);
    std::vector<uint32_t> words;
    graph.add_readback("vbr.frame.readback", image, [&words](const std::byte* data, size_t bytes) {
        words.resize(bytes / sizeof(uint32_t));
        std::memcpy(words.data(), data, words.size() * sizeof(uint32_t));
    });
    std::vector<float> depth_buffer;  // reversed, infinite: near / Z (raster_passes.h), 0 where empty
    if (with_depth)
        graph.add_readback("vbr.depth.readback", graph.copy_image_to_new_buffer("vbr.depth.copy", targets.depth_buffer),
                           [&depth_buffer](const std::byte* data, size_t bytes) {
                               depth_buffer.resize(bytes / sizeof(float));
                               std::memcpy(depth_buffer.data(), data, depth_buffer.size() * sizeof(float));
                           });
    if (auto ok = graph.compile(); !ok) return make_error("render: " + ok.error().reason);
    if (auto ok = graph.execute(); !ok) return make_error("render: " + ok.error().reason);
    frame.colour = Image<glm::u8vec3>(int(size.width), int(size.height));
    for (size_t i = 0; i < words.size() && i < frame.colour.pixels.size(); ++i) frame.colour.pixels[i] = unpack_rgb(words[i]);
    if (with_depth) {
        const float near_m = raster::RasterView{}.near_m;
        frame.depth_mm = Image<uint16_t>(int(size.width), int(size.height));
        for (size_t i = 0; i < depth_buffer.size() && i < frame.depth_mm.pixels.size(); ++i)
            frame.depth_mm.pixels[i] = depth_buffer[i] > 0 ? uint16_t(std::min(65535.0f, std::round(1000.0f * near_m / depth_buffer[i]))) : 0;
    }
    frame.profile = graph.profile();
    return frame;
}

}  // namespace headon::vbr
