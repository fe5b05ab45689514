#pragma once
// The upload pass that brings captured frames into the frame graph: two persistent device-local
// buffers (made once for the stream sizes) receive each frame through FrameGraph::add_upload, so
// steady-state frames allocate nothing on the GPU and the writes are roots the graph never culls.
// Layouts are the ones compute/depth reads (depth::DepthInput): depth as uint16 pixels packed two
// per 32-bit word (the last word zero-padded), colour as one RGBA8 word per pixel (alpha 255) — the
// same bytes as depth::pack_depth / depth::pack_rgba produce (tests/unit/test_capture_upload.cpp
// checks that). Depth stays in the source's units: consumers scale by SourceInfo::depth_unit_m.
#include <cstdint>
#include <vector>

#include "engine/capture/frame_queue.h"
#include "engine/gpu/resources.h"
#include "engine/graph/frame_graph.h"

namespace headon::capture {

struct UploadedFrame {
    graph::BufferHandle depth;  // invalid without depth
    graph::BufferHandle color;  // invalid without colour
};

class FrameUploader {
public:
    // `context` may be null (compile-only tests: virtual buffers). Errors: buffer creation.
    static Result<FrameUploader> create(gpu::Context* context, const SourceInfo& info);

    // Adds "capture.upload.depth" / "capture.upload.color" to `graph`. The bytes are copied into
    // the graph's staging at this call, so `frame` may go away afterwards. Errors: a frame whose
    // size differs from the stream's.
    Result<UploadedFrame> add_upload(graph::FrameGraph& graph, const CapturedFrame& frame);

private:
    SourceInfo m_info;
    gpu::Buffer m_depth, m_color;
    bool m_virtual = false;
    std::vector<uint32_t> m_depth_words, m_color_words;
};

}  // namespace headon::capture
