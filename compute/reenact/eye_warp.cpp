#include "compute/reenact/eye_warp.h"

#include <algorithm>
#include <cmath>

#include "compute/common/pass_helpers.h"

namespace headon::reenact {

using namespace graph;

namespace {

// Upper and lower lid points of one polygon (iBUG order: outer corner, two upper, inner corner, two
// lower) pushed apart, across the corner-to-corner axis, to at least `min_gap`; their offset along
// the axis is kept.
void open_lids(std::array<glm::dvec2, 12>& eyes, size_t first, double min_open) {
    const glm::dvec2 axis = eyes[first + 3] - eyes[first];
    const double width = glm::length(axis);
    if (!(width > 1e-9)) return;
    const glm::dvec2 along = axis / width, across(-along.y, along.x);
    const double min_gap = min_open * width;
    for (const auto& [upper, lower] : {std::pair<size_t, size_t>{1, 5}, {2, 4}}) {
        glm::dvec2& u = eyes[first + upper];
        glm::dvec2& l = eyes[first + lower];
        const glm::dvec2 mid = 0.5 * (u + l), d = u - l;
        double gap = glm::dot(d, across);
        if (std::abs(gap) >= min_gap) continue;
        // Which side is "up" comes from the corner order (the same for every face), not the image.
        const double side = gap < 0 ? -1.0 : gap > 0 ? 1.0 : (across.y < 0 ? 1.0 : -1.0);
        const glm::dvec2 half = 0.5 * glm::dot(d, along) * along + 0.5 * side * min_gap * across;
        u = mid + half, l = mid - half;
    }
}

bool inside_scaled(const std::array<glm::dvec2, 12>& eyes, size_t first, const glm::dvec2& centre, double factor,
                   const glm::dvec2& p) {
    const glm::dvec2 q = centre + (p - centre) / factor;
    bool inside = false;
    for (size_t k = 0; k < 6; ++k) {
        const glm::dvec2 a = eyes[first + k], b = eyes[first + (k + 1) % 6];
        if ((a.y > q.y) != (b.y > q.y) && q.x < a.x + (q.y - a.y) / (b.y - a.y) * (b.x - a.x)) inside = !inside;
    }
    return inside;
}

}  // namespace

shader::EyeWarpGeometry EyeWarpSetup::geometry() const {
    shader::EyeWarpGeometry g{};
    for (int r = 0; r < 3; ++r)
        g.crop_from_pixel[r] = glm::vec4(float(crop_from_pixel[0][r]), float(crop_from_pixel[1][r]), float(crop_from_pixel[2][r]), 0.0f);
    for (size_t k = 0; k < eyes.size(); ++k) {
        glm::vec4& pair = g.eyes[k / 2];
        if (k % 2 == 0) pair.x = float(eyes[k].x), pair.y = float(eyes[k].y);
        else pair.z = float(eyes[k].x), pair.w = float(eyes[k].y);
    }
    g.centres = glm::vec4(float(centre[0].x), float(centre[0].y), float(centre[1].x), float(centre[1].y));
    g.enlarge = glm::vec4(float(core_enlarge), float(band_enlarge), 0.0f, 0.0f);
    g.width = width, g.height = height, g.crop_width = crop_width, g.crop_height = crop_height;
    g.box_x = window.x, g.box_y = window.y, g.box_w = window.width, g.box_h = window.height;
    g.class_current = class_current, g.class_previous = class_previous;
    g.weight_current = float(weight_current);
    return g;
}

std::optional<glm::dmat3> crop_from_pixel(const eyes::EyeCropGeometry& crop, const Intrinsics& k,
                                          const glm::dmat4& colour_from_head) {
    const glm::dmat3 rotation(colour_from_head);
    const glm::dvec3 translation(colour_from_head[3]);
    const glm::dvec3 a = rotation * (crop.x_axis * crop.pixel_m), b = rotation * (crop.y_axis * crop.pixel_m);
    const glm::dvec3 c = rotation * crop.center + translation - 0.5 * double(crop.width) * a - 0.5 * double(crop.height) * b;
    const glm::dmat3 intrinsics(glm::dvec3(k.fx, 0, 0), glm::dvec3(0, k.fy, 0), glm::dvec3(k.cx, k.cy, 1));
    const glm::dmat3 pixel_from_crop = intrinsics * glm::dmat3(a, b, c);
    // Relative to the columns' sizes: an edge-on or through-the-centre plane has no inverse.
    const double scale = glm::length(pixel_from_crop[0]) * glm::length(pixel_from_crop[1]) * glm::length(pixel_from_crop[2]);
    if (!(std::abs(glm::determinant(pixel_from_crop)) > 1e-9 * scale)) return std::nullopt;
    return glm::inverse(pixel_from_crop);
}

std::optional<EyeWarpSetup> eye_warp_setup(const eyes::EyeCropGeometry& crop, const Intrinsics& k,
                                           const glm::dmat4& colour_from_head, const landmarks::LandmarkPoints& target,
                                           uint32_t border, const EyeWarpParams& params) {
    const auto homography = crop_from_pixel(crop, k, colour_from_head);
    if (!homography || crop.width <= 0 || crop.height <= 0 || k.width <= 0 || k.height <= 0) return std::nullopt;
    EyeWarpSetup s;
    s.crop_from_pixel = *homography;
    for (size_t i = 0; i < s.eyes.size(); ++i) s.eyes[i] = target[size_t(eyes::k_first_eye_landmark) + i];
    open_lids(s.eyes, 0, params.min_open);
    open_lids(s.eyes, 6, params.min_open);
    for (size_t e = 0; e < 2; ++e) {
        s.centre[e] = glm::dvec2(0.0);
        for (size_t i = 0; i < 6; ++i) s.centre[e] += s.eyes[6 * e + i] / 6.0;
    }
    s.core_enlarge = params.core_enlarge, s.band_enlarge = std::max(params.band_enlarge, params.core_enlarge);
    s.width = uint32_t(k.width), s.height = uint32_t(k.height);
    s.crop_width = uint32_t(crop.width), s.crop_height = uint32_t(crop.height);
    double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
    for (size_t i = 0; i < s.eyes.size(); ++i) {
        const glm::dvec2& c = s.centre[i / 6];
        const glm::dvec2 q = c + s.band_enlarge * (s.eyes[i] - c);
        if (!std::isfinite(q.x) || !std::isfinite(q.y)) return std::nullopt;
        x0 = std::min(x0, q.x), y0 = std::min(y0, q.y), x1 = std::max(x1, q.x), y1 = std::max(y1, q.y);
    }
    const double b = double(border);
    const double bx0 = std::max(0.0, std::floor(x0) - b), by0 = std::max(0.0, std::floor(y0) - b);
    const double bx1 = std::min(double(k.width), std::ceil(x1) + 1 + b), by1 = std::min(double(k.height), std::ceil(y1) + 1 + b);
    if (!(bx1 > bx0 && by1 > by0)) return std::nullopt;
    s.window = {uint32_t(bx0), uint32_t(by0), uint32_t(bx1 - bx0), uint32_t(by1 - by0)};
    return s;
}

EyeWarpImages add_eye_warp(FrameGraph& graph, BufferHandle textures, const EyeWarpSetup& setup) {
    const gpu::ComputePipeline* pipeline = graph.compute_pipeline(passes::storage_buffers_pipeline("reenact/eye_warp", 4, 0));
    const shader::EyeWarpGeometry geometry = setup.geometry();
    const BufferHandle geometry_buffer = graph.upload_new_buffer("reenact.eye_geometry", &geometry, sizeof(geometry));
    const uint64_t pixels = uint64_t(setup.width) * setup.height;
    struct Warp {
        BufferHandle geometry, textures, words, mask;
    };
    const Warp& warp = graph.add_pass<Warp>(
        "reenact.eye_warp", PassKind::compute,
        [&](PassBuilder& b, Warp& d) {
            d.geometry = b.read(geometry_buffer);
            d.textures = b.read(textures);
            // The Poisson solve uses values of the window only (its setup reads the ring around it for
            // fixed pixels, whose results it drops), and the pass writes all of it: no clear.
            d.words = b.write(b.create_buffer({.size = pixels * 4, .name = "reenact.eye_warped"}));
            d.mask = b.write(b.create_buffer({.size = pixels * 4, .name = "reenact.eye_mask"}));
        },
        [pipeline, w = setup.window.width, h = setup.window.height](const Warp& d, PassContext& ctx) {
            ctx.dispatch(pipeline, {d.geometry, d.textures, d.words, d.mask}, nullptr, 0, {(w + 7) / 8, (h + 7) / 8, 1});
        });
    return {warp.words, warp.mask};
}

namespace reference {

void eye_warp(const std::vector<uint32_t>& textures, const EyeWarpSetup& s, std::vector<uint32_t>& words,
              std::vector<float>& mask) {
    words.assign(size_t(s.width) * s.height, 0u);
    mask.assign(size_t(s.width) * s.height, 0.0f);
    const size_t texture_pixels = size_t(s.crop_width) * s.crop_height;
    auto texel = [&](uint32_t cls, int x, int y) {
        x = std::clamp(x, 0, int(s.crop_width) - 1), y = std::clamp(y, 0, int(s.crop_height) - 1);
        const uint32_t w = textures[cls * texture_pixels + size_t(y) * s.crop_width + size_t(x)];
        return glm::dvec3(w & 255u, (w >> 8) & 255u, (w >> 16) & 255u);
    };
    auto bilinear = [&](uint32_t cls, const glm::dvec2& st) {
        const glm::dvec2 f = st - 0.5, base = glm::floor(f), t = f - base;
        const int ix = int(base.x), iy = int(base.y);
        return glm::mix(glm::mix(texel(cls, ix, iy), texel(cls, ix + 1, iy), t.x),
                        glm::mix(texel(cls, ix, iy + 1), texel(cls, ix + 1, iy + 1), t.x), t.y);
    };
    for (uint32_t y = s.window.y; y < s.window.y + s.window.height && y < s.height; ++y)
        for (uint32_t x = s.window.x; x < s.window.x + s.window.width && x < s.width; ++x) {
            const glm::dvec2 p(x + 0.5, y + 0.5);
            const glm::dvec3 h = s.crop_from_pixel * glm::dvec3(p, 1.0);
            if (!(h.z > 0)) continue;
            const glm::dvec2 st = glm::dvec2(h) / h.z;
            if (!(st.x >= 0 && st.y >= 0 && st.x <= s.crop_width && st.y <= s.crop_height)) continue;
            const glm::dvec3 colour = glm::mix(bilinear(s.class_previous, st), bilinear(s.class_current, st), s.weight_current);
            uint32_t word = 255u << 24;
            for (int ch = 0; ch < 3; ++ch) word |= uint32_t(std::clamp(std::round(colour[ch]), 0.0, 255.0)) << (8 * ch);
            const size_t i = size_t(y) * s.width + x;
            words[i] = word;
            if (inside_scaled(s.eyes, 0, s.centre[0], s.core_enlarge, p) || inside_scaled(s.eyes, 6, s.centre[1], s.core_enlarge, p))
                mask[i] = 1.0f;
            else if (inside_scaled(s.eyes, 0, s.centre[0], s.band_enlarge, p) ||
                     inside_scaled(s.eyes, 6, s.centre[1], s.band_enlarge, p))
                mask[i] = 0.5f;
        }
}

}  // namespace reference

}  // namespace headon::reenact
