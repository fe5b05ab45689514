#include "engine/io/sequence_json.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <set>

#include <glm/geometric.hpp>

#include "engine/util/quoted.h"

namespace headon::io {
namespace {

using nlohmann::json;
using nlohmann::ordered_json;

constexpr const char* kSequenceFormat = "headon-sequence";
constexpr const char* kGroundTruthFormat = "headon-groundtruth";


// Error context: the file, and a field path built as the parser descends ("frames[3].color").
class Fields {
public:
    explicit Fields(const std::filesystem::path& file) : m_file(file) {}

    Error error(const std::string& field, const std::string& problem) const {
        return make_error(quoted(m_file) + ": field '" + field + "': " + problem);
    }
    Error file_error(const std::string& problem) const { return make_error(quoted(m_file) + ": " + problem); }

    static std::string join(const std::string& parent, const std::string& key) {
        return parent.empty() ? key : parent + "." + key;
    }
    static std::string index(const std::string& parent, size_t i) { return parent + "[" + std::to_string(i) + "]"; }

    // The member `key` of `object`, or nullptr when absent or null (null means "not given").
    const json* member(const json& object, const std::string& key) const {
        auto it = object.find(key);
        if (it == object.end() || it->is_null()) return nullptr;
        return &*it;
    }

    Result<const json*> required(const json& object, const std::string& parent, const std::string& key) const {
        const json* value = member(object, key);
        if (!value) return error(join(parent, key), "missing");
        return value;
    }

    Result<double> number(const json& value, const std::string& field) const {
        if (!value.is_number()) return error(field, "expected a number, got " + type_name(value));
        const double v = value.get<double>();
        if (!std::isfinite(v)) return error(field, "not a finite number");
        return v;
    }

    Result<int64_t> integer(const json& value, const std::string& field) const {
        if (!value.is_number_integer()) return error(field, "expected an integer, got " + type_name(value));
        if (value.is_number_unsigned() && value.get<uint64_t>() > uint64_t(INT64_MAX))
            return error(field, "integer out of range");
        return value.get<int64_t>();
    }

    Result<std::string> string(const json& value, const std::string& field) const {
        if (!value.is_string()) return error(field, "expected a string, got " + type_name(value));
        return value.get<std::string>();
    }

    Result<void> object(const json& value, const std::string& field) const {
        if (!value.is_object()) return error(field, "expected an object, got " + type_name(value));
        return {};
    }

