#pragma once
// The rig's mesh as glTF 2.0 binary (`rig.glb` of the rig bundle, docs/formats.md "Rig bundle"):
// the proxy with its skin (three joints torso → neck → head) and 53 morph targets, so any glTF
// viewer poses it, plus HeadOn's per-vertex masks as application attributes ("_MASK_FACE", …).
//
// glTF's morph semantics are absolute (shown = base + Σ w_t Δ_t, default w = mesh.weights), ours
// relative to the captured expression (rig_types.h). So the file's base POSITION is the proxy with
// the rest expression taken out, and mesh.weights are the rest weights: at its defaults a viewer
// shows the proxy as captured. Morph targets are sparse accessors over zeros (only the moving face
// vertices are stored). Reading undoes the base shift (float rounding: ~1e-7 m).
#include <cstdint>
#include <filesystem>

#include "engine/io/mesh_file.h"
#include "engine/io/rig_types.h"
#include "engine/util/result.h"

namespace headon::io {

struct RigMesh {
    TriangleMesh proxy;  // as captured (rest expression, rest pose), with normals
    MorphTargets morphs;
    Skeleton skeleton;
    SkinWeights skin;  // one per proxy vertex
    VertexMasks masks;  // each one per proxy vertex
};

// The invariants above; the error names the part.
Result<void> validate_rig_mesh(const RigMesh& rig);

// Written atomically (PATH.tmp, re-read and compared, renamed). Returns the file's size.
Result<uint64_t> write_rig_glb(const std::filesystem::path& path, const RigMesh& rig);

// Errors name the file: not a rig (no HeadOn rig extras, another version), missing or malformed
// accessors, counts that disagree.
Result<RigMesh> read_rig_glb(const std::filesystem::path& path);

}  // namespace headon::io
