#pragma once
// The frame graph (docs/architecture.md). A frame is described as passes that declare every resource access
// in a setup function and record commands in an execute function. compile() validates the
// declarations (stale handles, undeclared accesses, reads of never-written transients, dispatch and
// draw bindings against the shaders' SPIR-V: count, kind, read-only versus written), culls passes
// nothing consumes, keeps declaration order (always a valid topological order, because a handle can
// only be obtained from an earlier pass) and derives every synchronization2 barrier. execute()
// records one command buffer per run of GPU passes — one submit per frame unless a host pass splits
// it — writes a timestamp pair around every pass, waits, runs readback callbacks and fills the
// profile. Barriers are written nowhere else in HeadOn.
//
// compile() needs no GPU: the graph can be built with a null context for tests, and execute
// functions are dry-run during compile() to catch undeclared accesses.
#include <cstddef>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <vulkan/vulkan.h>

#include "engine/gpu/pipeline.h"
#include "engine/gpu/raster_pipeline.h"
#include "engine/gpu/resources.h"
#include "engine/graph/access.h"
#include "engine/graph/handles.h"
#include "engine/graph/transient_pool.h"
#include "engine/util/result.h"

namespace headon::gpu {
class Context;
}

namespace headon::graph {

class FrameGraph;
class PassContext;

struct PassTiming {
    std::string name;
    double ms = 0;
};

struct Profile {
    std::vector<PassTiming> passes;  // in execution order
    double total_ms() const;
    // Sum over passes whose name starts with `prefix` (a stage: "depth.", "icp.").
    double stage_ms(const std::string& prefix) const;
};

// One barrier derived by compile(): resource, source and destination scopes, image layouts.
struct BarrierRecord {
    uint32_t resource = 0;
    bool image = false;
    VkPipelineStageFlags2 src_stage = 0, dst_stage = 0;
    VkAccessFlags2 src_access = 0, dst_access = 0;
    VkImageLayout old_layout = VK_IMAGE_LAYOUT_UNDEFINED, new_layout = VK_IMAGE_LAYOUT_UNDEFINED;
};

// Declares a pass's accesses. Reads return the same handle; writes return the next version.
class PassBuilder {
public:
    BufferHandle create_buffer(const gpu::BufferDesc& desc);
    ImageHandle create_image(const gpu::ImageDesc& desc);
    BufferHandle read(BufferHandle handle, Access access = Access::storage_read);
    ImageHandle read(ImageHandle handle, Access access = Access::sampled_read);
    [[nodiscard]] BufferHandle write(BufferHandle handle, Access access = Access::storage_write);
    [[nodiscard]] ImageHandle write(ImageHandle handle, Access access = Access::storage_write);
    // Keeps the pass alive even if nothing reads what it writes.
    void side_effect();

private:
    friend class FrameGraph;
    PassBuilder(FrameGraph& graph, uint32_t pass) : m_graph(graph), m_pass(pass) {}
    FrameGraph& m_graph;
    uint32_t m_pass;
};

// A binding for PassContext::dispatch: a declared buffer or image handle.
struct Binding {
    enum class Kind : uint8_t { buffer, image } kind;
    uint32_t index, version;
    Binding(BufferHandle h) : kind(Kind::buffer), index(h.index), version(h.version) {}
    Binding(ImageHandle h) : kind(Kind::image), index(h.index), version(h.version) {}
};

// A colour attachment of PassContext::begin_rendering: cleared to `clear` unless `load` (then the
// previous contents are kept, e.g. a second raster pass drawing more meshes into the same targets).
struct ColorAttachment {
    ImageHandle image;
    VkClearColorValue clear{};
    bool load = false;
    static ColorAttachment cleared(ImageHandle image, glm::vec4 value) {
        ColorAttachment a{image};
        a.clear.float32[0] = value.x, a.clear.float32[1] = value.y, a.clear.float32[2] = value.z,
        a.clear.float32[3] = value.w;
        return a;
    }
    static ColorAttachment cleared_uint(ImageHandle image, uint32_t value) {
        ColorAttachment a{image};
        a.clear.uint32[0] = a.clear.uint32[1] = a.clear.uint32[2] = a.clear.uint32[3] = value;
        return a;
    }
};

struct DepthAttachment {
    ImageHandle image;  // invalid: no depth attachment
    float clear = 0.0f;
    bool load = false;
};

// What an execute function may do. Every resource it names must have been declared in setup.
class PassContext {
public:
    const std::string& pass_name() const;
    // compile() runs every execute function once without recording, to find undeclared accesses.
    bool dry_run() const { return m_dry_run; }

