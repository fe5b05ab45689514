#include "compute/depth/depth_conformance.h"

#include <bit>
#include <cmath>

#include "common/photometric_record.h"
#include "compute/common/gpu_run.h"
#include "compute/depth/depth_passes.h"
#include "compute/depth/depth_reference.h"
#include "compute/depth/depth_upload.h"

namespace headon::depth {

namespace {

using conformance::Check;
using conformance::ErrorStats;

// Tolerances. Float against double differs by rounding only (≈1e-7 relative), except where a
// neighbour's depth difference sits on the 3σ_d cut-off of the bilateral and the comparison falls
// the other way in float: that neighbour carries a weight ≤ exp(−4.5) and differs by ≤ 3σ_d, so
// it moves the filtered depth by at most exp(−4.5)·3σ_d ≈ 1.0 mm (σ_d = 3 cm). Seen on real
// 7-Scenes frames: 0.45 mm at one pixel. Validity is reported alongside.
constexpr double k_depth_tol_m = 1e-3;
// Downsampling gets the same float inputs as the reference and takes the mean of the ≤ 4 samples
// within the gate of the block's anchor: three float additions (sums ≤ 16 m below the 4 m depth
// cap, ½ ulp = 9.5e-7 m each, then divided by the count) and one division (≤ 2.5 ulp in Vulkan:
// 1.2e-6 m at 4 m) — under 2e-6 m. Measured: 2.4e-7 m (synthetic), 3.0e-7 m (7-Scenes). A sample
// whose gate test went the other way would move the mean by centimetres and fail.
constexpr double k_downsample_tol_m = 2e-6;
constexpr double k_vertex_tol_m = 1e-5;
constexpr double k_normal_tol_rad = 1e-3;
constexpr double k_intensity_tol = 1e-5;

std::vector<float> to_float(const Image<double>& image) {
    return std::vector<float>(image.pixels.begin(), image.pixels.end());
}

Image<double> float_image(const std::vector<float>& values, int w, int h) {
    Image<double> out(w, h);
    for (size_t i = 0; i < out.pixels.size(); ++i) out.pixels[i] = double(values[i]);
    return out;
}

// Scalar maps where 0 marks invalid: a validity mismatch counts as an error of the full value.
Check compare_scalar(const std::string& name, const std::vector<float>& gpu, const Image<double>& cpu, double tol,
                     const char* unit, bool zero_is_invalid) {
    ErrorStats stats;
    size_t mismatched = 0;
    if (gpu.size() != cpu.pixels.size()) return {name, INFINITY, INFINITY, tol, false, unit, "size mismatch"};
    for (size_t i = 0; i < gpu.size(); ++i) {
        double g = gpu[i], c = cpu.pixels[i];
        if (zero_is_invalid && ((g == 0.0) != (c == 0.0))) ++mismatched;
        stats.add(g - c);
    }
    return stats.check(name, tol, unit, std::to_string(stats.count()) + " pixels, " + std::to_string(mismatched) +
                                            " validity mismatches");
}

}  // namespace

std::vector<Check> check_depth_kernels(gpu::Context& context, graph::TransientPool& pool, const ConformanceFrame& frame,
                                       const DepthParams& params) {
    std::vector<Check> checks;
    const Intrinsics& k0 = frame.intrinsics;
    const std::string suffix = "." + frame.label;
    auto failed_run = [&](const std::string& name, const Result<void>& r) {
        checks.push_back({name, INFINITY, INFINITY, 0, false, "", "GPU run failed: " + r.error().reason});
    };

    // CPU reference chain (double).
    Image<double> cpu_filtered = reference::bilateral(reference::convert(frame.depth_mm, params), params);
    // Kernel inputs, rounded to float exactly as the GPU sees them.
    std::vector<float> filtered_f = to_float(cpu_filtered);
    Image<double> filtered_in = float_image(filtered_f, k0.width, k0.height);
    Image<double> cpu_down = reference::downsample(filtered_in, params);
    Image<glm::dvec3> cpu_vertices = reference::vertex_map(filtered_in, k0);
    Image<glm::dvec3> cpu_normals = reference::normal_map(cpu_vertices, params);
    Image<double> cpu_intensity = reference::intensity(frame.color);
    std::vector<float> intensity_f = to_float(cpu_intensity);
    Image<double> intensity_in = float_image(intensity_f, k0.width, k0.height);
    Image<double> cpu_intensity_down = reference::downsample_intensity(intensity_in);
    Image<glm::dvec2> cpu_gradient = reference::intensity_gradient(intensity_in);

    std::vector<float> gpu_filtered, gpu_down, gpu_intensity, gpu_intensity_down;
    std::vector<glm::vec4> gpu_surface;
    std::vector<glm::uvec4> gpu_gradient;
    auto run = gpu_run::run_once(context, pool, [&](graph::FrameGraph& g) {
        auto raw = gpu_run::upload(g, "conformance.raw_depth", pack_depth(frame.depth_mm));
        auto filtered_input = gpu_run::upload(g, "conformance.filtered", filtered_f);
        auto rgba = gpu_run::upload(g, "conformance.rgba", pack_rgba(frame.color));
        auto intensity_input = gpu_run::upload(g, "conformance.intensity", intensity_f);
        gpu_run::read_into(g, "readback.filter", add_filter(g, raw, k0, params), gpu_filtered);
        gpu_run::read_into(g, "readback.downsample", add_downsample(g, filtered_input, k0, 1, params), gpu_down);
        gpu_run::read_into(g, "readback.surface", add_vertex_normal(g, filtered_input, k0, 0, params), gpu_surface);
        gpu_run::read_into(g, "readback.intensity", add_intensity(g, rgba, k0), gpu_intensity);
        gpu_run::read_into(g, "readback.intensity_down", add_intensity_downsample(g, intensity_input, k0, 1),
                           gpu_intensity_down);
        gpu_run::read_into(g, "readback.gradient", add_gradient(g, intensity_input, k0, 0), gpu_gradient);
    });
    if (!run) {
        failed_run("depth" + suffix, run);
        return checks;
    }

    checks.push_back(compare_scalar("depth.filter" + suffix, gpu_filtered, cpu_filtered, k_depth_tol_m, "m", true));
    checks.push_back(compare_scalar("depth.downsample" + suffix, gpu_down, cpu_down, k_downsample_tol_m, "m", true));
    {
        // Surface records (depth, normal): the depth must be the input's exactly where the CPU has a
        // normal and 0 elsewhere; the vertex ICP rebuilds from it is then the reference vertex map.
        Image<double> cpu_surface_depth(k0.width, k0.height, 0.0);
        std::vector<float> gpu_surface_depth;
        ErrorStats normal_stats;
        size_t normal_mismatch = 0;
        for (size_t i = 0; i < cpu_normals.pixels.size(); ++i) {
            const glm::dvec3& cn = cpu_normals.pixels[i];
            const glm::vec4& record = gpu_surface[i];
            const glm::dvec3 gn(record.y, record.z, record.w);
            bool cpu_valid = cn != glm::dvec3(0.0), gpu_valid = record.x != 0.0f;
            if (cpu_valid) cpu_surface_depth.pixels[i] = cpu_vertices.pixels[i].z;
            gpu_surface_depth.push_back(record.x);
            if (cpu_valid != gpu_valid) {
                ++normal_mismatch;
                normal_stats.add(M_PI);
            } else if (cpu_valid) {
                double c = std::clamp(glm::dot(gn, cn) / glm::length(gn), -1.0, 1.0);
                normal_stats.add(std::acos(c));
            }
        }
        checks.push_back(compare_scalar("depth.surface.depth" + suffix, gpu_surface_depth, cpu_surface_depth,
                                        k_vertex_tol_m, "m", true));
        checks.push_back(normal_stats.check("depth.surface.normal" + suffix, k_normal_tol_rad, "rad",
                                            std::to_string(normal_mismatch) + " validity mismatches"));
    }
    checks.push_back(compare_scalar("depth.intensity" + suffix, gpu_intensity, cpu_intensity, k_intensity_tol, "", false));
    checks.push_back(compare_scalar("depth.intensity_downsample" + suffix, gpu_intensity_down, cpu_intensity_down,
                                    k_intensity_tol, "", false));
    {
        ErrorStats stats;
        // Photometric records of a pixel and its right neighbour (the last column repeats itself),
        // decoded (common/photometric_record.h): gradients against the reference, intensities
        // against the input (quantised to ≤ 7.7e-6).
        for (int y = 0; y < k0.height; ++y)
            for (int x = 0; x < k0.width; ++x) {
                const glm::uvec4& record = gpu_gradient[size_t(y) * size_t(k0.width) + size_t(x)];
                const int right = std::min(x + 1, k0.width - 1);
                const glm::dvec3 left_pixel(shader::photometric_left(record));
                const glm::dvec3 right_pixel(shader::photometric_right(record));
                stats.add(glm::length(glm::dvec2(left_pixel.y, left_pixel.z) - cpu_gradient.at(x, y)));
                stats.add(glm::length(glm::dvec2(right_pixel.y, right_pixel.z) - cpu_gradient.at(right, y)));
                stats.add(left_pixel.x - intensity_in.at(x, y));
                stats.add(right_pixel.x - intensity_in.at(right, y));
            }
        checks.push_back(stats.check("depth.gradient" + suffix, k_intensity_tol, ""));
    }
    return checks;
}

}  // namespace headon::depth
