#include "compute/raster/raster_passes.h"

#include <cassert>
#include <vector>

#include "common/raster_interface.h"

namespace headon::raster {

namespace {
constexpr VkFormat k_colour = VK_FORMAT_R8G8B8A8_UNORM, k_depth = VK_FORMAT_R32_SFLOAT,
                   k_normal = VK_FORMAT_R32G32B32A32_SFLOAT, k_triangle = VK_FORMAT_R32_UINT,
                   k_barycentric = VK_FORMAT_R32G32_SFLOAT, k_depth_buffer = VK_FORMAT_D32_SFLOAT;

// Attachment, plus what later passes may do with a target: sample or load it, copy it out.
gpu::ImageDesc target(const Intrinsics& k, VkFormat format, const char* name) {
    const bool depth = format == k_depth_buffer;
    VkImageUsageFlags usage = VK_IMAGE_USAGE_TRANSFER_SRC_BIT | VK_IMAGE_USAGE_SAMPLED_BIT |
                              (depth ? VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT
                                     : VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_STORAGE_BIT);
    return {.width = uint32_t(k.width), .height = uint32_t(k.height), .format = format, .usage = usage, .name = name};
}
}  // namespace

RasterTargets add_mesh_raster(graph::FrameGraph& graph, const RasterView& view,
                              std::span<const MeshRasterInput> meshes, const RasterTargets* into) {
    const gpu::RasterPipeline* pipeline = graph.raster_pipeline(
        {.vertex_shader = "raster/mesh_vs",
         .fragment_shader = "raster/mesh_fs",
         .bindings = {gpu::BindingKind::storage_buffer, gpu::BindingKind::storage_buffer,
                      gpu::BindingKind::storage_buffer},
         .push_constant_bytes = sizeof(shader::MeshRasterPush),
         .color_formats = {k_colour, k_depth, k_normal, k_triangle, k_barycentric},
         .depth_format = k_depth_buffer,
         .depth_compare = gpu::DepthCompare::greater});

    const gpu::RasterPipeline* textured = graph.raster_pipeline(
        {.vertex_shader = "raster/textured_vs",
         .fragment_shader = "raster/textured_fs",
         .bindings = {gpu::BindingKind::storage_buffer, gpu::BindingKind::storage_buffer,
                      gpu::BindingKind::storage_buffer, gpu::BindingKind::storage_buffer,
                      gpu::BindingKind::storage_buffer, gpu::BindingKind::sampled_image},
         .push_constant_bytes = sizeof(shader::MeshRasterPush),
         .color_formats = {k_colour, k_depth, k_normal, k_triangle, k_barycentric},
         .depth_format = k_depth_buffer,
         .depth_compare = gpu::DepthCompare::greater});

    const gpu::RasterPipeline* coverage = graph.raster_pipeline(
        {.vertex_shader = "raster/mesh_vs",
         .fragment_shader = "raster/coverage_fs",
         .bindings = {gpu::BindingKind::storage_buffer, gpu::BindingKind::storage_buffer,
                      gpu::BindingKind::storage_buffer},
         .push_constant_bytes = sizeof(shader::MeshRasterPush),
         .color_formats = {k_triangle, k_barycentric},
         .depth_format = k_depth_buffer,
         .depth_compare = gpu::DepthCompare::greater});

    struct Draw {
        graph::BufferHandle positions, triangles, normals, uvs, lighting;
        graph::ImageHandle albedo;
        uint32_t vertex_count;
        shader::MeshRasterPush push;
    };
    struct Data {
        RasterTargets out;
        std::vector<Draw> draws;
        bool load = false, coverage_only = false;
    };
    const Intrinsics& k = view.intrinsics;
    return graph.add_pass<Data>(
        "raster.mesh", graph::PassKind::raster,
        [&](graph::PassBuilder& b, Data& d) {
            d.load = into != nullptr;
            d.coverage_only = view.coverage_only;
            auto attach = [&](graph::ImageHandle existing, VkFormat format, const char* name, graph::Access access) {
                graph::ImageHandle h = into ? existing : b.create_image(target(k, format, name));
                return b.write(h, access);
            };
            const auto colour = graph::Access::color_attachment;
            if (!view.coverage_only) {
                d.out.colour = attach(into ? into->colour : graph::ImageHandle{}, k_colour, "raster.colour", colour);
                d.out.depth = attach(into ? into->depth : graph::ImageHandle{}, k_depth, "raster.depth", colour);
                d.out.normal = attach(into ? into->normal : graph::ImageHandle{}, k_normal, "raster.normal", colour);
            }
            d.out.triangle_id =
                attach(into ? into->triangle_id : graph::ImageHandle{}, k_triangle, "raster.triangle_id", colour);
            d.out.barycentric =
                attach(into ? into->barycentric : graph::ImageHandle{}, k_barycentric, "raster.barycentric", colour);
            d.out.depth_buffer = attach(into ? into->depth_buffer : graph::ImageHandle{}, k_depth_buffer,
                                        "raster.depth_buffer", graph::Access::depth_attachment);
            for (const MeshRasterInput& mesh : meshes) {
                Draw draw{.positions = b.read(mesh.positions),
                          .triangles = b.read(mesh.triangles),
                          .vertex_count = 3 * mesh.triangle_count};
                // Without normals (or with no normal target to fill) the positions stand in for
                // binding 2, which the shader then ignores.
                const bool smooth = mesh.normals.valid() && !view.coverage_only;
                draw.normals = smooth ? b.read(mesh.normals) : draw.positions;
                draw.push.smooth_normals = smooth ? 1u : 0u;
                draw.push.camera_from_model = mesh.camera_from_model;
                draw.push.intrinsics = glm::vec4(float(k.fx), float(k.fy), float(k.cx), float(k.cy));
                draw.push.ndc_scale = glm::vec2(2.0 / k.width, 2.0 / k.height);
                draw.push.near_m = view.near_m;
                draw.push.triangle_offset = mesh.triangle_offset;
                if (mesh.uvs.valid() && mesh.albedo.valid() && !view.coverage_only) {
                    draw.uvs = b.read(mesh.uvs);
                    draw.albedo = b.read(mesh.albedo, graph::Access::sampled_read);
                    draw.lighting = b.read(view.lighting);  // an invalid handle fails compile()
                }
                d.draws.push_back(draw);
            }
        },
        [pipeline, textured, coverage](const Data& d, graph::PassContext& ctx) {
            using graph::ColorAttachment;
            auto colour = [&](graph::ImageHandle h, glm::vec4 clear) {
                ColorAttachment a = ColorAttachment::cleared(h, clear);
                a.load = d.load;
                return a;
            };
            ColorAttachment triangle = ColorAttachment::cleared_uint(d.out.triangle_id, HEADON_RASTER_EMPTY_TRIANGLE);
            triangle.load = d.load;
            const graph::DepthAttachment depth{.image = d.out.depth_buffer, .clear = 0.0f, .load = d.load};
            if (d.coverage_only)
                ctx.begin_rendering({triangle, colour(d.out.barycentric, glm::vec4(0))}, depth);
            else
                ctx.begin_rendering({colour(d.out.colour, glm::vec4(0, 0, 0, 1)), colour(d.out.depth, glm::vec4(0)),
                                     colour(d.out.normal, glm::vec4(0)), triangle, colour(d.out.barycentric, glm::vec4(0))},
                                    depth);
            for (const Draw& draw : d.draws) {
                if (!draw.vertex_count) continue;
                if (d.coverage_only)
                    ctx.draw(coverage, {draw.positions, draw.triangles, draw.normals}, draw.push, draw.vertex_count);
                else if (draw.albedo.valid())
                    ctx.draw(textured, {draw.positions, draw.triangles, draw.normals, draw.uvs, draw.lighting, draw.albedo},
                             draw.push, draw.vertex_count);
                else
                    ctx.draw(pipeline, {draw.positions, draw.triangles, draw.normals}, draw.push, draw.vertex_count);
            }
            ctx.end_rendering();
        }).out;
}

graph::ImageHandle add_texture_upload(graph::FrameGraph& graph, graph::ImageHandle image, uint32_t width,
                                      uint32_t height, std::span<const uint32_t> texels) {
    assert(texels.size() == size_t(width) * height);
    const shader::TextureUploadPush push{width, height, 0, 0};
    const gpu::ComputePipeline* pipeline = graph.compute_pipeline(
        {.shader = "raster/texture_upload",
         .bindings = {gpu::BindingKind::storage_buffer, gpu::BindingKind::storage_image},
         .push_constant_bytes = sizeof(push)});
    const graph::BufferHandle source = graph.upload_new_buffer("raster.texture.texels", texels.data(), texels.size_bytes());
    struct Data {
        graph::BufferHandle texels;
        graph::ImageHandle out;
    };
    return graph.add_pass<Data>(
        "raster.texture.upload", graph::PassKind::compute,
        [&](graph::PassBuilder& b, Data& d) {
            d.texels = b.read(source);
            d.out = b.write(image, graph::Access::storage_write);
        },
        [pipeline, push](const Data& d, graph::PassContext& ctx) {
            constexpr uint32_t g = HEADON_RASTER_UPLOAD_GROUP;
            ctx.dispatch(pipeline, {d.texels, d.out}, push, {(push.width + g - 1) / g, (push.height + g - 1) / g, 1});
        }).out;
}

}  // namespace headon::raster