    static std::string type_name(const json& value) {
        if (value.is_number_float()) return "a fractional number";
        if (value.is_number()) return "a number";
        return std::string("a ") + value.type_name();
    }

private:
    std::filesystem::path m_file;
};

Result<glm::dvec3> parse_vec3(const Fields& f, const json& value, const std::string& field) {
    if (!value.is_array() || value.size() != 3) return f.error(field, "expected an array of 3 numbers");
    glm::dvec3 v;
    for (int i = 0; i < 3; ++i) {
        auto n = f.number(value[size_t(i)], Fields::index(field, size_t(i)));
        if (!n) return n.error();
        v[i] = *n;
    }
    return v;
}

// 4×4 as 4 rows of 4 numbers (row-major, as one reads a matrix); returned column-major (GLM).
Result<glm::dmat4> parse_rigid(const Fields& f, const json& value, const std::string& field) {
    if (!value.is_array() || value.size() != 4) return f.error(field, "expected 4 rows of 4 numbers");
    glm::dmat4 m(1.0);
    for (size_t row = 0; row < 4; ++row) {
        const json& r = value[row];
        const std::string row_field = Fields::index(field, row);
        if (!r.is_array() || r.size() != 4) return f.error(row_field, "expected a row of 4 numbers");
        for (size_t col = 0; col < 4; ++col) {
            auto n = f.number(r[col], Fields::index(row_field, col));
            if (!n) return n.error();
            m[int(col)][int(row)] = *n;
        }
    }
    if (std::string problem = rigid_transform_problem(m); !problem.empty()) return f.error(field, problem);
    return m;
}

ordered_json rigid_to_json(const glm::dmat4& m) { return ordered_json(rigid_rows_json(m)); }

Result<CameraCalibration> parse_calibration(const Fields& f, const json& value, const std::string& field, int width,
                                            int height) {
    if (auto ok = f.object(value, field); !ok) return ok.error();
    CameraCalibration c;
    c.pinhole.width = width;
    c.pinhole.height = height;
    double* targets[] = {&c.pinhole.fx, &c.pinhole.fy, &c.pinhole.cx, &c.pinhole.cy};
    const char* names[] = {"fx", "fy", "cx", "cy"};
    for (int i = 0; i < 4; ++i) {
        auto member = f.required(value, field, names[i]);
        if (!member) return member.error();
        auto n = f.number(**member, Fields::join(field, names[i]));
        if (!n) return n.error();
        *targets[i] = *n;
    }
    if (c.pinhole.fx <= 0) return f.error(Fields::join(field, "fx"), "must be positive");
    if (c.pinhole.fy <= 0) return f.error(Fields::join(field, "fy"), "must be positive");
    if (const json* d = f.member(value, "distortion")) {
        const std::string dfield = Fields::join(field, "distortion");
        if (auto ok = f.object(*d, dfield); !ok) return ok.error();
        auto model_value = f.required(*d, dfield, "model");
        if (!model_value) return model_value.error();
        auto model = f.string(**model_value, Fields::join(dfield, "model"));
        if (!model) return model.error();
        const json* coefficients = f.member(*d, "coefficients");
        const std::string cfield = Fields::join(dfield, "coefficients");
        if (*model == "none") {
            if (coefficients && !coefficients->empty()) return f.error(cfield, "must be empty for model 'none'");
        } else if (*model == "opencv") {
            c.distortion.model = DistortionModel::opencv;
            if (!coefficients || !coefficients->is_array() || coefficients->size() != 5)
                return f.error(cfield, "model 'opencv' needs 5 numbers: k1 k2 p1 p2 k3");
            for (size_t i = 0; i < 5; ++i) {
                auto n = f.number((*coefficients)[i], Fields::index(cfield, i));
                if (!n) return n.error();
                c.distortion.coefficients.push_back(*n);
            }
        } else {
            return f.error(Fields::join(dfield, "model"), "unsupported distortion model '" + *model + "' (none, opencv)");
        }
    }
    return c;
}

ordered_json calibration_to_json(const std::optional<CameraCalibration>& c) {
    if (!c) return nullptr;
    ordered_json distortion = {{"model", c->distortion.model == DistortionModel::opencv ? "opencv" : "none"},
                               {"coefficients", c->distortion.coefficients}};
    return {{"fx", c->pinhole.fx}, {"fy", c->pinhole.fy}, {"cx", c->pinhole.cx}, {"cy", c->pinhole.cy},
            {"distortion", distortion}};
}

Result<void> parse_size(const Fields& f, const json& stream, const std::string& field, int& width, int& height) {
    for (auto [key, target] : {std::pair{"width", &width}, std::pair{"height", &height}}) {
        auto member = f.required(stream, field, key);
        if (!member) return member.error();
        auto n = f.integer(**member, Fields::join(field, key));
        if (!n) return n.error();
        if (*n <= 0 || *n > 65535) return f.error(Fields::join(field, key), "must be between 1 and 65535");
        *target = int(*n);
    }
    return {};
}

Result<ColorStream> parse_color_stream(const Fields& f, const json& value) {
    const std::string field = "color";
    if (auto ok = f.object(value, field); !ok) return ok.error();
    ColorStream s;
    if (auto ok = parse_size(f, value, field, s.width, s.height); !ok) return ok.error();
    auto format = f.required(value, field, "pixel_format");
    if (!format) return format.error();
    auto name = f.string(**format, "color.pixel_format");
    if (!name) return name.error();
    if (*name != "rgb8") return f.error("color.pixel_format", "unsupported pixel format '" + *name + "' (rgb8)");
    if (const json* k = f.member(value, "intrinsics")) {
        auto c = parse_calibration(f, *k, "color.intrinsics", s.width, s.height);
        if (!c) return c.error();
        s.calibration = *c;
    }
    return s;
}

Result<DepthStream> parse_depth_stream(const Fields& f, const json& value) {
    const std::string field = "depth";
    if (auto ok = f.object(value, field); !ok) return ok.error();
    DepthStream s;
    if (auto ok = parse_size(f, value, field, s.width, s.height); !ok) return ok.error();
    auto format = f.required(value, field, "pixel_format");
    if (!format) return format.error();
    auto name = f.string(**format, "depth.pixel_format");
    if (!name) return name.error();
    if (*name == "u16") s.encoding = DepthEncoding::png_u16;
    else if (*name == "f32") s.encoding = DepthEncoding::exr_f32;
    else return f.error("depth.pixel_format", "unsupported pixel format '" + *name + "' (u16 in PNG, f32 in EXR)");
    auto unit = f.required(value, field, "unit_m");
    if (!unit) return unit.error();
    auto unit_m = f.number(**unit, "depth.unit_m");
    if (!unit_m) return unit_m.error();
    if (*unit_m <= 0) return f.error("depth.unit_m", "must be positive");
    if (s.encoding == DepthEncoding::exr_f32 && *unit_m != 1.0)
        return f.error("depth.unit_m", "must be 1 for f32 depth (EXR stores metres)");
    s.unit_m = *unit_m;
    if (const json* k = f.member(value, "intrinsics")) {
        auto c = parse_calibration(f, *k, "depth.intrinsics", s.width, s.height);
        if (!c) return c.error();
        s.calibration = *c;
    }
    return s;
}

ordered_json info_header_json(const SequenceInfo& info) {
    ordered_json j;
    j["format"] = kSequenceFormat;
    j["version"] = kSequenceVersion;
    j["sensor"] = info.sensor;
    if (info.color)
        j["color"] = {{"width", info.color->width},
                      {"height", info.color->height},
                      {"pixel_format", "rgb8"},
                      {"intrinsics", calibration_to_json(info.color->calibration)}};
    if (info.depth)
        j["depth"] = {{"width", info.depth->width},
                      {"height", info.depth->height},
                      {"pixel_format", info.depth->encoding == DepthEncoding::exr_f32 ? "f32" : "u16"},
                      {"unit_m", info.depth->unit_m},
                      {"intrinsics", calibration_to_json(info.depth->calibration)}};
    j["depth_to_color"] = info.depth_to_color ? rigid_to_json(*info.depth_to_color) : ordered_json(nullptr);
    // ordered_json and json are different types; round-trip the free-form object through text.
    j["provenance"] = ordered_json::parse(info.provenance.dump());
    return j;
}

// Objects indented, arrays on one line: matrices read as rows, frames as one line each.
void pretty(const ordered_json& j, int indent, std::string& out) {
    if (!j.is_object() || j.empty()) {
        out += j.dump();
        return;
    }
    out += "{\n";
    size_t i = 0;
    for (auto it = j.begin(); it != j.end(); ++it, ++i) {
        out += std::string(size_t(indent + 2), ' ') + ordered_json(it.key()).dump() + ": ";
        pretty(*it, indent + 2, out);
        out += i + 1 < j.size() ? ",\n" : "\n";
    }
    out += std::string(size_t(indent), ' ') + "}";
}

bool has_extension(const std::string& name, const std::vector<std::string>& extensions) {
    std::string lower = name;
    std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    for (const std::string& e : extensions)
        if (lower.ends_with(e)) return true;
    return false;
}

// A frame's file name: relative, inside `folder`, no "..", the extension the encoding needs.
Result<std::string> parse_file_name(const Fields& f, const json& value, const std::string& field, const char* folder,
                                    const std::vector<std::string>& extensions, const char* extension_text) {
    auto name = f.string(value, field);
    if (!name) return name.error();
    const std::filesystem::path p(*name);
    if (p.is_absolute() || !name->starts_with(std::string(folder) + "/"))
        return f.error(field, "'" + *name + "' must be a relative path inside " + folder + "/");
    for (const auto& part : p)
        if (part == "..") return f.error(field, "'" + *name + "' must not contain '..'");
    if (!has_extension(*name, extensions))
        return f.error(field, "'" + *name + "' must end in " + extension_text);
    return *name;
}

Result<void> parse_frames(const Fields& f, const json& root, Sequence& s, bool allow_no_frames) {
    auto frames = f.required(root, "", "frames");
    if (!frames) return frames.error();
    if (!(*frames)->is_array()) return f.error("frames", "expected an array, got " + Fields::type_name(**frames));
    if ((*frames)->empty() && !allow_no_frames) return f.error("frames", "the sequence has no frames");
    std::set<std::string> used;
    for (size_t i = 0; i < (*frames)->size(); ++i) {
        const json& frame = (**frames)[i];
        const std::string field = Fields::index("frames", i);
        if (auto ok = f.object(frame, field); !ok) return ok.error();
        SequenceFrameEntry entry;
        auto ts = f.required(frame, field, "timestamp_us");
        if (!ts) return ts.error();
        auto t = f.integer(**ts, field + ".timestamp_us");
        if (!t) return t.error();
        entry.timestamp_us = *t;
        if (!s.frames.empty() && entry.timestamp_us <= s.frames.back().timestamp_us)
            return f.error(field + ".timestamp_us", std::to_string(entry.timestamp_us) +
                                                        " is not greater than the previous frame's " +
                                                        std::to_string(s.frames.back().timestamp_us) +
                                                        " (timestamps must increase strictly)");
        if (const json* dts = f.member(frame, "depth_timestamp_us")) {
            auto d = f.integer(*dts, field + ".depth_timestamp_us");
            if (!d) return d.error();
            entry.depth_timestamp_us = *d;
        }
        const bool exr = s.info.depth && s.info.depth->encoding == DepthEncoding::exr_f32;
        struct Slot {
            const char* key;
            bool present;
            std::string* target;
            std::vector<std::string> extensions;
            const char* extension_text;
        };
        const Slot slots[] = {
            {"color", bool(s.info.color), &entry.color_file, {".png", ".jpg", ".jpeg"}, ".png, .jpg or .jpeg"},
            {"depth", bool(s.info.depth), &entry.depth_file, {exr ? ".exr" : ".png"},
             exr ? ".exr (pixel format f32)" : ".png (pixel format u16)"},
        };
        for (const Slot& slot : slots) {
            const std::string slot_field = field + "." + slot.key;
            const json* value = f.member(frame, slot.key);
            if (!slot.present) {
                if (value) return f.error(slot_field, std::string("the sequence has no ") + slot.key + " stream");
                continue;
            }
            if (!value) return f.error(slot_field, "missing");
            auto name = parse_file_name(f, *value, slot_field, slot.key, slot.extensions, slot.extension_text);
            if (!name) return name.error();
            if (!used.insert(*name).second) return f.error(slot_field, "'" + *name + "' is used by an earlier frame");
            *slot.target = *name;
        }
        s.frames.push_back(std::move(entry));
    }
    return {};
}

Result<nlohmann::json> parse_text(const std::string& text, const Fields& f) {
    try {
        return nlohmann::json::parse(text);
    } catch (const nlohmann::json::parse_error& e) {
        // Byte offsets mean little to a person with an editor: give the line and column too.
        // e.byte is 1-based and points at the last character read.
        const size_t byte = std::min(e.byte > 0 ? e.byte - 1 : 0, text.size());
        const size_t line = size_t(std::count(text.begin(), text.begin() + long(byte), '\n')) + 1;
        const size_t line_start = byte == 0 ? std::string::npos : text.rfind('\n', byte - 1);
        const size_t column = byte - (line_start == std::string::npos ? 0 : line_start + 1) + 1;
        // Cut short: the parser failed with nothing but white space after the failure point.
        const bool truncated = text.find_first_not_of(" \t\r\n", byte + 1) == std::string::npos;
        return f.file_error(std::string(truncated ? "truncated JSON (the file ends early)" : "invalid JSON") +
                            " at line " + std::to_string(line) + ", column " + std::to_string(column) + " (" +
                            e.what() + ")");
    } catch (const std::exception& e) {
        return f.file_error(std::string("invalid JSON (") + e.what() + ")");
    }
}

Result<void> parse_format_and_version(const Fields& f, const json& root, const char* format, int& version) {
    if (!root.is_object()) return f.file_error("expected a JSON object at the top level, got " + Fields::type_name(root));
    auto fmt = f.required(root, "", "format");
    if (!fmt) return fmt.error();
    auto name = f.string(**fmt, "format");
    if (!name) return name.error();
    if (*name != format) return f.error("format", "'" + *name + "' is not '" + format + "'");
    auto v = f.required(root, "", "version");
    if (!v) return v.error();
    auto n = f.integer(**v, "version");
    if (!n) return n.error();
    if (*n < 1) return f.error("version", std::to_string(*n) + " is not a valid version (1 or more)");
    if (*n > kSequenceVersion)
        return f.error("version", std::to_string(*n) + " is newer than this reader (version " +
                                      std::to_string(kSequenceVersion) + "); update HeadOn");
    version = int(*n);
    return {};
}

Result<SequenceInfo> parse_header(const Fields& f, const json& root) {
    SequenceInfo info;
    auto sensor = f.required(root, "", "sensor");
    if (!sensor) return sensor.error();
    auto sensor_name = f.string(**sensor, "sensor");
    if (!sensor_name) return sensor_name.error();
    info.sensor = *sensor_name;
    if (const json* c = f.member(root, "color")) {
        auto stream = parse_color_stream(f, *c);
        if (!stream) return stream.error();
        info.color = *stream;
    }
    if (const json* d = f.member(root, "depth")) {
        auto stream = parse_depth_stream(f, *d);
        if (!stream) return stream.error();
        info.depth = *stream;
    }
    if (!info.color && !info.depth) return f.file_error("no 'color' and no 'depth' stream: a sequence needs one");
    if (const json* e = f.member(root, "depth_to_color")) {
        auto m = parse_rigid(f, *e, "depth_to_color");
        if (!m) return m.error();
        info.depth_to_color = *m;
        if (!info.color || !info.depth) return f.error("depth_to_color", "needs both a colour and a depth stream");
    }
    if (const json* p = f.member(root, "provenance")) {
        if (auto ok = f.object(*p, "provenance"); !ok) return ok.error();
        info.provenance = *p;
    }
    return info;
}

Result<HeadPose> parse_head_pose(const Fields& f, const json& value, const std::string& field) {
    if (auto ok = f.object(value, field); !ok) return ok.error();
    HeadPose pose;
    if (const json* camera = f.member(value, "camera")) {
        auto name = f.string(*camera, field + ".camera");
        if (!name) return name.error();
        if (*name != "depth" && *name != "color")
            return f.error(field + ".camera", "'" + *name + "' is not 'depth' or 'color'");
        pose.camera = *name;
    }
    if (const json* m = f.member(value, "head_to_camera")) {
        auto rigid = parse_rigid(f, *m, field + ".head_to_camera");
        if (!rigid) return rigid.error();
        pose.head_to_camera = *rigid;
    }
    if (const json* c = f.member(value, "center_m")) {
        auto v = parse_vec3(f, *c, field + ".center_m");
        if (!v) return v.error();
        pose.center_m = *v;
    }
    if (const json* a = f.member(value, "angles_deg")) {
        auto v = parse_vec3(f, *a, field + ".angles_deg");
        if (!v) return v.error();
        pose.angles_deg = *v;
        auto convention = f.required(value, field, "angles_convention");
        if (!convention) return convention.error();
        auto text = f.string(**convention, field + ".angles_convention");
        if (!text) return text.error();
        pose.angles_convention = *text;
    }
    if (!pose.head_to_camera && !pose.center_m)
        return f.error(field, "needs 'head_to_camera' or 'center_m'");
    return pose;
}

ordered_json head_pose_to_json(const HeadPose& pose) {
    ordered_json j;
    j["camera"] = pose.camera;
    if (pose.head_to_camera) j["head_to_camera"] = rigid_to_json(*pose.head_to_camera);
    if (pose.center_m) j["center_m"] = {pose.center_m->x, pose.center_m->y, pose.center_m->z};
    if (pose.angles_deg) {
        j["angles_deg"] = {pose.angles_deg->x, pose.angles_deg->y, pose.angles_deg->z};
        j["angles_convention"] = pose.angles_convention;
    }
    return j;
}

}  // namespace

nlohmann::json rigid_rows_json(const glm::dmat4& m) {
    nlohmann::json rows = nlohmann::json::array();
    for (int row = 0; row < 4; ++row) rows.push_back({m[0][row], m[1][row], m[2][row], m[3][row]});
    return rows;
}

Result<glm::dmat4> parse_rigid_rows(const nlohmann::json& rows, const std::filesystem::path& file,
                                    const std::string& field) {
    return parse_rigid(Fields(file), rows, field);
}

std::string rigid_transform_problem(const glm::dmat4& m) {
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r)
            if (!std::isfinite(m[c][r])) return "not a finite matrix";
    if (std::abs(m[0][3]) > 1e-6 || std::abs(m[1][3]) > 1e-6 || std::abs(m[2][3]) > 1e-6 || std::abs(m[3][3] - 1) > 1e-6)
        return "last row is not 0 0 0 1";
    double worst = 0;
    for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b)
            worst = std::max(worst, std::abs(glm::dot(glm::dvec3(m[a]), glm::dvec3(m[b])) - (a == b ? 1.0 : 0.0)));
    const double det = glm::dot(glm::dvec3(m[0]), glm::cross(glm::dvec3(m[1]), glm::dvec3(m[2])));
    if (worst > 1e-3 || det < 0) return "rotation part is not orthonormal with determinant +1";
    return {};
}

