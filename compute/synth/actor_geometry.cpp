#include "compute/synth/actor_geometry.h"

#include <algorithm>
#include <cmath>
#include <map>

#include <glm/gtc/matrix_transform.hpp>

#include "compute/face/blendshape_reference.h"

namespace headon::synth {

namespace {

double smoothstep(double e0, double e1, double x) {
    const double t = std::clamp((x - e0) / (e1 - e0), 0.0, 1.0);
    return t * t * (3 - 2 * t);
}

const char* const k_skin_regions[] = {"face", "head_and_neck", "mouth_socket", "eye_socket_left", "eye_socket_right"};

std::vector<const face::FaceRegion*> regions_of(const face::FaceModel& model, Part part) {
    std::vector<const char*> names;
    switch (part) {
        case Part::skin: names.assign(std::begin(k_skin_regions), std::end(k_skin_regions)); break;
        case Part::mouth: names = {"gums_and_tongue", "teeth"}; break;
        // ICT's eyeball is two nested layers sharing one UV layout: the outer shell ("sclera_*":
        // the white with the cornea's bulge, meant to be transparent over the iris) and an inner
        // layer carrying the iris ("iris_*"), whose UVs crowd its front into most of the square.
        // Drawn opaque, the outer shell hides the inner layer, so only the shell is drawn; painting
        // both into one texture let the inner layer's iris overwrite the shell's white.
        case Part::eye_left: names = {"sclera_left"}; break;
        case Part::eye_right: names = {"sclera_right"}; break;
        // ICT's eyelashes are cards meant for an alpha texture; drawn opaque they read as thick
        // black eyeliner over half the eye, so the part stays empty (the lid margin is painted).
        case Part::lashes: break;
    }
    std::vector<const face::FaceRegion*> out;
    for (const char* n : names)
        if (const face::FaceRegion* r = model.region(n)) out.push_back(r);
    return out;
}

// Least-squares sphere through points: |p|² = 2 c·p + (r² − |c|²), linear in (c, d).
void fit_sphere(const std::vector<glm::dvec3>& points, glm::dvec3& centre, double& radius) {
    glm::dmat4 a(0.0);
    glm::dvec4 b(0.0);
    for (const auto& p : points) {
        const glm::dvec4 row(2 * p.x, 2 * p.y, 2 * p.z, 1.0);
        a += glm::outerProduct(row, row);
        b += row * glm::dot(p, p);
    }
    const glm::dvec4 x = glm::inverse(a) * b;
    centre = glm::dvec3(x);
    radius = std::sqrt(std::max(0.0, x.w + glm::dot(centre, centre)));
}

// The rig of one eyeball, from its outer shell (the drawn surface): the sphere through it, the
// optical axis through the cornea's cap (the shell's vertices within 0.5 mm of its farthest front
// point; ICT's iris layer is centred on it) and the pupil on the cornea apex along that axis.
EyeRig make_eye(const face::FaceModel& model, const PosedFace& face, const char* sclera) {
    EyeRig eye;
    std::vector<glm::dvec3> points;
    const face::FaceRegion* s = model.region(sclera);
    for (uint32_t v = s->vertex_begin; v < s->vertex_end; ++v) points.push_back(face.rest(v));
    fit_sphere(points, eye.centre, eye.radius);
    double apex = 0;  // the cornea stands out of the front of the shell (the face looks toward −z)
    for (const glm::dvec3& p : points)
        if (p.z < eye.centre.z) apex = std::max(apex, glm::length(p - eye.centre));
    glm::dvec3 cap(0.0);
    for (const glm::dvec3& p : points)
        if (p.z < eye.centre.z && glm::length(p - eye.centre) > apex - 0.0005) cap += glm::normalize(p - eye.centre);
    eye.axis = glm::normalize(cap);
    double front = 0;
    for (uint32_t v = s->vertex_begin; v < s->vertex_end; ++v) front = std::max(front, glm::dot(face.rest(v) - eye.centre, eye.axis));
    eye.pupil_rest = eye.centre + eye.axis * front;
    const glm::dvec3 forward(0.0, 0.0, -1.0), cross = glm::cross(eye.axis, forward);
    const double angle = std::atan2(glm::length(cross), glm::dot(eye.axis, forward));
    if (glm::length(cross) > 1e-12) eye.to_forward = glm::dmat3(glm::rotate(glm::dmat4(1.0), angle, glm::normalize(cross)));
    return eye;
}

// The open boundary of the skin part (the bottom of the neck), as model vertices.
std::vector<uint32_t> skin_boundary(const face::FaceModel& model) {
    std::map<std::pair<uint32_t, uint32_t>, int> edges;
    for (const face::FaceRegion* r : regions_of(model, Part::skin))
        for (uint32_t t = r->triangle_begin; t < r->triangle_end; ++t)
            for (int c = 0; c < 3; ++c) {
                const uint32_t a = model.source_vertex[model.triangles[t][c]];
                const uint32_t b = model.source_vertex[model.triangles[t][(c + 1) % 3]];
                ++edges[{std::min(a, b), std::max(a, b)}];
            }
    std::vector<uint32_t> out;
    for (const auto& [e, n] : edges)
        if (n == 1) out.push_back(e.first), out.push_back(e.second);
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
}

double superellipse(double c, double exponent) { return (c < 0 ? -1.0 : 1.0) * std::pow(std::abs(c), 2.0 / exponent); }

BodyMesh make_body(const Actor& actor, const face::FaceModel& model, const PosedFace& face) {
    BodyMesh body;
    std::vector<uint32_t> loop = skin_boundary(model);
    glm::dvec3 centre(0.0);
    for (uint32_t v : loop) centre += face.rest(v);
    centre /= double(loop.size());
    auto angle = [&](uint32_t v) {
        const glm::dvec3 p = face.rest(v) - centre;
        return std::atan2(p.x, -p.z);  // 0 in front (−z), ±π at the back
    };
    std::sort(loop.begin(), loop.end(), [&](uint32_t a, uint32_t b) { return angle(a) < angle(b); });
    loop.push_back(loop.front());  // the seam column
    body.columns = uint32_t(loop.size());
    body.top_source = loop;

    const double a = actor.body.shoulder_half_width_m, b = actor.body.chest_half_depth_m;
    const double zc = centre.z + 0.01;
    constexpr uint32_t k_shoulder = 10, k_torso = 12;
    body.rings = 1 + k_shoulder + k_torso;
    const double torso_length = 0.45;
    for (uint32_t k = 0; k < body.rings; ++k) {
        for (uint32_t c = 0; c < body.columns; ++c) {
            const glm::dvec3 p0 = face.rest(loop[c]);
            const double phi = c + 1 == body.columns ? angle(loop[0]) + 2 * M_PI : angle(loop[c]);
            const double s = std::sin(phi), co = std::cos(phi);
            // The shoulder ring: a rounded box; the shoulders' tops lie lower at the sides than the chest's front.
            const glm::dvec3 shoulder(a * superellipse(s, 2.6), std::max(p0.y + 0.02, 0.205) + 0.06 * co * co,
                                      zc - b * superellipse(co, 2.6));
            glm::dvec3 p;
            if (k <= k_shoulder) {
                // Over the shoulders the surface leaves the neck outward, then turns down; over the
                // chest and back it goes down first: the easing of the two directions swaps with
                // the side (sin² φ), so the front has no shelf.
                const double t = double(k) / k_shoulder, side = s * s;
                const double fast = std::sin(t * M_PI / 2), slow = 1 - std::cos(t * M_PI / 2);
                const double h = side * fast + (1 - side) * slow, v = side * slow + (1 - side) * fast;
                p = glm::dvec3(p0.x + (shoulder.x - p0.x) * h, p0.y + (shoulder.y - p0.y) * v, p0.z + (shoulder.z - p0.z) * h);
            } else {
                const double t = double(k - k_shoulder) / k_torso;
                const double wa = a * (1 - 0.08 * t), wb = b * (1 + 0.06 * std::sin(M_PI * std::min(1.0, 1.5 * t)));
                p = glm::dvec3(wa * superellipse(s, 2.6), shoulder.y + torso_length * t, zc - wb * superellipse(co, 2.6));
            }
            body.rest.push_back(p);
            const double tw = double(k) / k_shoulder;
            const double w_head = std::max(0.0, 1.0 - 1.6 * tw), w_torso = std::clamp(1.6 * tw - 0.6, 0.0, 1.0);
            body.weights.emplace_back(w_torso, 1.0 - w_head - w_torso, w_head);
        }
    }
    // v by arc length down the front column, u around from the back seam.
    double length = 0;
    body.ring_v.push_back(0);
    const uint32_t front = body.columns / 2;
    for (uint32_t k = 1; k < body.rings; ++k) {
        length += glm::length(body.rest[k * body.columns + front] - body.rest[(k - 1) * body.columns + front]);
        body.ring_v.push_back(length);
    }
    for (double& v : body.ring_v) v /= length;
    for (uint32_t k = 0; k < body.rings; ++k)
        for (uint32_t c = 0; c < body.columns; ++c) body.uvs.emplace_back(float(c) / float(body.columns - 1), float(body.ring_v[k]));
    for (uint32_t k = 0; k + 1 < body.rings; ++k)
        for (uint32_t c = 0; c + 1 < body.columns; ++c) {
            const uint32_t i0 = k * body.columns + c, i1 = i0 + 1, i2 = i0 + body.columns, i3 = i2 + 1;
            body.triangles.emplace_back(i0, i2, i1, 0u);
            body.triangles.emplace_back(i1, i2, i3, 0u);
        }
    return body;
}

Background make_background(const Actor& actor, const Intrinsics& k) {
    Background bg;
    const double z = actor.background.distance_m;
    const double hw = 1.25 * z * std::max(k.cx, k.width - k.cx) / k.fx, hh = 1.25 * z * std::max(k.cy, k.height - k.cy) / k.fy;
    constexpr int n = 4;  // a small grid, so no triangle spans the whole view
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) {
            const double u = double(i) / n, v = double(j) / n;
            bg.positions.emplace_back(float(-hw + 2 * hw * u), float(-hh + 2 * hh * v), float(z), 1.0f);
            bg.uvs.emplace_back(float(u), float(v));
        }
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            const uint32_t i0 = uint32_t(j * (n + 1) + i), i1 = i0 + 1, i2 = i0 + n + 1, i3 = i2 + 1;
            bg.triangles.emplace_back(i0, i2, i1, 0u);
            bg.triangles.emplace_back(i1, i2, i3, 0u);
        }
    return bg;
}

}  // namespace

