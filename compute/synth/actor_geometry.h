#pragma once
// The geometry of a synthetic actor, in the head model's frame at rest (docs/formats.md "face
// model": metres, x right, y down, z forward, the face looking toward −z), built once per actor:
//
// - the ICT head split into parts drawn separately: skin (face, head and neck, mouth and eye
//   sockets), mouth interior (gums, tongue, teeth), the two eyeballs (posed on their own to gaze).
//   ICT's transparent overlays (lacrimal fluid, eye blend, eye occlusion) and its eyelash cards
//   are not drawn (Part::lashes is empty: opaque, the cards would read as black eyeliner);
// - atlas UVs per render vertex: ICT lays parts out in UV tiles u ∈ [k, k+1) (face 0, head and
//   neck 1, gums 2, teeth 3, eyelashes 6; the eyeballs reuse tile 0, both with the same layout);
//   each part's texture holds its tiles side by side (textures.h);
// - the eyeballs: of ICT's two nested layers (an outer shell with the cornea's bulge, an inner
//   iris layer meant to be seen through it) only the outer shell is drawn, opaque (it hides the
//   inner one), and painted white, iris and pupil by the angle from its own axis (textures.h);
// - the eye rig: each eyeball's centre (sphere fit), radius, axis through the cornea's cap and the
//   rest pupil (the cornea apex);
// - a hair shell: the scalp's skin triangles offset outward along the rest normals;
// - the upper body: rings from the ICT mesh's open neck boundary (so head and body join without a
//   gap) over the shoulders down the torso, skinned to a torso/neck/head skeleton;
// - the background wall, a textured plane.
//
// The face part is evaluated on the GPU (face::add_face_evaluation); the small dynamic parts (hair
// shell, body) and the ground-truth points (landmarks, pupils) are evaluated here on the CPU from
// the same model: PosedFace::position is the CPU form of the blendshape sum for single vertices.
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "compute/face/face_model.h"
#include "compute/synth/actor.h"
#include "engine/util/camera.h"

namespace headon::synth {

enum class Part : uint8_t { skin, mouth, eye_left, eye_right, lashes };
inline constexpr size_t k_part_count = 5;

// neutral + Σ identity Δ at every render vertex, in double; expressions added per vertex on demand.
class PosedFace {
public:
    PosedFace(const face::FaceModel& model, std::span<const float> identity);
    const glm::dvec3& rest(uint32_t render_vertex) const { return m_rest[render_vertex]; }
    // rest + Σ_j expression[j] Δ_{identity_count + j}: the model at these weights (head frame).
    glm::dvec3 position(uint32_t render_vertex, std::span<const float> expression) const;
    const face::FaceModel& model() const { return *m_model; }

private:
    const face::FaceModel* m_model;
    std::vector<glm::dvec3> m_rest;
};

struct EyeRig {
    glm::dvec3 centre{};      // head frame, rest
    double radius = 0;
    glm::dvec3 pupil_rest{};  // the cornea apex on the rest optical axis
    glm::dvec3 axis{};        // unit, rest optical axis through the cornea: ICT's eyes diverge, ~7° outward of −z each
    // Turns `axis` onto −z about the centre, so that gaze (0, 0) looks straight ahead with both eyes:
    // eye pose = head · T(centre) · gaze_rotation · to_forward · T(−centre).
    glm::dmat3 to_forward{1.0};
};

struct HairShell {
    std::vector<uint32_t> source;       // render vertex of the skin under each shell vertex
    std::vector<double> offset_m;       // along the rest normal
    std::vector<glm::dvec3> rest_normal;
    std::vector<glm::uvec4> triangles;  // shell vertex indices
    std::vector<glm::vec2> uvs;         // the skin atlas UVs of the sources
};

// Joints of the skeleton, head frame at rest. The torso frame has the head frame's axes and its
// origin at `torso`; rotations of the neck and head turn about `neck` and `head`.
struct Skeleton {
    glm::dvec3 torso{0.0, 0.30, 0.02};
    glm::dvec3 neck{0.0, 0.13, 0.03};
    glm::dvec3 head{0.0, 0.03, 0.01};
};

struct BodyMesh {
    uint32_t columns = 0, rings = 0;              // vertex (r, c) = r · columns + c; column `columns − 1` duplicates 0 (UV seam)
    std::vector<uint32_t> top_source;             // per column: the ICT boundary render vertex of ring 0
    std::vector<glm::dvec3> rest;                 // rest positions (ring 0 taken from the posed face per frame)
    std::vector<glm::dvec3> weights;              // per vertex: (torso, neck, head) skinning weights, sum 1
    std::vector<glm::uvec4> triangles;
    std::vector<glm::vec2> uvs;                   // u around (0 front-left … 1), v down the body
    std::vector<double> ring_v;                   // v of each ring (for the texture's collar line)
};

struct Background {
    std::vector<glm::vec4> positions;  // camera frame (the camera is the world)
    std::vector<glm::uvec4> triangles;
    std::vector<glm::vec2> uvs;
};

struct ActorGeometry {
    std::array<std::vector<glm::uvec4>, k_part_count> parts;  // render-vertex triangles per Part
    std::vector<glm::vec2> atlas_uvs;                          // per render vertex
    std::array<EyeRig, 2> eyes;                                // 0 left (the subject's, +x), 1 right
    HairShell hair;
    Skeleton skeleton;
    BodyMesh body;
    Background background;
    std::vector<double> hair_mask;  // per render vertex, 0…1 (textures paint the scalp with it)
    double brow_y = 0;              // the hairline model's inputs (hair_mask): mean y of the brow landmarks,
    double head_centre_z = 0;       // and the head's front–back centre above the brows
};

// An eyeball's pose for a gaze rotation (gaze_rotation(), scenario.h) under this head pose: rest
// head frame → camera, head · T(centre) · gaze · to_forward · T(−centre).
glm::dmat4 eye_pose(const EyeRig& eye, const glm::dmat4& head, const glm::dmat3& gaze);

// UV tiles of each part's texture (first tile, tile count).
glm::uvec2 part_tiles(Part part);

// Hair mask of a rest point of the skin (1 on the scalp, 0 on the face), from the hairline model.
double hair_mask(const Actor& actor, const glm::dvec3& p, double brow_y, double centre_z);

ActorGeometry build_actor_geometry(const Actor& actor, const PosedFace& face, const Intrinsics& camera);

// Per frame (CPU): hair shell and body vertices for these expression weights and bone poses
// (each bone's transform from the head frame at rest to the camera). Normals by area-weighted
// triangle sums.
struct BonePoses {
    glm::dmat4 torso{1.0}, neck{1.0}, head{1.0};  // rest head frame → camera
};
void pose_hair(const HairShell& hair, const PosedFace& face, std::span<const float> expression, const glm::dmat4& head,
               std::vector<glm::vec4>& positions, std::vector<glm::vec4>& normals);
void pose_body(const BodyMesh& body, const PosedFace& face, std::span<const float> expression, const BonePoses& bones,
               std::vector<glm::vec4>& positions, std::vector<glm::vec4>& normals);
void vertex_normals(std::span<const glm::vec4> positions, std::span<const glm::uvec4> triangles, std::vector<glm::vec4>& normals);

}  // namespace headon::synth
