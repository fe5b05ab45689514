// Frame-graph compilation without a GPU: culling, ordering, derived barriers and misuse reports.
#include <functional>

#include <gtest/gtest.h>

#include "engine/graph/frame_graph.h"

using namespace headon;
using namespace headon::graph;

namespace {

struct One {
    BufferHandle out;
};
struct Two {
    BufferHandle in, out;
};

// producer → consumer → readback, plus an unconsumed pass that must be culled.
struct Chain {
    FrameGraph graph{nullptr, nullptr};
    BufferHandle produced, consumed;

    Chain() {
        produced = graph
                       .add_pass<One>(
                           "test.produce", PassKind::compute,
                           [](PassBuilder& b, One& d) {
                               d.out = b.write(b.create_buffer({.size = 64, .name = "test.a"}));
                           },
                           [](const One& d, PassContext& ctx) { ctx.dispatch(nullptr, {d.out}, nullptr, 0, {1, 1, 1}); })
                       .out;
        consumed = graph
                       .add_pass<Two>(
                           "test.consume", PassKind::compute,
                           [&](PassBuilder& b, Two& d) {
                               d.in = b.read(produced);
                               d.out = b.write(b.create_buffer({.size = 64, .name = "test.b"}));
                           },
                           [](const Two& d, PassContext& ctx) {
                               ctx.dispatch(nullptr, {d.in, d.out}, nullptr, 0, {1, 1, 1});
                           })
                       .out;
        graph.add_pass<One>(
            "test.unused", PassKind::compute,
            [&](PassBuilder& b, One& d) {
                b.read(produced);
                d.out = b.write(b.create_buffer({.size = 64, .name = "test.c"}));
            },
            [](const One&, PassContext&) {});
        graph.add_readback("test.readback", consumed, [](const std::byte*, size_t) {});
    }
};

bool has_barrier(const std::vector<BarrierRecord>& barriers, VkPipelineStageFlags2 src, VkAccessFlags2 src_access,
                 VkPipelineStageFlags2 dst, VkAccessFlags2 dst_access) {
    for (const auto& b : barriers)
        if ((b.src_stage & src) && (b.src_access & src_access) && (b.dst_stage & dst) && (b.dst_access & dst_access))
            return true;
    return false;
}

}  // namespace

TEST(FrameGraph, CullsPassesNothingConsumes) {
    Chain chain;
    ASSERT_TRUE(chain.graph.compile().ok());
    EXPECT_EQ(chain.graph.live_pass_names(),
              (std::vector<std::string>{"test.produce", "test.consume", "test.readback"}));
    EXPECT_EQ(chain.graph.culled_pass_names(), (std::vector<std::string>{"test.unused"}));
}

TEST(FrameGraph, DerivesReadAfterWriteBarriers) {
    Chain chain;
    ASSERT_TRUE(chain.graph.compile().ok());
    // Nothing precedes the producer's first write of a transient.
    EXPECT_TRUE(chain.graph.barriers_before("test.produce").empty());
    const auto& consume = chain.graph.barriers_before("test.consume");
    ASSERT_EQ(consume.size(), 1u);
    EXPECT_EQ(chain.graph.resource_name(consume[0].resource), "test.a");
    EXPECT_TRUE(has_barrier(consume, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                            VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_READ_BIT));
    EXPECT_TRUE(has_barrier(chain.graph.barriers_before("test.readback"), VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                            VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT, VK_PIPELINE_STAGE_2_COPY_BIT,
                            VK_ACCESS_2_TRANSFER_READ_BIT));
}

