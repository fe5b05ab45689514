#pragma once
// The parts of a target-actor rig (issue 9) as plain data, in the proxy's space (the first body
// camera: OpenCV axes, metres). The calibration stages fill them (compute/transfer: morph targets
// and face-region masks; compute/body: skeleton, skin weights and body-part masks), the rig bundle
// stores them, and the deformation (blendshapes, then linear blend skinning) reads them.
#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <glm/glm.hpp>

namespace headon::io {

// Expression blendshapes carried onto the proxy. Sparse: only the proxy vertices that move are
// listed. Target t's displacement of proxy vertex vertices[k] is deltas[t * vertices.size() + k].
// A deformed vertex is  rest + Σ_t (w_t − rest_weights_t) · Δ_t : the proxy was captured wearing
// the expression the face fit found (rest_weights), so w = rest_weights reproduces it.
struct MorphTargets {
    std::vector<std::string> names;    // target_count, the face model's expression order
    std::vector<double> rest_weights;  // target_count
    std::vector<uint32_t> vertices;    // ascending proxy vertex indices
    std::vector<glm::vec3> deltas;     // target_count × vertices.size(), metres, proxy space

    size_t target_count() const { return names.size(); }
};

// The three-joint chain torso → neck → head, each with 3 rotational degrees of freedom. A joint's
// rotation turns everything below it in the chain about the joint's rest position.
enum class JointId : uint32_t { torso = 0, neck = 1, head = 2 };
inline constexpr uint32_t joint_count = 3;
inline constexpr std::array<const char*, joint_count> joint_names{"torso", "neck", "head"};
inline constexpr std::array<int, joint_count> joint_parents{-1, 0, 1};

struct Skeleton {
    std::array<glm::dvec3, joint_count> rest_positions{};  // proxy space, metres
};

// Per proxy vertex: the weights of (torso, neck, head), non-negative, summing to 1.
using SkinWeights = std::vector<glm::vec3>;

// Per proxy vertex masks, 0 … 1 (feathered toward their borders), by name: "face", "eye_left",
// "eye_right", "mouth_interior" (from the transfer), "head", "neck", "body" (from the skinning).
using VertexMasks = std::map<std::string, std::vector<float>>;

}  // namespace headon::io
