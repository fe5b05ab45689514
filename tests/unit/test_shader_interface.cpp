// Shader bindings reflected from the embedded SPIR-V (SPIRV-Cross), no GPU: kinds, GLSL names,
// read-only / written, and the check of a pipeline layout against them.
#include <string>

#include <gtest/gtest.h>

#include "engine/gpu/pipeline.h"
#include "engine/gpu/raster_pipeline.h"
#include "engine/gpu/shader_interface.h"

using namespace headon;
using gpu::BindingKind;

TEST(ShaderInterface, ReadonlyAndWriteonlyBuffersComeFromTheSpirv) {
    auto shader = gpu::reflect_shader("depth/downsample");
    ASSERT_TRUE(shader.ok()) << shader.error().reason;
    ASSERT_EQ(shader->bindings.size(), 2u);
    const gpu::ShaderBinding& in = shader->bindings[0];
    const gpu::ShaderBinding& out = shader->bindings[1];
    EXPECT_EQ(in.set, 0u);
    EXPECT_EQ(in.binding, 0u);
    EXPECT_EQ(in.kind, BindingKind::storage_buffer);
    EXPECT_EQ(in.name, "In");  // from the unoptimised copy: -O strips OpName
    EXPECT_TRUE(in.used && in.reads && !in.writes);
    EXPECT_EQ(out.binding, 1u);
    EXPECT_EQ(out.name, "Out");
    EXPECT_TRUE(out.used && !out.reads && out.writes);
}

TEST(ShaderInterface, PlainBuffersReadAndWriteAndImagesKeepTheirKind) {
    auto splat = gpu::reflect_shader("registration/splat");
    ASSERT_TRUE(splat.ok()) << splat.error().reason;
    const gpu::ShaderBinding* nearest = splat->find(0, 1);
    ASSERT_NE(nearest, nullptr);
    EXPECT_EQ(nearest->name, "Nearest");
    EXPECT_TRUE(nearest->reads && nearest->writes);

    auto upload = gpu::reflect_shader("raster/texture_upload");
    ASSERT_TRUE(upload.ok()) << upload.error().reason;
    const gpu::ShaderBinding* target = upload->find(0, 1);
    ASSERT_NE(target, nullptr);
    EXPECT_EQ(target->kind, BindingKind::storage_image);
    EXPECT_EQ(target->name, "target");
    EXPECT_TRUE(!target->reads && target->writes);
}

TEST(ShaderInterface, RasterStagesMergeIntoOneLayout) {
    const std::vector<BindingKind> layout{BindingKind::storage_buffer, BindingKind::storage_buffer,
                                          BindingKind::storage_buffer, BindingKind::storage_buffer,
                                          BindingKind::storage_buffer, BindingKind::sampled_image};
    auto merged = gpu::raster_interface(
        {.vertex_shader = "raster/textured_vs", .fragment_shader = "raster/textured_fs", .bindings = layout});
    ASSERT_TRUE(merged.ok()) << merged.error().reason;
    EXPECT_EQ(merged->shader, "raster/textured_vs+raster/textured_fs");
    ASSERT_EQ(merged->bindings.size(), 6u);
    const gpu::ShaderBinding* albedo = merged->find(0, 5);
    ASSERT_NE(albedo, nullptr);
    EXPECT_EQ(albedo->kind, BindingKind::sampled_image);
    EXPECT_EQ(albedo->name, "albedo");
    EXPECT_TRUE(albedo->reads && !albedo->writes);
    for (const auto& b : merged->bindings) EXPECT_FALSE(b.writes) << b.name;
}

TEST(ShaderInterface, LayoutMustCoverTheShaderWithTheSameKinds) {
    auto short_layout = gpu::compute_interface({.shader = "depth/downsample", .bindings = {BindingKind::storage_buffer}});
    ASSERT_FALSE(short_layout.ok());
    EXPECT_NE(short_layout.error().reason.find("depth/downsample: set 0 binding 1 ('Out') is beyond the pipeline "
                                               "layout's 1 bindings"),
              std::string::npos)
        << short_layout.error().reason;

    auto wrong_kind = gpu::compute_interface(
        {.shader = "depth/downsample", .bindings = {BindingKind::storage_buffer, BindingKind::storage_image}});
    ASSERT_FALSE(wrong_kind.ok());
    EXPECT_NE(wrong_kind.error().reason.find("set 0 binding 1 ('Out') is a storage buffer in the shader but a "
                                             "storage image in the layout"),
              std::string::npos)
        << wrong_kind.error().reason;

    auto missing = gpu::reflect_shader("nowhere/none");
    ASSERT_FALSE(missing.ok());
    EXPECT_NE(missing.error().reason.find("not compiled into this binary"), std::string::npos);
}