TEST(FrameGraph, IterativeSolverUnrollsIntoVersionedPasses) {
    // An imported state buffer updated by N unrolled iterations: each iteration reads the previous
    // version and writes the next, so every step needs a write-after-write/read barrier.
    FrameGraph graph(nullptr, nullptr);
    BufferHandle state = graph.import_virtual_buffer("test.state", 64);
    for (int i = 0; i < 3; ++i) {
        state = graph
                    .add_pass<One>(
                        "test.step." + std::to_string(i), PassKind::compute,
                        [&](PassBuilder& b, One& d) { d.out = b.write(state, Access::storage_read_write); },
                        [](const One& d, PassContext& ctx) { ctx.dispatch(nullptr, {d.out}, nullptr, 0, {1, 1, 1}); })
                    .out;
    }
    EXPECT_EQ(state.version, 3u);
    ASSERT_TRUE(graph.compile().ok());
    EXPECT_EQ(graph.live_pass_names().size(), 3u);  // writes to an imported resource are kept
    for (int i = 1; i < 3; ++i) {
        const auto& b = graph.barriers_before("test.step." + std::to_string(i));
        ASSERT_EQ(b.size(), 1u) << i;
        EXPECT_EQ(b[0].src_access & VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT);
        EXPECT_EQ(b[0].dst_access & VK_ACCESS_2_SHADER_STORAGE_READ_BIT, VK_ACCESS_2_SHADER_STORAGE_READ_BIT);
    }
}

TEST(FrameGraph, WriteAfterReadNeedsAnExecutionDependency) {
    FrameGraph graph(nullptr, nullptr);
    BufferHandle buffer = graph.import_virtual_buffer("test.shared", 64);
    graph.add_pass<One>(
        "test.reader", PassKind::compute,
        [&](PassBuilder& b, One& d) {
            b.read(buffer);
            d.out = b.write(b.create_buffer({.size = 4, .name = "test.sink"}));
            b.side_effect();
        },
        [](const One&, PassContext&) {});
    graph.add_pass<One>(
        "test.writer", PassKind::transfer,
        [&](PassBuilder& b, One& d) { d.out = b.write(buffer, Access::transfer_write); },
        [](const One& d, PassContext& ctx) { ctx.fill_buffer(d.out, 0); });
    ASSERT_TRUE(graph.compile().ok());
    const auto& b = graph.barriers_before("test.writer");
    ASSERT_EQ(b.size(), 1u);
    EXPECT_TRUE(b[0].src_stage & VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT);
    EXPECT_TRUE(b[0].dst_stage & VK_PIPELINE_STAGE_2_COPY_BIT);
}

