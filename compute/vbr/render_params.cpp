#include "compute/vbr/render_params.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <limits>
#include <numbers>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "engine/io/atomic_file.h"
#include "engine/util/quoted.h"

namespace headon::vbr {

namespace {

using nlohmann::json;

constexpr double k_weight_slack = 1e-6;  // trackers' weights come out of a clamped solve, rounded
constexpr double k_angle_slack = 1e-9;   // a written angle of exactly π may read back an ulp above
constexpr size_t torso = size_t(io::JointId::torso), neck = size_t(io::JointId::neck), head = size_t(io::JointId::head);

// One line of the file, for messages: "render parameters 'p.jsonl' line 3: 'torso.rotation' is missing".
struct Line {
    const std::filesystem::path& file;
    size_t number = 0;
    Error error(const std::string& what) const {
        return make_error("render parameters " + quoted(file) + " line " + std::to_string(number) + ": " + what);
    }
};

const char* type_name(const json& v) {
    if (v.is_null()) return "null";
    if (v.is_boolean()) return "a boolean";
    if (v.is_number()) return "a number";
    if (v.is_string()) return "a string";
    if (v.is_array()) return "an array";
    return "an object";
}

Result<const json*> member(const Line& line, const json& object, const std::string& prefix, const char* key) {
    const auto it = object.find(key);
    if (it == object.end()) return line.error("'" + prefix + key + "' is missing");
    return &*it;
}

Result<const json*> object_member(const Line& line, const json& object, const char* key) {
    auto m = member(line, object, "", key);
    if (!m) return m.error();
    if (!(*m)->is_object()) return line.error(std::string("'") + key + "' is " + type_name(**m) + ", not an object");
    return *m;
}

Result<double> finite_number(const Line& line, const json& v, const std::string& field) {
    if (!v.is_number()) return line.error("'" + field + "' is " + type_name(v) + ", not a number");
    const double x = v.get<double>();
    if (!std::isfinite(x)) return line.error("'" + field + "' is not a finite number");
    return x;
}

Result<glm::dvec3> vector3(const Line& line, const json& object, const std::string& prefix, const char* key) {
    auto m = member(line, object, prefix, key);
    if (!m) return m.error();
    const std::string field = prefix + key;
    if (!(*m)->is_array() || (*m)->size() != 3)
        return line.error("'" + field + "' is " + type_name(**m) + ((*m)->is_array() ? " of " + std::to_string((*m)->size()) + " values" : "") +
                          ", not 3 numbers");
    glm::dvec3 out;
    for (int i = 0; i < 3; ++i) {
        auto x = finite_number(line, (**m)[size_t(i)], field + "[" + std::to_string(i) + "]");
        if (!x) return x.error();
        out[i] = *x;
    }
    return out;
}

Result<glm::dvec3> joint_rotation(const Line& line, const json& root, const char* joint) {
    auto part = object_member(line, root, joint);
    if (!part) return part.error();
    auto r = vector3(line, **part, std::string(joint) + ".", "rotation");
    if (!r) return r.error();
    if (glm::length(*r) > std::numbers::pi + k_angle_slack)
        return line.error(std::string("'") + joint + ".rotation' turns by " + std::to_string(glm::length(*r)) +
                          " rad, more than π (write the same rotation with the angle in [0, π])");
    return *r;
}

Result<std::vector<double>> expression(const Line& line, const json& root, size_t expression_count) {
    auto m = member(line, root, "", "expression");
    if (!m) return m.error();
    if (!(*m)->is_array()) return line.error(std::string("'expression' is ") + type_name(**m) + ", not an array");
    if ((*m)->size() != expression_count)
        return line.error("'expression' has " + std::to_string((*m)->size()) + " weights, the rig " + std::to_string(expression_count));
    std::vector<double> weights;
    weights.reserve(expression_count);
    for (size_t t = 0; t < expression_count; ++t) {
        const std::string field = "expression[" + std::to_string(t) + "]";
        auto w = finite_number(line, (**m)[t], field);
        if (!w) return w.error();
        if (*w < -k_weight_slack || *w > 1.0 + k_weight_slack)
            return line.error("'" + field + "' is " + std::to_string(*w) + ", outside [0, 1]");
        weights.push_back(std::clamp(*w, 0.0, 1.0));
    }
    return weights;
}

Result<void> gaze(const Line& line, const json& root, int class_count, FrameParams& out) {
    const auto it = root.find("gaze");
    if (it == root.end()) return {};
    if (!it->is_object()) return line.error(std::string("'gaze' is ") + type_name(*it) + ", not an object");
    if (const auto c = it->find("class"); c != it->end()) {
        if (!c->is_number_integer()) return line.error(std::string("'gaze.class' is ") + type_name(*c) + ", not an integer");
        const int64_t k = c->get<int64_t>();
        if (k < 0 || k >= class_count)
            return line.error("'gaze.class' is " + std::to_string(k) + ", the rig's classes are 0 … " + std::to_string(class_count - 1));
        out.gaze_class = int(k);
    }
    if (const auto c = it->find("closed"); c != it->end()) {
        if (!c->is_boolean()) return line.error(std::string("'gaze.closed' is ") + type_name(*c) + ", not true or false");
        out.eyes_closed = c->get<bool>();
    }
    if (out.eyes_closed && out.gaze_class >= 0) return line.error("'gaze' is both closed and of class " + std::to_string(out.gaze_class));
    return {};
}

Result<FrameParams> parse_line(const Line& line, const std::string& text, size_t expression_count, int class_count) {
    json root;
    try {
        root = json::parse(text);
    } catch (const json::exception& e) {
        return line.error(std::string("not JSON (") + e.what() + ")");
    }
    if (!root.is_object()) return line.error(std::string("is ") + type_name(root) + ", not a JSON object");
    FrameParams p;
    auto frame = member(line, root, "", "frame");
    if (!frame) return frame.error();
    if (!(*frame)->is_number_unsigned()) return line.error("'frame' is not a non-negative integer");
    p.frame = (*frame)->get<size_t>();
    auto time = member(line, root, "", "timestamp_us");
    if (!time) return time.error();
    if (!(*time)->is_number_integer() || ((*time)->is_number_unsigned() && (*time)->get<uint64_t>() > uint64_t(INT64_MAX)))
        return line.error("'timestamp_us' is not an integer of microseconds");
    p.timestamp_us = (*time)->get<int64_t>();
    auto weights = expression(line, root, expression_count);
    if (!weights) return weights.error();
    p.pose.expression = std::move(*weights);

    auto torso_part = object_member(line, root, "torso");
    if (!torso_part) return torso_part.error();
    auto t = vector3(line, **torso_part, "torso.", "translation_m");
    if (!t) return t.error();
    p.pose.root[3] = glm::dvec4(*t, 1.0);
    const std::array<const char*, io::joint_count> names = io::joint_names;
    for (size_t j = 0; j < io::joint_count; ++j) {
        auto r = joint_rotation(line, root, names[j]);
        if (!r) return r.error();
        p.pose.rotations[j] = *r;
    }
    auto g = gaze(line, root, class_count, p);
    if (!g) return g.error();
    return p;
}

// What write_render_params refuses (the reader's checks, on the struct), as "frame N <problem>"; empty if none.
std::string frame_problem(const FrameParams& p, const FrameParams* previous) {
    if (previous && p.frame <= previous->frame)
        return "is not after the previous frame, " + std::to_string(previous->frame);
    if (p.pose.expression.empty()) return "has no expression weights";
    for (double w : p.pose.expression)
        if (!std::isfinite(w) || w < -k_weight_slack || w > 1.0 + k_weight_slack) return "has an expression weight outside [0, 1] or not finite";
    for (size_t j = 0; j < io::joint_count; ++j) {
        const glm::dvec3& r = p.pose.rotations[j];
        if (!std::isfinite(r.x) || !std::isfinite(r.y) || !std::isfinite(r.z)) return std::string("has a ") + io::joint_names[j] + " rotation that is not finite";
        if (glm::length(r) > std::numbers::pi + k_angle_slack) return std::string("has a ") + io::joint_names[j] + " rotation of more than π";
    }
    const glm::dmat4& root = p.pose.root;
    for (int c = 0; c < 3; ++c)
        for (int r = 0; r < 4; ++r)
            if (std::abs(root[c][r] - (c == r ? 1.0 : 0.0)) > 1e-12) return "has a root that is not a pure translation (the format holds the torso translation only)";
    const glm::dvec3 t(root[3]);
    if (!std::isfinite(t.x) || !std::isfinite(t.y) || !std::isfinite(t.z) || root[3][3] != 1.0) return "has a root translation that is not finite";
    if (p.gaze_class >= 0 && p.eyes_closed) return "has both a gaze class and closed eyes";
    return {};
}

nlohmann::ordered_json vector_json(const glm::dvec3& v) { return nlohmann::ordered_json::array({v.x, v.y, v.z}); }

}  // namespace

Result<std::vector<FrameParams>> read_render_params(const std::filesystem::path& file, size_t expression_count,
                                                    int class_count) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(file, ec)) return make_error("render parameters " + quoted(file) + " do not exist");
    std::ifstream in(file, std::ios::binary);
    if (!in) return make_error("render parameters: cannot read " + quoted(file));
    std::vector<FrameParams> frames;
    std::string text;
    for (size_t number = 1; std::getline(in, text); ++number) {
        if (text.find_first_not_of(" \t\r") == std::string::npos) continue;
        const Line line{file, number};
        auto p = parse_line(line, text, expression_count, class_count);
        if (!p) return p.error();
        if (!frames.empty() && p->frame <= frames.back().frame)
            return line.error("frame " + std::to_string(p->frame) + " is not greater than the previous line's " +
                              std::to_string(frames.back().frame));
        frames.push_back(std::move(*p));
    }
    if (in.bad()) return make_error("render parameters: error reading " + quoted(file));
    if (frames.empty()) return make_error("render parameters " + quoted(file) + " hold no frame (an empty file)");
    return frames;
}

