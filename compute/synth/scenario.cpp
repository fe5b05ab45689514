#include "compute/synth/scenario.h"

#include <algorithm>
#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

#include "compute/synth/random.h"

namespace headon::synth {

namespace {

constexpr double k_deg = M_PI / 180.0;

double smoothstep(double e0, double e1, double x) {
    const double t = std::clamp((x - e0) / (e1 - e0), 0.0, 1.0);
    return t * t * (3 - 2 * t);
}

glm::dmat4 rotation(const glm::dvec3& axis_angle) {
    const double angle = glm::length(axis_angle);
    if (angle < 1e-12) return glm::dmat4(1.0);
    return glm::rotate(glm::dmat4(1.0), angle, axis_angle / angle);
}

glm::dmat4 about(const glm::dvec3& point, const glm::dvec3& axis_angle) {
    return glm::translate(glm::dmat4(1.0), point) * rotation(axis_angle) * glm::translate(glm::dmat4(1.0), -point);
}

// A blink's closure at time t (s) for a blink starting at `start`: close in 80 ms, hold 40 ms,
// open in 140 ms.
double blink(double t, double start) {
    const double d = t - start;
    if (d < 0 || d > 0.26) return 0;
    if (d < 0.08) return smoothstep(0.0, 0.08, d);
    if (d < 0.12) return 1;
    return 1 - smoothstep(0.12, 0.26, d);
}

// Smooth band-limited wobble in about [−1, 1]: three sinusoids with seeded frequencies and phases.
double wobble(uint64_t key, double t, double f_lo, double f_hi) {
    double s = 0;
    for (uint64_t k = 0; k < 3; ++k) {
        const double f = f_lo + (f_hi - f_lo) * to_unit(hash(key, k, 1));
        const double phase = 2 * M_PI * to_unit(hash(key, k, 2));
        s += std::sin(2 * M_PI * f * t + phase) / 1.8;
    }
    return s;
}

struct Expressions {
    const std::vector<std::string>& names;
    std::vector<float>& weights;
    void set(const char* name, double value) {
        for (size_t i = 0; i < names.size(); ++i)
            if (names[i] == name) weights[i] = float(std::clamp(value, 0.0, 1.0));
    }
};

}  // namespace

std::optional<Scenario> parse_scenario(const std::string& name) {
    if (name == "body-calibration") return Scenario::body_calibration;
    if (name == "eye-calibration") return Scenario::eye_calibration;
    if (name == "performance") return Scenario::performance;
    if (name == "background") return Scenario::background;
    return std::nullopt;
}

const char* scenario_name(Scenario s) {
    switch (s) {
        case Scenario::body_calibration: return "body-calibration";
        case Scenario::eye_calibration: return "eye-calibration";
        case Scenario::performance: return "performance";
        case Scenario::background: return "background";
    }
    return "?";
}

double default_duration_s(Scenario s) {
    switch (s) {
        case Scenario::body_calibration: return 10.0;
        case Scenario::eye_calibration: return 20.0;
        case Scenario::performance: return 10.0;
        case Scenario::background: return 1.0;
    }
    return 1.0;
}

glm::dmat4 rest_torso_to_camera(const Skeleton& skeleton, double head_y, double head_z) {
    return glm::translate(glm::dmat4(1.0), glm::dvec3(0.0, head_y, head_z) + skeleton.torso);
}

glm::dmat3 gaze_rotation(double yaw_deg, double pitch_deg) {
    // R = Ry(−yaw) · Rx(−pitch) maps (0, 0, −1) to (sin yaw cos pitch, −sin pitch, −cos yaw cos pitch).
    return glm::dmat3(glm::rotate(glm::dmat4(1.0), -yaw_deg * k_deg, glm::dvec3(0, 1, 0)) *
                      glm::rotate(glm::dmat4(1.0), -pitch_deg * k_deg, glm::dvec3(1, 0, 0)));
}

BonePoses bone_poses(const FrameState& s, const Skeleton& k) {
    BonePoses b;
    b.torso = s.torso_to_camera * glm::translate(glm::dmat4(1.0), -k.torso);
    b.neck = b.torso * about(k.neck, s.neck_rotation);
    b.head = b.neck * about(k.head, s.head_rotation);
    return b;
}

FrameState animate(Scenario scenario, uint64_t seed, uint32_t index, uint32_t count, double fps,
                   const std::vector<std::string>& names, const Skeleton& skeleton) {
    FrameState s;
    s.expression.assign(names.size(), 0.0f);
    Expressions ex{names, s.expression};
    const glm::dmat4 rest = rest_torso_to_camera(skeleton);
    s.torso_to_camera = rest;
    const double t = double(index) / fps;                                  // seconds
    const double u = count > 1 ? double(index) / double(count - 1) : 0.5;  // 0…1 over the sequence
    const uint64_t key = hash(seed, stream_animation);

    switch (scenario) {
        case Scenario::background: s.actor = false; break;
        case Scenario::body_calibration: {
            const double yaw = (-90.0 + 180.0 * (0.5 - 0.5 * std::cos(M_PI * u))) * k_deg;
            s.torso_to_camera = rest * glm::rotate(glm::dmat4(1.0), yaw, glm::dvec3(0, 1, 0));
            break;
        }
        case Scenario::eye_calibration: {
            constexpr int cols = 5, rows = 3;
            const double slot = u * cols * rows;
            const int target = std::min(cols * rows - 1, int(slot));
            const double within = slot - target;  // 0…1 inside the target's slot
            auto point = [&](int i) { return glm::dvec2(-20.0 + 10.0 * (i % cols), 10.0 - 10.0 * (i / cols)); };
            const glm::dvec2 to = point(target), from = target > 0 ? point(target - 1) : to;
            const double saccade = smoothstep(0.0, 0.1, within);
            const glm::dvec2 gaze = from + (to - from) * saccade;
            s.gaze_yaw_deg = gaze.x, s.gaze_pitch_deg = gaze.y;
            s.gaze_class = saccade >= 1.0 ? target : -1;
            // Four blinks, at seeded moments within four quarters of the sequence (in sequence time).
            const double duration = double(count) / fps;
            double closure = 0;
            for (uint64_t b = 0; b < 4; ++b) {
                const double at = duration * (0.25 * double(b) + 0.05 + 0.15 * to_unit(hash(key, 100 + b)));
                closure = std::max(closure, blink(t, at));
            }
            s.eye_closure = {closure, closure};
            break;
        }
        case Scenario::performance: {
            // Phrases: talking for 1.5–3 s, pausing 0.3–0.8 s, seeded.
            double phrase_start = 0, talking = 0;
            for (uint64_t p = 0; phrase_start < t + 1; ++p) {
                const double length = 1.5 + 1.5 * to_unit(hash(key, 200 + p)), pause = 0.3 + 0.5 * to_unit(hash(key, 300 + p));
                talking = std::max(talking, smoothstep(phrase_start, phrase_start + 0.15, t) *
                                                (1.0 - smoothstep(phrase_start + length - 0.15, phrase_start + length, t)));
                phrase_start += length + pause;
            }
            const double syllable = 0.5 - 0.5 * std::cos(2 * M_PI * (4.2 * t + 0.3 * wobble(key + 1, t, 0.2, 0.5)));
            const double amplitude = 0.18 + 0.12 * (0.5 + 0.5 * wobble(key + 2, t, 0.3, 0.9));
            ex.set("jawOpen", talking * amplitude * std::pow(syllable, 1.3));
            ex.set("mouthFunnel", talking * 0.35 * std::max(0.0, wobble(key + 3, t, 0.6, 1.6)));
            ex.set("mouthPucker", talking * 0.3 * std::max(0.0, wobble(key + 4, t, 0.5, 1.4)));
            ex.set("mouthStretch_L", talking * 0.25 * std::max(0.0, wobble(key + 5, t, 0.5, 1.2)));
            ex.set("mouthStretch_R", talking * 0.25 * std::max(0.0, wobble(key + 5, t + 0.05, 0.5, 1.2)));
            ex.set("mouthLowerDown_L", talking * 0.3 * syllable * (0.5 + 0.5 * wobble(key + 6, t, 0.3, 0.8)));
            ex.set("mouthLowerDown_R", talking * 0.3 * syllable * (0.5 + 0.5 * wobble(key + 6, t, 0.3, 0.8)));
            ex.set("mouthUpperUp_L", talking * 0.2 * std::max(0.0, wobble(key + 7, t, 0.4, 1.0)));
            ex.set("mouthUpperUp_R", talking * 0.2 * std::max(0.0, wobble(key + 7, t, 0.4, 1.0)));
            ex.set("mouthClose", talking * 0.15 * (1.0 - syllable));
            // Smiles: a slow envelope, sometimes strong.
            const double smile = std::max(0.0, 0.2 + 0.6 * wobble(key + 8, t, 0.05, 0.2));
            ex.set("mouthSmile_L", smile);
            ex.set("mouthSmile_R", smile * (0.85 + 0.15 * wobble(key + 9, t, 0.1, 0.3)));
            ex.set("cheekSquint_L", 0.5 * smile);
            ex.set("cheekSquint_R", 0.5 * smile);
            // Brows: emphasis raises and an occasional frown.
            const double raise = std::max(0.0, wobble(key + 10, t, 0.2, 0.7));
            ex.set("browInnerUp_L", 0.6 * raise), ex.set("browInnerUp_R", 0.6 * raise);
            ex.set("browOuterUp_L", 0.5 * raise), ex.set("browOuterUp_R", 0.5 * raise);
            const double frown = std::max(0.0, wobble(key + 11, t, 0.1, 0.3) - 0.5);
            ex.set("browDown_L", frown), ex.set("browDown_R", frown);
            // Blinks every 2–5 s.
            double closure = 0, at = 0.5 + 1.5 * to_unit(hash(key, 400));
            for (uint64_t b = 0; at < t + 1; ++b) {
                closure = std::max(closure, blink(t, at));
                at += 2.0 + 3.0 * to_unit(hash(key, 500 + b));
            }
            s.eye_closure = {closure, closure};
            // Gaze: saccades to seeded targets every 0.8–2.5 s (a 60 ms move), with micro-jitter.
            glm::dvec2 gaze(0.0), previous(0.0);
            double when = 0;
            for (uint64_t g = 0;; ++g) {
                const glm::dvec2 target(-15 + 30 * to_unit(hash(key, 600 + g)), -8 + 16 * to_unit(hash(key, 700 + g)));
                if (when > t) break;
                previous = gaze;
                gaze = previous + (target - previous) * smoothstep(when, when + 0.06, t);
                when += 0.8 + 1.7 * to_unit(hash(key, 800 + g));
            }
            s.gaze_yaw_deg = gaze.x + 0.3 * wobble(key + 12, t, 2.0, 5.0);
            s.gaze_pitch_deg = gaze.y + 0.3 * wobble(key + 13, t, 2.0, 5.0);
            // Head and torso: slow turns and nods (the neck takes 40 %, the head 60 %), torso sway.
            const glm::dvec3 head(9.0 * wobble(key + 14, t, 0.1, 0.5) * k_deg,    // pitch about x
                                  14.0 * wobble(key + 15, t, 0.05, 0.3) * k_deg,  // yaw about y
                                  5.0 * wobble(key + 16, t, 0.1, 0.4) * k_deg);   // roll about z
            s.neck_rotation = 0.4 * head;
            s.head_rotation = 0.6 * head;
            const glm::dvec3 sway(0.012 * wobble(key + 17, t, 0.05, 0.2), 0.004 * wobble(key + 18, t, 0.1, 0.3),
                                  0.015 * wobble(key + 19, t, 0.05, 0.2));
            s.torso_to_camera = glm::translate(glm::dmat4(1.0), sway) * rest *
                                glm::rotate(glm::dmat4(1.0), 4.0 * k_deg * wobble(key + 20, t, 0.05, 0.2), glm::dvec3(0, 1, 0));
            break;
        }
    }
    ex.set("eyeBlink_L", s.eye_closure[0]);
    ex.set("eyeBlink_R", s.eye_closure[1]);
    return s;
}

}  // namespace headon::synth
