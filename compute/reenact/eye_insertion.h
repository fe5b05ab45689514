#pragma once
// The eye insertion of the reenactment (issue 12, paper §6.2 and Fig. 8): "Using the eye class
// index estimated by our gaze tracker, we select the corresponding eye texture from the
// calibration sequence and insert the eye texture, again using Poisson image blending. To produce
// temporally smooth transitions between eye classes, we blend between the eye texture of the
// current and preceding frame."
//
// Per output frame, into the frame's RGBA8 words (the renderer's output, the colour camera's size):
//   reenact.eye_warp          the class texture(s) on the head-fixed crop plane, moved with the
//                             head, blended across a class change; the mask (eye_warp.h)
//   eyes.poisson.*            the Poisson solve over the eyes' window, copied core and mixed band
//                             (Guidance::by_mask), warm-started from the previous frame's
//                             correction while the eyes stay inserted (poisson_passes.h)
//   eyes.poisson.paste        the solved pixels written into the frame in place
// Nothing is added when no class is wanted (gaze −1 and eyes open) or the eyes leave the frame.
//
// The temporal blend (EyeTransition): a class change fades the new texture in over
// `transition_frames` frames (weights 1/N, 2/N, …, 1) from the texture shown before. The paper
// blends the current and preceding frame's textures; over N frames rather than one because a single
// frame's 50/50 blend still jumps by half the change, which the eye sees at 30 Hz.
#include <algorithm>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "compute/common/persistent_buffer.h"
#include "compute/eyes/eye_crop.h"
#include "compute/poisson/poisson_params.h"
#include "compute/poisson/poisson_warm_start.h"
#include "compute/reenact/eye_warp.h"
#include "engine/gpu/context.h"
#include "engine/gpu/resources.h"
#include "engine/io/rig_bundle.h"
#include "engine/util/result.h"

namespace headon::reenact {

struct EyeInsertionParams {
    EyeWarpParams warp;
    uint32_t transition_frames = 3;  // 0 or 1: a class change shows at once
    bool warm_start = true;
    poisson::PoissonParams poisson = default_poisson();
    static poisson::PoissonParams default_poisson() {
        poisson::PoissonParams p;
        p.guidance = poisson::Guidance::by_mask;  // eye_warp.h: copied core, mixed band
        return p;
    }
};

// Which textures a frame blends: weight · current + (1 − weight) · previous.
struct EyeBlend {
    int current = -1, previous = -1;
    double weight = 1;
};

// The blend schedule between classes, host-side state only.
class EyeTransition {
public:
    explicit EyeTransition(uint32_t frames) : m_frames(frames) {}
    // The frame's blend for the wanted class (< 0: none; the next class then shows at once).
    std::optional<EyeBlend> next(int wanted);
    void reset() { m_target = -1; }

private:
    uint32_t m_frames;
    int m_target = -1, m_from = -1;
    uint32_t m_step = 0;  // frames since the change to m_target, 1 on its first
    double weight() const { return m_frames <= 1 ? 1.0 : std::min(1.0, double(m_step) / double(m_frames)); }
};

// The rig's eye folder as the insertion reads it (eyes.json "crop", "closed_class", "classes").
struct EyeTextureSet {
    eyes::EyeCropGeometry crop;
    int closed_class = -1;
    std::vector<bool> present;       // per class id: a texture was given
    std::vector<uint32_t> words;     // RGBA8, class id c at c · width · height (absent: zeros)
};
// Errors name the file: eyes.json missing or malformed, a texture missing or of another size.
Result<EyeTextureSet> load_eye_textures(const std::filesystem::path& eyes_dir);

class EyeInsertion {
public:
    // Loads the rig's eye textures and uploads them once (with the first frame's graph).
    // Errors name the file (load_eye_textures), or the parameters (poisson::check_params).
    static Result<std::unique_ptr<EyeInsertion>> create(gpu::Context& context, const io::RigBundle& rig,
                                                        const EyeInsertionParams& params = {});

    // Adds the passes for one output frame (the colour camera's size) and returns frame_words' next
    // version, or frame_words itself when there is nothing to insert. colour_from_head: proxy rest
    // → output colour camera of the head part (rig.depth_to_colour · G_head); gaze_class: the rig's
    // class (−1 none); closed: the closed-eyes texture instead; target_landmarks: the target's 68
    // landmarks in the output. One call per output frame, in order, each graph executed before the
    // next call's (the warm start and the blend carry over).
    graph::BufferHandle add(graph::FrameGraph& graph, graph::BufferHandle frame_words, const glm::dmat4& colour_from_head,
                            int gaze_class, bool closed, const landmarks::LandmarkPoints& target_landmarks);

    // The last add()'s choice (for tests, tools): its blend and warp, none when nothing was inserted.
    const std::optional<EyeBlend>& last_blend() const { return m_last_blend; }
    const std::optional<EyeWarpSetup>& last_setup() const { return m_last_setup; }
    bool last_warm() const { return m_last_warm; }
    const EyeTextureSet& textures() const { return m_textures; }
    const Intrinsics& camera() const { return m_camera; }

private:
    EyeInsertion(const EyeInsertionParams& params, EyeTextureSet textures, const Intrinsics& camera)
        : m_params(params), m_textures(std::move(textures)), m_camera(camera), m_transition(params.transition_frames) {}
    void forget() {
        m_transition.reset();
        if (m_warm) m_warm->forget();
        m_last_blend.reset();
        m_last_setup.reset();
        m_last_warm = false;
    }

    EyeInsertionParams m_params;
    EyeTextureSet m_textures;
    Intrinsics m_camera;
    EyeTransition m_transition;
    std::optional<passes::PersistentBuffer> m_texture_buffer;
    std::optional<poisson::WarmStart> m_warm;  // with params.warm_start
    std::optional<EyeBlend> m_last_blend;
    std::optional<EyeWarpSetup> m_last_setup;
    bool m_last_warm = false;
};

}  // namespace headon::reenact
