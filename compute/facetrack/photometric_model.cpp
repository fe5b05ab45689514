#include "compute/facetrack/photometric_model.h"

#include <algorithm>
#include <cmath>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "compute/face/blendshape_reference.h"

namespace headon::facetrack {

PhotometricFrame photometric_frame(const Image<glm::u8vec3>& colour) {
    PhotometricFrame f;
    f.width = colour.width;
    f.height = colour.height;
    cv::Mat in(colour.height, colour.width, CV_8UC3, const_cast<glm::u8vec3*>(colour.pixels.data()));
    cv::Mat smooth, gx, gy;
    in.convertTo(smooth, CV_32FC3, 1.0 / 255.0);
    // Smoothed so that the linearisation reaches beyond a pixel (and the JPEG/sensor noise averages out).
    cv::GaussianBlur(smooth, smooth, cv::Size(0, 0), 1.0);
    cv::Sobel(smooth, gx, CV_32F, 1, 0, 3, 1.0 / 8.0, 0, cv::BORDER_REPLICATE);
    cv::Sobel(smooth, gy, CV_32F, 0, 1, 3, 1.0 / 8.0, 0, cv::BORDER_REPLICATE);
    f.records.resize(size_t(f.width) * size_t(f.height) * 3);
    for (int y = 0; y < f.height; ++y) {
        const auto* s = smooth.ptr<cv::Vec3f>(y);
        const auto* x_ = gx.ptr<cv::Vec3f>(y);
        const auto* y_ = gy.ptr<cv::Vec3f>(y);
        for (int x = 0; x < f.width; ++x) {
            const size_t i = (size_t(y) * size_t(f.width) + size_t(x)) * 3;
            f.records[i] = glm::vec4(s[x][0], s[x][1], s[x][2], 0.0f);
            f.records[i + 1] = glm::vec4(x_[x][0], x_[x][1], x_[x][2], 0.0f);
            f.records[i + 2] = glm::vec4(y_[x][0], y_[x][1], y_[x][2], 0.0f);
        }
    }
    return f;
}

PhotometricSample sample_photometric(const PhotometricFrame& frame, glm::dvec2 pixel) {
    PhotometricSample s;
    const glm::dvec2 xy = pixel - 0.5;
    const glm::dvec2 corner = glm::floor(xy);
    if (!(corner.x >= 0 && corner.y >= 0 && corner.x + 1 < frame.width && corner.y + 1 < frame.height)) return s;
    const glm::dvec2 t = xy - corner;
    const size_t i00 = (size_t(corner.y) * size_t(frame.width) + size_t(corner.x)) * 3, i01 = i00 + 3 * size_t(frame.width);
    const double w[4] = {(1 - t.x) * (1 - t.y), t.x * (1 - t.y), (1 - t.x) * t.y, t.x * t.y};
    const size_t at[4] = {i00, i00 + 3, i01, i01 + 3};
    for (int k = 0; k < 4; ++k) {
        s.colour += w[k] * glm::dvec3(frame.records[at[k]]);
        s.gx += w[k] * glm::dvec3(frame.records[at[k] + 1]);
        s.gy += w[k] * glm::dvec3(frame.records[at[k] + 2]);
    }
    s.inside = true;
    return s;
}

PhotometricModel::PhotometricModel(std::vector<uint32_t> vertices, int albedo_frames, double min_facing_cos)
    : m_vertices(std::move(vertices)), m_albedo_frames(albedo_frames), m_min_facing_cos(min_facing_cos),
      m_albedo_sum(m_vertices.size(), glm::dvec3(0.0)), m_count(m_vertices.size(), 0) {}

PhotometricModel::View PhotometricModel::view(const face::FaceModel& model, std::span<const float> coefficients,
                                              const glm::dmat4& pose, const PhotometricFrame& frame,
                                              const Intrinsics& camera) const {
    std::vector<double> c(coefficients.begin(), coefficients.begin() + std::min<size_t>(coefficients.size(), model.target_count()));
    c.resize(model.target_count(), 0.0);
    const std::vector<glm::dvec3> positions = face::reference::evaluate(model, c);
    const std::vector<glm::dvec3> normals = face::reference::vertex_normals(model, positions);
    View v;
    for (uint32_t vertex : m_vertices) {
        const glm::dvec3 p(pose * glm::dvec4(positions[vertex], 1.0));
        const glm::dvec3 n = glm::normalize(glm::dmat3(pose) * normals[vertex]);
        v.positions.push_back(p);
        v.normals.push_back(n);
        PhotometricSample s;
        if (p.z > 0.05) s = sample_photometric(frame, {camera.fx * p.x / p.z + camera.cx, camera.fy * p.y / p.z + camera.cy});
        v.samples.push_back(s);
        v.visible.push_back(s.inside && -glm::dot(n, glm::normalize(p)) >= m_min_facing_cos);
    }
    return v;
}

raster::ShCoefficients PhotometricModel::fit_lighting(const View& view) const {
    // Per channel: min Σ (a_c Σ_b l_b Y_b(n) − I_c)², a small ridge keeping unseen bands near 0.
    raster::ShCoefficients sh{};
    for (int c = 0; c < 3; ++c) {
        cv::Matx<double, 9, 9> ata = cv::Matx<double, 9, 9>::eye() * 1e-3;
        cv::Matx<double, 9, 1> atb = cv::Matx<double, 9, 1>::zeros();
        for (size_t i = 0; i < m_vertices.size(); ++i) {
            if (!view.visible[i]) continue;
            const std::array<double, 9> y = raster::sh_basis(view.normals[i]);
            const double a = albedo(i)[c];
            for (int j = 0; j < 9; ++j) {
                atb(j) += a * y[size_t(j)] * view.samples[i].colour[c];
                for (int k = 0; k < 9; ++k) ata(j, k) += a * a * y[size_t(j)] * y[size_t(k)];
            }
        }
        cv::Matx<double, 9, 1> l;
        cv::solve(ata, atb, l, cv::DECOMP_CHOLESKY);
        for (int b = 0; b < 9; ++b) sh[size_t(b)][c] = l(b);
    }
    return sh;
}

namespace {
glm::dvec3 shading(const raster::ShCoefficients& sh, const glm::dvec3& n) {
    const std::array<double, 9> y = raster::sh_basis(n);
    glm::dvec3 s(0.0);
    for (size_t b = 0; b < 9; ++b) s += y[b] * sh[b];
    return s;
}
}  // namespace

void PhotometricModel::add_albedo_frame(const View& view, const raster::ShCoefficients& lighting) {
    if (albedo_fixed()) return;
    for (size_t i = 0; i < m_vertices.size(); ++i) {
        if (!view.visible[i]) continue;
        // Shading floored at 0.05: a vertex the fit leaves nearly unlit would get a runaway albedo.
        const glm::dvec3 s = glm::max(shading(lighting, view.normals[i]), glm::dvec3(0.05));
        m_albedo_sum[i] += view.samples[i].colour / s;
        ++m_count[i];
    }
    ++m_frames;
}

std::vector<glm::vec4> PhotometricModel::appearance(const View& view, const raster::ShCoefficients& lighting) const {
    std::vector<glm::vec4> out(m_vertices.size(), glm::vec4(0.0f));
    for (size_t i = 0; i < m_vertices.size(); ++i)
        if (view.visible[i] && m_count[i])
            out[i] = glm::vec4(glm::vec3(albedo(i) * shading(lighting, view.normals[i])), 1.0f);
    return out;
}

}  // namespace headon::facetrack