PosedFace::PosedFace(const face::FaceModel& model, std::span<const float> identity) : m_model(&model) {
    std::vector<double> c(model.target_count(), 0.0);
    for (size_t i = 0; i < identity.size() && i < model.identity_count; ++i) c[i] = identity[i];
    m_rest = face::reference::evaluate(model, c);
}

glm::dvec3 PosedFace::position(uint32_t v, std::span<const float> expression) const {
    glm::dvec3 p = m_rest[v];
    for (size_t j = 0; j < expression.size() && j < m_model->expression_count; ++j)
        if (expression[j] != 0.0f) p += double(expression[j]) * m_model->delta(m_model->identity_count + uint32_t(j), v);
    return p;
}

glm::uvec2 part_tiles(Part part) {
    switch (part) {
        case Part::skin: return {0, 2};
        case Part::mouth: return {2, 2};
        case Part::eye_left:
        case Part::eye_right: return {0, 1};
        case Part::lashes: return {6, 1};
    }
    return {0, 1};
}

glm::dmat4 eye_pose(const EyeRig& eye, const glm::dmat4& head, const glm::dmat3& gaze) {
    return head * glm::translate(glm::dmat4(1.0), eye.centre) * glm::dmat4(gaze) * glm::dmat4(eye.to_forward) *
           glm::translate(glm::dmat4(1.0), -eye.centre);
}

