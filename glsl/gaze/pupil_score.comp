#version 460
// Pupil search, pass 1: the dark-disc score of every candidate pupil centre of both eyes.
//
// Why a disc and not Timm & Barth's gradient vote: at 640×480 and 0.8 m an iris is 8–10 px across,
// so it has a few dozen edge gradients, most of them on the lid line or the painted lashes; the
// matched filter below averages over all ~50 iris pixels instead, so sensor noise averages out.
// The disc and its surrounding ring only count pixels inside the lid polygon: where a lid covers
// part of the iris, the covered part drops out of both means instead of pulling the centre toward
// the opening, and the visible iris arcs still fix the centre. Disc and ring weights fall off over
// one pixel, so the score is continuous in the candidate position (pass 2 refines it sub-pixel).
// Score: mean luma of the ring − mean luma of the disc (0..1, higher is a darker disc), −1 where
// the candidate lies outside the lid polygon or too little of the disc is visible.
#include "common/gaze_interface.h"
#include "gaze/pupil_common.glsl"

layout(local_size_x = 64) in;
layout(std430, binding = 0) readonly buffer Colour { uint rgba[]; };
layout(std430, binding = 1) readonly buffer Regions { PupilEyeRegion eyes[2]; };
layout(std430, binding = 2) writeonly buffer Scores { float scores[]; };
layout(push_constant) uniform PushBlock { PupilScorePush pc; };

void main() {
    const uint k = gl_GlobalInvocationID.x;
    if (k >= pc.candidates) return;
    const uint e = k >= eyes[1].first ? 1u : 0u;
    const PupilEyeRegion eye = eyes[e];
    const uint local = k - eye.first;
    const vec2 c = eye.grid.xy + eye.grid.z * vec2(float(local % eye.grid_w), float(local / eye.grid_w));
    const vec2 lid[6] = vec2[6](eye.lid01.xy, eye.lid01.zw, eye.lid23.xy, eye.lid23.zw, eye.lid45.xy, eye.lid45.zw);
    if (!inside_lids(lid, c)) {
        scores[k] = -1.0;
        return;
    }
    const float radius = eye.disc.x, outer = eye.disc.y;
    const int i0 = max(int(floor(c.x - outer - 0.5)), 0), i1 = min(int(ceil(c.x + outer + 0.5)), int(pc.width) - 1);
    const int j0 = max(int(floor(c.y - outer - 0.5)), 0), j1 = min(int(ceil(c.y + outer + 0.5)), int(pc.height) - 1);
    float disc_w = 0.0, disc_sum = 0.0, ring_w = 0.0, ring_sum = 0.0;
    for (int j = j0; j <= j1; ++j) {
        for (int i = i0; i <= i1; ++i) {
            const vec2 p = vec2(float(i) + 0.5, float(j) + 0.5);
            if (!inside_lids(lid, p)) continue;
            const float d = length(p - c);
            const float w_in = clamp(radius + 0.5 - d, 0.0, 1.0);
            const float w_ring = clamp(d - radius + 0.5, 0.0, 1.0) * clamp(outer + 0.5 - d, 0.0, 1.0);
            if (w_in + w_ring == 0.0) continue;
            const float y = luma_of(rgba[uint(j) * pc.width + uint(i)]);
            disc_w += w_in, disc_sum += w_in * y;
            ring_w += w_ring, ring_sum += w_ring * y;
        }
    }
    scores[k] = (disc_w < eye.disc.z || ring_w < eye.disc.w) ? -1.0 : ring_sum / ring_w - disc_sum / disc_w;
}
