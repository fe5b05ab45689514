#include "compute/body/torso_proxy.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>
#include <opencv2/imgproc.hpp>

namespace headon::body {

Result<NeckLine> neck_line_from_landmarks(const landmarks::LandmarkPoints& points) {
    const glm::dvec2 chin = points[8], bridge = points[27];
    if (!std::isfinite(chin.x) || !std::isfinite(chin.y) || !std::isfinite(bridge.x) || !std::isfinite(bridge.y))
        return make_error("neck line: the chin or nose-bridge landmark is not finite");
    const double scale = glm::distance(chin, bridge);
    if (!(scale > 1.0)) return make_error("neck line: the nose bridge lies on the chin (a degenerate face)");
    return NeckLine{chin, scale};
}

int neck_cut_row(const NeckLine& neck, const TorsoProxyParams& params, int height) {
    const double row = std::ceil(neck.chin_px.y + params.neck_gap * neck.scale_px);
    return int(std::clamp(row, 0.0, double(height)));
}

bool below_neck(int x, int y, const NeckLine& neck, const TorsoProxyParams& params) {
    const double below_chin = y + 0.5 - neck.chin_px.y, beside = std::abs(x + 0.5 - neck.chin_px.x);
    if (below_chin >= params.neck_gap * neck.scale_px) return true;
    return beside >= params.neck_half_width * neck.scale_px && below_chin >= params.shoulder_gap * neck.scale_px;
}

Result<Image<float>> average_depth(const std::vector<Image<uint16_t>>& depth_mm, const TorsoProxyParams& params,
                                   float depth_scale) {
    if (depth_mm.empty()) return make_error("torso proxy: no depth frames to average");
    const int w = depth_mm[0].width, h = depth_mm[0].height;
    for (const auto& d : depth_mm)
        if (d.width != w || d.height != h) return make_error("torso proxy: the averaged depth frames differ in size");
    const size_t needed = size_t(std::max(1.0, std::ceil(params.min_valid_fraction * double(depth_mm.size()))));
    Image<float> out(w, h, 0.f);
    std::vector<uint16_t> samples;
    for (size_t i = 0; i < out.pixels.size(); ++i) {
        samples.clear();
        for (const auto& d : depth_mm)
            if (d.pixels[i] != 0) samples.push_back(d.pixels[i]);
        if (samples.size() < needed) continue;
        std::nth_element(samples.begin(), samples.begin() + std::ptrdiff_t(samples.size() / 2), samples.end());
        const double median = samples[samples.size() / 2] * double(depth_scale);
        double sum = 0;
        size_t kept = 0;
        for (uint16_t s : samples) {
            const double z = s * double(depth_scale);
            if (std::abs(z - median) <= params.consistency_m) sum += z, ++kept;
        }
        if (kept >= needed) out.pixels[i] = float(sum / double(kept));
    }
    return out;
}

Result<TorsoRegion> torso_region(const Image<float>& depth_m, const std::vector<NeckLine>& necks, const TorsoProxyParams& params) {
    const int w = depth_m.width, h = depth_m.height;
    if (necks.empty()) return make_error("torso proxy: no neck line");
    // The chin's depth is taken at the lowest neck line's chin.
    NeckLine neck = necks[0];
    for (const NeckLine& n : necks)
        if (neck_cut_row(n, params, h) > neck_cut_row(neck, params, h)) neck = n;
    // The face's depth: the median valid depth within a fifth of the face's scale around a point a
    // third of it above the chin (lips and chin: landmark 8 itself lies on the face's outline, where
    // half of any window is neck or room).
    std::vector<float> around;
    const int r = std::max(2, int(0.2 * neck.scale_px));
    const int cx = int(std::floor(neck.chin_px.x)), cy = int(std::floor(neck.chin_px.y - neck.scale_px / 3.0));
    for (int y = cy - r; y <= cy + r; ++y)
        for (int x = cx - r; x <= cx + r; ++x)
            if (depth_m.contains(x, y) && depth_m.at(x, y) > 0) around.push_back(depth_m.at(x, y));
    if (around.empty())
        return make_error("torso proxy: no depth on the face above the chin at pixel (" + std::to_string(cx) + ", " + std::to_string(cy) +
                          "): is the face in front of the depth camera?");
    std::nth_element(around.begin(), around.begin() + std::ptrdiff_t(around.size() / 2), around.end());
    TorsoRegion region;
    region.chin_depth_m = around[around.size() / 2];
    region.cut_row = neck_cut_row(neck, params, h);
    const float near = region.chin_depth_m - params.gate_front_m, far = region.chin_depth_m + params.gate_back_m;
    auto inside = [&](int x, int y) {
        const float z = depth_m.at(x, y);
        if (!(z > 0 && z >= near && z <= far)) return false;
        for (const NeckLine& n : necks)
            if (!below_neck(x, y, n, params)) return false;
        return true;
    };
    // Foreground pixels whose neighbours (right, below) are all foreground at a continuous depth are
    // joined; a pixel next to a depth step is left out, which splits the components there.
    cv::Mat fg(h, w, CV_8U, cv::Scalar(0));
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            if (!inside(x, y)) continue;
            bool smooth = true;
            const float z = depth_m.at(x, y);
            for (auto [dx, dy] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
                const int nx = x + dx, ny = y + dy;
                if (depth_m.contains(nx, ny) && inside(nx, ny) && std::abs(depth_m.at(nx, ny) - z) > params.max_step_m) smooth = false;
            }
            if (smooth) fg.at<uint8_t>(y, x) = 1;
        }
    cv::Mat labels, stats, centroids;
    const int n = cv::connectedComponentsWithStats(fg, labels, stats, centroids, 4, CV_32S);
    int best = 0, best_area = 0;
    for (int l = 1; l < n; ++l)
        if (stats.at<int>(l, cv::CC_STAT_AREA) > best_area) best = l, best_area = stats.at<int>(l, cv::CC_STAT_AREA);
    if (best_area < params.min_pixels)
        return make_error("torso proxy: no body below the neck (row " + std::to_string(region.cut_row) + "): the largest region is " +
                          std::to_string(best_area) + " pixels, " + std::to_string(params.min_pixels) + " are needed");
    region.mask = Image<uint8_t>(w, h, 0);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            if (labels.at<int>(y, x) == best) region.mask.at(x, y) = 255;
    region.pixels = best_area;
    return region;
}

