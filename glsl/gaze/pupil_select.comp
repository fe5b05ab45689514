#version 460
// Pupil search, pass 2: one workgroup per eye finds its best candidate (a strided run per
// invocation held in registers, then a shared-memory tree; ties go to the lower index, as in the
// CPU reference) and refines it by a parabola through its neighbours' scores along x and y.
#include "common/gaze_interface.h"

layout(local_size_x = 256) in;
layout(std430, binding = 0) readonly buffer Regions { PupilEyeRegion eyes[2]; };
layout(std430, binding = 1) readonly buffer Scores { float scores[]; };
layout(std430, binding = 2) writeonly buffer Results { PupilResult results[2]; };

shared float best_score[256];
shared uint best_index[256];

// The parabola's vertex between three samples, in steps (−0.5..0.5); 0 without a valid neighbour.
float vertex_offset(float left, float centre, float right) {
    if (left < -0.5 || right < -0.5) return 0.0;
    const float curvature = left - 2.0 * centre + right;
    return curvature < 0.0 ? clamp(0.5 * (left - right) / curvature, -0.5, 0.5) : 0.0;
}

void main() {
    const uint e = gl_WorkGroupID.x, t = gl_LocalInvocationID.x;
    const PupilEyeRegion eye = eyes[e];
    const uint count = eye.grid_w * eye.grid_h;
    float score = -2.0;
    uint index = 0xFFFFFFFFu;
    for (uint k = t; k < count; k += 256u) {
        const float s = scores[eye.first + k];
        if (s > score) score = s, index = k;  // k grows, so a tie keeps the lower index
    }
    best_score[t] = score, best_index[t] = index;
    barrier();
    for (uint half_size = 128u; half_size > 0u; half_size >>= 1) {
        if (t < half_size) {
            const float s = best_score[t + half_size];
            const uint i = best_index[t + half_size];
            if (s > best_score[t] || (s == best_score[t] && i < best_index[t])) best_score[t] = s, best_index[t] = i;
        }
        barrier();
    }
    if (t != 0u) return;
    const float s0 = best_score[0];
    const uint k = best_index[0];
    if (!(s0 > 0.0) || k == 0xFFFFFFFFu) {
        results[e].pupil = vec4(0.0);
        return;
    }
    const uint gx = k % eye.grid_w, gy = k / eye.grid_w;
    const uint base = eye.first;
    const float ox = (gx > 0u && gx + 1u < eye.grid_w)
        ? vertex_offset(scores[base + k - 1u], s0, scores[base + k + 1u]) : 0.0;
    const float oy = (gy > 0u && gy + 1u < eye.grid_h)
        ? vertex_offset(scores[base + k - eye.grid_w], s0, scores[base + k + eye.grid_w]) : 0.0;
    const vec2 p = eye.grid.xy + eye.grid.z * vec2(float(gx) + ox, float(gy) + oy);
    results[e].pupil = vec4(p, s0, 1.0);
}
