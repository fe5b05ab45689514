// PassContext::check_bindings: a dispatch's (or draw's) handles against the pipeline's shader
// bindings. Handles are matched to bindings by position (handle i → binding i of set 0), so the
// count must match the layout; each handle must be declared in setup with an access of the
// binding's kind; and what setup declared must be what the shader does with the binding, as its
// SPIR-V says (engine/gpu/shader_interface.h):
//   - read-only in setup, but the shader may write it (not `readonly`): the write would race with
//     the readers the graph did not order after it;
//   - a write in setup, but the shader never writes it (`readonly`, or unused): the new version
//     the graph hands on is the old contents, and the barriers guard a write that never happens;
//   - storage_write (previous contents not needed) in setup, but the shader reads it (not
//     `writeonly`): the graph may cull the pass that produced what the shader reads.
#include <string>

#include "engine/graph/frame_graph.h"

namespace headon::graph {

namespace {
bool compatible(Access access, gpu::BindingKind kind) {
    switch (kind) {
        case gpu::BindingKind::storage_buffer:
        case gpu::BindingKind::storage_image:
            return access == Access::storage_read || access == Access::storage_write ||
                   access == Access::storage_read_write;
        case gpu::BindingKind::uniform_buffer: return access == Access::uniform_read;
        case gpu::BindingKind::sampled_image: return access == Access::sampled_read;
    }
    return false;
}

const char* accesses_for(gpu::BindingKind kind) {
    switch (kind) {
        case gpu::BindingKind::storage_buffer:
        case gpu::BindingKind::storage_image: return "storage_read, storage_write or storage_read_write";
        case gpu::BindingKind::uniform_buffer: return "uniform_read";
        case gpu::BindingKind::sampled_image: return "sampled_read";
    }
    return "?";
}

bool is_image(gpu::BindingKind kind) {
    return kind == gpu::BindingKind::storage_image || kind == gpu::BindingKind::sampled_image;
}
}  // namespace

bool PassContext::check_bindings(const std::string& pipeline, const std::vector<gpu::BindingKind>& layout,
                                 const gpu::ShaderInterface& shader, std::initializer_list<Binding> bindings) {
    const auto& pass = *m_graph.m_passes[m_pass];
    bool ok = true;
    auto report = [&](const std::string& message) {
        ok = false;
        if (dry_run()) m_graph.fail(message);
        else fatal(message);
    };
    // "set 0 binding 2 ('Normals') of raster/mesh_vs+raster/mesh_fs"
    auto binding_name = [&](uint32_t i) {
        const gpu::ShaderBinding* b = shader.find(0, i);
        std::string name = !b ? " (not declared by the shader)" : b->name.empty() ? "" : " ('" + b->name + "')";
        return "set 0 binding " + std::to_string(i) + name + " of " + pipeline;
    };
    // Messages are built only on failure: this runs for every dispatch of every frame.
    auto prefix = [&] { return "pass '" + pass.name + "' "; };

    if (bindings.size() != layout.size()) {
        std::string message = prefix() + "binds " + std::to_string(bindings.size()) + " handle" +
                              (bindings.size() == 1 ? "" : "s") + " to " + pipeline + ", which has " +
                              std::to_string(layout.size()) + " binding" + (layout.size() == 1 ? "" : "s") + ": ";
        if (bindings.size() < layout.size()) {
            message += binding_name(uint32_t(bindings.size()));
            message += bindings.size() + 1 == layout.size() ? " is left unbound" : " and later ones are left unbound";
        } else {
            const Binding& extra = *(bindings.begin() + layout.size());
            message += "handle " + std::to_string(layout.size()) + " ('" + m_graph.m_resources[extra.index].name +
                       "') has no binding";
        }
        report(message);
    }

    uint32_t i = 0;
    for (const Binding& handle : bindings) {
        const uint32_t slot = i++;
        if (slot >= layout.size()) break;
        const gpu::BindingKind kind = layout[slot];
        const std::string& resource = m_graph.m_resources[handle.index].name;
        const bool image = handle.kind == Binding::Kind::image;
        if (image != is_image(kind)) {
            report(prefix() + "binds " + (image ? "image" : "buffer") + " '" + resource + "' to " + binding_name(slot) +
                   ", a " + gpu::binding_kind_name(kind));
            continue;
        }
        // The use that declared this version in setup (check_declared found at least one).
        const FrameGraph::PassNode::Use* use = nullptr;
        for (const auto& u : pass.uses)
            if (u.resource == handle.index && u.version == handle.version && (!use || compatible(u.access, kind)))
                use = &u;
        if (!use) continue;
        if (!compatible(use->access, kind)) {
            report(prefix() + "declares '" + resource + "' " + access_name(use->access) + " but binds it to " +
                   binding_name(slot) + ", a " + gpu::binding_kind_name(kind) + ", which needs " + accesses_for(kind));
            continue;
        }
        const gpu::ShaderBinding* sb = shader.find(0, slot);
        const bool shader_reads = sb && sb->reads, shader_writes = sb && sb->writes;
        const bool declared_write = describe_access(use->access, pass.kind).writes;
        auto declared = [&] { return std::string(" (") + access_name(use->access) + ")"; };
        if (shader_writes && !declared_write)
            report(prefix() + "declares '" + resource + "' read-only" + declared() + " but binds it to " +
                   binding_name(slot) + ", which the shader writes (not readonly in GLSL): declare the write in "
                   "setup, or make the binding readonly");
        else if (declared_write && !shader_writes)
            report(prefix() + "declares a write of '" + resource + "'" + declared() + " but binds it to " +
                   binding_name(slot) + ", which the shader " +
                   (sb && sb->used ? "only reads (readonly in GLSL)" : "never uses") + ": the write never happens");
        else if (use->access == Access::storage_write && shader_reads)
            report(prefix() + "declares '" + resource + "' storage_write, which does not keep its previous contents, "
                   "but binds it to " + binding_name(slot) + ", which the shader also reads (not writeonly in GLSL): "
                   "declare storage_read_write, or make the binding writeonly");
    }
    return ok;
}

}  // namespace headon::graph