nlohmann::ordered_json render_params_json(const FrameParams& p) {
    // Keys in the documented order (ordered_json), doubles in their shortest exact form.
    nlohmann::ordered_json line;
    line["frame"] = p.frame;
    line["timestamp_us"] = p.timestamp_us;
    line["expression"] = p.pose.expression;
    line["torso"] = {{"rotation", vector_json(p.pose.rotations[torso])}, {"translation_m", vector_json(glm::dvec3(p.pose.root[3]))}};
    line["neck"] = {{"rotation", vector_json(p.pose.rotations[neck])}};
    line["head"] = {{"rotation", vector_json(p.pose.rotations[head])}};
    if (p.gaze_class >= 0) line["gaze"] = {{"class", p.gaze_class}};
    if (p.eyes_closed) line["gaze"] = {{"closed", true}};
    return line;
}

Result<void> write_render_params(const std::filesystem::path& file, const std::vector<FrameParams>& frames) {
    if (frames.empty()) return make_error("render parameters " + quoted(file) + ": no frames to write");
    std::ostringstream out;
    for (size_t i = 0; i < frames.size(); ++i) {
        const FrameParams& p = frames[i];
        if (const std::string problem = frame_problem(p, i ? &frames[i - 1] : nullptr); !problem.empty())
            return make_error("render parameters " + quoted(file) + ": frame " + std::to_string(p.frame) + " " + problem);
        out << render_params_json(p).dump() << '\n';
    }
    return io::write_file_atomic(file, out.str());
}

}  // namespace headon::vbr
