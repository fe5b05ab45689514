#pragma once
// The rig's eye texture carried into the output frame (paper §6.2: "we select the corresponding eye
// texture from the calibration sequence and insert the eye texture"), before the Poisson blend
// inserts it (eye_insertion.h). Each class texture is a crop of a plane rectangle fixed to the head
// in the proxy frame (compute/eyes/eye_crop.h). In the output, that plane has moved with the head
// (colour_from_head), so an output pixel's ray meets it at one crop place: the homography of the
// plane maps every output pixel to it exactly (a plane seen by a pinhole camera), so no per-pixel
// ray–plane intersection is needed.
//
// The region (the Poisson mask) is the two eyes' lid polygons (iBUG 36–41, 42–47, the target's
// face model at the rendered pose projected into the output), each enlarged about its centre:
//   core (mask 1, source gradients: copied) = enlarged by `core_enlarge`: the iris, sclera and lids come
//     from the texture alone; mixed gradients there would keep the target's own iris edges, which
//     are stronger than a looked-away texture's sclera, and show two irises;
//   band (mask 0.5, mixed gradients) = out to `band_enlarge`: the region's edge falls on the lids
//     and the skin around them, where mixed gradients keep whichever edges are stronger, so a
//     small misplacement of the crop against the rendered lids leaves no seam.
// The core is generous (1.5×) because the polygons come from the face fit and the texture from the
// eye calibration's plane, which disagree by ~2.5 px on the studio's rigs (docs/accuracy.md, "Eye
// insertion"): with a core of 1.15× and a band to 1.6×, the rendered target's open eye, lying
// partly in the band, kept its strong sclera edges there through the closed-eyes texture (a grey
// patch where the lids should be); at 1.5× / 2.0× it is gone.
// A closed or nearly closed lid polygon (the model's eyes shut, or a blink) would make no region;
// the closed-eyes texture must still go in, so each polygon's upper and lower lid points are first
// pushed apart to at least `min_open` of the eye's width (a normal open eye is ~0.3–0.35).
// Pixels whose ray misses the crop rectangle are outside the region whatever the polygons say.
//
//   reenact.eye_warp   one invocation per pixel of the Poisson window (region box + border): the
//                      blended texture as RGBA8 words (alpha 255 inside the crop) and the mask
#include <array>
#include <optional>
#include <vector>

#include <glm/glm.hpp>

#include "compute/eyes/eye_crop.h"
#include "compute/landmarks/face_landmarks.h"
#include "compute/poisson/poisson_window.h"
#include "engine/graph/frame_graph.h"
#include "engine/util/camera.h"
#include "reenact/eye_warp_interface.h"

namespace headon::reenact {

struct EyeWarpParams {
    double core_enlarge = 1.5;  // the copied core about each lid polygon's centre
    double band_enlarge = 2.0;  // the mixed band's outer edge: the lids and some skin
    double min_open = 0.3;       // each polygon opened to at least this × the eye's width
};

// What one frame's warp needs, in double (the CPU reference reads this; the pass gets it in float).
struct EyeWarpSetup {
    glm::dmat3 crop_from_pixel{1.0};             // column-major glm: crop_h = M · (u, v, 1)
    std::array<glm::dvec2, 12> eyes{};           // opened lid polygons, output pixels
    glm::dvec2 centre[2]{};                      // each polygon's centre
    double core_enlarge = 1, band_enlarge = 1;
    uint32_t width = 0, height = 0;              // the output frame
    uint32_t crop_width = 0, crop_height = 0;
    poisson::PoissonWindow window;               // the band's bounding box + `border`, in the frame
    uint32_t class_current = 0, class_previous = 0;
    double weight_current = 1;
    shader::EyeWarpGeometry geometry() const;    // the same in float for the pass
};

// The homography from output pixels to the crop of `crop` (proxy frame) moved by colour_from_head
// into a camera of intrinsics `k`; nullopt when the plane passes through the camera's centre.
std::optional<glm::dmat3> crop_from_pixel(const eyes::EyeCropGeometry& crop, const Intrinsics& k,
                                          const glm::dmat4& colour_from_head);

// The frame's setup, or nullopt when there is nothing to warp: the plane degenerate, the band
// outside the frame. `border` is the Poisson window's fixed border (PoissonParams::border).
std::optional<EyeWarpSetup> eye_warp_setup(const eyes::EyeCropGeometry& crop, const Intrinsics& k,
                                           const glm::dmat4& colour_from_head, const landmarks::LandmarkPoints& target,
                                           uint32_t border, const EyeWarpParams& params = {});

struct EyeWarpImages {
    graph::BufferHandle words;  // frame-sized RGBA8 words; written in the window only
    graph::BufferHandle mask;   // frame-sized float; written in the window only
};

// `textures`: every class texture, RGBA8 words, class c at c · crop_width · crop_height.
EyeWarpImages add_eye_warp(graph::FrameGraph& graph, graph::BufferHandle textures, const EyeWarpSetup& setup);

namespace reference {
// The same in double precision over the window (words 0 and mask 0 elsewhere). A pixel whose ray
// lands exactly on the crop's or a polygon's edge may fall to either side in float: the
// conformance check compares the pixels both call inside and counts the others.
void eye_warp(const std::vector<uint32_t>& textures, const EyeWarpSetup& setup, std::vector<uint32_t>& words,
              std::vector<float>& mask);
}  // namespace reference

}  // namespace headon::reenact
