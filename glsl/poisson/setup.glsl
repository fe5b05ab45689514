// The system of one Poisson solve on the level-0 window, and the starting iterate (shared by
// setup_cold.comp and setup_warm.comp, which define WARM_START or not). Specification:
// compute/poisson/poisson_passes.h; CPU reference: poisson::reference::build_system.
//
// Pixel p of the window is unknown when its mask is > 0 and every neighbour it has in the frame
// lies in the window (so the window's own ring is fixed unless it is the frame's edge). For an
// unknown p with n in-frame neighbours q:
//     n·u_p − Σ_q u_q = Σ_q v_pq,   v_pq = the guidance of the pair (p, q),
// every fixed u_q being the destination. Gradients are taken in whole 8-bit levels (integers), so the
// mixed choice |Δdestination| > |Δsource| is exact and the same as the double reference's.
#include "common/poisson_interface.h"

layout(local_size_x = 8, local_size_y = 8, local_size_z = 1) in;
layout(std430, binding = 0) readonly buffer Destination { uint destination[]; };
layout(std430, binding = 1) readonly buffer Source { uint source[]; };
layout(std430, binding = 2) readonly buffer Mask { float mask[]; };
layout(std430, binding = 3) writeonly buffer System { vec4 system_out[]; };  // xyz: Σ v, w: n (0 = fixed)
layout(std430, binding = 4) writeonly buffer Start { vec4 start[]; };       // u: source (+ warm offset) or destination
layout(std430, binding = 5) writeonly buffer Couplings { vec4 couplings[]; }; // 1 per existing neighbour
#ifdef WARM_START
layout(std430, binding = 6) readonly buffer Warm { vec4 warm[]; };          // xyz: offset, w: serial
#endif
layout(push_constant) uniform PushBlock { PoissonFramePush pc; };

ivec3 levels(uint word) { return ivec3(word & 0xFFu, (word >> 8) & 0xFFu, (word >> 16) & 0xFFu); }

// The guidance of the pair (p, q) for one neighbour, 0 when the neighbour does not exist; `copied_p`:
// p's mask is ≥ 1 (by-mask guidance copies the source's gradient where q's is too).
ivec3 guidance(ivec3 dp, ivec3 sp, uint q, bool exists, bool copied_p) {
    const ivec3 dd = dp - levels(destination[q]);
    const ivec3 ds = sp - levels(source[q]);
    const ivec3 mixed = mix(ds, dd, greaterThan(abs(dd), abs(ds)));
    const bool copy = pc.guidance == HEADON_POISSON_GUIDANCE_SOURCE ||
                      (pc.guidance == HEADON_POISSON_GUIDANCE_BY_MASK && copied_p && mask[q] >= 1.0);
    return exists ? (copy ? ds : mixed) : ivec3(0);
}

void main() {
    const uvec2 w = gl_GlobalInvocationID.xy;
    if (w.x >= pc.window_width || w.y >= pc.window_height) return;
    const uint fx = pc.window_x + w.x, fy = pc.window_y + w.y;
    const uint p = fy * pc.frame_width + fx;
    const bool has_left = fx > 0u, has_right = fx + 1u < pc.frame_width;
    const bool has_up = fy > 0u, has_down = fy + 1u < pc.frame_height;
    // Neighbours read in bounds (clamped), counted only where they exist.
    const uint left = has_left ? p - 1u : p, right = has_right ? p + 1u : p;
    const uint up = has_up ? p - pc.frame_width : p, down = has_down ? p + pc.frame_width : p;
    const bool window_holds_neighbours = (!has_left || w.x > 0u) && (!has_right || w.x + 1u < pc.window_width) &&
                                         (!has_up || w.y > 0u) && (!has_down || w.y + 1u < pc.window_height);
    const float mp = mask[p];
    const bool unknown = mp > 0.0 && window_holds_neighbours;
    const ivec3 dp = levels(destination[p]), sp = levels(source[p]);
    const bool copied = mp >= 1.0;
    const ivec3 b = guidance(dp, sp, left, has_left, copied) + guidance(dp, sp, right, has_right, copied) +
                    guidance(dp, sp, up, has_up, copied) + guidance(dp, sp, down, has_down, copied);
    const float n = float(uint(has_left) + uint(has_right) + uint(has_up) + uint(has_down));
    const uint i = w.y * pc.window_width + w.x;
    system_out[i] = unknown ? vec4(vec3(b), n) : vec4(0.0);
    couplings[i] = unknown ? vec4(float(has_left), float(has_right), float(has_up), float(has_down)) : vec4(0.0);
#ifdef WARM_START
    // The previous frame's correction (its solution minus its source) where that frame solved this
    // pixel: the correction is smooth and moves little, while the content under it may change.
    const vec4 previous = warm[p];
    const vec3 offset = previous.w == pc.warm_serial ? previous.xyz : vec3(0.0);
#else
    const vec3 offset = vec3(0.0);
#endif
    start[i] = unknown ? vec4(vec3(sp) + offset, 0.0) : vec4(vec3(dp), 0.0);
}