Result<Sequence> parse_sequence_json(const std::string& text, const std::filesystem::path& path, bool allow_no_frames) {
    const Fields f(path);
    auto root = parse_text(text, f);
    if (!root) return root.error();
    Sequence s;
    if (auto ok = parse_format_and_version(f, *root, kSequenceFormat, s.version); !ok) return ok.error();
    auto info = parse_header(f, *root);
    if (!info) return info.error();
    s.info = std::move(*info);
    if (const json* g = f.member(*root, "groundtruth")) {
        auto name = parse_file_name(f, *g, "groundtruth", "groundtruth", {".json"}, ".json");
        if (!name) return name.error();
        s.groundtruth_file = *name;
    }
    if (auto ok = parse_frames(f, *root, s, allow_no_frames); !ok) return ok.error();
    return s;
}

Result<std::vector<FrameGroundTruth>> parse_groundtruth_json(const std::string& text, const std::filesystem::path& path,
                                                             size_t frame_count, SequenceInfo& info) {
    const Fields f(path);
    auto root = parse_text(text, f);
    if (!root) return root.error();
    int version = 0;
    if (auto ok = parse_format_and_version(f, *root, kGroundTruthFormat, version); !ok) return ok.error();
    if (const json* d = f.member(*root, "description")) {
        if (auto ok = f.object(*d, "description"); !ok) return ok.error();
        info.groundtruth_description = *d;
    }
    auto frames = f.required(*root, "", "frames");
    if (!frames) return frames.error();
    if (!(*frames)->is_array()) return f.error("frames", "expected an array, got " + Fields::type_name(**frames));
    if ((*frames)->size() != frame_count)
        return f.error("frames", "has " + std::to_string((*frames)->size()) + " entries, the sequence has " +
                                     std::to_string(frame_count) + " frames (one entry per frame, {} when unknown)");
    std::vector<FrameGroundTruth> result;
    result.reserve(frame_count);
    for (size_t i = 0; i < frame_count; ++i) {
        const json& frame = (**frames)[i];
        const std::string field = Fields::index("frames", i);
        if (auto ok = f.object(frame, field); !ok) return ok.error();
        FrameGroundTruth gt;
        for (auto it = frame.begin(); it != frame.end(); ++it) {
            if (it.key() == "camera_to_world") {
                if (it->is_null()) continue;
                auto m = parse_rigid(f, *it, field + ".camera_to_world");
                if (!m) return m.error();
                gt.camera_to_world = *m;
            } else if (it.key() == "head_pose") {
                if (it->is_null()) continue;
                auto pose = parse_head_pose(f, *it, field + ".head_pose");
                if (!pose) return pose.error();
                gt.head_pose = *pose;
            } else {
                gt.extra[it.key()] = *it;  // a later stage's field: kept, not judged
            }
        }
        result.push_back(std::move(gt));
    }
    return result;
}

