#include "compute/tsdf/tsdf_reference.h"

#include <algorithm>
#include <cmath>

#include "common/tsdf_interface.h"
#include "engine/util/pixel_packing.h"

namespace headon::tsdf::reference {

namespace {

constexpr int B = HEADON_TSDF_BLOCK;
constexpr double k_pixel_eps = 1e-3;  // px: float projection may land on either side of an edge
constexpr double k_sdf_eps = 1e-5;    // m: float distance may fall on either side of −μ

glm::dvec3 back_project(double x, double y, double z, const Intrinsics& k) {
    return {(x + 0.5 - k.cx) / k.fx * z, (y + 0.5 - k.cy) / k.fy * z, z};
}

glm::dvec3 transform(const glm::dmat4& m, const glm::dvec3& p) { return glm::dvec3(m * glm::dvec4(p, 1.0)); }

glm::ivec3 floor_div(const glm::ivec3& v) { return {v.x >> 3, v.y >> 3, v.z >> 3}; }
int local_index(const glm::ivec3& v) { return (v.x & 7) + 8 * (v.y & 7) + 64 * (v.z & 7); }

// Does the segment a→b meet the box [lo, hi]? (slab test)
bool segment_meets_box(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& lo, const glm::dvec3& hi) {
    double t0 = 0.0, t1 = 1.0;
    for (int i = 0; i < 3; ++i) {
        double d = b[i] - a[i];
        if (std::abs(d) < 1e-300) {
            if (a[i] < lo[i] || a[i] > hi[i]) return false;
            continue;
        }
        double ta = (lo[i] - a[i]) / d, tb = (hi[i] - a[i]) / d;
        if (ta > tb) std::swap(ta, tb);
        t0 = std::max(t0, ta);
        t1 = std::min(t1, tb);
        if (t0 > t1) return false;
    }
    return true;
}

// Amanatides–Woo over unit cells from a to b, as glsl/tsdf/allocate.comp.
template <class Visit>
void walk_cells(const glm::dvec3& a, const glm::dvec3& b, Visit&& visit) {
    glm::ivec3 cell(std::floor(a.x), std::floor(a.y), std::floor(a.z));
    const glm::ivec3 last(std::floor(b.x), std::floor(b.y), std::floor(b.z));
    const glm::dvec3 dir = b - a;
    glm::ivec3 step;
    glm::dvec3 t_max, t_delta;
    for (int i = 0; i < 3; ++i) {
        step[i] = dir[i] > 0 ? 1 : (dir[i] < 0 ? -1 : 0);
        double inv = 1.0 / std::max(std::abs(dir[i]), 1e-30);
        double boundary = cell[i] + (dir[i] > 0 ? 1.0 : 0.0);
        t_max[i] = step[i] == 0 ? 1e30 : std::abs(boundary - a[i]) * inv;
        t_delta[i] = step[i] == 0 ? 1e30 : inv;
    }
    for (int n = 0; n < 32; ++n) {
        visit(cell);
        if (cell == last) break;
        int axis = (t_max.x <= t_max.y && t_max.x <= t_max.z) ? 0 : (t_max.y <= t_max.z ? 1 : 2);
        if (t_max[axis] > 1.0) break;
        cell[axis] += step[axis];
        t_max[axis] += t_delta[axis];
    }
}

bool in_key_range(const glm::ivec3& b) {
    return glm::all(glm::greaterThanEqual(b, glm::ivec3(-HEADON_TSDF_KEY_BIAS))) &&
           glm::all(glm::lessThan(b, glm::ivec3(HEADON_TSDF_KEY_BIAS)));
}

}  // namespace

const Voxel* Volume::voxel(const glm::ivec3& v) const {
    auto it = blocks.find(floor_div(v));
    if (it == blocks.end()) return nullptr;
    return &it->second->voxels[local_index(v)];
}

BandBlocks band_blocks(const Image<double>& depth, const Intrinsics& k, const glm::dmat4& world_from_camera,
                       const TsdfParams& params, double eps) {
    BandBlocks out;
    const double block_size = params.voxel_size_m * B;
    const double mu = params.truncation();
    for (int y = 0; y < depth.height; ++y)
        for (int x = 0; x < depth.width; ++x) {
            const double d = depth.at(x, y);
            if (!(d > 0.0 && d >= params.depth_min_m && d <= params.depth_max_m)) continue;
            const glm::dvec3 a = transform(world_from_camera, back_project(x, y, std::max(d - mu, 1e-3), k)) / block_size;
            const glm::dvec3 b = transform(world_from_camera, back_project(x, y, d + mu, k)) / block_size;
            walk_cells(a, b, [&](const glm::ivec3& cell) {
                if (!in_key_range(cell)) return;
                out.exact.insert(cell);
                const glm::dvec3 lo(cell), hi = lo + 1.0;
                if (segment_meets_box(a, b, lo + eps, hi - eps)) out.subset.insert(cell);
                for (int dz = -1; dz <= 1; ++dz)
                    for (int dy = -1; dy <= 1; ++dy)
                        for (int dx = -1; dx <= 1; ++dx) {
                            const glm::ivec3 n = cell + glm::ivec3(dx, dy, dz);
                            const glm::dvec3 nlo(n);
                            if (segment_meets_box(a, b, nlo - eps, nlo + 1.0 + eps)) out.superset.insert(n);
                        }
            });
        }
    return out;
}

void integrate(Volume& volume, const Image<double>& depth, const Image<glm::u8vec3>* rgb, const Intrinsics& k,
               const glm::dmat4& world_from_camera) {
    const TsdfParams& p = volume.params;
    const BandBlocks band = band_blocks(depth, k, world_from_camera, p);
    volume.touched.assign(band.exact.begin(), band.exact.end());
    const glm::dmat4 camera_from_world = glm::inverse(world_from_camera);
    const double mu = p.truncation();
    for (const glm::ivec3& b : volume.touched) {
        auto& slot = volume.blocks[b];
        if (!slot) slot = std::make_unique<Block>();
        Block& block = *slot;
        if (!band.subset.count(b)) block.ambiguous = true;
        for (int i = 0; i < 512; ++i) {
            const glm::ivec3 v = b * B + glm::ivec3(i & 7, (i >> 3) & 7, i >> 6);
            const glm::dvec3 pc = transform(camera_from_world, (glm::dvec3(v) + 0.5) * double(p.voxel_size_m));
            if (!(pc.z > 0.0)) continue;
            const double u = k.fx * pc.x / pc.z + k.cx, w = k.fy * pc.y / pc.z + k.cy;
            if (!(u >= 0.0 && w >= 0.0 && u < k.width && w < k.height)) {
                if (u > -k_pixel_eps && w > -k_pixel_eps && u < k.width + k_pixel_eps && w < k.height + k_pixel_eps)
                    block.voxels[i].ambiguous = true;
                continue;
            }
            Voxel& voxel = block.voxels[i];
            const double fu = u - std::floor(u), fw = w - std::floor(w);
            if (fu < k_pixel_eps || fu > 1.0 - k_pixel_eps || fw < k_pixel_eps || fw > 1.0 - k_pixel_eps)
                voxel.ambiguous = true;
            const int qx = int(u), qy = int(w);
            const double d = depth.at(qx, qy);
            if (!(d > 0.0 && d >= p.depth_min_m && d <= p.depth_max_m)) continue;
            const double sdf = d - pc.z;
            if (std::abs(sdf + mu) < k_sdf_eps) voxel.ambiguous = true;
            if (sdf < -mu) continue;
            const double tsdf = std::min(1.0, sdf / mu);
            const double weight = voxel.weight;
            voxel.tsdf = (voxel.tsdf * weight + tsdf) / (weight + 1.0);
            if (rgb) voxel.rgb = (voxel.rgb * weight + glm::dvec3(rgb->at(qx, qy)) / 255.0) / (weight + 1.0);
            voxel.weight = std::min(weight + 1.0, double(p.max_weight));
        }
    }
}

std::vector<glm::dvec2> tile_intervals(const Volume& volume, const Intrinsics& k, const glm::dmat4& camera_from_world) {
    const int tx = (k.width + HEADON_TSDF_TILE - 1) / HEADON_TSDF_TILE;
    const int ty = (k.height + HEADON_TSDF_TILE - 1) / HEADON_TSDF_TILE;
    std::vector<glm::dvec2> tiles(size_t(tx) * ty, glm::dvec2(1e30, 0.0));
    const double block_size = volume.params.voxel_size_m * B;
    for (const glm::ivec3& b : volume.touched) {
        glm::dvec2 lo(1e30), hi(-1e30);
        double z_lo = 1e30, z_hi = 0.0;
        for (int c = 0; c < 8; ++c) {
            const glm::dvec3 corner = (glm::dvec3(b) + glm::dvec3(c & 1, (c >> 1) & 1, c >> 2)) * block_size;
            const glm::dvec3 p = transform(camera_from_world, corner);
            const glm::dvec2 uv(k.fx * p.x / std::max(p.z, 1e-6) + k.cx, k.fy * p.y / std::max(p.z, 1e-6) + k.cy);
            lo = glm::min(lo, uv);
            hi = glm::max(hi, uv);
            z_lo = std::min(z_lo, p.z);
            z_hi = std::max(z_hi, p.z);
        }
        if (z_lo < volume.params.depth_min_m) continue;
        const int x0 = std::max(int(std::floor(lo.x / HEADON_TSDF_TILE)), 0);
        const int y0 = std::max(int(std::floor(lo.y / HEADON_TSDF_TILE)), 0);
        const int x1 = std::min(int(std::floor(hi.x / HEADON_TSDF_TILE)), tx - 1);
        const int y1 = std::min(int(std::floor(hi.y / HEADON_TSDF_TILE)), ty - 1);
        for (int y = y0; y <= y1; ++y)
            for (int x = x0; x <= x1; ++x) {
                glm::dvec2& t = tiles[size_t(y) * tx + x];
                t.x = std::min(t.x, z_lo);
                t.y = std::max(t.y, z_hi);
            }
    }
    return tiles;
}

namespace {

// Positions are float on the GPU: within this distance of a voxel face either side may be read.
constexpr double k_position_eps = 1e-5;  // m
constexpr double k_value_eps = 1e-6;     // a tsdf this close to 0 may take either sign in float
constexpr double k_branch_agree_m = 1e-6;  // two traced branches that end this close agree
constexpr double k_float_position = 1e-6;  // relative error of a float sample position (a few roundings)

// As glsl/tsdf/raycast.comp: the nearest voxel's tsdf, 2 when unobserved.
double nearest(const Volume& volume, const glm::dvec3& x) {
    const glm::dvec3 g = glm::floor(x / double(volume.params.voxel_size_m));
    const Voxel* v = volume.voxel(glm::ivec3(g));
    return (v && v->weight > 0.0) ? v->tsdf : 2.0;
}

bool trilinear(const Volume& volume, const glm::dvec3& x, double& value, glm::dvec3& gradient, glm::dvec3& rgb) {
    const glm::dvec3 g = x / double(volume.params.voxel_size_m) - 0.5;
    const glm::dvec3 base_f = glm::floor(g);
    const glm::ivec3 base(base_f);
    const glm::dvec3 fr = g - base_f;
    value = 0.0;
    gradient = glm::dvec3(0.0);
    rgb = glm::dvec3(0.0);
    bool valid = true;
    for (int c = 0; c < 8; ++c) {
        const glm::ivec3 o(c & 1, (c >> 1) & 1, c >> 2);
        const Voxel* v = volume.voxel(base + o);
        const double tsdf = v ? v->tsdf : 0.0;
        valid = valid && v && v->weight > 0.0;
        const glm::dvec3 w(o.x ? fr.x : 1 - fr.x, o.y ? fr.y : 1 - fr.y, o.z ? fr.z : 1 - fr.z);
        const glm::dvec3 s(o.x ? 1 : -1, o.y ? 1 : -1, o.z ? 1 : -1);
        value += w.x * w.y * w.z * tsdf;
        gradient += s * glm::dvec3(w.y * w.z, w.x * w.z, w.x * w.y) * tsdf;
        if (v) rgb += w.x * w.y * w.z * v->rgb;
    }
    return valid;
}

// The axes on which x lies within ε of a face of the grid with the given offset (0: voxel faces,
// 0.5: trilinear cells, whose corners are voxel centres).
int near_faces(const glm::dvec3& x, double voxel, double offset) {
    int mask = 0;
    for (int i = 0; i < 3; ++i) {
        const double g = x[i] / voxel - offset;
        if (std::abs(g - std::round(g)) * voxel < k_position_eps) mask |= 1 << i;
    }
    return mask;
}

struct Tracer {
    const Volume& volume;
    double voxel;
    bool ambiguous = false;