    void dispatch(const gpu::ComputePipeline* pipeline, std::initializer_list<Binding> bindings,
                  const void* push_constants, uint32_t push_bytes, glm::uvec3 groups);
    template <class Push>
    void dispatch(const gpu::ComputePipeline* pipeline, std::initializer_list<Binding> bindings, const Push& push,
                  glm::uvec3 groups) {
        dispatch(pipeline, bindings, &push, sizeof(Push), groups);
    }
    // Raster passes: begin_rendering … draw … end_rendering (dynamic rendering). Every attachment
    // must be declared in setup with Access::color_attachment / depth_attachment (the graph derives
    // the layout transitions and barriers). The render area and viewport are the first attachment's
    // full extent; several draws in one rendering scope share the targets and the depth test.
    void begin_rendering(std::initializer_list<ColorAttachment> colors, DepthAttachment depth = {});
    void draw(const gpu::RasterPipeline* pipeline, std::initializer_list<Binding> bindings, const void* push_constants,
              uint32_t push_bytes, uint32_t vertex_count, uint32_t instance_count = 1);
    template <class Push>
    void draw(const gpu::RasterPipeline* pipeline, std::initializer_list<Binding> bindings, const Push& push,
              uint32_t vertex_count, uint32_t instance_count = 1) {
        draw(pipeline, bindings, &push, sizeof(Push), vertex_count, instance_count);
    }
    void end_rendering();
    // Tightly packed texels, row-major; `src` declared transfer_read, `dst` transfer_write.
    void copy_image_to_buffer(ImageHandle src, BufferHandle dst);

    void copy_buffer(BufferHandle src, BufferHandle dst, VkDeviceSize bytes, VkDeviceSize src_offset = 0,
                     VkDeviceSize dst_offset = 0);
    void fill_buffer(BufferHandle dst, uint32_t value);
    // Host passes only: the mapped bytes of a host-visible buffer.
    std::byte* host_pointer(BufferHandle handle);
    VkDeviceSize buffer_size(BufferHandle handle);

    // For engine-level helpers (raster set-up); compute/ never calls Vulkan directly.
    VkCommandBuffer command_buffer() const { return m_cmd; }
    VkBuffer vk_buffer(BufferHandle handle);
    gpu::Image* image(ImageHandle handle);

private:
    friend class FrameGraph;
    PassContext(FrameGraph& graph, uint32_t pass, VkCommandBuffer cmd, bool dry_run)
        : m_graph(graph), m_pass(pass), m_cmd(cmd), m_dry_run(dry_run) {}
    bool check_declared(uint32_t index, uint32_t version, bool image);
    bool check_declared_as(uint32_t index, uint32_t version, Access access);
    // Checks a dispatch's or draw's handles against the pipeline: one per layout binding, each of
    // the binding's kind, declared with an access of that kind, and read-only / written as the
    // shader's SPIR-V says. During the dry run a mismatch is a compile() error, later fatal.
    bool check_bindings(const std::string& pipeline, const std::vector<gpu::BindingKind>& layout,
                        const gpu::ShaderInterface& shader, std::initializer_list<Binding> bindings);
    void push_bindings(VkPipelineBindPoint bind_point, VkPipelineLayout layout,
                       const std::vector<gpu::BindingKind>& kinds, std::initializer_list<Binding> bindings);
    [[noreturn]] void fatal(const std::string& message) const;
    FrameGraph& m_graph;
    uint32_t m_pass;
    VkCommandBuffer m_cmd;
    bool m_dry_run;
    bool m_rendering = false;
    VkExtent2D m_render_extent{};
};

class FrameGraph {
public:
    // context may be null for compile-only use (tests); pool keeps transients between frames.
    FrameGraph(gpu::Context* context, TransientPool* pool);
    ~FrameGraph();
    FrameGraph(const FrameGraph&) = delete;
    FrameGraph& operator=(const FrameGraph&) = delete;

    // Persistent resources live outside the graph; their last access state is read on import and
    // written back after execute.
    BufferHandle import_buffer(const std::string& name, gpu::Buffer& buffer);
    ImageHandle import_image(const std::string& name, gpu::Image& image);
    // Describes an imported resource without a GPU object (compile-only tests).
    BufferHandle import_virtual_buffer(const std::string& name, VkDeviceSize size);

    template <class Data, class Setup, class Execute>
    const Data& add_pass(const std::string& name, PassKind kind, Setup&& setup, Execute&& execute) {
        auto node = std::make_unique<TypedPass<Data>>();
        node->name = name;
        node->kind = kind;
        node->run = [ex = std::forward<Execute>(execute)](const void* data, PassContext& ctx) {
            ex(*static_cast<const Data*>(data), ctx);
        };
        Data* data = &node->data;
        node->data_ptr = data;
        m_passes.push_back(std::move(node));
        PassBuilder builder(*this, uint32_t(m_passes.size() - 1));
        setup(builder, *data);
        return *data;
    }

