#include "engine/graph/frame_graph.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "engine/gpu/context.h"

namespace headon::graph {

namespace {
constexpr int k_imported = -1;     // version 0 of an imported resource comes from outside
constexpr int k_unwritten = -2;    // version 0 of a transient holds nothing yet

bool reads_previous_contents(Access access) {
    return access == Access::storage_read_write || access == Access::color_attachment ||
           access == Access::depth_attachment;
}
}  // namespace

double Profile::total_ms() const {
    double sum = 0;
    for (const auto& p : passes) sum += p.ms;
    return sum;
}

double Profile::stage_ms(const std::string& prefix) const {
    double sum = 0;
    for (const auto& p : passes)
        if (p.name.rfind(prefix, 0) == 0) sum += p.ms;
    return sum;
}

// ---- declaration ----------------------------------------------------------------------------------

FrameGraph::FrameGraph(gpu::Context* context, TransientPool* pool) : m_context(context), m_pool(pool) {}
FrameGraph::~FrameGraph() = default;

const gpu::ComputePipeline* FrameGraph::compute_pipeline(const gpu::ComputePipelineDesc& desc) {
    if (!m_context) {
        auto& described = m_described_compute[desc];
        if (!described) {
            auto interface = gpu::compute_interface(desc);
            if (!interface) {
                std::fprintf(stderr, "headon: fatal: %s\n", interface.error().reason.c_str());
                std::abort();
            }
            described = std::make_unique<gpu::ComputePipeline>();
            described->desc = desc;
            described->interface = std::move(*interface);
        }
        return described.get();
    }
    auto pipeline = m_context->pipelines().compute(desc);
    if (!pipeline) {
        std::fprintf(stderr, "headon: fatal: %s\n", pipeline.error().reason.c_str());
        std::abort();
    }
    return *pipeline;
}

void FrameGraph::fail(const std::string& message) {
    // A pass dispatching in a loop would repeat the same misuse once per dispatch.
    if (std::find(m_errors.begin(), m_errors.end(), message) == m_errors.end()) m_errors.push_back(message);
}

uint32_t FrameGraph::add_resource(ResourceNode node) {
    m_resources.push_back(std::move(node));
    return uint32_t(m_resources.size() - 1);
}

BufferHandle FrameGraph::import_buffer(const std::string& name, gpu::Buffer& buffer) {
    ResourceNode node;
    node.name = name;
    node.imported = true;
    node.buffer = &buffer;
    node.buffer_desc = buffer.desc();
    node.producers = {k_imported};
    return {add_resource(std::move(node)), 0};
}

BufferHandle FrameGraph::import_virtual_buffer(const std::string& name, VkDeviceSize size) {
    ResourceNode node;
    node.name = name;
    node.imported = true;
    node.buffer_desc.size = size;
    node.producers = {k_imported};
    return {add_resource(std::move(node)), 0};
}

ImageHandle FrameGraph::import_image(const std::string& name, gpu::Image& image) {
    ResourceNode node;
    node.name = name;
    node.image = true;
    node.imported = true;
    node.image_object = &image;
    node.image_desc = image.desc();
    node.producers = {k_imported};
    return {add_resource(std::move(node)), 0};
}

void FrameGraph::record_use(uint32_t pass, uint32_t resource, uint32_t version, Access access, bool write) {
    m_passes[pass]->uses.push_back({resource, version, access, write});
}

BufferHandle PassBuilder::create_buffer(const gpu::BufferDesc& desc) {
    FrameGraph::ResourceNode node;
    node.name = desc.name;
    node.buffer_desc = desc;
    node.producers = {k_unwritten};
    return {m_graph.add_resource(std::move(node)), 0};
}

ImageHandle PassBuilder::create_image(const gpu::ImageDesc& desc) {
    FrameGraph::ResourceNode node;
    node.name = desc.name;
    node.image = true;
    node.image_desc = desc;
    node.producers = {k_unwritten};
    return {m_graph.add_resource(std::move(node)), 0};
}

namespace {
template <class H>
bool check_handle(const std::string& pass, H handle, size_t resources, const char* verb,
                  std::vector<std::string>& errors) {
    if (!handle.valid() || handle.index >= resources) {
        errors.push_back("pass '" + pass + "' " + verb + " an invalid handle");
        return false;
    }
    return true;
}
}  // namespace

void FrameGraph::read_resource(uint32_t pass, uint32_t resource, uint32_t version, Access access, bool image) {
    const std::string& pass_name = m_passes[pass]->name;
    auto& r = m_resources[resource];
    if (r.image != image)
        fail("pass '" + pass_name + "' reads '" + r.name + "' through a handle of the wrong kind");
    else if (version != r.version)
        fail("pass '" + pass_name + "' reads '" + r.name + "' through a stale handle (version " +
             std::to_string(version) + ", current " + std::to_string(r.version) + ")");
    else if (r.producers[version] == k_unwritten)
        fail("pass '" + pass_name + "' reads '" + r.name + "' before any pass wrote it");
    record_use(pass, resource, version, access, false);
}

BufferHandle PassBuilder::read(BufferHandle handle, Access access) {
    const std::string& pass = m_graph.m_passes[m_pass]->name;
    if (check_handle(pass, handle, m_graph.m_resources.size(), "reads", m_graph.m_errors))
        m_graph.read_resource(m_pass, handle.index, handle.version, access, false);
    return handle;
}

ImageHandle PassBuilder::read(ImageHandle handle, Access access) {
    const std::string& pass = m_graph.m_passes[m_pass]->name;
    if (check_handle(pass, handle, m_graph.m_resources.size(), "reads", m_graph.m_errors))
        m_graph.read_resource(m_pass, handle.index, handle.version, access, true);
    return handle;
}

uint32_t FrameGraph::write_resource(uint32_t pass, uint32_t resource, uint32_t version, Access access, bool image) {
    const std::string& pass_name = m_passes[pass]->name;
    auto& r = m_resources[resource];
    if (r.image != image)
        fail("pass '" + pass_name + "' writes '" + r.name + "' through a handle of the wrong kind");
    if (version != r.version) {
        fail("pass '" + pass_name + "' writes '" + r.name + "' through a stale handle (version " +
             std::to_string(version) + ", current " + std::to_string(r.version) + ")");
        return version;
    }
    if (!describe_access(access, m_passes[pass]->kind).writes)
        fail("pass '" + pass_name + "' declares a write of '" + r.name + "' with read-only access " +
             access_name(access));
    r.version += 1;
    r.producers.push_back(int(pass));
    record_use(pass, resource, r.version, access, true);
    return r.version;
}

BufferHandle PassBuilder::write(BufferHandle handle, Access access) {
    const std::string& pass = m_graph.m_passes[m_pass]->name;
    if (!check_handle(pass, handle, m_graph.m_resources.size(), "writes", m_graph.m_errors)) return handle;
    return {handle.index, m_graph.write_resource(m_pass, handle.index, handle.version, access, false)};
}

ImageHandle PassBuilder::write(ImageHandle handle, Access access) {
    const std::string& pass = m_graph.m_passes[m_pass]->name;
    if (!check_handle(pass, handle, m_graph.m_resources.size(), "writes", m_graph.m_errors)) return handle;
    return {handle.index, m_graph.write_resource(m_pass, handle.index, handle.version, access, true)};
}

void PassBuilder::side_effect() { m_graph.m_passes[m_pass]->side_effect = true; }

// ---- uploads and readbacks -------------------------------------------------------------------------

namespace {
struct TransferData {
    BufferHandle buffer;
    uint32_t slot = 0;
};
}  // namespace

BufferHandle FrameGraph::add_upload(const std::string& name, BufferHandle dst, const void* bytes, size_t size) {
    uint32_t slot = uint32_t(m_uploads.size());
    Upload upload;
    upload.resource = dst.index;
    upload.bytes.resize(size);
    std::memcpy(upload.bytes.data(), bytes, size);
    m_uploads.push_back(std::move(upload));
    const auto& data = add_pass<TransferData>(
        name, PassKind::transfer,
        [&](PassBuilder& b, TransferData& d) {
            d.buffer = b.write(dst, Access::transfer_write);
            d.slot = slot;
        },
        [this](const TransferData& d, PassContext& ctx) {
            if (!ctx.check_declared(d.buffer.index, d.buffer.version, false) || ctx.dry_run()) return;
            Upload& up = m_uploads[d.slot];
            std::memcpy(up.staging->mapped(), up.bytes.data(), up.bytes.size());
            VkBufferCopy region{0, 0, up.bytes.size()};
            vkCmdCopyBuffer(ctx.command_buffer(), up.staging->handle(), ctx.vk_buffer(d.buffer), 1, &region);
        });
    return data.buffer;
}

BufferHandle FrameGraph::upload_new_buffer(const std::string& name, const void* bytes, size_t size) {
    ResourceNode node;
    node.name = name;
    node.buffer_desc = {.size = size, .name = name};
    node.producers = {k_unwritten};
    BufferHandle handle{add_resource(std::move(node)), 0};
    return add_upload(name + ".upload", handle, bytes, size);
}

void FrameGraph::add_readback(const std::string& name, BufferHandle src,
                              std::function<void(const std::byte*, size_t)> done) {
    uint32_t slot = uint32_t(m_readbacks.size());
    m_readbacks.push_back({src.index, std::move(done), nullptr});
    add_pass<TransferData>(
        name, PassKind::transfer,
        [&](PassBuilder& b, TransferData& d) {
            d.buffer = b.read(src, Access::transfer_read);
            d.slot = slot;
            b.side_effect();
        },
        [this](const TransferData& d, PassContext& ctx) {
            if (!ctx.check_declared(d.buffer.index, d.buffer.version, false) || ctx.dry_run()) return;
            Readback& rb = m_readbacks[d.slot];
            VkBufferCopy region{0, 0, rb.staging->size()};
            vkCmdCopyBuffer(ctx.command_buffer(), ctx.vk_buffer(d.buffer), rb.staging->handle(), 1, &region);
        });
}

// ---- compile --------------------------------------------------------------------------------------

void FrameGraph::cull() {
    for (auto& pass : m_passes) {
        pass->live = pass->side_effect || pass->kind == PassKind::host;
        for (const auto& use : pass->uses)
            if (use.write && m_resources[use.resource].imported) pass->live = true;
    }
    // Reverse declaration order visits every consumer before its producers.
    for (size_t i = m_passes.size(); i-- > 0;) {
        if (!m_passes[i]->live) continue;
        for (const auto& use : m_passes[i]->uses) {
            const auto& producers = m_resources[use.resource].producers;
            uint32_t needed = use.write ? use.version - 1 : use.version;
            if (use.write && !reads_previous_contents(use.access)) continue;
            int producer = producers[needed];
            if (producer >= 0) m_passes[size_t(producer)]->live = true;
        }
    }
}

void FrameGraph::derive_barriers() {
    struct Tracked {
        VkPipelineStageFlags2 write_stage = 0;
        VkAccessFlags2 write_access = 0;
        VkPipelineStageFlags2 read_stages = 0;  // readers since the last write, already synchronized
        VkAccessFlags2 read_access = 0;
        VkImageLayout layout = VK_IMAGE_LAYOUT_UNDEFINED;
    };
    std::vector<Tracked> state(m_resources.size());
    for (size_t r = 0; r < m_resources.size(); ++r) {
        const auto& res = m_resources[r];
        if (!res.imported) continue;
        gpu::AccessState initial;
        if (res.buffer) initial = res.buffer->state();
        if (res.image_object) initial = res.image_object->state();
        state[r].write_stage = initial.stage;
        state[r].write_access = initial.access;
        state[r].layout = initial.layout;
    }

    for (auto& pass : m_passes) {
        pass->barriers.clear();
        if (!pass->live) continue;
        // Merge this pass's uses per resource: one barrier per resource per pass.
        struct Merged {
            uint32_t resource;
            VkPipelineStageFlags2 stage = 0;
            VkAccessFlags2 access = 0;
            VkImageLayout layout = VK_IMAGE_LAYOUT_UNDEFINED;
            bool writes = false;
        };
        std::vector<Merged> merged;
        for (const auto& use : pass->uses) {
            AccessInfo info = describe_access(use.access, pass->kind);
            auto it = std::find_if(merged.begin(), merged.end(), [&](const Merged& m) { return m.resource == use.resource; });
            if (it == merged.end()) {
                merged.push_back({use.resource, info.stage, info.access, info.layout, info.writes});
                continue;
            }
            if (m_resources[use.resource].image && it->layout != info.layout)
                fail("pass '" + pass->name + "' uses image '" + m_resources[use.resource].name +
                     "' in two layouts at once");
            it->stage |= info.stage;
            it->access |= info.access;
            it->writes = it->writes || info.writes;
        }
        for (const Merged& m : merged) {
            Tracked& t = state[m.resource];
            bool image = m_resources[m.resource].image;
            bool layout_change = image && m.layout != t.layout;
            BarrierRecord barrier;
            barrier.resource = m.resource;
            barrier.image = image;
            barrier.old_layout = image ? t.layout : VK_IMAGE_LAYOUT_UNDEFINED;
            barrier.new_layout = image ? m.layout : VK_IMAGE_LAYOUT_UNDEFINED;
            barrier.dst_stage = m.stage;
            barrier.dst_access = m.access;
            bool needed = false;
            if (m.writes || layout_change) {
                // Write after write/read, or a layout transition: wait for everything before.
                barrier.src_stage = t.write_stage | t.read_stages;
                barrier.src_access = t.write_access;
                needed = barrier.src_stage != 0 || layout_change;
                // A transition behaves like a write: later accesses must be ordered after it.
                t.write_stage = m.stage;
                t.write_access = m.writes ? m.access : 0;
                t.read_stages = m.writes ? 0 : m.stage;
                t.read_access = m.writes ? 0 : m.access;
                if (image) t.layout = m.layout;
            } else if ((t.read_stages & m.stage) != m.stage || (t.read_access & m.access) != m.access) {
                // Read after a write (or transition) not yet made visible to this stage and access.
                barrier.src_stage = t.write_stage;
                barrier.src_access = t.write_access;
                needed = t.write_stage != 0;
                t.read_stages |= m.stage;
                t.read_access |= m.access;
            }
            if (needed) pass->barriers.push_back(barrier);
        }
    }
    m_final_states.assign(m_resources.size(), {});
    for (size_t r = 0; r < m_resources.size(); ++r)
        m_final_states[r] = {state[r].write_stage | state[r].read_stages, state[r].write_access, state[r].layout};
}

void FrameGraph::dry_run_executes() {
    for (uint32_t i = 0; i < m_passes.size(); ++i) {
        auto& pass = *m_passes[i];
        if (!pass.live || pass.kind == PassKind::host) continue;
        PassContext ctx(*this, i, VK_NULL_HANDLE, true);
        pass.run(pass.data_ptr, ctx);
        if (ctx.m_rendering) fail("pass '" + pass.name + "' begins rendering without ending it");
    }
}

Result<void> FrameGraph::compile() {
    if (m_errors.empty()) {
        cull();
        derive_barriers();
        dry_run_executes();
    }
    if (!m_errors.empty()) {
        std::string message = "frame graph: ";
        for (size_t i = 0; i < m_errors.size(); ++i) message += (i ? "; " : "") + m_errors[i];
        return make_error(message);
    }
    m_compiled = true;
    return {};
}

std::vector<std::string> FrameGraph::live_pass_names() const {
    std::vector<std::string> names;
    for (const auto& p : m_passes)
        if (p->live) names.push_back(p->name);
    return names;
}

std::vector<std::string> FrameGraph::culled_pass_names() const {
    std::vector<std::string> names;
    for (const auto& p : m_passes)
        if (!p->live) names.push_back(p->name);
    return names;
}

const std::vector<BarrierRecord>& FrameGraph::barriers_before(const std::string& pass) const {
    static const std::vector<BarrierRecord> none;
    for (const auto& p : m_passes)
        if (p->name == pass) return p->barriers;
    return none;
}

// ---- pass context ----------------------------------------------------------------------------------

const std::string& PassContext::pass_name() const { return m_graph.m_passes[m_pass]->name; }

bool PassContext::check_declared(uint32_t index, uint32_t version, bool image) {
    const auto& pass = *m_graph.m_passes[m_pass];
    for (const auto& use : pass.uses)
        if (use.resource == index && use.version == version) return true;
    std::string what = index < m_graph.m_resources.size() ? "'" + m_graph.m_resources[index].name + "'"
                                                          : std::string("an invalid resource");
    std::string message = "pass '" + pass.name + "' uses " + (image ? "image " : "buffer ") + what +
                          " (version " + std::to_string(version) + ") without declaring it in setup";
    if (dry_run()) {
        m_graph.fail(message);
        return false;
    }
    std::fprintf(stderr, "headon: fatal: %s\n", message.c_str());
    std::abort();
}

VkBuffer PassContext::vk_buffer(BufferHandle handle) {
    if (!check_declared(handle.index, handle.version, false) || dry_run()) return VK_NULL_HANDLE;
    return m_graph.m_resources[handle.index].buffer->handle();
}

VkDeviceSize PassContext::buffer_size(BufferHandle handle) {
    if (!check_declared(handle.index, handle.version, false)) return 0;
    return m_graph.m_resources[handle.index].buffer_desc.size;
}

gpu::Image* PassContext::image(ImageHandle handle) {
    if (!check_declared(handle.index, handle.version, true) || dry_run()) return nullptr;
    return m_graph.m_resources[handle.index].image_object;
}

std::byte* PassContext::host_pointer(BufferHandle handle) {
    if (!check_declared(handle.index, handle.version, false) || dry_run()) return nullptr;
    std::byte* mapped = m_graph.m_resources[handle.index].buffer->mapped();
    if (!mapped) {
        std::fprintf(stderr, "headon: fatal: pass '%s' needs '%s' host-visible\n", pass_name().c_str(),
                     m_graph.m_resources[handle.index].name.c_str());
        std::abort();
    }
    return mapped;
}

void PassContext::dispatch(const gpu::ComputePipeline* pipeline, std::initializer_list<Binding> bindings,
                           const void* push_constants, uint32_t push_bytes, glm::uvec3 groups) {
    bool ok = true;
    for (const Binding& b : bindings) ok = check_declared(b.index, b.version, b.kind == Binding::Kind::image) && ok;
    // Unit tests dry-run dispatches without a pipeline; every real one has one.
    if (ok && pipeline)
        ok = check_bindings(pipeline->desc.shader, pipeline->desc.bindings, pipeline->interface, bindings);
    if (!ok || dry_run()) return;
    if (!pipeline) {
        std::fprintf(stderr, "headon: fatal: pass '%s' dispatches without a pipeline\n", pass_name().c_str());
        std::abort();
    }
    vkCmdBindPipeline(m_cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline->pipeline);
    push_bindings(VK_PIPELINE_BIND_POINT_COMPUTE, pipeline->layout, pipeline->desc.bindings, bindings);
    if (push_bytes)
        vkCmdPushConstants(m_cmd, pipeline->layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, push_bytes, push_constants);
    vkCmdDispatch(m_cmd, groups.x, groups.y, groups.z);
}

void PassContext::copy_buffer(BufferHandle src, BufferHandle dst, VkDeviceSize bytes, VkDeviceSize src_offset,
                              VkDeviceSize dst_offset) {
    bool ok = check_declared(src.index, src.version, false);
    ok = check_declared(dst.index, dst.version, false) && ok;
    if (!ok || dry_run()) return;
    VkBufferCopy region{src_offset, dst_offset, bytes};
    vkCmdCopyBuffer(m_cmd, m_graph.m_resources[src.index].buffer->handle(),
                    m_graph.m_resources[dst.index].buffer->handle(), 1, &region);
}

void PassContext::fill_buffer(BufferHandle dst, uint32_t value) {
    if (!check_declared(dst.index, dst.version, false) || dry_run()) return;
    vkCmdFillBuffer(m_cmd, m_graph.m_resources[dst.index].buffer->handle(), 0, VK_WHOLE_SIZE, value);
}

// Pushes one descriptor per binding, typed by the pipeline layout's binding kinds (check_bindings
// has matched the handles to the layout).
void PassContext::push_bindings(VkPipelineBindPoint bind_point, VkPipelineLayout layout,
                                const std::vector<gpu::BindingKind>& kinds, std::initializer_list<Binding> bindings) {
    if (bindings.size() == 0) return;
    std::vector<VkWriteDescriptorSet> writes(bindings.size());
    std::vector<VkDescriptorBufferInfo> buffer_infos(bindings.size());
    std::vector<VkDescriptorImageInfo> image_infos(bindings.size());
    uint32_t i = 0;
    for (const Binding& b : bindings) {
        VkWriteDescriptorSet& w = writes[i];
        w = {VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
        w.dstBinding = i;
        w.descriptorCount = 1;
        auto& res = m_graph.m_resources[b.index];
        switch (kinds[i]) {
            case gpu::BindingKind::storage_buffer:
            case gpu::BindingKind::uniform_buffer:
                buffer_infos[i] = {res.buffer->handle(), 0, VK_WHOLE_SIZE};
                w.descriptorType = kinds[i] == gpu::BindingKind::storage_buffer
                                       ? VK_DESCRIPTOR_TYPE_STORAGE_BUFFER
                                       : VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER;
                w.pBufferInfo = &buffer_infos[i];
                break;
            case gpu::BindingKind::storage_image:
                image_infos[i] = {VK_NULL_HANDLE, res.image_object->view(), VK_IMAGE_LAYOUT_GENERAL};
                w.descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_IMAGE;
                w.pImageInfo = &image_infos[i];
                break;
            case gpu::BindingKind::sampled_image:
                image_infos[i] = {m_graph.m_context->pipelines().linear_clamp_sampler(), res.image_object->view(),
                                  VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
                w.descriptorType = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
                w.pImageInfo = &image_infos[i];
                break;
        }
        ++i;
    }
    m_graph.m_context->cmd_push_descriptor_set(m_cmd, bind_point, layout, 0, uint32_t(writes.size()), writes.data());
}

void PassContext::fatal(const std::string& message) const {
    std::fprintf(stderr, "headon: fatal: %s\n", message.c_str());
    std::abort();
}

}  // namespace headon::graph