    double sample(const glm::dvec3& x) {
        const double f = nearest(volume, x);
        const int faces = near_faces(x, voxel, 0.0);
        for (int i = 0; i < 3; ++i)
            if (faces & (1 << i))
                for (double s : {-1.0, 1.0}) {
                    glm::dvec3 y = x;
                    y[i] += s * 2.0 * k_position_eps;
                    if (nearest(volume, y) != f) ambiguous = true;
                }
        if (std::abs(f) < k_value_eps) ambiguous = true;
        return f;
    }

    // sign_matters: the caller branches on the value's sign (not so at the final hit point, whose
    // value is ≈ 0 by construction and only feeds the normal).
    // near_zero: instead of marking the ray, say whether the sign could go either way (the caller
    // traces both).
    bool evaluate(const glm::dvec3& x, double& value, glm::dvec3& gradient, glm::dvec3& rgb, bool sign_matters = true,
                  bool* near_zero = nullptr) {
        const bool valid = trilinear(volume, x, value, gradient, rgb);
        const int faces = near_faces(x, voxel, 0.5);
        for (int i = 0; i < 3; ++i)
            if (faces & (1 << i))
                for (double s : {-1.0, 1.0}) {
                    glm::dvec3 y = x, g2, c2;
                    double v2;
                    y[i] += s * 2.0 * k_position_eps;
                    const bool valid2 = trilinear(volume, y, v2, g2, c2);
                    if (valid2 != valid) ambiguous = true;
                    if (valid && valid2 && glm::length(g2) > 0 && glm::length(gradient) > 0 &&
                        glm::dot(glm::normalize(g2), glm::normalize(gradient)) < std::cos(1e-4))
                        ambiguous = true;
                }
        // Float rounds the sample position by ~|x|·2⁻²³ per operation, which moves the value by the
        // gradient times that: far from the origin this outweighs k_value_eps.
        const double value_eps = std::max(k_value_eps, glm::length(gradient) / voxel * glm::length(x) * k_float_position);
        const bool either_sign = sign_matters && valid && std::abs(value) < value_eps;
        if (near_zero) *near_zero = either_sign;
        else if (either_sign) ambiguous = true;
        return valid;
    }
};

}  // namespace

RaycastImage raycast(const Volume& volume, const Intrinsics& k, const glm::dmat4& camera_from_world) {
    const size_t n = size_t(k.width) * k.height;
    RaycastImage out{std::vector<double>(n, 0.0), std::vector<glm::dvec3>(n, glm::dvec3(0.0)),
                     std::vector<glm::dvec3>(n, glm::dvec3(0.0)), std::vector<double>(n, 0.0),
                     std::vector<uint8_t>(n, 0)};
    const std::vector<glm::dvec2> tiles = tile_intervals(volume, k, camera_from_world);
    const int tx = (k.width + HEADON_TSDF_TILE - 1) / HEADON_TSDF_TILE;
    const glm::dmat3 r(camera_from_world);
    const glm::dmat3 rt = glm::transpose(r);
    const glm::dvec3 origin = -(rt * glm::dvec3(camera_from_world[3]));
    const double step = 0.5 * volume.params.truncation();
    for (int y = 0; y < k.height; ++y)
        for (int x = 0; x < k.width; ++x) {
            const glm::dvec2 interval = tiles[size_t(y / HEADON_TSDF_TILE) * tx + x / HEADON_TSDF_TILE];
            if (interval.x > interval.y) continue;
            const size_t px = size_t(y) * k.width + x;
            Tracer tracer{volume, double(volume.params.voxel_size_m)};
            const glm::dvec3 ray_camera =
                glm::normalize(glm::dvec3((x + 0.5 - k.cx) / k.fx, (y + 0.5 - k.cy) / k.fy, 1.0));
            const glm::dvec3 ray = rt * ray_camera;
            const double z0 = std::max(interval.x, double(volume.params.depth_min_m)), z1 = interval.y;
            const double s0 = z0 / ray_camera.z / step, s1 = z1 / ray_camera.z / step;
            if (std::abs(s0 - std::round(s0)) < 1e-5 || std::abs(s1 - std::round(s1)) < 1e-5) tracer.ambiguous = true;
            const int k0 = int(std::floor(s0));
            const int k1 = std::min(int(std::ceil(s1)), k0 + HEADON_TSDF_MAX_STEPS);
            double previous = 2.0, f_hit = 0.0;
            int hit = -1;
            for (int s = k0; s <= k1; ++s) {
                const double f = tracer.sample(origin + (s * step) * ray);
                if (previous > 0.0 && previous <= 1.0 && f < 0.0) {
                    hit = s;
                    f_hit = f;
                    break;
                }
                previous = f;
            }
            out.ambiguous[px] = tracer.ambiguous;
            if (hit < 0) continue;
            double ta = (hit - 1) * step, tb = hit * step, fa = previous, fb = f_hit, fm;
            glm::dvec3 gradient, rgb;
            // As the shader: an end whose trilinear value has the other end's sign moves the bracket a step.
            double fc;
            const bool valid_a = tracer.evaluate(origin + ta * ray, fm, gradient, rgb);
            if (valid_a && fm > 0.0) {
                fa = fm;
            } else if (valid_a && tracer.evaluate(origin + (ta - step) * ray, fc, gradient, rgb) && fc > 0.0) {
                tb = ta, fb = fm;
                ta -= step, fa = fc;
            }
            const bool valid_b = tracer.evaluate(origin + tb * ray, fm, gradient, rgb);
            if (valid_b && fm < 0.0) {
                fb = fm;
            } else if (valid_b && tracer.evaluate(origin + (tb + step) * ray, fc, gradient, rgb) && fc < 0.0) {
                ta = tb, fa = fm;
                tb += step, fb = fc;
            }
            // Two secant steps (as the shader). A step whose value may take either sign in float is
            // traced both ways; the ray is ambiguous only if the two ends differ (a value ≈ 0 at an end
            // pins the final interpolation there whichever side it replaces, so they mostly agree).
            const auto refine = [&](const auto& self, double a, double fa_, double b, double fb_, int it) -> double {
                if (it == 2) return a + (b - a) * fa_ / (fa_ - fb_);
                const double tm = a + (b - a) * fa_ / (fa_ - fb_);
                double f;
                glm::dvec3 g, c;
                bool near_zero = false;
                if (!tracer.evaluate(origin + tm * ray, f, g, c, true, &near_zero)) return a + (b - a) * fa_ / (fa_ - fb_);
                const double positive = self(self, tm, f, b, fb_, it + 1);
                if (!near_zero && f > 0.0) return positive;
                const double negative = self(self, a, fa_, tm, f, it + 1);
                if (near_zero && std::abs(positive - negative) > k_branch_agree_m) tracer.ambiguous = true;
                return f > 0.0 ? positive : negative;
            };
            const double t = refine(refine, ta, fa, tb, fb, 0);
            out.depth[px] = t * ray_camera.z;
            const bool valid = tracer.evaluate(origin + t * ray, fm, gradient, rgb, false);
            const glm::dvec3 nc = r * gradient;
            if (valid && glm::length(nc) > 0.0) out.normal[px] = glm::normalize(nc);
            out.gradient_norm[px] = glm::length(gradient);
            out.rgb[px] = rgb;
            out.ambiguous[px] = tracer.ambiguous;
        }
    return out;
}

bool trilinear_at(const Volume& volume, const glm::dvec3& x, double& value, glm::dvec3& gradient) {
    glm::dvec3 rgb;
    return trilinear(volume, x, value, gradient, rgb);
}

Volume from_snapshot(const VolumeSnapshot& s, const TsdfParams& params) {
    Volume volume;
    volume.params = params;
    const uint32_t blocks = std::min<uint32_t>(s.counters.blocks, uint32_t(s.blocks.size()));
    for (uint32_t i = 0; i < blocks; ++i) {
        auto block = std::make_unique<Block>();
        for (int v = 0; v < 512; ++v) {
            const glm::vec2 value = s.voxels[size_t(i) * 512 + v];
            block->voxels[v].tsdf = value.x;
            block->voxels[v].weight = value.y;
            if (!s.colours.empty()) {
                const uint32_t c = s.colours[size_t(i) * 512 + v];
                block->voxels[v].rgb = unpack_rgb_unit(c);
            }
        }
        volume.blocks[glm::ivec3(s.blocks[i])] = std::move(block);
    }
    const uint32_t touched = std::min<uint32_t>(s.counters.touched, uint32_t(s.touched.size()));
    for (uint32_t i = 0; i < touched; ++i) volume.touched.push_back(glm::ivec3(s.blocks[s.touched[i]]));
    return volume;
}

}  // namespace headon::tsdf::reference