    // Copies `bytes` into `dst` at the start of the frame (staging buffer from the pool).
    [[nodiscard]] BufferHandle add_upload(const std::string& name, BufferHandle dst, const void* bytes, size_t size);
    // A new transient buffer holding `bytes` (upload at the start of the frame).
    [[nodiscard]] BufferHandle upload_new_buffer(const std::string& name, const void* bytes, size_t size);
    // Copies `src` to host memory after the frame and calls `done` with the bytes (an explicit
    // CPU sync point). Keeps its producers alive.
    void add_readback(const std::string& name, BufferHandle src,
                      std::function<void(const std::byte* data, size_t size)> done);

    // The context passes are built for (null in compile-only tests), and a cached compute pipeline
    // for it. Without a context it is description-only (no Vulkan objects, the shader interface
    // reflected from the embedded SPIR-V), so compile() checks dispatch bindings in GPU-free tests.
    // A pipeline that cannot be built (a shader missing from the binary, a layout that disagrees
    // with the shader) aborts, because that is a build error, not an input error.
    gpu::Context* context() const { return m_context; }
    const gpu::ComputePipeline* compute_pipeline(const gpu::ComputePipelineDesc& desc);
    const gpu::RasterPipeline* raster_pipeline(const gpu::RasterPipelineDesc& desc);

    // A transfer pass copying an image into a new transient buffer (tightly packed texels), e.g.
    // for add_readback. Formats: 8/16/32-bit colour formats and D32/D16.
    [[nodiscard]] BufferHandle copy_image_to_new_buffer(const std::string& name, ImageHandle image);

    Result<void> compile();
    // Requires a successful compile() and a context.
    Result<void> execute();

    // Introspection (tests, `headon` diagnostics).
    const Profile& profile() const { return m_profile; }
    std::vector<std::string> live_pass_names() const;
    std::vector<std::string> culled_pass_names() const;
    const std::vector<BarrierRecord>& barriers_before(const std::string& pass) const;
    const std::string& resource_name(uint32_t index) const { return m_resources[index].name; }

private:
    friend class PassBuilder;
    friend class PassContext;

    struct PassNode {
        virtual ~PassNode() = default;
        std::string name;
        PassKind kind = PassKind::compute;
        std::function<void(const void*, PassContext&)> run;
        const void* data_ptr = nullptr;
        struct Use {
            uint32_t resource, version;  // version read, or version produced by a write
            Access access;
            bool write;
        };
        std::vector<Use> uses;
        bool side_effect = false;
        bool live = false;
        std::vector<BarrierRecord> barriers;
    };
    template <class Data>
    struct TypedPass : PassNode {
        Data data{};
    };

    struct ResourceNode {
        std::string name;
        bool image = false;
        bool imported = false;
        gpu::BufferDesc buffer_desc;
        gpu::ImageDesc image_desc;
        gpu::Buffer* buffer = nullptr;  // imported, or acquired from the pool at execute
        gpu::Image* image_object = nullptr;
        uint32_t version = 0;           // current (latest) version
        std::vector<int> producers;     // producers[v] = pass that wrote version v (-1: import/none)
    };

    uint32_t add_resource(ResourceNode node);
    void record_use(uint32_t pass, uint32_t resource, uint32_t version, Access access, bool write);
    void read_resource(uint32_t pass, uint32_t resource, uint32_t version, Access access, bool image);
    uint32_t write_resource(uint32_t pass, uint32_t resource, uint32_t version, Access access, bool image);
    void fail(const std::string& message);
    void cull();
    void derive_barriers();
    void dry_run_executes();
    Result<void> acquire_resources();
    void record_barriers(VkCommandBuffer cmd, const std::vector<BarrierRecord>& barriers);

    gpu::Context* m_context;
    TransientPool* m_pool;
    std::vector<std::unique_ptr<PassNode>> m_passes;
    std::vector<ResourceNode> m_resources;
    std::vector<std::string> m_errors;
    std::vector<gpu::AccessState> m_final_states;  // per resource after the last live pass
    struct Upload {
        uint32_t resource;
        std::vector<std::byte> bytes;
        gpu::Buffer* staging = nullptr;
    };
    std::vector<Upload> m_uploads;  // indexed by upload id (pass data)
    struct Readback {
        uint32_t resource;
        std::function<void(const std::byte*, size_t)> done;
        gpu::Buffer* staging = nullptr;
    };
    std::vector<Readback> m_readbacks;
    bool m_compiled = false;
    Profile m_profile;
    // Description-only pipelines of a graph without a context.
    std::map<gpu::ComputePipelineDesc, std::unique_ptr<gpu::ComputePipeline>> m_described_compute;
    std::vector<std::unique_ptr<gpu::RasterPipeline>> m_described_raster;
};

}  // namespace headon::graph
