#include "compute/face/ict_source.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cstring>
#include <cstdlib>
#include <fstream>
#include <regex>
#include <sstream>

#include <nlohmann/json.hpp>

#include "engine/util/quoted.h"

extern char** environ;

namespace headon::face {

namespace fs = std::filesystem;

namespace {

Result<std::string> read_text(const fs::path& path, const char* what) {
    std::ifstream in(path, std::ios::binary);
    if (!in) return make_error("cannot read " + std::string(what) + " " + quoted(path));
    std::ostringstream text;
    text << in.rdbuf();
    return std::move(text).str();
}

bool is_archive(const fs::path& p) {
    const std::string name = p.filename().string();
    for (const char* ext : {".tar", ".tar.xz", ".txz", ".tar.gz", ".tgz", ".tar.bz2"})
        if (name.size() > std::strlen(ext) && name.compare(name.size() - std::strlen(ext), std::string::npos, ext) == 0)
            return true;
    return false;
}

// `tar -xf ARCHIVE -C DIR` (GNU tar detects the compression), output captured for the message.
Result<void> unpack(const fs::path& archive, const fs::path& into) {
    const fs::path log = into.parent_path() / "tar.log";
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
    posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
    std::string archive_arg = archive.string(), into_arg = into.string();
    std::string tar = "tar", x = "-xf", c = "-C";
    char* argv[] = {tar.data(), x.data(), archive_arg.data(), c.data(), into_arg.data(), nullptr};
    pid_t pid = 0;
    int spawned = posix_spawnp(&pid, "tar", &actions, nullptr, argv, environ);
    posix_spawn_file_actions_destroy(&actions);
    if (spawned != 0) return make_error("cannot unpack " + quoted(archive) + ": `tar` could not be started");
    int status = 0;
    while (waitpid(pid, &status, 0) < 0)
        if (errno != EINTR) return make_error("cannot unpack " + quoted(archive) + ": lost the `tar` process");
    if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return {};
    auto log_text = read_text(log, "tar output");
    std::string output = log_text ? *log_text : "";
    while (!output.empty() && std::isspace(static_cast<unsigned char>(output.back()))) output.pop_back();
    return make_error("cannot unpack " + quoted(archive) + " (truncated or not a tar archive?)" +
                      (output.empty() ? "" : ": " + output));
}

// The FaceXModel folder and README.md under `root`, in the layouts the ICT repository comes in.
Result<void> locate(const fs::path& root, const fs::path& shown, fs::path& model_dir, fs::path& readme) {
    std::error_code ec;
    auto has_neutral = [&](const fs::path& dir) { return fs::is_regular_file(dir / "generic_neutral_mesh.obj", ec); };
    std::vector<fs::path> candidates = {root, root / "FaceXModel"};
    if (fs::is_directory(root, ec))
        for (const auto& entry : fs::directory_iterator(root, ec))
            if (entry.is_directory(ec)) candidates.push_back(entry.path() / "FaceXModel");
    for (const fs::path& dir : candidates) {
        if (!has_neutral(dir)) continue;
        model_dir = dir;
        for (const fs::path& r : {dir / "README.md", dir.parent_path() / "README.md"})
            if (fs::is_regular_file(r, ec)) {
                readme = r;
                return {};
            }
        return make_error("no README.md beside " + quoted(dir) + " in " + quoted(shown) +
                          ": the ICT README gives the landmark indices and the region ranges");
    }
    return make_error("no FaceXModel/generic_neutral_mesh.obj in " + quoted(shown) +
                      " (expected the ICT-FaceKit repository, its FaceXModel folder or a tarball of it)");
}

std::string snake_case(const std::string& text) {
    std::string out;
    for (char ch : text) {
        if (std::isalnum(static_cast<unsigned char>(ch))) out += char(std::tolower(static_cast<unsigned char>(ch)));
        else if (!out.empty() && out.back() != '_') out += '_';
    }
    while (!out.empty() && out.back() == '_') out.pop_back();
    return out;
}

Result<std::vector<uint32_t>> parse_index_line(const std::string& line, const fs::path& path, const std::string& what) {
    std::vector<uint32_t> out;
    std::stringstream stream(line);
    std::string item;
    while (std::getline(stream, item, ',')) {
        const size_t a = item.find_first_not_of(" \t\r"), b = item.find_last_not_of(" \t\r");
        if (a == std::string::npos) continue;
        item = item.substr(a, b - a + 1);
        if (item.find_first_not_of("0123456789") != std::string::npos)
            return make_error(quoted(path) + ": '" + item + "' in the " + what + " list is not an index");
        out.push_back(uint32_t(std::stoul(item)));
    }
    return out;
}

}  // namespace

// ---- IctSource ------------------------------------------------------------------------------------

Result<IctSource> IctSource::open(const fs::path& input) {
    std::error_code ec;
    if (!fs::exists(input, ec)) return make_error("ICT input " + quoted(input) + " does not exist");
    IctSource source;
    source.m_input = input;
    if (fs::is_directory(input, ec)) {
        source.m_root = input;
    } else {
        if (!is_archive(input))
            return make_error("ICT input " + quoted(input) + " is neither a folder nor a .tar/.tar.xz/.tar.gz archive");
        std::string pattern = (fs::temp_directory_path(ec) / "headon-ict-XXXXXX").string();
        if (!::mkdtemp(pattern.data())) return make_error("cannot create a temporary folder to unpack " + quoted(input));
        source.m_temporary = pattern;
        source.m_root = source.m_temporary / "unpacked";
        fs::create_directories(source.m_root, ec);
        if (auto ok = unpack(input, source.m_root); !ok) return ok.error();
    }
    if (auto ok = locate(source.m_root, input, source.m_model_dir, source.m_readme); !ok) return ok.error();
    return source;
}

IctSource::IctSource(IctSource&& other) noexcept { *this = std::move(other); }

IctSource& IctSource::operator=(IctSource&& other) noexcept {
    if (this != &other) {
        std::error_code ec;
        if (!m_temporary.empty()) fs::remove_all(m_temporary, ec);
        m_input = std::move(other.m_input);
        m_root = std::move(other.m_root);
        m_model_dir = std::move(other.m_model_dir);
        m_readme = std::move(other.m_readme);
        m_temporary = std::move(other.m_temporary);
        other.m_temporary.clear();
    }
    return *this;
}

IctSource::~IctSource() {
    std::error_code ec;
    if (!m_temporary.empty()) fs::remove_all(m_temporary, ec);
}

std::string IctSource::describe(const fs::path& file) const {
    if (m_temporary.empty()) return quoted(file);
    return quoted(file.lexically_relative(m_root)) + " in " + quoted(m_input);
}

// ---- README.md ------------------------------------------------------------------------------------

Result<IctReadme> parse_ict_readme(const fs::path& path) {
    auto text = read_text(path, "the ICT README");
    if (!text) return text.error();
    IctReadme out;
    // | #3 | Eye socket left | [13294:13677] | [13226:13629] | 384 | 404 |
    static const std::regex row(
        R"(^\|\s*([^|]*?)\s*\|\s*([^|]*?)\s*\|\s*\[(\d+):(\d+)\]\s*\|\s*\[(\d+):(\d+)\]\s*\|\s*(\d+)\s*\|\s*(\d+)\s*\|)");
    static const std::regex substitutes(R"(substitutes (\d+)-(\d+))");
    const std::vector<std::pair<std::string, std::string>> sections = {{"Face Model Topology", "topology"},
                                                                       {"Face Area Details", "face_area"},
                                                                       {"Eyeball Details", "eyeball"},
                                                                       {"Teeth Details", "teeth"}};
    std::string group;
    bool all_row = false;
    // Landmark lists: the label line, then the first line of comma-separated indices after it.
    struct List {
        const char* label;
        std::vector<uint32_t>* target;
        size_t expected;
        int first_replaced;  // -1: not a substitute list
    };
    std::vector<List> lists = {{"Multi-PIE 68 point facial landmarks", &out.landmarks.multi_pie_68, 68, -1},
                               {"Right jawline", &out.landmarks.jawline_right, 8, 0},
                               {"Left jawline", &out.landmarks.jawline_left, 8, 9},
                               {"Right extended jawline", &out.landmarks.jawline_right_extended, 17, -1},
                               {"Left extended jawline", &out.landmarks.jawline_left_extended, 17, -1}};
    const List* pending = nullptr;
    std::istringstream lines(*text);
    std::string line;
    int line_number = 0;
    while (std::getline(lines, line)) {
        ++line_number;
        if (!line.empty() && line.back() == '\r') line.pop_back();
        const std::string at = quoted(path) + " line " + std::to_string(line_number);
        if (line.rfind("#", 0) == 0) {
            group.clear();
            for (const auto& [title, name] : sections)
                if (line.find(title) != std::string::npos) group = name;
            continue;
        }
        std::smatch m;
        if (std::regex_search(line, m, row)) {
            const uint32_t v0 = uint32_t(std::stoul(m[3])), v1 = uint32_t(std::stoul(m[4]));
            const uint32_t p0 = uint32_t(std::stoul(m[5])), p1 = uint32_t(std::stoul(m[6]));
            const uint32_t vn = uint32_t(std::stoul(m[7])), pn = uint32_t(std::stoul(m[8]));
            if (v1 < v0 || p1 < p0 || v1 - v0 + 1 != vn || p1 - p0 + 1 != pn)
                return make_error(at + ": the ranges of '" + m[2].str() + "' disagree with its counts");
            if (m[2] == "All") {
                out.vertex_count = vn;
                out.polygon_count = pn;
                all_row = true;
                continue;
            }
            if (group.empty()) return make_error(at + ": a region table outside the known sections");
            out.regions.push_back({.name = snake_case(m[2]), .group = group, .vertex_begin = v0, .vertex_end = v1 + 1,
                                   .polygon_begin = p0, .polygon_end = p1 + 1});
            continue;
        }
        if (pending) {
            if (line.find_first_of("0123456789") == std::string::npos) continue;
            auto indices = parse_index_line(line, path, pending->label);
            if (!indices) return indices.error();
            if (indices->size() != pending->expected)
                return make_error(at + ": the '" + pending->label + "' list has " + std::to_string(indices->size()) +
                                  " indices, expected " + std::to_string(pending->expected));
            *pending->target = std::move(*indices);
            pending = nullptr;
            continue;
        }
        for (const List& list : lists) {
            if (line.rfind(list.label, 0) != 0) continue;
            if (list.first_replaced >= 0) {
                // "Right jawline (substitutes 0-7 in Multi PIE):" — the lists replace fixed points.
                std::smatch s;
                if (!std::regex_search(line, s, substitutes) || std::stoi(s[1]) != list.first_replaced ||
                    std::stoi(s[2]) != list.first_replaced + int(list.expected) - 1)
                    return make_error(at + ": expected '" + list.label + " (substitutes " +
                                      std::to_string(list.first_replaced) + "-" +
                                      std::to_string(list.first_replaced + int(list.expected) - 1) + " …)'");
            }
            pending = &list;
            break;
        }
    }
    if (!all_row) return make_error(quoted(path) + " has no topology table with an 'All' row (not the ICT README?)");
    for (const List& list : lists)
        if (list.target->empty())
            return make_error(quoted(path) + " has no '" + list.label + "' list under \"Facial Landmarks\"");
    // The topology table must partition the mesh, as the converter's regions promise.
    uint32_t next_vertex = 0, next_polygon = 0;
    for (const FaceRegion& r : out.regions) {
        if (r.group != "topology") continue;
        if (r.vertex_begin != next_vertex || r.polygon_begin != next_polygon)
            return make_error(quoted(path) + ": the topology table does not cover the mesh contiguously at '" + r.name + "'");
        next_vertex = r.vertex_end;
        next_polygon = r.polygon_end;
    }
    if (next_vertex != out.vertex_count || next_polygon != out.polygon_count)
        return make_error(quoted(path) + ": the topology table does not add up to the 'All' row");
    for (const auto* list : {&out.landmarks.multi_pie_68, &out.landmarks.jawline_right, &out.landmarks.jawline_left,
                             &out.landmarks.jawline_right_extended, &out.landmarks.jawline_left_extended})
        for (uint32_t i : *list)
            if (i >= out.vertex_count) return make_error(quoted(path) + ": landmark vertex " + std::to_string(i) + " is out of range");
    return out;
}

// ---- vertex_indices.json --------------------------------------------------------------------------

Result<IctVertexIndices> parse_ict_vertex_indices(const fs::path& path) {
    auto text = read_text(path, "ICT vertex indices");
    if (!text) return text.error();
    auto json = nlohmann::json::parse(*text, nullptr, /*allow_exceptions=*/false);
    if (json.is_discarded()) return make_error(quoted(path) + " is not valid JSON (truncated?)");
    IctVertexIndices out;
    try {
        out.expressions = json.at("expressions").get<std::vector<std::string>>();
        out.landmarks = json.at("idx_to_landmark_verts").get<std::vector<uint32_t>>();
        out.rigid_landmarks = json.at("idx_to_rigid_landmark_idx").get<std::vector<uint32_t>>();
        out.vertex_sets["fitting"] = json.at("idx_to_fitting_verts").get<std::vector<uint32_t>>();
        out.vertex_sets["rigid"] = json.at("idx_to_rigid_verts").get<std::vector<uint32_t>>();
        out.vertex_sets["laplacian_rigid"] = json.at("idx_to_lap_rigid_verts").get<std::vector<uint32_t>>();
    } catch (const nlohmann::json::exception& e) {
        return make_error(quoted(path) + ": " + e.what());
    }
    if (out.expressions.empty()) return make_error(quoted(path) + " lists no expressions");
    for (uint32_t i : out.rigid_landmarks)
        if (i >= out.landmarks.size()) return make_error(quoted(path) + ": a rigid landmark index is out of range");
    return out;
}

}  // namespace headon::face
