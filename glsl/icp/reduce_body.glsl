// Per-pixel Jacobian rows of projective RGB-D alignment, reduced into partial normal equations,
// one row per subgroup. Included by reduce_point_to_plane.comp (HYBRID 0) and reduce_hybrid.comp
// (HYBRID 1). CPU reference: compute/icp/icp_reference.cpp (accumulate).
//
// Fast on lavapipe (docs/performance.md); times are the 4 finest-level iterations at 640×480, same-run
// comparisons on the 2-core CI machine:
// - each invocation accumulates a run of pixels in named vec4 registers: no local arrays, no
//   shared memory, no barriers; solve.comp sums the rows;
// - few gathered loads, as a load costs per lane: one vec4 per pixel and side (depth + normal, the
//   vertex rebuilt from the depth) instead of two, and two photometric records per bilinear sample
//   (common/photometric_record.h) instead of eight loads: hybrid 15.6 → 12.7 ms. (A normal in
//   2×16 octahedral bits, for 2-word surface records, was slower: 8.1 → 9.3 ms, decoding costs
//   more than the two components it saves);
// - no branch in the pixel loop: lavapipe executes both sides of every branch and pays for the
//   masks, so a rejected pixel adds a zero row (its loads read a clamped, in-range pixel).
//   Against a `continue` per test: point-to-plane 11.5 → 9.1 ms, hybrid 32.6 → 21.0 ms;
// - runs of 8 invocations sweep contiguous spans (below): 9.1 → 8.4 ms, hybrid 20.5 → 18.0 ms.
#extension GL_KHR_shader_subgroup_arithmetic : require
#include "common/camera.glsl"
#include "common/photometric_record.h"
#include "common/icp_interface.h"

layout(local_size_x = 64, local_size_y = 1, local_size_z = 1) in;

layout(std430, binding = 0) readonly buffer State { IcpState state; };
// Surface records (depth, normal.xyz), 0 without a normal: see depth/vertex_normal.comp.
layout(std430, binding = 1) readonly buffer SourceSurface { vec4 source_surface[]; };
layout(std430, binding = 2) readonly buffer TargetSurface { vec4 target_surface[]; };
layout(std430, binding = 3) writeonly buffer Partials { vec4 partials[]; };
#if HYBRID
// Photometric records of a pixel and its right neighbour (common/photometric_record.h).
layout(std430, binding = 4) readonly buffer SourcePhotometric { uvec4 source_photometric[]; };
layout(std430, binding = 5) readonly buffer TargetPhotometric { uvec4 target_photometric[]; };
#endif
layout(push_constant) uniform PushBlock { IcpReducePush pc; };

// One Jacobian row J = [a | b] with residual r into the accumulators, which hold the partial-sum
// row layout of icp_interface.h: the 21 upper-triangle products of JᵀJ in row order, then Jᵀr, Σr²
// and the count. Named vec4s, as local arrays would live in memory on lavapipe.
#define ADD_ROW(a, b, r, weight)                        \
    {                                                   \
        vec3 wa = (weight) * (a), wb = (weight) * (b);  \
        s0 += vec4(wa.x * (a), wa.x * (b).x);           \
        s1 += vec4(wa.x * (b).yz, wa.y * (a).yz);       \
        s2 += vec4(wa.y * (b), wa.z * (a).z);           \
        s3 += vec4(wa.z * (b), wb.x * (b).x);           \
        s4 += vec4(wb.x * (b).yz, wb.y * (b).yz);       \
        s5 += vec4(wb.z * (b).z, wa * (r));             \
        s6.xyz += wb * (r);                             \
    }

// The accumulators and the dispatch's constants, shared by add_pixel() and main().
vec4 s0 = vec4(0.0), s1 = vec4(0.0), s2 = vec4(0.0), s3 = vec4(0.0), s4 = vec4(0.0), s5 = vec4(0.0);
vec4 s6 = vec4(0.0);  // w: Σ r² of the point-to-plane rows
float count = 0.0;
mat3 R;
vec3 t;
vec2 size, f, c;

