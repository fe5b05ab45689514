#include "compute/vbr/field_extension_conformance.h"

#include <cmath>
#include <random>
#include <string>

#include "compute/common/gpu_run.h"
#include "compute/vbr/field_extension_reference.h"

namespace headon::vbr {

double Blob::radius(glm::dvec2 p) const {
    const glm::dvec2 d = p - centre;
    const double c = std::cos(angle), s = std::sin(angle);
    const glm::dvec2 local(c * d.x + s * d.y, -s * d.x + c * d.y);
    return glm::length(local / axes);
}

std::vector<Blob> make_part_blobs(uint32_t seed, const FieldExtent& extent) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    const glm::dvec2 size(extent.width, extent.height);
    // Head, neck and body of a portrait, in fractions of the image, jittered by the seed.
    const glm::dvec2 centres[3] = {{0.5, 0.36}, {0.5, 0.62}, {0.5, 1.0}};
    const glm::dvec2 axes[3] = {{0.13, 0.22}, {0.07, 0.08}, {0.36, 0.3}};
    std::vector<Blob> blobs;
    for (uint32_t k = 0; k < extent.layers; ++k) {
        Blob b;
        b.centre = (centres[k % 3] + glm::dvec2(0.04 * unit(rng), 0.03 * unit(rng))) * size;
        b.axes = axes[k % 3] * (1.0 + 0.15 * unit(rng)) * size;
        b.angle = 0.25 * unit(rng);
        blobs.push_back(b);
    }
    return blobs;
}

glm::dvec3 WarpLike::operator()(glm::dvec2 p) const {
    const glm::dvec2 d = p - centre;
    const double c = std::cos(angle), s = std::sin(angle);
    const glm::dvec2 rotated(c * d.x - s * d.y, s * d.x + c * d.y);
    const glm::dvec2 v = rotated - d + translation + wave * glm::dvec2(std::sin(p.y / wavelength), std::cos(p.x / wavelength));
    return {v, 0.01 * glm::length(d)};  // z: something smooth, so the third component is checked too
}

WarpLike make_warp_like(uint32_t seed, uint32_t layer, const Blob& blob) {
    std::mt19937 rng(seed * 7919u + layer);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    return {blob.centre, glm::dvec2(15.0 * unit(rng), 10.0 * unit(rng)), 0.2 * unit(rng), 2.0 * unit(rng),
            60.0 + 40.0 * std::abs(unit(rng))};
}

Result<std::vector<glm::vec4>> run_field_extension(gpu::Context& context, graph::TransientPool& pool,
                                                   const std::vector<glm::vec4>& field, const FieldExtent& extent) {
    if (auto ok = check_field(extent, field.size()); !ok) return ok.error();
    std::vector<glm::vec4> out;
    auto ran = gpu_run::run_once(context, pool, [&](graph::FrameGraph& graph) {
        const graph::BufferHandle in = gpu_run::upload(graph, "vbr.conformance.field", field);
        gpu_run::read_into(graph, "vbr.conformance.extended", add_field_extension(graph, in, extent), out);
    });
    if (!ran) return ran.error();
    if (out.size() != field.size()) return make_error("vbr: the GPU returned " + std::to_string(out.size()) + " values");
    return out;
}

namespace {

conformance::Check compare(gpu::Context& context, graph::TransientPool& pool, const std::string& name,
                           const std::vector<glm::vec4>& field, const FieldExtent& extent, const std::string& what) {
    auto gpu = run_field_extension(context, pool, field, extent);
    if (!gpu) return {name, INFINITY, INFINITY, 0, false, "", gpu.error().reason};
    const std::vector<glm::dvec4> expected =
        reference::extend_field(std::vector<glm::dvec4>(field.begin(), field.end()), extent);
    double largest = 0.0;
    size_t known = 0;
    for (const glm::vec4& p : field)
        if (p.w > 0.0f) {
            largest = std::max({largest, std::abs(double(p.x)), std::abs(double(p.y)), std::abs(double(p.z))});
            ++known;
        }
    conformance::ErrorStats errors;
    for (size_t i = 0; i < field.size(); ++i)
        for (int c = 0; c < 4; ++c) errors.add(double((*gpu)[i][c]) - expected[i][c]);
    return errors.check(name, std::ldexp(std::max(largest, 1.0), -16), "field",
                        what + ", " + std::to_string(known) + " pixels with w > 0, max |v| " +
                            std::to_string(int(std::ceil(largest))));
}

// 37×23 (odd at every level: 37 19 10 5 3 2 1 × 23 12 6 3 2 1 1), scattered known pixels including
// the corners in layer 0, none in layer 1; NaN wherever w = 0.
std::vector<glm::vec4> make_odd_field(uint32_t seed, const FieldExtent& extent) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    std::vector<glm::vec4> field(extent.values(), glm::vec4(NAN, NAN, NAN, 0.0f));
    std::vector<glm::uvec2> spots = {{0, 0}, {extent.width - 1, 0}, {0, extent.height - 1},
                                     {extent.width - 1, extent.height - 1}};
    while (spots.size() < 12)
        spots.emplace_back(uint32_t(std::uniform_int_distribution<uint32_t>(0, extent.width - 1)(rng)),
                           uint32_t(std::uniform_int_distribution<uint32_t>(0, extent.height - 1)(rng)));
    for (size_t i = 0; i < spots.size(); ++i) {
        const float w = i % 3 == 2 ? float(0.5 + 0.5 * unit(rng)) : 1.0f;  // some partly known, never 0
        field[size_t(spots[i].y) * extent.width + spots[i].x] =
            glm::vec4(float(20.0 * unit(rng)), float(20.0 * unit(rng)), float(20.0 * unit(rng)), std::max(w, 0.01f));
    }
    return field;
}

}  // namespace

std::vector<conformance::Check> check_field_extension(gpu::Context& context, graph::TransientPool& pool,
                                                      uint32_t seed) {
    const FieldExtent parts{640, 480, 3};
    const std::vector<Blob> blobs = make_part_blobs(seed, parts);
    std::vector<WarpLike> warps;
    for (uint32_t k = 0; k < parts.layers; ++k) warps.push_back(make_warp_like(seed, k, blobs[k]));
    const std::vector<glm::vec4> field =
        make_blob_field(parts, blobs, [&](uint32_t k, glm::dvec2 p) { return warps[k](p); });
    const FieldExtent odd{37, 23, 2};
    return {compare(context, pool, "vbr.extend.blobs", field, parts, "640×480×3 head/neck/body"),
            compare(context, pool, "vbr.extend.odd", make_odd_field(seed, odd), odd, "37×23×2, layer 1 empty")};
}

}  // namespace headon::vbr