double hair_mask(const Actor& actor, const glm::dvec3& p, double brow_y, double centre_z) {
    const double theta = std::atan2(p.x, -(p.z - centre_z));
    const double c = std::cos(theta);
    const double y_front = brow_y - actor.hair.hairline_m;
    const double y_side = -0.062 + actor.hair.sideburn_m;
    const double y_back = 0.05;
    const double y_line = c >= 0 ? y_side + (y_front - y_side) * std::pow(c, 0.7) : y_side + (y_back - y_side) * std::pow(-c, 0.8);
    return smoothstep(0.0, 0.012, y_line - p.y);
}

ActorGeometry build_actor_geometry(const Actor& actor, const PosedFace& face, const Intrinsics& camera) {
    const face::FaceModel& model = face.model();
    ActorGeometry g;
    g.atlas_uvs.assign(model.vertex_count(), glm::vec2(0.0f));
    std::vector<bool> in_skin(model.vertex_count(), false);
    for (size_t p = 0; p < k_part_count; ++p) {
        const Part part = Part(p);
        const glm::uvec2 tiles = part_tiles(part);
        for (const face::FaceRegion* r : regions_of(model, part))
            for (uint32_t t = r->triangle_begin; t < r->triangle_end; ++t) {
                const glm::uvec3 tri = model.triangles[t];
                g.parts[p].emplace_back(tri, 0u);
                for (int c = 0; c < 3; ++c) {
                    const glm::vec2 uv = model.uvs[tri[c]];
                    g.atlas_uvs[tri[c]] = glm::vec2((uv.x - float(tiles.x)) / float(tiles.y), uv.y);
                    if (part == Part::skin) in_skin[tri[c]] = true;
                }
            }
    }
    g.eyes[0] = make_eye(model, face, "sclera_left");
    g.eyes[1] = make_eye(model, face, "sclera_right");

    // Hairline model inputs: the brows' height and the head's front-back centre.
    double brow_y = 0;
    for (int i = 17; i <= 26; ++i) brow_y += face.rest(model.landmarks.multi_pie_68[size_t(i)]).y / 10.0;
    double z_min = 1e9, z_max = -1e9;
    for (uint32_t v = 0; v < model.vertex_count(); ++v)
        if (in_skin[v] && face.rest(v).y < -0.06) z_min = std::min(z_min, face.rest(v).z), z_max = std::max(z_max, face.rest(v).z);
    const double centre_z = 0.5 * (z_min + z_max);
    g.brow_y = brow_y;
    g.head_centre_z = centre_z;
    g.hair_mask.assign(model.vertex_count(), 0.0);
    const face::FaceRegion* face_region = model.region("face");
    const face::FaceRegion* head_region = model.region("head_and_neck");
    for (uint32_t v = 0; v < model.vertex_count(); ++v) {
        const uint32_t m = model.source_vertex[v];
        const bool scalp = (m >= face_region->vertex_begin && m < face_region->vertex_end) ||
                           (m >= head_region->vertex_begin && m < head_region->vertex_end);
        if (scalp) g.hair_mask[v] = hair_mask(actor, face.rest(v), brow_y, centre_z);
    }

    // The hair shell over every skin triangle that touches the scalp.
    std::vector<glm::dvec3> rest(model.vertex_count());
    for (uint32_t v = 0; v < model.vertex_count(); ++v) rest[v] = face.rest(v);
    const std::vector<glm::dvec3> normals = face::reference::vertex_normals(model, rest);
    std::vector<int64_t> shell_index(model.vertex_count(), -1);
    for (const glm::uvec4& t : g.parts[size_t(Part::skin)]) {
        if (std::max({g.hair_mask[t.x], g.hair_mask[t.y], g.hair_mask[t.z]}) < 0.02) continue;
        glm::uvec4 shell(0u);
        for (int c = 0; c < 3; ++c) {
            const uint32_t v = t[c];
            if (shell_index[v] < 0) {
                shell_index[v] = int64_t(g.hair.source.size());
                g.hair.source.push_back(v);
                const double crown = smoothstep(-0.06, -0.12, face.rest(v).y);
                g.hair.offset_m.push_back(0.0015 + actor.hair.thickness_m * smoothstep(0.0, 1.0, g.hair_mask[v]) * (0.7 + 0.3 * crown));
                g.hair.rest_normal.push_back(normals[v]);
                g.hair.uvs.push_back(g.atlas_uvs[v]);
            }
            shell[c] = uint32_t(shell_index[v]);
        }
        g.hair.triangles.push_back(shell);
    }
    g.body = make_body(actor, model, face);
    g.background = make_background(actor, camera);
    return g;
}