// Source pixel i at (x, y) = p; out-of-range pixels (in_range false) add nothing.
void add_pixel(uint i, uvec2 p, bool in_range) {
    vec4 source = source_surface[i];
    vec3 v = R * back_project(vec2(p), source.x, pc.intrinsics) + t;
    vec2 uv = f * v.xy / v.z + c;
    bool inside = all(bvec4(all(bvec2(in_range, source.x != 0.0)), v.z > 0.0,
                            all(greaterThanEqual(uv, vec2(0.0))), all(lessThan(uv, size))));
    uvec2 q = uvec2(mix(vec2(0.0), uv, bvec2(inside)));
    vec4 target = target_surface[q.y * pc.width + q.x];
    vec3 nt = target.yzw;
    vec3 diff = v - back_project(vec2(q), target.x, pc.intrinsics);
    bool inlier = all(bvec4(inside, target.x != 0.0, dot(diff, diff) <= pc.max_distance * pc.max_distance,
                            dot(R * source.yzw, nt) >= pc.min_normal_cos));

    // Zeroed, not just weighted by 0: a rejected pixel's values may be inf or NaN. mix() with a
    // bool is a select, where ?: may become a branch.
    nt = mix(vec3(0.0), nt, bvec3(inlier));
    float r = mix(0.0, dot(nt, diff), inlier);
    vec3 jw = cross(v, nt);
    ADD_ROW(jw, nt, r, 1.0);
    s6.w += r * r;
    count += float(inlier);
#if HYBRID
    // Bilinear sample at the projected point (pixel centres at +0.5), when its 2×2 footprint
    // is inside the target.
    vec2 st = uv - 0.5;
    bool footprint = all(bvec3(inlier, all(greaterThanEqual(st, vec2(0.0))), all(lessThan(st, size - 1.0))));
    uvec2 corner = uvec2(mix(vec2(0.0), st, bvec2(footprint)));
    vec2 a = mix(vec2(0.0), st - vec2(corner), bvec2(footprint));
    uint k = corner.y * pc.width + corner.x;
    uvec4 top = target_photometric[k], bottom = target_photometric[k + pc.width];
    vec3 tap = mix(mix(photometric_left(top), photometric_right(top), a.x),
                   mix(photometric_left(bottom), photometric_right(bottom), a.x), a.y);
    float it = tap.x;
    vec2 g = tap.yz;
    // I_s as photometric_left() decodes it, from the record's first word only (a 1-word load).
    float rc = mix(0.0, it - unpackUnorm2x16(source_photometric[i].x).x, footprint);
    float inv_z = 1.0 / v.z;
    vec3 di_dv = vec3(g.x * f.x * inv_z, g.y * f.y * inv_z, -(g.x * f.x * v.x + g.y * f.y * v.y) * inv_z * inv_z);
    di_dv = mix(vec3(0.0), di_dv, bvec3(footprint));
    vec3 jc = cross(v, di_dv);
    ADD_ROW(jc, di_dv, rc, pc.photometric_weight);
#endif
}

uvec2 next(uvec2 p) {
    p.x += 8u;
    return p + mix(uvec2(0u), uvec2(-pc.width, 1u), bvec2(p.x >= pc.width));
}

void main() {
    const mat4 T = state.target_from_source;
    R = mat3(T);
    t = T[3].xyz;
    const uint pixels = pc.width * pc.height;
    size = vec2(pc.width, pc.height);
    f = pc.intrinsics.xy;
    c = pc.intrinsics.zw;

    // Every run of 8 invocations sweeps one contiguous span of pixels, 8 neighbours at a time, so
    // the source is read as a stream and the target near it, rather than striding the whole image
    // by pc.invocations. Pixel i = x + y·width; x and y follow i without a division (an integer
    // division per pixel is 8 scalar divisions on lavapipe). Two pixels per loop step halve the
    // loop's own cost (lavapipe applies its exit mask to every accumulator each step):
    // point-to-plane 8.3 → 7.7 ms, hybrid 12.5 → 11.5 ms. Four per step: point-to-plane ≈ 5%
    // faster, hybrid 5% slower; as an inner loop, hybrid 50% slower (not unrolled). With the
    // eight photometric loads of before, the hybrid body ran 2× slower unrolled at all.
    const uint step = 16u;
    const uint sweeps = pc.invocations / 8u;
    const uint span = (((pixels + sweeps - 1u) / sweeps) + step - 1u) / step * step;
    const uint first = (gl_GlobalInvocationID.x / 8u) * span + gl_GlobalInvocationID.x % 8u;
    const uint end = min(first - gl_GlobalInvocationID.x % 8u + span, pixels);
    uvec2 p = uvec2(first % pc.width, first / pc.width);
    for (uint i = first; i < end; i += step) {
        add_pixel(i, p, true);
        p = next(p);
        add_pixel(min(i + 8u, pixels - 1u), p, i + 8u < end);
        p = next(p);
    }

    // One row per subgroup rather than per invocation, so solve.comp sums 8× fewer rows on
    // lavapipe (0.07 → 0.02 ms per solve). The host cannot know the subgroup count, so every row
    // carries the number of rows in its last float (icp_interface.h).
    const uint row = gl_WorkGroupID.x * gl_NumSubgroups + gl_SubgroupID;
    const vec4 s7 = vec4(subgroupAdd(count), 0.0, 0.0, float(gl_NumWorkGroups.x * gl_NumSubgroups));
    s0 = subgroupAdd(s0);
    s1 = subgroupAdd(s1);
    s2 = subgroupAdd(s2);
    s3 = subgroupAdd(s3);
    s4 = subgroupAdd(s4);
    s5 = subgroupAdd(s5);
    s6 = subgroupAdd(s6);
    if (!subgroupElect()) return;
    const uint base = row * (HEADON_ICP_PARTIAL_STRIDE / 4);
    partials[base + 0u] = s0;
    partials[base + 1u] = s1;
    partials[base + 2u] = s2;
    partials[base + 3u] = s3;
    partials[base + 4u] = s4;
    partials[base + 5u] = s5;
    partials[base + 6u] = s6;
    partials[base + 7u] = s7;
}
