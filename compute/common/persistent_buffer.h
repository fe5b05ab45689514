#pragma once
// A GPU buffer that outlives frame graphs and changes rarely (a rig's constant data, the keyframe a
// part has retrieved): the next graph that imports it after set() also uploads the new contents,
// every later one only imports it. The host copy is kept: the graph reads it when it executes.
#include <cstring>
#include <string>
#include <vector>

#include "engine/gpu/resources.h"
#include "engine/graph/frame_graph.h"

namespace headon::passes {

class PersistentBuffer {
public:
    // Errors: a failed allocation. `bytes` is the buffer's fixed size.
    static Result<PersistentBuffer> create(gpu::Context& context, size_t bytes, const std::string& name) {
        auto buffer = gpu::Buffer::create(context, {.size = VkDeviceSize(bytes), .name = name});
        if (!buffer) return buffer.error();
        PersistentBuffer out;
        out.m_name = name;
        out.m_size = bytes;
        out.m_buffer = std::move(*buffer);
        return out;
    }
    template <class T>
    void set(const std::vector<T>& values) {
        m_pending.resize(std::min(m_size, values.size() * sizeof(T)));
        std::memcpy(m_pending.data(), values.data(), m_pending.size());
        m_dirty = true;
    }
    // What the buffer holds (or will hold once the next graph has uploaded it), as T.
    template <class T>
    std::vector<T> contents() const {
        std::vector<T> values(m_pending.size() / sizeof(T));
        std::memcpy(values.data(), m_pending.data(), values.size() * sizeof(T));
        return values;
    }
    graph::BufferHandle import(graph::FrameGraph& graph) {
        graph::BufferHandle handle = graph.import_buffer(m_name, m_buffer);
        if (m_dirty) {
            handle = graph.add_upload(m_name + ".upload", handle, m_pending.data(), m_pending.size());
            m_dirty = false;
        }
        return handle;
    }

private:
    std::string m_name;
    size_t m_size = 0;
    gpu::Buffer m_buffer;
    std::vector<std::byte> m_pending;
    bool m_dirty = false;
};

}  // namespace headon::passes
