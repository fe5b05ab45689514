#pragma once
// CPU reference of the voxel-hashed TSDF in double precision: the same algorithm as glsl/tsdf/*.comp
// (allocation along the truncation band, projective integration, tile intervals, ray casting), on
// a std::unordered_map of blocks. Conformance checks run it on the GPU's inputs — and ray-cast the
// GPU's own volume — and compare.
//
// Where float and double may legitimately decide differently, the reference says so instead of
// guessing: allocation returns the blocks within ε of a band segment (a superset) and those the
// segment crosses deeper than ε (a subset); a voxel whose projection falls within ε of a pixel edge,
// or whose distance sits within ε of the −μ cut-off, is marked ambiguous and not compared.
#include <cstdint>
#include <memory>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include <glm/glm.hpp>

#include "compute/tsdf/tsdf_params.h"
#include "compute/tsdf/tsdf_volume.h"
#include "engine/util/camera.h"
#include "engine/util/image.h"

namespace headon::tsdf::reference {

struct IvecHash {
    size_t operator()(const glm::ivec3& b) const {
        return (size_t(uint32_t(b.x)) * 73856093u) ^ (size_t(uint32_t(b.y)) * 19349669u) ^
               (size_t(uint32_t(b.z)) * 83492791u);
    }
};
using BlockSet = std::unordered_set<glm::ivec3, IvecHash>;

struct Voxel {
    double tsdf = 0, weight = 0;
    glm::dvec3 rgb{0.0};     // [0, 1]
    bool ambiguous = false;  // float may have decided an update differently (sticky)
};
struct Block {
    Voxel voxels[512];
    bool ambiguous = false;  // allocated by one rounding and not the other in some frame
};

struct Volume {
    TsdfParams params;
    std::unordered_map<glm::ivec3, std::unique_ptr<Block>, IvecHash> blocks;
    std::vector<glm::ivec3> touched;  // by the last allocation

    const Voxel* voxel(const glm::ivec3& v) const;
};

struct BandBlocks {
    BlockSet exact, superset, subset;
};

// The blocks the truncation bands of `depth` (metres, 0 = invalid) cross, seen from
// world_from_camera; margin_blocks: ε of the superset and subset, in block lengths.
BandBlocks band_blocks(const Image<double>& depth, const Intrinsics& k, const glm::dmat4& world_from_camera,
                       const TsdfParams& params, double margin_blocks = 1e-3);

// Allocates the exact band blocks (touched = them) and fuses the frame into every touched voxel;
// `rgb` may be null. Blocks outside the band subset are marked ambiguous.
void integrate(Volume& volume, const Image<double>& depth, const Image<glm::u8vec3>* rgb, const Intrinsics& k,
               const glm::dmat4& world_from_camera);

// Per tile (HEADON_TSDF_TILE² pixels, row-major) the [min, max] camera z of the touched blocks
// covering it; min > max where none does.
std::vector<glm::dvec2> tile_intervals(const Volume& volume, const Intrinsics& k, const glm::dmat4& camera_from_world);

struct RaycastImage {
    std::vector<double> depth;       // 0 = no hit
    std::vector<glm::dvec3> normal;  // camera space, 0 without a normal
    std::vector<glm::dvec3> rgb;
    std::vector<double> gradient_norm;  // |∇tsdf| per voxel at the hit (≈ voxel/μ on a clean surface)
    // Rays float may trace differently: a sample within ε of a voxel face whose neighbour across it
    // holds another value, a trilinear evaluation within ε of a cell face where the neighbouring
    // cell's validity or gradient differs, or a sign test on a value within ε of 0.
    std::vector<uint8_t> ambiguous;
};
RaycastImage raycast(const Volume& volume, const Intrinsics& k, const glm::dmat4& camera_from_world);

// The trilinear field at world point x: value and gradient (per voxel); false where a corner is
// unobserved. What the ray caster's normals are made of.
bool trilinear_at(const Volume& volume, const glm::dvec3& x, double& value, glm::dvec3& gradient);

// The GPU's volume on the CPU (its float values widened), to ray-cast or mesh it with the reference.
Volume from_snapshot(const VolumeSnapshot& snapshot, const TsdfParams& params);

}  // namespace headon::tsdf::reference
