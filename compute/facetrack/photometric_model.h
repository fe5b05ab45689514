#pragma once
// The CPU half of the RGB-only mode's dense photometric term (issue 11 item 1, paper §6.1): the
// frame's colour and gradients as the GPU kernel reads them, the per-vertex albedo and the frame's
// 2nd-order spherical-harmonics lighting (9 RGB coefficients, 27 numbers, compute/raster/sh_lighting.h).
//
// The ICT model has no albedo basis, so the albedo is estimated per photometric vertex over the
// first `albedo_frames` tracked frames: at each, after the solve, the lighting is fitted to the
// visible vertices' colours (linear least squares per channel, the current albedo estimate — 1
// before the first — times the SH basis at the posed normal), and the colour divided by that
// shading is averaged into the vertex's albedo; then it is fixed. Each later frame fits its lighting
// at its starting geometry (the previous frame's result) with the fixed albedo, and the model colour
// albedo × shading of every vertex is what the GPU kernel compares with the frame — shading, lighting
// and visibility are held over the frame's iterations (the lighting is solved in closed form on the
// CPU once a frame, not in the GPU normal equations: the tracker's 72-column rows have no room for
// 27 more unknowns). Visibility: the posed normal faces the camera (cos ≥ min_facing_cos) and the
// vertex projects inside the frame; self-occlusion (the nose on a turned head) is not tested.
#include <cstdint>
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "compute/face/face_model.h"
#include "compute/raster/sh_lighting.h"
#include "engine/util/camera.h"
#include "engine/util/image.h"

namespace headon::facetrack {

// Three vec4 per pixel: colour in [0, 1] (Gaussian-smoothed, σ = 1 px), ∂/∂x, ∂/∂y (per pixel).
struct PhotometricFrame {
    int width = 0, height = 0;
    std::vector<glm::vec4> records;
};
PhotometricFrame photometric_frame(const Image<glm::u8vec3>& colour);

struct PhotometricSample {
    bool inside = false;
    glm::dvec3 colour{0.0}, gx{0.0}, gy{0.0};
};
// Bilinear, texel centres at +0.5, as the kernel samples.
PhotometricSample sample_photometric(const PhotometricFrame& frame, glm::dvec2 pixel);

class PhotometricModel {
public:
    PhotometricModel(std::vector<uint32_t> vertices, int albedo_frames, double min_facing_cos);

    // The photometric vertices posed at `coefficients` (HEADON_FACE_MAX_TARGETS floats) and `pose`,
    // with their samples of the frame and whether they are visible.
    struct View {
        std::vector<glm::dvec3> positions, normals;  // camera space
        std::vector<PhotometricSample> samples;
        std::vector<bool> visible;
    };
    View view(const face::FaceModel& model, std::span<const float> coefficients, const glm::dmat4& pose,
              const PhotometricFrame& frame, const Intrinsics& camera) const;

    raster::ShCoefficients fit_lighting(const View& view) const;
    void add_albedo_frame(const View& view, const raster::ShCoefficients& lighting);

    // Per vertex: (albedo × shading, visibility 1) where visible with an albedo, else 0.
    std::vector<glm::vec4> appearance(const View& view, const raster::ShCoefficients& lighting) const;

    const std::vector<uint32_t>& vertices() const { return m_vertices; }
    int albedo_frames_done() const { return m_frames; }
    bool has_albedo() const { return m_frames > 0; }
    bool albedo_fixed() const { return m_frames >= m_albedo_frames; }

private:
    glm::dvec3 albedo(size_t i) const { return m_count[i] ? m_albedo_sum[i] / double(m_count[i]) : glm::dvec3(1.0); }

    std::vector<uint32_t> m_vertices;
    int m_albedo_frames;
    double m_min_facing_cos;
    int m_frames = 0;
    std::vector<glm::dvec3> m_albedo_sum;
    std::vector<uint32_t> m_count;
};

}  // namespace headon::facetrack
