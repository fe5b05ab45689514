#include "compute/synth/textures.h"

#include <algorithm>
#include <cmath>
#include <functional>

#include "compute/synth/noise.h"
#include "compute/synth/random.h"

namespace headon::synth {

namespace {

using Paint = std::function<glm::dvec3(const glm::dvec3& p, uint32_t triangle)>;

double smoothstep(double e0, double e1, double x) {
    const double t = std::clamp((x - e0) / (e1 - e0), 0.0, 1.0);
    return t * t * (3 - 2 * t);
}

glm::u8vec4 to_texel(const glm::dvec3& c) {
    const glm::dvec3 q = glm::clamp(c, 0.0, 1.0) * 255.0 + 0.5;
    return {uint8_t(q.x), uint8_t(q.y), uint8_t(q.z), 255};
}

// Rasterises triangles (render vertices) at their atlas UVs into `image`, calling `paint` at the
// interpolated rest position of every covered texel centre; marks covered texels in `covered`.
void paint_triangles(Image<glm::u8vec4>& image, std::vector<uint8_t>& covered, const std::vector<glm::uvec4>& triangles,
                     const std::vector<glm::vec2>& uvs, const std::function<glm::dvec3(uint32_t)>& position, const Paint& paint) {
    const double w = image.width, h = image.height;
    for (uint32_t t = 0; t < triangles.size(); ++t) {
        const glm::uvec4 tri = triangles[t];
        const glm::dvec2 a(uvs[tri.x].x * w, uvs[tri.x].y * h), b(uvs[tri.y].x * w, uvs[tri.y].y * h),
            c(uvs[tri.z].x * w, uvs[tri.z].y * h);
        const double area = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
        if (std::abs(area) < 1e-12) continue;
        const int x0 = std::max(0, int(std::floor(std::min({a.x, b.x, c.x})))), x1 = std::min(image.width - 1, int(std::ceil(std::max({a.x, b.x, c.x}))));
        const int y0 = std::max(0, int(std::floor(std::min({a.y, b.y, c.y})))), y1 = std::min(image.height - 1, int(std::ceil(std::max({a.y, b.y, c.y}))));
        const glm::dvec3 pa = position(tri.x), pb = position(tri.y), pc = position(tri.z);
        for (int y = y0; y <= y1; ++y)
            for (int x = x0; x <= x1; ++x) {
                const glm::dvec2 q(x + 0.5, y + 0.5);
                const double l1 = ((q.x - a.x) * (c.y - a.y) - (q.y - a.y) * (c.x - a.x)) / area;
                const double l2 = ((b.x - a.x) * (q.y - a.y) - (b.y - a.y) * (q.x - a.x)) / area;
                const double l0 = 1 - l1 - l2;
                constexpr double e = -1e-9;
                if (l0 < e || l1 < e || l2 < e) continue;
                image.at(x, y) = to_texel(paint(l0 * pa + l1 * pb + l2 * pc, t));
                covered[size_t(y) * image.width + x] = 1;
            }
    }
}

// Fills uncovered texels from covered 4-neighbours, `steps` times, then anything left with `fill`.
void dilate(Image<glm::u8vec4>& image, std::vector<uint8_t>& covered, int steps, glm::u8vec4 fill) {
    for (int s = 0; s < steps; ++s) {
        std::vector<uint8_t> next = covered;
        for (int y = 0; y < image.height; ++y)
            for (int x = 0; x < image.width; ++x) {
                if (covered[size_t(y) * image.width + x]) continue;
                glm::uvec4 sum(0);
                uint32_t n = 0;
                const int dx[4] = {1, -1, 0, 0}, dy[4] = {0, 0, 1, -1};
                for (int k = 0; k < 4; ++k) {
                    const int nx = x + dx[k], ny = y + dy[k];
                    if (!image.contains(nx, ny) || !covered[size_t(ny) * image.width + nx]) continue;
                    sum += glm::uvec4(image.at(nx, ny));
                    ++n;
                }
                if (n) {
                    image.at(x, y) = glm::u8vec4(sum / n);
                    next[size_t(y) * image.width + x] = 1;
                }
            }
        covered.swap(next);
    }
    for (size_t i = 0; i < covered.size(); ++i)
        if (!covered[i]) image.pixels[i] = fill;
}

// Distance from q to the segment ab, and the position t ∈ [0, 1] along it.
double segment_distance(const glm::dvec2& q, const glm::dvec2& a, const glm::dvec2& b, double& t) {
    const glm::dvec2 ab = b - a;
    t = std::clamp(glm::dot(q - a, ab) / glm::dot(ab, ab), 0.0, 1.0);
    return glm::length(q - (a + t * ab));
}

// Signed distance to a closed polygon in the x–y plane (negative inside).
double polygon_distance(const glm::dvec2& q, const std::vector<glm::dvec2>& poly) {
    double d = 1e9;
    bool inside = false;
    for (size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
        double t;
        d = std::min(d, segment_distance(q, poly[j], poly[i], t));
        if ((poly[i].y > q.y) != (poly[j].y > q.y) &&
            q.x < (poly[j].x - poly[i].x) * (q.y - poly[i].y) / (poly[j].y - poly[i].y) + poly[i].x)
            inside = !inside;
    }
    return inside ? -d : d;
}

struct FaceFeatures {
    std::vector<glm::dvec2> outer_lip;                 // landmarks 48–59, x–y
    std::array<std::vector<glm::dvec2>, 2> brows;      // 17–21 (right), 22–26 (left)
    std::array<std::vector<glm::dvec2>, 2> eyes;       // 36–41, 42–47: the lid margins
    std::array<glm::dvec2, 2> cheeks;
    glm::dvec2 nose;
    double front_z = 0;                                // points nearer the camera than this are "the face"
};

FaceFeatures face_features(const PosedFace& face) {
    const auto& lm = face.model().landmarks.multi_pie_68;
    auto at = [&](int i) { const glm::dvec3 p = face.rest(lm[size_t(i)]); return glm::dvec2(p.x, p.y); };
    FaceFeatures f;
    for (int i = 48; i <= 59; ++i) f.outer_lip.push_back(at(i));
    for (int i = 17; i <= 21; ++i) f.brows[0].push_back(at(i));
    for (int i = 22; i <= 26; ++i) f.brows[1].push_back(at(i));
    for (int i = 36; i <= 41; ++i) f.eyes[0].push_back(at(i));
    for (int i = 42; i <= 47; ++i) f.eyes[1].push_back(at(i));
    f.cheeks = {0.5 * (at(2) + at(31)) + glm::dvec2(0.0, -0.008), 0.5 * (at(14) + at(35)) + glm::dvec2(0.0, -0.008)};
    f.nose = at(30);
    f.front_z = face.rest(lm[0]).z;  // the jaw's side: nearer points are on the face's front
    return f;
}

// How much brow covers q (0…1): within a half-width that thins from the inner end outward.
double brow_density(const FaceFeatures& f, const glm::dvec2& q, uint64_t seed) {
    double best = 0;
    for (int side = 0; side < 2; ++side) {
        const auto& b = f.brows[size_t(side)];
        for (size_t i = 0; i + 1 < b.size(); ++i) {
            double t;
            // The landmarks follow the brow's lower-middle; the hair sits about 1.5 mm above them.
            const glm::dvec2 lift(0.0, -0.0015);
            const double d = segment_distance(q, b[i] + lift, b[i + 1] + lift, t);
            const double along = (double(i) + t) / double(b.size() - 1);  // 0 at the outer end for the right brow
            const double inner = side == 0 ? along : 1.0 - along;
            const double half_width = 0.0018 + 0.0022 * inner;
            best = std::max(best, 1.0 - smoothstep(half_width * 0.6, half_width, d));
        }
    }
    const double strands = 0.75 + 0.25 * value_noise(seed, glm::dvec3(q.x * 2500, q.y * 600, 0.0));
    return best * strands;
}

}  // namespace

ActorTextures paint_textures(const Actor& actor, const ActorGeometry& g, const PosedFace& face, int scale_down) {
    const face::FaceModel& model = face.model();
    ActorTextures out;
    const uint64_t seed = hash(actor.seed, stream_texture);
    const FaceFeatures features = face_features(face);
    auto rest = [&](uint32_t v) { return face.rest(v); };
    const int s = std::max(1, scale_down);

    // Region of a render vertex (the first region of the topology group containing it).
    auto region_of = [&](uint32_t render_vertex) -> std::string {
        const uint32_t m = model.source_vertex[render_vertex];
        for (const auto& r : model.regions)
            if (r.group == "topology" && m >= r.vertex_begin && m < r.vertex_end) return r.name;
        return "";
    };

    const double brow_y = g.brow_y, centre_z = g.head_centre_z;

    // Skin, lips, brows, eye and mouth sockets, scalp hair.
    {
        out.skin = Image<glm::u8vec4>(2048 / s, 1024 / s);
        std::vector<uint8_t> covered(out.skin.pixels.size(), 0);
        const auto& tris = g.parts[size_t(Part::skin)];
        std::vector<uint8_t> kind(tris.size(), 0);  // 0 skin, 1 mouth socket, 2 eye socket
        for (size_t t = 0; t < tris.size(); ++t) {
            const std::string r = region_of(tris[t].x);
            kind[t] = r == "mouth_socket" ? 1 : (r.rfind("eye_socket", 0) == 0 ? 2 : 0);
        }
        const glm::dvec3 tone = actor.skin.tone;
        paint_triangles(out.skin, covered, tris, g.atlas_uvs, rest, [&](const glm::dvec3& p, uint32_t t) -> glm::dvec3 {
            if (kind[t] == 1) return glm::dvec3(0.30, 0.09, 0.09) * (0.9 + 0.1 * value_noise(seed + 11, p * 300.0));
            const glm::dvec3 q = tone * (1.0 + actor.skin.variation * fractal_noise(seed + 1, p * 45.0, 4)) *
                                 (1.0 + 0.03 * value_noise(seed + 2, p * 900.0));
            if (kind[t] == 2) return q * glm::dvec3(0.82, 0.6, 0.58);
            glm::dvec3 c = q;
            const glm::dvec2 xy(p.x, p.y);
            const bool front = p.z < features.front_z;
            // Redness on cheeks and nose.
            double red = 0;
            for (const auto& ch : features.cheeks) red = std::max(red, std::exp(-glm::dot(xy - ch, xy - ch) / (2 * 0.018 * 0.018)));
            red = std::max(red, 0.7 * std::exp(-glm::dot(xy - features.nose, xy - features.nose) / (2 * 0.01 * 0.01)));
            if (front) c *= glm::dvec3(1.0 + 0.6 * actor.skin.redness * red, 1.0 - actor.skin.redness * red, 1.0 - actor.skin.redness * red);
            // Lips.
            if (front) {
                const double d = polygon_distance(xy, features.outer_lip);
                const double lip = 1.0 - smoothstep(-0.0004, 0.0008, d);
                c = glm::mix(c, actor.skin.lip * (1.0 + 0.05 * value_noise(seed + 3, p * 1500.0)), lip);
                // The lid margins: a thin dark line where the lashes grow (the upper lid's heavier).
                for (const auto& eye : features.eyes) {
                    const double d = std::abs(polygon_distance(xy, eye));
                    const double upper = xy.y < 0.5 * (eye[1].y + eye[4].y) ? 1.0 : 0.5;
                    c = glm::mix(c, actor.hair.colour * 0.7, 0.75 * upper * (1.0 - smoothstep(0.0004, 0.0012, d)));
                }
                const double brow = front ? brow_density(features, xy, seed + 4) : 0.0;
                c = glm::mix(c, actor.hair.colour * 1.2, 0.85 * brow);
            }
            // Scalp: hair colour with strands (noise stretched along the head's vertical lines).
            const double m = hair_mask(actor, p, brow_y, centre_z);
            if (m > 0) {
                const double theta = std::atan2(p.x, -(p.z - centre_z));
                const double strands = fractal_noise(seed + 5, glm::dvec3(theta * 60.0, p.y * 25.0, 0.0), 3);
                c = glm::mix(c, actor.hair.colour * (1.0 + actor.hair.strand_contrast * strands), m);
            }
            return c;
        });
        dilate(out.skin, covered, 6, to_texel(tone));
    }

    // Mouth interior: tongue and gums pink-red, teeth off-white, darker toward the back.
    {
        out.mouth = Image<glm::u8vec4>(1024 / s, 512 / s);
        std::vector<uint8_t> covered(out.mouth.pixels.size(), 0);
        const auto& tris = g.parts[size_t(Part::mouth)];
        std::vector<uint8_t> teeth(tris.size(), 0);
        for (size_t t = 0; t < tris.size(); ++t) teeth[t] = region_of(tris[t].x) == "teeth";
        paint_triangles(out.mouth, covered, tris, g.atlas_uvs, rest, [&](const glm::dvec3& p, uint32_t t) -> glm::dvec3 {
            const double back = smoothstep(-0.10, -0.05, p.z);  // deeper in the mouth: darker
            const glm::dvec3 c = teeth[t] ? glm::dvec3(0.86, 0.83, 0.74) : glm::dvec3(0.70, 0.30, 0.30);
            return c * (1.0 - 0.5 * back) * (1.0 + 0.04 * value_noise(seed + 7, p * 600.0));
        });
        dilate(out.mouth, covered, 6, glm::u8vec4(150, 70, 70, 255));
    }
    // Eyes: sclera, iris with radial fibres and a dark limbus, pupil, by the angle from the axis.
    // One texture per eye, each painted from its own eyeball's shell and rig: the two share ICT's
    // UV layout, but their axes diverge, so one eye's texture would put the other's iris off axis.
    for (int e = 0; e < 2; ++e) {
        Image<glm::u8vec4>& image = out.eyes[size_t(e)];
        image = Image<glm::u8vec4>(512 / s, 512 / s);
        std::vector<uint8_t> covered(image.pixels.size(), 0);
        const EyeRig& eye = g.eyes[size_t(e)];
        const glm::dvec3 side = glm::normalize(glm::cross(eye.axis, glm::dvec3(0, 1, 0)));
        const glm::dvec3 up = glm::cross(side, eye.axis);
        paint_triangles(image, covered, g.parts[size_t(e == 0 ? Part::eye_left : Part::eye_right)], g.atlas_uvs, rest,
                        [&](const glm::dvec3& p, uint32_t) -> glm::dvec3 {
                            const glm::dvec3 d = glm::normalize(p - eye.centre);
                            const double angle = std::acos(std::clamp(glm::dot(d, eye.axis), -1.0, 1.0)) * 180.0 / M_PI;
                            const double azimuth = std::atan2(glm::dot(d, up), glm::dot(d, side));
                            const glm::dvec3 sclera = glm::dvec3(0.80, 0.77, 0.72) * (1.0 - 0.15 * smoothstep(50.0, 90.0, angle)) +
                                                      glm::dvec3(0.05, -0.03, -0.03) * smoothstep(40.0, 80.0, angle);
                            const double fibres = value_noise(seed + 8, glm::dvec3(azimuth * 40.0, angle * 0.6, 0.0));
                            glm::dvec3 iris = actor.eyes.iris * (1.0 + 0.35 * fibres) *
                                              (1.0 - 0.45 * smoothstep(actor.eyes.iris_radius_deg - 5.0, actor.eyes.iris_radius_deg, angle));
                            iris = glm::mix(iris, actor.eyes.iris * 1.6, 0.3 * (1.0 - smoothstep(actor.eyes.pupil_radius_deg, actor.eyes.pupil_radius_deg + 6.0, angle)));
                            const glm::dvec3 pupil(0.015, 0.012, 0.012);
                            glm::dvec3 c = glm::mix(iris, sclera, smoothstep(actor.eyes.iris_radius_deg - 1.0, actor.eyes.iris_radius_deg + 1.0, angle));
                            return glm::mix(pupil, c, smoothstep(actor.eyes.pupil_radius_deg - 1.0, actor.eyes.pupil_radius_deg + 1.0, angle));
                        });
        dilate(image, covered, 8, glm::u8vec4(200, 195, 185, 255));
    }
    out.lashes = Image<glm::u8vec4>(8, 8, to_texel(actor.hair.colour * 0.6));

    // Body: the lower neck in skin, then clothing below a collar line; stripes if any.
    {
        const int w = 512 / s, h = 512 / s;
        out.body = Image<glm::u8vec4>(w, h);
        const BodyMesh& body = g.body;
        const double length = 0.6;  // about the body's length in metres, for stripe spacing
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
                const double u = (x + 0.5) / w, v = (y + 0.5) / h;
                const double front = std::cos(2 * M_PI * (u - 0.5));  // 1 in front, −1 at the back
                // The clothing starts where the ICT mesh's neck ends (ring 0: low in front, higher at
                // the sides and back, a natural crew neckline); a V-neck dips in front.
                double collar = body.ring_v[0] + 0.004;
                if (actor.body.collar == 1) collar += 0.12 * std::pow(std::max(0.0, front), 12.0);  // V-neck
                if (actor.body.collar == 2) collar -= 0.01;
                const glm::dvec3 p(u * 8.0, v * 8.0, 0.0);
                const glm::dvec3 skin = actor.skin.tone * (1.0 + actor.skin.variation * fractal_noise(seed + 1, p * 3.0, 3));
                glm::dvec3 cloth = actor.body.clothing * (1.0 + 0.06 * fractal_noise(seed + 9, glm::dvec3(u * 60, v * 60, 0), 3));
                if (actor.body.stripe_period_m > 0 && std::fmod(v * length, actor.body.stripe_period_m) < 0.35 * actor.body.stripe_period_m)
                    cloth = actor.body.clothing_accent;
                const double band = actor.body.collar == 2 ? 0.025 : 0.01;
                if (v > collar && v < collar + band) cloth = actor.body.clothing_accent * 0.9;
                // Folds: a soft darkening along the sides and under the chest.
                cloth *= 1.0 - 0.12 * std::pow(std::abs(std::sin(2 * M_PI * u)), 6.0);
                out.body.at(x, y) = to_texel(v < collar ? skin : cloth);
            }
    }
    // Background wall.
    {
        const int w = 512 / s, h = 384 / s;
        out.background = Image<glm::u8vec4>(w, h);
        const BackgroundParams& bg = actor.background;
        const double picture_u = bg.picture_u;
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
                const double u = (x + 0.5) / w, v = (y + 0.5) / h;
                glm::dvec3 c = bg.wall * (1.05 - 0.15 * v) * (1.0 + 0.05 * fractal_noise(seed + 10, glm::dvec3(u * 12, v * 9, 0), 4));
                if (bg.pattern == 1 && std::fmod(u * 7.0, 1.0) < 0.06) c = bg.accent;
                if (bg.pattern == 2 && (std::fmod(u * 10.0, 1.0) < 0.03 || std::fmod(v * 7.5, 1.0) < 0.04)) c = bg.accent;
                // A framed picture on the wall, off to one side.
                const double fx = (u - picture_u) / 0.1, fy = (v - 0.3) / 0.12;
                if (std::abs(fx) < 1 && std::abs(fy) < 1)
                    c = std::max(std::abs(fx), std::abs(fy)) > 0.85 ? glm::dvec3(0.15, 0.1, 0.06)
                                                                   : glm::dvec3(0.25 + 0.2 * v, 0.35, 0.45 - 0.2 * u);
                out.background.at(x, y) = to_texel(c);
            }
    }
    return out;
}

}  // namespace headon::synth
