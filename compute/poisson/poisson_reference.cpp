#include "compute/poisson/poisson_reference.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "common/poisson_interface.h"

namespace headon::poisson::reference {

namespace {

glm::ivec3 levels(glm::u8vec3 c) { return glm::ivec3(c); }

// Σ_q c_pq·u_q over the four neighbours (a coupling is 0 where the neighbour is missing).
glm::dvec3 neighbour_sum(const Level& l, uint32_t x, uint32_t y) {
    const glm::dvec4& c = l.couplings[l.index(x, y)];
    glm::dvec3 sum(0.0);
    if (x > 0) sum += c.x * l.u[l.index(x - 1, y)];
    if (x + 1 < l.width) sum += c.y * l.u[l.index(x + 1, y)];
    if (y > 0) sum += c.z * l.u[l.index(x, y - 1)];
    if (y + 1 < l.height) sum += c.w * l.u[l.index(x, y + 1)];
    return sum;
}

glm::dvec3 residual_at(const Level& l, uint32_t x, uint32_t y) {
    const size_t i = l.index(x, y);
    const glm::dvec4& s = l.system[i];
    if (s.w <= 0.0) return glm::dvec3(0.0);
    return glm::dvec3(s) - (s.w * l.u[i] - neighbour_sum(l, x, y));
}

}  // namespace

Result<System> build_system(const Image<glm::u8vec3>& destination, const Image<glm::u8vec3>& source,
                            const Image<float>& mask, const PoissonWindow& window, Guidance guidance) {
    if (destination.width != source.width || destination.height != source.height || destination.width != mask.width ||
        destination.height != mask.height)
        return make_error("poisson: destination " + std::to_string(destination.width) + "×" +
                          std::to_string(destination.height) + ", source " + std::to_string(source.width) + "×" +
                          std::to_string(source.height) + " and mask " + std::to_string(mask.width) + "×" +
                          std::to_string(mask.height) + " differ in size");
    if (auto ok = check_window(uint32_t(destination.width), uint32_t(destination.height), window); !ok) return ok.error();
    System sys;
    sys.frame_width = uint32_t(destination.width);
    sys.frame_height = uint32_t(destination.height);
    sys.window = window;
    Level& l = sys.level0;
    l.width = window.width;
    l.height = window.height;
    l.u.resize(window.pixels());
    l.system.assign(window.pixels(), glm::dvec4(0.0));
    l.couplings.assign(window.pixels(), glm::dvec4(0.0));
    sys.source.resize(window.pixels());
    sys.destination.resize(window.pixels());
    const int fw = destination.width, fh = destination.height;
    for (uint32_t wy = 0; wy < window.height; ++wy)
        for (uint32_t wx = 0; wx < window.width; ++wx) {
            const int x = int(window.x + wx), y = int(window.y + wy);
            const size_t i = l.index(wx, wy);
            const glm::ivec3 dp = levels(destination.at(x, y)), sp = levels(source.at(x, y));
            sys.source[i] = glm::dvec3(sp);
            sys.destination[i] = glm::dvec3(dp);
            l.u[i] = glm::dvec3(dp);
            bool unknown = mask.at(x, y) > 0.0f;
            glm::ivec3 b(0);
            int n = 0;
            const glm::ivec2 offsets[4] = {{-1, 0}, {1, 0}, {0, -1}, {0, 1}};
            for (const glm::ivec2 o : offsets) {
                const int qx = x + o.x, qy = y + o.y;
                if (qx < 0 || qy < 0 || qx >= fw || qy >= fh) continue;  // the frame's edge: no neighbour
                ++n;
                if (qx < int(window.x) || qy < int(window.y) || qx >= int(window.x + window.width) ||
                    qy >= int(window.y + window.height))
                    unknown = false;  // a neighbour outside the window: p is fixed
                const glm::ivec3 dd = dp - levels(destination.at(qx, qy)), ds = sp - levels(source.at(qx, qy));
                const bool copy = guidance == Guidance::source ||
                                  (guidance == Guidance::by_mask && mask.at(x, y) >= 1.0f && mask.at(qx, qy) >= 1.0f);
                for (int c = 0; c < 3; ++c) b[c] += !copy && std::abs(dd[c]) > std::abs(ds[c]) ? dd[c] : ds[c];
            }
            if (!unknown) continue;
            l.system[i] = glm::dvec4(glm::dvec3(b), double(n));
            l.couplings[i] = glm::dvec4(x > 0, x + 1 < fw, y > 0, y + 1 < fh);
            l.u[i] = glm::dvec3(sp);
            ++sys.unknowns;
        }
    return sys;
}

double max_residual(const System& system, const std::vector<glm::dvec3>& u) {
    Level l = system.level0;
    for (size_t i = 0; i < l.u.size(); ++i) l.u[i] = l.system[i].w > 0.0 ? u[i] : system.destination[i];
    double worst = 0.0;
    for (uint32_t y = 0; y < l.height; ++y)
        for (uint32_t x = 0; x < l.width; ++x) {
            const glm::dvec3 r = residual_at(l, x, y);
            worst = std::max({worst, std::abs(r.x), std::abs(r.y), std::abs(r.z)});
            if (std::isnan(r.x + r.y + r.z)) return INFINITY;
        }
    return worst;
}

Result<std::vector<glm::dvec3>> solve_exact(const System& system) {
    // Conjugate gradients on the unknowns, each channel its own (componentwise) scalars: A x = b with
    // A = n·I − (adjacency among unknowns), b = Σ v + Σ of the fixed neighbours' destination.
    const Level& l0 = system.level0;
    Level x = l0;  // start: the cold start; fixed pixels stay the destination throughout
    auto apply = [&](const std::vector<glm::dvec3>& v, std::vector<glm::dvec3>& out) {
        out.assign(v.size(), glm::dvec3(0.0));
        for (uint32_t y = 0; y < l0.height; ++y)
            for (uint32_t xx = 0; xx < l0.width; ++xx) {
                const size_t i = l0.index(xx, y);
                if (l0.system[i].w <= 0.0) continue;
                glm::dvec3 s = l0.system[i].w * v[i];
                auto sub = [&](size_t j) {
                    if (l0.system[j].w > 0.0) s -= v[j];
                };
                if (xx > 0) sub(i - 1);
                if (xx + 1 < l0.width) sub(i + 1);
                if (y > 0) sub(i - l0.width);
                if (y + 1 < l0.height) sub(i + l0.width);
                out[i] = s;
            }
    };
    // r = b − A x through the residual of the full level (fixed neighbours included).
    std::vector<glm::dvec3> r(l0.u.size(), glm::dvec3(0.0));
    for (uint32_t y = 0; y < l0.height; ++y)
        for (uint32_t xx = 0; xx < l0.width; ++xx) r[l0.index(xx, y)] = residual_at(x, xx, y);
    std::vector<glm::dvec3> p = r, ap;
    glm::dvec3 rr(0.0);
    for (const auto& v : r) rr += v * v;
    const size_t max_iterations = 20 * system.unknowns + 100;
    for (size_t it = 0; it < max_iterations; ++it) {
        double worst = 0.0;
        for (const auto& v : r) worst = std::max({worst, std::abs(v.x), std::abs(v.y), std::abs(v.z)});
        if (worst < 1e-10) return x.u;
        apply(p, ap);
        glm::dvec3 pap(0.0);
        for (size_t i = 0; i < p.size(); ++i) pap += p[i] * ap[i];
        const glm::dvec3 alpha = glm::mix(glm::dvec3(0.0), rr / pap, glm::greaterThan(pap, glm::dvec3(0.0)));
        for (size_t i = 0; i < p.size(); ++i) {
            x.u[i] += alpha * p[i];
            r[i] -= alpha * ap[i];
        }
        glm::dvec3 rr_next(0.0);
        for (const auto& v : r) rr_next += v * v;
        const glm::dvec3 beta = glm::mix(glm::dvec3(0.0), rr_next / rr, glm::greaterThan(rr, glm::dvec3(0.0)));
        rr = rr_next;
        for (size_t i = 0; i < p.size(); ++i) p[i] = r[i] + beta * p[i];
    }
    return make_error("poisson: the reference solve did not converge (" + std::to_string(system.unknowns) +
                      " unknowns; does some fixed pixel border the region?)");
}

Level jacobi_sweep(const Level& l, double omega) {
    Level out = l;
    for (uint32_t y = 0; y < l.height; ++y)
        for (uint32_t x = 0; x < l.width; ++x) {
            const size_t i = l.index(x, y);
            const glm::dvec4& s = l.system[i];
            if (s.w <= 0.0) continue;
            const glm::dvec3 jacobi = (neighbour_sum(l, x, y) + glm::dvec3(s)) / s.w;
            out.u[i] = (1.0 - omega) * l.u[i] + omega * jacobi;
        }
    return out;
}

Level restrict_residual(const Level& fine, glm::uvec2 coarse_size) {
    Level c;
    c.width = coarse_size.x;
    c.height = coarse_size.y;
    c.u.assign(size_t(c.width) * c.height, glm::dvec3(0.0));
    c.system.assign(c.u.size(), glm::dvec4(0.0));
    c.couplings.assign(c.u.size(), glm::dvec4(0.0));
    auto unknown = [&](uint32_t x, uint32_t y) {
        return x < fine.width && y < fine.height && fine.system[fine.index(x, y)].w > 0.0;
    };
    for (uint32_t y = 0; y < c.height; ++y)
        for (uint32_t x = 0; x < c.width; ++x) {
            glm::dvec3 sum(0.0);
            double diagonal = 0.0;
            glm::dvec4 coupling(0.0);
            bool any = false;
            bool all = true;
            for (uint32_t j = 0; j < 2; ++j)
                for (uint32_t i = 0; i < 2; ++i) {
                    const uint32_t fx = 2 * x + i, fy = 2 * y + j;
                    if (fx < fine.width && fy < fine.height && !unknown(fx, fy)) all = false;
                }
            if (!all) continue;
            for (uint32_t j = 0; j < 2; ++j)
                for (uint32_t i = 0; i < 2; ++i) {
                    const uint32_t fx = 2 * x + i, fy = 2 * y + j;
                    if (!unknown(fx, fy)) continue;
                    any = true;
                    const size_t f = fine.index(fx, fy);
                    const glm::dvec4& k = fine.couplings[f];
                    sum += residual_at(fine, fx, fy);
                    // ½·Pᵀ A P with P piecewise constant: the children's diagonals less the couplings
                    // between unknown children of this cell; couplings to unknown children of a
                    // neighbouring cell add up to that cell's coupling.
                    diagonal += fine.system[f].w;
                    const bool left_unknown = fx > 0 && unknown(fx - 1, fy), right_unknown = unknown(fx + 1, fy);
                    const bool up_unknown = fy > 0 && unknown(fx, fy - 1), down_unknown = unknown(fx, fy + 1);
                    if (left_unknown) (i == 1 ? diagonal -= k.x : coupling.x += k.x);
                    if (right_unknown) (i == 0 ? diagonal -= k.y : coupling.y += k.y);
                    if (up_unknown) (j == 1 ? diagonal -= k.z : coupling.z += k.z);
                    if (down_unknown) (j == 0 ? diagonal -= k.w : coupling.w += k.w);
                }
            if (!any) continue;
            const size_t ci = c.index(x, y);
            c.system[ci] = glm::dvec4(sum, 0.5 * diagonal);
            c.couplings[ci] = 0.5 * coupling;
        }
    return c;
}

std::vector<glm::dvec3> prolong_correction(const Level& fine, const Level& coarse) {
    std::vector<glm::dvec3> out = fine.u;
    // A coarse index beyond the window reads as a zero correction (the finer levels' fixed pixels lie
    // there, or the frame's edge, where 0 under-corrects a little and the sweeps finish it).
    auto at = [&](int x, int y) {
        if (x < 0 || y < 0 || x >= int(coarse.width) || y >= int(coarse.height)) return glm::dvec3(0.0);
        return coarse.u[coarse.index(uint32_t(x), uint32_t(y))];
    };
    for (uint32_t y = 0; y < fine.height; ++y)
        for (uint32_t x = 0; x < fine.width; ++x) {
            const size_t i = fine.index(x, y);
            if (fine.system[i].w <= 0.0) continue;
            const int x0 = (int(x) - 1) >> 1, y0 = (int(y) - 1) >> 1;  // floor(x/2 − ¼)
            const double fx = (x & 1u) ? 0.75 : 0.25, fy = (y & 1u) ? 0.75 : 0.25;  // weights of x0, y0
            const glm::dvec3 top = fx * at(x0, y0) + (1.0 - fx) * at(x0 + 1, y0);
            const glm::dvec3 bottom = fx * at(x0, y0 + 1) + (1.0 - fx) * at(x0 + 1, y0 + 1);
            out[i] += fy * top + (1.0 - fy) * bottom;
        }
    return out;
}

namespace {

Level cycle(Level level, const std::vector<glm::uvec2>& sizes, size_t l, const PoissonParams& p) {
    auto sweeps = [&](uint32_t count) {
        for (uint32_t i = 0; i < count; ++i) level = jacobi_sweep(level, p.omega);
    };
    if (l + 1 == sizes.size()) {
        sweeps(p.coarsest_sweeps);
        return level;
    }
    sweeps(p.pre_sweeps);
    const Level coarse = cycle(restrict_residual(level, sizes[l + 1]), sizes, l + 1, p);
    level.u = prolong_correction(level, coarse);
    sweeps(p.post_sweeps);
    return level;
}

}  // namespace

std::vector<glm::dvec3> run_schedule(const System& system, const std::vector<glm::dvec3>& start,
                                     const PoissonParams& params) {
    Level level = system.level0;
    level.u = start;
    const std::vector<glm::uvec2> sizes = poisson_levels({level.width, level.height}, params.max_levels);
    for (uint32_t c = 0; c < params.cycles; ++c) level = cycle(std::move(level), sizes, 0, params);
    return level.u;
}

std::vector<glm::dvec3> warm_start(const System& system, const std::vector<glm::dvec3>& correction,
                                   const std::vector<bool>& valid) {
    std::vector<glm::dvec3> start = system.level0.u;
    for (size_t i = 0; i < start.size(); ++i)
        if (system.level0.system[i].w > 0.0) start[i] = system.source[i] + (valid[i] ? correction[i] : glm::dvec3(0.0));
    return start;
}

}  // namespace headon::poisson::reference