TEST(FrameGraph, ImageLayoutTransitionsFollowAccesses) {
    FrameGraph graph(nullptr, nullptr);
    struct Img {
        ImageHandle image;
    };
    ImageHandle image = graph
                            .add_pass<Img>(
                                "test.draw", PassKind::raster,
                                [](PassBuilder& b, Img& d) {
                                    d.image = b.write(b.create_image({.width = 4, .height = 4, .name = "test.colour"}),
                                                      Access::color_attachment);
                                },
                                [](const Img&, PassContext&) {})
                            .image;
    graph.add_pass<One>(
        "test.sample", PassKind::compute,
        [&](PassBuilder& b, One& d) {
            b.read(image, Access::sampled_read);
            d.out = b.write(b.create_buffer({.size = 4, .name = "test.out"}));
            b.side_effect();
        },
        [](const One&, PassContext&) {});
    ASSERT_TRUE(graph.compile().ok());
    const auto& draw = graph.barriers_before("test.draw");
    ASSERT_EQ(draw.size(), 1u);
    EXPECT_EQ(draw[0].old_layout, VK_IMAGE_LAYOUT_UNDEFINED);
    EXPECT_EQ(draw[0].new_layout, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL);
    const auto& sample = graph.barriers_before("test.sample");
    ASSERT_EQ(sample.size(), 1u);
    EXPECT_EQ(sample[0].old_layout, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL);
    EXPECT_EQ(sample[0].new_layout, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
    EXPECT_TRUE(sample[0].src_access & VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT);
}

TEST(FrameGraph, ReportsStaleHandleWithPassAndResource) {
    FrameGraph graph(nullptr, nullptr);
    BufferHandle v0 = graph.import_virtual_buffer("test.pose", 64);
    graph.add_pass<One>(
        "test.update", PassKind::compute, [&](PassBuilder& b, One& d) { d.out = b.write(v0); },
        [](const One&, PassContext&) {});
    graph.add_pass<One>(
        "test.late_reader", PassKind::compute,
        [&](PassBuilder& b, One& d) {
            b.read(v0);  // stale: test.update produced version 1
            d.out = b.write(b.create_buffer({.size = 4, .name = "test.x"}));
            b.side_effect();
        },
        [](const One&, PassContext&) {});
    auto result = graph.compile();
    ASSERT_FALSE(result.ok());
    const std::string& why = result.error().reason;
    EXPECT_NE(why.find("test.late_reader"), std::string::npos) << why;
    EXPECT_NE(why.find("test.pose"), std::string::npos) << why;
    EXPECT_NE(why.find("stale"), std::string::npos) << why;
}

TEST(FrameGraph, ReportsUndeclaredAccessWithPassAndResource) {
    FrameGraph graph(nullptr, nullptr);
    BufferHandle hidden = graph.import_virtual_buffer("test.hidden", 64);
    graph.add_pass<One>(
        "test.sneaky", PassKind::compute,
        [&](PassBuilder& b, One& d) { d.out = b.write(b.create_buffer({.size = 4, .name = "test.y"})); b.side_effect(); },
        [hidden](const One& d, PassContext& ctx) { ctx.dispatch(nullptr, {hidden, d.out}, nullptr, 0, {1, 1, 1}); });
    auto result = graph.compile();
    ASSERT_FALSE(result.ok());
    const std::string& why = result.error().reason;
    EXPECT_NE(why.find("test.sneaky"), std::string::npos) << why;
    EXPECT_NE(why.find("test.hidden"), std::string::npos) << why;
    EXPECT_NE(why.find("without declaring"), std::string::npos) << why;
}

TEST(FrameGraph, ReportsReadOfNeverWrittenTransient) {
    FrameGraph graph(nullptr, nullptr);
    graph.add_pass<One>(
        "test.reads_garbage", PassKind::compute,
        [](PassBuilder& b, One& d) {
            b.read(b.create_buffer({.size = 4, .name = "test.empty"}));
            d.out = b.write(b.create_buffer({.size = 4, .name = "test.z"}));
            b.side_effect();
        },
        [](const One&, PassContext&) {});
    auto result = graph.compile();
    ASSERT_FALSE(result.ok());
    EXPECT_NE(result.error().reason.find("test.empty"), std::string::npos) << result.error().reason;
}

TEST(FrameGraph, ReadOnlyAccessCannotBeAWrite) {
    FrameGraph graph(nullptr, nullptr);
    BufferHandle b0 = graph.import_virtual_buffer("test.ro", 64);
    graph.add_pass<One>(
        "test.bad_write", PassKind::compute, [&](PassBuilder& b, One& d) { d.out = b.write(b0, Access::storage_read); },
        [](const One&, PassContext&) {});
    auto result = graph.compile();
    ASSERT_FALSE(result.ok());
    EXPECT_NE(result.error().reason.find("read-only"), std::string::npos) << result.error().reason;
}

// ---- dispatch bindings against the shader's SPIR-V (reflected without a GPU) ----------------------

namespace {

// depth/downsample, reflected from the embedded SPIR-V: set 0 binding 0 is `readonly buffer In`,
// binding 1 `writeonly buffer Out`.
const gpu::ComputePipelineDesc k_downsample{
    .shader = "depth/downsample", .bindings = {gpu::BindingKind::storage_buffer, gpu::BindingKind::storage_buffer}};

struct Downsample {
    BufferHandle fine, coarse;
};

// One live pass, "test.downsample", over two imported buffers "test.fine" and "test.coarse":
// `setup` declares them, `execute` dispatches depth/downsample.
Result<void> compile_downsample(
    const std::function<void(PassBuilder&, BufferHandle fine, BufferHandle coarse, Downsample&)>& setup,
    const std::function<void(const Downsample&, PassContext&, const gpu::ComputePipeline*)>& execute) {
    FrameGraph graph(nullptr, nullptr);
    const gpu::ComputePipeline* pipeline = graph.compute_pipeline(k_downsample);
    EXPECT_NE(pipeline, nullptr) << "a graph without a context still describes its pipelines";
    BufferHandle fine = graph.import_virtual_buffer("test.fine", 64);
    BufferHandle coarse = graph.import_virtual_buffer("test.coarse", 16);
    graph.add_pass<Downsample>(
        "test.downsample", PassKind::compute,
        [&](PassBuilder& b, Downsample& d) {
            setup(b, fine, coarse, d);
            b.side_effect();
        },
        [pipeline, execute](const Downsample& d, PassContext& ctx) { execute(d, ctx, pipeline); });
    return graph.compile();
}

void declare_as_the_shader_does(PassBuilder& b, BufferHandle fine, BufferHandle coarse, Downsample& d) {
    d.fine = b.read(fine);
    d.coarse = b.write(coarse);
}

#define EXPECT_REASON(result, text) \
    EXPECT_NE((result).error().reason.find(text), std::string::npos) << (result).error().reason

}  // namespace

TEST(FrameGraphBindings, DispatchMatchingTheShaderCompiles) {
    auto result = compile_downsample(declare_as_the_shader_does, [](const Downsample& d, PassContext& ctx,
                                                                    const gpu::ComputePipeline* p) {
        ctx.dispatch(p, {d.fine, d.coarse}, nullptr, 0, {1, 1, 1});
    });
    EXPECT_TRUE(result.ok()) << result.error().reason;
}

TEST(FrameGraphBindings, OneHandleTooFewFailsCompileNamingPassAndBinding) {
    auto result = compile_downsample(declare_as_the_shader_does, [](const Downsample& d, PassContext& ctx,
                                                                    const gpu::ComputePipeline* p) {
        ctx.dispatch(p, {d.fine}, nullptr, 0, {1, 1, 1});
    });
    ASSERT_FALSE(result.ok());
    EXPECT_REASON(result, "pass 'test.downsample' binds 1 handle to depth/downsample, which has 2 bindings");
    EXPECT_REASON(result, "set 0 binding 1 ('Out') of depth/downsample is left unbound");
}

TEST(FrameGraphBindings, OneHandleTooManyFailsCompile) {
    auto result = compile_downsample(declare_as_the_shader_does, [](const Downsample& d, PassContext& ctx,
                                                                    const gpu::ComputePipeline* p) {
        ctx.dispatch(p, {d.fine, d.coarse, d.fine}, nullptr, 0, {1, 1, 1});
    });
    ASSERT_FALSE(result.ok());
    EXPECT_REASON(result, "pass 'test.downsample' binds 3 handles to depth/downsample, which has 2 bindings");
    EXPECT_REASON(result, "handle 2 ('test.fine') has no binding");
}

TEST(FrameGraphBindings, WritingAReadOnlyBindingFailsCompileNamingPassAndBinding) {
    // Setup declares a write of test.fine, but binding 0 is `readonly`: the new version the graph
    // would hand on is the old contents.
    auto result = compile_downsample(
        [](PassBuilder& b, BufferHandle fine, BufferHandle coarse, Downsample& d) {
            d.fine = b.write(fine, Access::storage_read_write);
            d.coarse = b.write(coarse);
        },
        [](const Downsample& d, PassContext& ctx, const gpu::ComputePipeline* p) {
            ctx.dispatch(p, {d.fine, d.coarse}, nullptr, 0, {1, 1, 1});
        });
    ASSERT_FALSE(result.ok());
    EXPECT_REASON(result, "pass 'test.downsample' declares a write of 'test.fine' (storage_read_write) but binds it "
                          "to set 0 binding 0 ('In') of depth/downsample, which the shader only reads");
}

TEST(FrameGraphBindings, ReadOnlyDeclarationOfABindingTheShaderWritesFailsCompile) {
    // Setup declares test.coarse read-only, but binding 1 is written: no barrier would order the
    // write against other readers.
    auto result = compile_downsample(
        [](PassBuilder& b, BufferHandle fine, BufferHandle coarse, Downsample& d) {
            d.fine = b.read(fine);
            d.coarse = b.read(coarse);
        },
        [](const Downsample& d, PassContext& ctx, const gpu::ComputePipeline* p) {
            ctx.dispatch(p, {d.fine, d.coarse}, nullptr, 0, {1, 1, 1});
        });
    ASSERT_FALSE(result.ok());
    EXPECT_REASON(result, "pass 'test.downsample' declares 'test.coarse' read-only (storage_read) but binds it to "
                          "set 0 binding 1 ('Out') of depth/downsample, which the shader writes");
}

TEST(FrameGraphBindings, SwappedHandlesReportBothBindings) {
    auto result = compile_downsample(declare_as_the_shader_does, [](const Downsample& d, PassContext& ctx,
                                                                    const gpu::ComputePipeline* p) {
        ctx.dispatch(p, {d.coarse, d.fine}, nullptr, 0, {1, 1, 1});
    });
    ASSERT_FALSE(result.ok());
    EXPECT_REASON(result, "declares a write of 'test.coarse' (storage_write) but binds it to set 0 binding 0 ('In')");
    EXPECT_REASON(result, "declares 'test.fine' read-only (storage_read) but binds it to set 0 binding 1 ('Out')");
}

TEST(FrameGraphBindings, AccessOfTheWrongDescriptorKindFailsCompile) {
    auto result = compile_downsample(
        [](PassBuilder& b, BufferHandle fine, BufferHandle coarse, Downsample& d) {
            d.fine = b.read(fine, Access::uniform_read);
            d.coarse = b.write(coarse);
        },
        [](const Downsample& d, PassContext& ctx, const gpu::ComputePipeline* p) {
            ctx.dispatch(p, {d.fine, d.coarse}, nullptr, 0, {1, 1, 1});
        });
    ASSERT_FALSE(result.ok());
    EXPECT_REASON(result, "declares 'test.fine' uniform_read but binds it to set 0 binding 0 ('In') of "
                          "depth/downsample, a storage buffer");
}

TEST(FrameGraphBindings, DiscardingContentsTheShaderReadsFailsCompile) {
    // registration/splat: binding 1 is `buffer Nearest`, cleared by an earlier pass and then
    // atomicMin-ed: storage_write would let the graph cull the clear.
    FrameGraph graph(nullptr, nullptr);
    const gpu::ComputePipeline* splat = graph.compute_pipeline(
        {.shader = "registration/splat",
         .bindings = {gpu::BindingKind::storage_buffer, gpu::BindingKind::storage_buffer}});
    BufferHandle depth = graph.import_virtual_buffer("test.depth", 64);
    graph.add_pass<Two>(
        "test.splat", PassKind::compute,
        [&](PassBuilder& b, Two& d) {
            d.in = b.read(depth);
            d.out = b.write(b.create_buffer({.size = 64, .name = "test.nearest"}), Access::storage_write);
            b.side_effect();
        },
        [splat](const Two& d, PassContext& ctx) { ctx.dispatch(splat, {d.in, d.out}, nullptr, 0, {1, 1, 1}); });
    auto result = graph.compile();
    ASSERT_FALSE(result.ok());
    EXPECT_REASON(result, "pass 'test.splat' declares 'test.nearest' storage_write");
    EXPECT_REASON(result, "set 0 binding 1 ('Nearest') of registration/splat, which the shader also reads");
}

TEST(FrameGraphBindings, ImageHandleOnABufferBindingFailsCompile) {
    FrameGraph graph(nullptr, nullptr);
    const gpu::ComputePipeline* upload = graph.compute_pipeline(
        {.shader = "raster/texture_upload",
         .bindings = {gpu::BindingKind::storage_buffer, gpu::BindingKind::storage_image}});
    struct Data {
        ImageHandle image;
        BufferHandle texels;
    };
    BufferHandle texels = graph.import_virtual_buffer("test.texels", 64);
    graph.add_pass<Data>(
        "test.upload", PassKind::compute,
        [&](PassBuilder& b, Data& d) {
            d.texels = b.read(texels);
            d.image = b.write(b.create_image({.width = 4, .height = 4, .name = "test.image"}));
            b.side_effect();
        },
        [upload](const Data& d, PassContext& ctx) { ctx.dispatch(upload, {d.image, d.texels}, nullptr, 0, {1, 1, 1}); });
    auto result = graph.compile();
    ASSERT_FALSE(result.ok());
    EXPECT_REASON(result, "pass 'test.upload' binds image 'test.image' to set 0 binding 0 ('Texels') of "
                          "raster/texture_upload, a storage buffer");
    EXPECT_REASON(result, "binds buffer 'test.texels' to set 0 binding 1 ('target')");
}