Result<io::TriangleMesh> mesh_depth_region(const Image<float>& depth_m, const Image<uint8_t>& mask, const Intrinsics& k,
                                           const TorsoProxyParams& params) {
    const int s = std::max(1, params.grid_step);
    const int gw = (depth_m.width + s - 1) / s, gh = (depth_m.height + s - 1) / s;
    std::vector<int> index(size_t(gw) * size_t(gh), -1);
    io::TriangleMesh mesh;
    for (int gy = 0; gy < gh; ++gy)
        for (int gx = 0; gx < gw; ++gx) {
            const int x = gx * s, y = gy * s;
            const float z = depth_m.at(x, y);
            if (!mask.at(x, y) || z <= 0) continue;
            index[size_t(gy) * size_t(gw) + size_t(gx)] = int(mesh.positions.size());
            mesh.positions.push_back({float((x + 0.5 - k.cx) / k.fx * z), float((y + 0.5 - k.cy) / k.fy * z), z});
        }
    const float max_step = params.max_step_m * float(s);
    auto at = [&](int gx, int gy) { return index[size_t(gy) * size_t(gw) + size_t(gx)]; };
    auto add = [&](int a, int b, int c) {
        if (a < 0 || b < 0 || c < 0) return;
        const float za = mesh.positions[size_t(a)].z, zb = mesh.positions[size_t(b)].z, zc = mesh.positions[size_t(c)].z;
        if (std::max({za, zb, zc}) - std::min({za, zb, zc}) > max_step) return;
        mesh.triangles.push_back({uint32_t(a), uint32_t(b), uint32_t(c)});
    };
    for (int gy = 0; gy + 1 < gh; ++gy)
        for (int gx = 0; gx + 1 < gw; ++gx) {
            add(at(gx, gy), at(gx, gy + 1), at(gx + 1, gy));
            add(at(gx + 1, gy), at(gx, gy + 1), at(gx + 1, gy + 1));
        }
    if (mesh.triangles.empty()) return make_error("torso proxy: the torso region has no triangle");
    // Area-weighted vertex normals, turned toward the camera (the depth map sees the front side).
    mesh.normals.assign(mesh.positions.size(), glm::vec3(0));
    for (const glm::uvec3& t : mesh.triangles) {
        const glm::vec3 n = glm::cross(mesh.positions[t.y] - mesh.positions[t.x], mesh.positions[t.z] - mesh.positions[t.x]);
        for (uint32_t v : {t.x, t.y, t.z}) mesh.normals[v] += n;
    }
    for (size_t i = 0; i < mesh.normals.size(); ++i) {
        glm::vec3 n = mesh.normals[i];
        const float len = glm::length(n);
        n = len > 0 ? n / len : glm::vec3(0, 0, -1);
        if (glm::dot(n, mesh.positions[i]) > 0) n = -n;
        mesh.normals[i] = n;
    }
    return mesh;
}

Result<TorsoProxy> build_torso_proxy(const std::vector<Image<uint16_t>>& depth_mm, const std::vector<NeckLine>& necks,
                                     const Intrinsics& k, const TorsoProxyParams& params,
                                     const std::vector<Image<glm::u8vec3>>* colors) {
    if (colors) {
        if (colors->size() != depth_mm.size()) return make_error("torso proxy: one colour image per depth frame is needed");
        for (const auto& c : *colors)
            if (c.width != k.width || c.height != k.height) return make_error("torso proxy: a colour image of another size than depth");
    }
    if (necks.size() != depth_mm.size()) return make_error("torso proxy: one neck line per depth frame is needed");
    if (!depth_mm.empty() && (depth_mm[0].width != k.width || depth_mm[0].height != k.height))
        return make_error("torso proxy: the depth frames are " + std::to_string(depth_mm[0].width) + "×" +
                          std::to_string(depth_mm[0].height) + ", the camera " + std::to_string(k.width) + "×" + std::to_string(k.height));
    auto average = average_depth(depth_mm, params);
    if (!average) return average.error();
    auto region = torso_region(*average, necks, params);
    if (!region) return region.error();
    auto mesh = mesh_depth_region(*average, region->mask, k, params);
    if (!mesh) return mesh.error();
    TorsoProxy proxy{std::move(*mesh), std::move(*region), std::move(*average), {}, {}};
    if (colors && !colors->empty()) {
        proxy.albedo = Image<glm::u8vec4>(k.width, k.height);
        for (size_t i = 0; i < proxy.albedo.pixels.size(); ++i) {
            glm::dvec3 sum(0);
            for (const auto& c : *colors) sum += glm::dvec3(c.pixels[i]);
            proxy.albedo.pixels[i] = glm::u8vec4(glm::u8vec3(glm::round(sum / double(colors->size()))), 255);
        }
        for (const glm::vec3& p : proxy.mesh.positions)
            proxy.uvs.push_back({float((p.x / p.z * k.fx + k.cx) / k.width), float((p.y / p.z * k.fy + k.cy) / k.height)});
    }
    return proxy;
}

}  // namespace headon::body