void vertex_normals(std::span<const glm::vec4> positions, std::span<const glm::uvec4> triangles,
                    std::vector<glm::vec4>& normals) {
    std::vector<glm::dvec3> sum(positions.size(), glm::dvec3(0.0));
    for (const glm::uvec4& t : triangles) {
        const glm::dvec3 a(positions[t.x]), b(positions[t.y]), c(positions[t.z]);
        const glm::dvec3 n = glm::cross(b - a, c - a);
        sum[t.x] += n, sum[t.y] += n, sum[t.z] += n;
    }
    normals.resize(positions.size());
    for (size_t i = 0; i < sum.size(); ++i) {
        const double len = glm::length(sum[i]);
        normals[i] = len > 0 ? glm::vec4(glm::vec3(sum[i] / len), 0.0f) : glm::vec4(0.0f);
    }
}

void pose_hair(const HairShell& hair, const PosedFace& face, std::span<const float> expression, const glm::dmat4& head,
               std::vector<glm::vec4>& positions, std::vector<glm::vec4>& normals) {
    positions.resize(hair.source.size());
    for (size_t i = 0; i < hair.source.size(); ++i) {
        const glm::dvec3 p = face.position(hair.source[i], expression) + hair.rest_normal[i] * hair.offset_m[i];
        positions[i] = glm::vec4(glm::vec3(head * glm::dvec4(p, 1.0)), 1.0f);
    }
    vertex_normals(positions, hair.triangles, normals);
}

void pose_body(const BodyMesh& body, const PosedFace& face, std::span<const float> expression, const BonePoses& bones,
               std::vector<glm::vec4>& positions, std::vector<glm::vec4>& normals) {
    positions.resize(body.rest.size());
    for (uint32_t c = 0; c < body.columns; ++c) {
        const glm::dvec3 p = face.position(body.top_source[c], expression);
        positions[c] = glm::vec4(glm::vec3(bones.head * glm::dvec4(p, 1.0)), 1.0f);
    }
    for (size_t i = body.columns; i < body.rest.size(); ++i) {
        const glm::dvec4 r(body.rest[i], 1.0);
        const glm::dvec3 w = body.weights[i];
        const glm::dvec4 p = w.x * (bones.torso * r) + w.y * (bones.neck * r) + w.z * (bones.head * r);
        positions[i] = glm::vec4(glm::vec3(p), 1.0f);
    }
    vertex_normals(positions, body.triangles, normals);
}

}  // namespace headon::synth