std::string sequence_json_text(const Sequence& s, bool with_groundtruth) {
    ordered_json header = info_header_json(s.info);
    if (with_groundtruth) header["groundtruth"] = s.groundtruth_file.empty() ? kGroundTruthJson : s.groundtruth_file;
    std::string text;
    pretty(header, 0, text);
    text.pop_back();  // the closing brace; the frame list follows, one compact frame per line
    while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
    text += ",\n  \"frames\": [";
    for (size_t i = 0; i < s.frames.size(); ++i) {
        const SequenceFrameEntry& frame = s.frames[i];
        ordered_json j;
        j["timestamp_us"] = frame.timestamp_us;
        if (frame.depth_timestamp_us) j["depth_timestamp_us"] = *frame.depth_timestamp_us;
        if (!frame.color_file.empty()) j["color"] = frame.color_file;
        if (!frame.depth_file.empty()) j["depth"] = frame.depth_file;
        text += (i ? ",\n    " : "\n    ") + j.dump();
    }
    text += "\n  ]\n}\n";
    return text;
}

std::string groundtruth_json_text(const SequenceInfo& info, const std::vector<FrameGroundTruth>& groundtruth) {
    ordered_json header;
    header["format"] = kGroundTruthFormat;
    header["version"] = kSequenceVersion;
    header["description"] = ordered_json::parse(info.groundtruth_description.dump());
    std::string text;
    pretty(header, 0, text);
    text.pop_back();
    while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
    text += ",\n  \"frames\": [";
    for (size_t i = 0; i < groundtruth.size(); ++i) {
        const FrameGroundTruth& gt = groundtruth[i];
        ordered_json j = ordered_json::object();
        if (gt.camera_to_world) j["camera_to_world"] = rigid_to_json(*gt.camera_to_world);
        if (gt.head_pose) j["head_pose"] = head_pose_to_json(*gt.head_pose);
        const ordered_json extra = ordered_json::parse(gt.extra.dump());
        for (auto it = extra.begin(); it != extra.end(); ++it) j[it.key()] = *it;
        text += (i ? ",\n    " : "\n    ") + j.dump();
    }
    text += "\n  ]\n}\n";
    return text;
}

Result<void> validate_sequence_info(const SequenceInfo& info, const std::filesystem::path& path) {
    Sequence s;
    s.info = info;
    auto parsed = parse_sequence_json(sequence_json_text(s, false), path, /*allow_no_frames=*/true);
    if (!parsed) return parsed.error();
    return {};
}

}  // namespace headon::io
