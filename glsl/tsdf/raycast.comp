#version 460
// tsdf.raycast: one ray per pixel through the model, marched inside its tile's interval
// (tsdf.interval) at sample positions t = k·s, s = μ/2 (multiples of the step, so the samples do not
// depend on rounding of the interval), reading the nearest voxel. The first step from an observed
// positive to an observed negative sample brackets the surface (moved by a step where the
// trilinear field disagrees with the nearest voxels about an end's sign); two secant steps on the
// trilinear field and a final interpolation place it. Outputs: depth (camera z, 0 = no hit), the surface
// record (z, unit normal facing the camera: the trilinear field's gradient) ICP reads, and colour.
// CPU reference: tsdf_reference.cpp (raycast).
//
// With s = μ/2 a sign change is never stepped over: from the last positive sample the next lies
// at most μ/2 behind the surface, inside the observed band.
#include "common/tsdf_interface.h"

layout(local_size_x = 64) in;
layout(constant_id = 0) const bool WITH_COLOR = false;
layout(std430, binding = 0) readonly buffer Keys { uint keys[]; };
layout(std430, binding = 1) readonly buffer Values { uint values[]; };
layout(std430, binding = 2) readonly buffer Voxels { vec2 voxels[]; };
layout(std430, binding = 3) readonly buffer Colours { uint colours[]; };
layout(std430, binding = 4) readonly buffer Tiles { uvec2 tiles[]; };
layout(std430, binding = 5) writeonly buffer DepthOut { float depth_out[]; };
layout(std430, binding = 6) writeonly buffer SurfaceOut { vec4 surface_out[]; };
layout(std430, binding = 7) writeonly buffer ColourOut { uint colour_out[]; };
layout(push_constant) uniform PushBlock { TsdfPush pc; };

#include "tsdf/hash.glsl"

// The observed tsdf of the voxel containing x (world), or 2.0 (unobserved).
float nearest(vec3 x) {
    ivec3 voxel = ivec3(floor(x / pc.voxel_size));
    uint block = lookup_block(block_of(voxel), pc.slot_mask);
    if (block == HEADON_TSDF_EMPTY) return 2.0;
    vec2 v = voxels[block * uint(HEADON_TSDF_BLOCK_VOXELS) + local_index(voxel)];
    return v.y > 0.0 ? v.x : 2.0;
}

// Trilinear value, gradient (per voxel) and colour at x; false when a corner is unobserved.
bool trilinear(vec3 x, out float value, out vec3 gradient, out vec3 rgb) {
    vec3 g = x / pc.voxel_size - 0.5;
    ivec3 base = ivec3(floor(g));
    vec3 fr = g - vec3(base);
    value = 0.0;
    gradient = vec3(0.0);
    rgb = vec3(0.0);
    bool valid = true;
    for (int k = 0; k < 8; ++k) {
        ivec3 o = ivec3(k & 1, (k >> 1) & 1, k >> 2);
        ivec3 corner = base + o;
        uint block = lookup_block(block_of(corner), pc.slot_mask);
        uint index = block * uint(HEADON_TSDF_BLOCK_VOXELS) + local_index(corner);
        vec2 v = block == HEADON_TSDF_EMPTY ? vec2(0.0) : voxels[index];
        valid = valid && v.y > 0.0;
        vec3 w = mix(1.0 - fr, fr, vec3(o));
        vec3 s = mix(vec3(-1.0), vec3(1.0), vec3(o));
        value += w.x * w.y * w.z * v.x;
        gradient += s * vec3(w.y * w.z, w.x * w.z, w.x * w.y) * v.x;
        if (WITH_COLOR && block != HEADON_TSDF_EMPTY) rgb += w.x * w.y * w.z * unpackUnorm4x8(colours[index]).rgb;
    }
    return valid;
}

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= pc.width * pc.height) return;
    uvec2 pixel = uvec2(i % pc.width, i / pc.width);
    uint tiles_x = (pc.width + uint(HEADON_TSDF_TILE - 1)) / uint(HEADON_TSDF_TILE);
    uvec2 interval = tiles[(pixel.y / uint(HEADON_TSDF_TILE)) * tiles_x + pixel.x / uint(HEADON_TSDF_TILE)];
    mat3 rt = transpose(mat3(pc.pose));
    vec3 origin = -(rt * pc.pose[3].xyz);
    vec3 ray_camera = normalize(vec3((vec2(pixel) + 0.5 - pc.intrinsics.zw) / pc.intrinsics.xy, 1.0));
    vec3 ray = rt * ray_camera;
    float step_t = 0.5 * pc.truncation;

    float hit_z = 0.0;
    vec4 surface = vec4(0.0);
    vec3 hit_rgb = vec3(0.0);
    if (interval.y != 0u) {
        float z0 = max(uintBitsToFloat(~interval.x), pc.depth_min), z1 = uintBitsToFloat(interval.y);
        int k0 = int(floor(z0 / ray_camera.z / step_t)), k1 = int(ceil(z1 / ray_camera.z / step_t));
        k1 = min(k1, k0 + HEADON_TSDF_MAX_STEPS);
        float previous = 2.0;
        int hit = -1;
        float f_hit = 0.0;
        for (int k = k0; k <= k1; ++k) {
            float f = nearest(origin + (float(k) * step_t) * ray);
            if (previous > 0.0 && previous <= 1.0 && f < 0.0) {
                hit = k;
                f_hit = f;
                break;
            }
            previous = f;
        }
        if (hit >= 0) {
            float ta = float(hit - 1) * step_t, tb = float(hit) * step_t;
            float fa = previous, fb = f_hit;
            vec3 gradient, rgb;
            float fm;
            // Trilinear values at the bracket where they are observed, else the nearest ones. The
            // nearest voxels' staircase can bracket a step early or late: when the trilinear field at
            // an end already has the other end's sign, the bracket moves one step where it holds.
            float fc;
            bool valid_a = trilinear(origin + ta * ray, fm, gradient, rgb);
            if (valid_a && fm > 0.0) {
                fa = fm;
            } else if (valid_a && trilinear(origin + (ta - step_t) * ray, fc, gradient, rgb) && fc > 0.0) {
                tb = ta;
                fb = fm;
                ta -= step_t;
                fa = fc;
            }
            bool valid_b = trilinear(origin + tb * ray, fm, gradient, rgb);
            if (valid_b && fm < 0.0) {
                fb = fm;
            } else if (valid_b && trilinear(origin + (tb + step_t) * ray, fc, gradient, rgb) && fc < 0.0) {
                ta = tb;
                fa = fm;
                tb += step_t;
                fb = fc;
            }
            for (int it = 0; it < 2; ++it) {
                float tm = ta + (tb - ta) * fa / (fa - fb);
                if (!trilinear(origin + tm * ray, fm, gradient, rgb)) break;
                if (fm > 0.0) {
                    ta = tm;
                    fa = fm;
                } else {
                    tb = tm;
                    fb = fm;
                }
            }
            float t = ta + (tb - ta) * fa / (fa - fb);
            hit_z = t * ray_camera.z;
            bool valid = trilinear(origin + t * ray, fm, gradient, rgb);
            vec3 n = mat3(pc.pose) * gradient;
            float len = length(n);
            surface = (valid && len > 0.0) ? vec4(hit_z, n / len) : vec4(0.0);
            hit_rgb = rgb;
        }
    }
    depth_out[i] = hit_z;
    surface_out[i] = surface;
    colour_out[i] = WITH_COLOR ? packUnorm4x8(vec4(hit_rgb, 1.0)) : 0u;
}
