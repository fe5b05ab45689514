#pragma once
// Extension of a sparse field to the whole image by push–pull (Gortler et al. 1996, "The
// Lumigraph", §3.2.2: the pull/push scattered-data interpolation), what paper §5.2 calls "a
// Laplacian image pyramid": the renderer knows each part's warp field only where the deformed
// proxy covers, and the hair and silhouette next to it must move with it.
//
// The field: `layers` planes of width × height, one vec4 per pixel, layer-major then row-major
// (pixel (x, y) of layer k at k·width·height + y·width + x). xyz = value, w = confidence (0 =
// unknown, 1 = known; read as clamp(w, 0, 1)). A pixel with w = 0 contributes nothing, whatever its
// xyz holds (NaN included).
//
// Semantics (field_extension_reference.h computes exactly this in double, the passes in float):
//
// Levels. Level 0 is the input. Level l+1 is ceil(W_l / 2) × ceil(H_l / 2); the pyramid stops at
// the first level L that is 1 × 1 (L = 0 for a 1 × 1 input). Coarse pixel (X, Y) of level l+1 has
// the children (2X + i, 2Y + j), i, j ∈ {0, 1}, of level l that lie inside level l (one or two at an
// odd right or bottom border).
//
// Pull (l = 0 … L−1, pass `name.pull.l<l+1>`): with s = Σ w_c·v_c and W = Σ w_c over the children
// (summed in the order (0,0), (1,0), (0,1), (1,1)), level l+1 holds
//     v = s / W,  w = min(1, W)        if W > 0,        else v = 0, w = 0.
// So a coarse pixel with one fully known child counts as fully known (Gortler's clamp).
//
// Push (l = L−1 … 0, pass `name.push.l<l>`): the filled level F_l from the pulled level P_l and the
// filled coarser level F_{l+1}:
//     F_l.xyz = w·v + (1 − w)·up(F_{l+1}).xyz      (w·v taken as 0 where w = 0)
//     F_l.w   = up(F_{l+1}).w
// where (v, w) = P_l (P_0 = the input). The coarsest filled level is F_L = (P_L.xyz, 1) if P_L.w > 0,
// else (0, 0, 0, 0): it is read directly by the push of level L−1, so it has no pass of its own (for
// a 1 × 1 field, L = 0, the one push of level 0 reads F_0 := push(P_0, F_L)).
// up() is bilinear interpolation of the coarser level at the finer pixel's centre: fine pixel x
// (centre x + ½) lies at coarse index position u = (x + ½)/2 − ½ = x/2 − ¼, so
//     x0 = floor(u) = (x − 1) >> 1 (arithmetic),  fx = u − x0 = ¾ if x is even, ¼ if odd,
// and up = (1−fy)·((1−fx)·F(x0, y0) + fx·F(x0+1, y0)) + fy·((1−fx)·F(x0, y0+1) + fx·F(x0+1, y0+1)),
// each coarse index clamped to [0, W_{l+1} − 1] (resp. height): the image's edge pixels repeat.
//
// Consequences (tested): a pixel with w = 1 keeps its value exactly; every output value is a convex
// combination of known values (so it lies within their range, and a constant stays that constant);
// the output's w is 1 everywhere in a layer with at least one pixel of w > 0, and a layer without
// one is 0 everywhere. Where every pixel the bilinear chain of levels 0 … k−1 reads for two
// neighbours is unknown (w = 0), their difference is at most 2^-k times the range of the known
// values (each push halves a difference, and F_k stays within the range). So push–pull does not
// extrapolate gradients: away from the known pixels the field flattens towards a local mean.
#include <cstdint>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "engine/graph/frame_graph.h"
#include "engine/util/result.h"

namespace headon::vbr {

struct FieldExtent {
    uint32_t width = 0, height = 0, layers = 1;
    size_t pixels_per_layer() const { return size_t(width) * size_t(height); }
    size_t values() const { return pixels_per_layer() * size_t(layers); }
};

// The sizes of levels 0 … L by the rule above (level 0 = the extent's own).
std::vector<glm::uvec2> field_levels(const FieldExtent& extent);

// Width, height and layers at least 1, a field that fits a buffer, and `values` matching it.
Result<void> check_field(const FieldExtent& extent, size_t values);

// Adds the pull and push passes; returns a new transient buffer of the field's layout. `field` is
// only read. All layers of a level go in one dispatch. Precondition: check_field(extent, ·) holds.
graph::BufferHandle add_field_extension(graph::FrameGraph& graph, graph::BufferHandle field, const FieldExtent& extent,
                                        const std::string& name = "vbr.extend");

}  // namespace headon::vbr
