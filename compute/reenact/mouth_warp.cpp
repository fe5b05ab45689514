#include "compute/reenact/mouth_warp.h"

#include <algorithm>
#include <cmath>

#include "compute/common/pass_helpers.h"

namespace headon::reenact {

using namespace graph;

namespace {

glm::dvec2 centre_of(const LipPolygon& p) {
    glm::dvec2 c(0.0);
    for (const glm::dvec2& q : p) c += q;
    return c / double(p.size());
}

void put(glm::vec4 (&out)[4], const LipPolygon& p, const glm::dvec2& centre, double enlarge) {
    for (size_t k = 0; k < p.size(); ++k) {
        const glm::vec2 q(centre + enlarge * (p[k] - centre));
        if (k % 2 == 0) out[k / 2].x = q.x, out[k / 2].y = q.y;
        else out[k / 2].z = q.x, out[k / 2].w = q.y;
    }
}

glm::dvec2 corner(const glm::vec4 (&pts)[4], uint32_t k) {
    const glm::vec4& pair = pts[(k & 7u) >> 1];
    return (k & 1u) == 0 ? glm::dvec2(pair.x, pair.y) : glm::dvec2(pair.z, pair.w);
}

}  // namespace

std::optional<shader::MouthWarpGeometry> mouth_warp_geometry(const LipPolygon& target, const LipPolygon& source, int width,
                                                         int height, int source_width, int source_height,
                                                         const MouthWarpParams& params) {
    // iBUG inner lips: 60 and 64 the corners, 61–63 the upper lip, 67–65 the lower one facing them.
    const double open = (glm::length(target[1] - target[7]) + glm::length(target[2] - target[6]) +
                         glm::length(target[3] - target[5])) / 3.0;
    if (!(open >= params.min_open_px)) return std::nullopt;
    shader::MouthWarpGeometry push{};
    const glm::dvec2 tc = centre_of(target), sc = centre_of(source);
    put(push.target, target, tc, params.enlarge);
    put(push.source, source, sc, params.enlarge);
    push.centres = glm::vec4(float(tc.x), float(tc.y), float(sc.x), float(sc.y));
    push.inner = glm::vec4(float(1.0 / params.enlarge), 0.0f, 0.0f, 0.0f);
    push.width = uint32_t(width), push.height = uint32_t(height);
    push.source_width = uint32_t(source_width), push.source_height = uint32_t(source_height);
    double x0 = 1e30, y0 = 1e30, x1 = -1e30, y1 = -1e30;
    for (uint32_t k = 0; k < 8; ++k) {
        const glm::dvec2 q = corner(push.target, k);
        x0 = std::min(x0, q.x), y0 = std::min(y0, q.y), x1 = std::max(x1, q.x), y1 = std::max(y1, q.y);
    }
    const int bx0 = std::max(0, int(std::floor(x0))), by0 = std::max(0, int(std::floor(y0)));
    const int bx1 = std::min(width, int(std::ceil(x1)) + 1), by1 = std::min(height, int(std::ceil(y1)) + 1);
    if (bx1 <= bx0 || by1 <= by0) return std::nullopt;
    push.box_x = uint32_t(bx0), push.box_y = uint32_t(by0), push.box_w = uint32_t(bx1 - bx0), push.box_h = uint32_t(by1 - by0);
    return push;
}

MouthWarpOutput add_mouth_warp(FrameGraph& graph, BufferHandle source_words, const shader::MouthWarpGeometry& push) {
    const gpu::ComputePipeline* pipeline = graph.compute_pipeline(passes::storage_buffers_pipeline("reenact/mouth_warp", 4, 0));
    struct Clear {
        BufferHandle out, mask;
    };
    const Clear& clear = graph.add_pass<Clear>(
        "reenact.mouth_clear", PassKind::transfer,
        [&](PassBuilder& b, Clear& d) {
            d.out = b.write(b.create_buffer({.size = uint64_t(push.width) * push.height * 4, .name = "reenact.mouth_warped"}),
                            Access::transfer_write);
            d.mask = b.write(b.create_buffer({.size = uint64_t(push.width) * push.height * 4, .name = "reenact.mouth_mask"}),
                             Access::transfer_write);
        },
        [](const Clear& d, PassContext& ctx) {
            ctx.fill_buffer(d.out, 0);
            ctx.fill_buffer(d.mask, 0);  // 0.0f
        });
    const BufferHandle geometry = graph.upload_new_buffer("reenact.mouth_geometry", &push, sizeof(push));
    struct Warp {
        BufferHandle geometry, source, out, mask;
    };
    const Warp& warp = graph.add_pass<Warp>(
        "reenact.mouth_warp", PassKind::compute,
        [&](PassBuilder& b, Warp& d) {
            d.geometry = b.read(geometry);
            d.source = b.read(source_words);
            d.out = b.write(clear.out, Access::storage_read_write);  // outside the box: the clear's zeros
            d.mask = b.write(clear.mask, Access::storage_read_write);
        },
        [pipeline, push](const Warp& d, PassContext& ctx) {
            ctx.dispatch(pipeline, {d.geometry, d.source, d.out, d.mask}, nullptr, 0, {(push.box_w + 7) / 8, (push.box_h + 7) / 8, 1});
        });
    return {warp.out, warp.mask};
}

namespace reference {

std::vector<uint32_t> mouth_warp(const std::vector<uint32_t>& source_words, const shader::MouthWarpGeometry& push,
                                 std::vector<float>* mask) {
    std::vector<uint32_t> out(size_t(push.width) * push.height, 0u);
    if (mask) mask->assign(out.size(), 0.0f);
    const glm::dvec2 c(push.centres.x, push.centres.y), sc(push.centres.z, push.centres.w);
    auto fetch = [&](int x, int y) {
        x = std::clamp(x, 0, int(push.source_width) - 1), y = std::clamp(y, 0, int(push.source_height) - 1);
        const uint32_t w = source_words[size_t(y) * push.source_width + size_t(x)];
        return glm::dvec3(w & 255u, (w >> 8) & 255u, (w >> 16) & 255u);
    };
    for (uint32_t y = push.box_y; y < push.box_y + push.box_h && y < push.height; ++y)
        for (uint32_t x = push.box_x; x < push.box_x + push.box_w && x < push.width; ++x) {
            const glm::dvec2 q = glm::dvec2(x + 0.5, y + 0.5) - c;
            for (uint32_t k = 0; k < 8; ++k) {
                const glm::dvec2 a = corner(push.target, k) - c, b = corner(push.target, k + 1) - c;
                const double det = a.x * b.y - a.y * b.x;
                if (std::abs(det) < 1e-6) continue;
                const double u = (q.x * b.y - q.y * b.x) / det, v = (a.x * q.y - a.y * q.x) / det;
                if (u < 0 || v < 0 || u + v > 1) continue;
                const glm::dvec2 s = sc + u * (corner(push.source, k) - sc) + v * (corner(push.source, k + 1) - sc);
                const glm::dvec2 f = s - 0.5, base = glm::floor(f), t = f - base;
                const int ix = int(base.x), iy = int(base.y);
                const glm::dvec3 colour = glm::mix(glm::mix(fetch(ix, iy), fetch(ix + 1, iy), t.x),
                                                   glm::mix(fetch(ix, iy + 1), fetch(ix + 1, iy + 1), t.x), t.y);
                uint32_t word = 255u << 24;
                for (int ch = 0; ch < 3; ++ch) word |= uint32_t(std::clamp(std::round(colour[ch]), 0.0, 255.0)) << (8 * ch);
                out[size_t(y) * push.width + x] = word;
                if (mask) (*mask)[size_t(y) * push.width + x] = u + v <= double(push.inner.x) ? 1.0f : 0.5f;
                break;
            }
        }
    return out;
}

}  // namespace reference

}  // namespace headon::reenact
