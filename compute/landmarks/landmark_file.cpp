#include "compute/landmarks/landmark_file.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "engine/io/atomic_file.h"
#include "engine/io/number_lines.h"
#include "engine/util/quoted.h"

namespace headon::landmarks {
namespace {

std::string trimmed(const std::string& s) {
    const size_t a = s.find_first_not_of(" \t\r");
    if (a == std::string::npos) return {};
    return s.substr(a, s.find_last_not_of(" \t\r") - a + 1);
}

Error at_line(const std::filesystem::path& path, int line, const std::string& what) {
    return make_error("landmark file " + quoted(path) + ", line " + std::to_string(line) + ": " + what);
}

Result<void> check_file(const std::filesystem::path& path) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) return make_error("landmark file " + quoted(path) + ": no such file");
    return {};
}

}  // namespace

Result<LandmarkPoints> read_pts(const std::filesystem::path& path) {
    if (auto ok = check_file(path); !ok) return ok.error();
    std::ifstream in(path);
    if (!in) return make_error("landmark file " + quoted(path) + ": cannot open for reading");
    // The header's keys in order; the value of n_points must be 68.
    enum class Expect { version, n_points, open, points, close, end } expect = Expect::version;
    LandmarkPoints points{};
    int count = 0;
    std::string text;
    int number = 0;
    while (std::getline(in, text)) {
        ++number;
        const std::string line = trimmed(text);
        if (line.empty()) continue;
        switch (expect) {
            case Expect::version:
                if (line.rfind("version:", 0) != 0 || trimmed(line.substr(8)) != "1")
                    return at_line(path, number, "expected 'version: 1', found '" + line + "'");
                expect = Expect::n_points;
                break;
            case Expect::n_points: {
                auto n = line.rfind("n_points:", 0) == 0 ? io::parse_number_line(line.substr(9)) : std::nullopt;
                if (!n || n->size() != 1) return at_line(path, number, "expected 'n_points: 68', found '" + line + "'");
                if ((*n)[0] != kLandmarkCount)
                    return at_line(path, number, "has " + line.substr(9) + " points; the iBUG layout has 68");
                expect = Expect::open;
                break;
            }
            case Expect::open:
                if (line != "{") return at_line(path, number, "expected '{', found '" + line + "'");
                expect = Expect::points;
                break;
            case Expect::points: {
                if (line == "}") return at_line(path, number, "'}' after " + std::to_string(count) + " of 68 points");
                std::string bad;
                auto xy = io::parse_number_line(line, &bad);
                if (!xy) return at_line(path, number, "'" + bad + "' is not a finite number");
                if (xy->size() != 2) return at_line(path, number, "expected two numbers 'x y', found '" + line + "'");
                points[size_t(count)] = {(*xy)[0] - 0.5, (*xy)[1] - 0.5};
                if (++count == kLandmarkCount) expect = Expect::close;
                break;
            }
            case Expect::close:
                if (line != "}") return at_line(path, number, "expected '}' after 68 points, found '" + line + "'");
                expect = Expect::end;
                break;
            case Expect::end: return at_line(path, number, "unexpected '" + line + "' after '}'");
        }
    }
    if (in.bad()) return make_error("landmark file " + quoted(path) + ": read error");
    if (expect != Expect::end) {
        const char* missing = expect == Expect::version    ? "the 'version: 1' header"
                              : expect == Expect::n_points ? "the 'n_points: 68' header"
                              : expect == Expect::open     ? "'{'"
                              : expect == Expect::points   ? "points"
                                                           : "the closing '}'";
        return make_error("landmark file " + quoted(path) + " ends early: missing " + missing +
                          (expect == Expect::points ? " (" + std::to_string(count) + " of 68 read)" : std::string()));
    }
    return points;
}

Result<LandmarkPoints> read_ljson(const std::filesystem::path& path, const std::string& group) {
    if (auto ok = check_file(path); !ok) return ok.error();
    const std::string where = "landmark file " + quoted(path);
    std::ifstream in(path);
    nlohmann::json doc = nlohmann::json::parse(in, nullptr, false);
    if (doc.is_discarded()) return make_error(where + ": not valid JSON");
    if (!doc.contains("version") || doc["version"] != 3) return make_error(where + ": not menpo LJSON version 3");
    if (!doc.contains("groups") || !doc["groups"].is_object() || doc["groups"].empty())
        return make_error(where + ": no 'groups'");
    const auto& groups = doc["groups"];
    std::string name = group;
    if (name.empty()) name = groups.size() == 1 ? groups.begin().key() : "LJSON";
    if (!groups.contains(name)) return make_error(where + ": no group '" + name + "'");
    const auto& g = groups[name];
    if (!g.contains("landmarks") || !g["landmarks"].contains("points") || !g["landmarks"]["points"].is_array())
        return make_error(where + ": group '" + name + "' has no 'landmarks.points' array");
    const auto& pts = g["landmarks"]["points"];
    if (pts.size() != size_t(kLandmarkCount))
        return make_error(where + ": group '" + name + "' has " + std::to_string(pts.size()) +
                          " points; the iBUG layout has 68");
    LandmarkPoints points{};
    for (size_t i = 0; i < pts.size(); ++i) {
        const auto& p = pts[i];
        if (!p.is_array() || p.size() != 2 || !p[0].is_number() || !p[1].is_number())
            return make_error(where + ": point " + std::to_string(i) + " is not a [y, x] pair of numbers");
        const double y = p[0].get<double>(), x = p[1].get<double>();
        if (!std::isfinite(x) || !std::isfinite(y)) return make_error(where + ": point " + std::to_string(i) + " is not finite");
        points[i] = {x + 0.5, y + 0.5};
    }
    return points;
}

Result<LandmarkPoints> read_landmark_file(const std::filesystem::path& path) {
    const std::string ext = path.extension().string();
    if (ext == ".pts") return read_pts(path);
    if (ext == ".ljson") return read_ljson(path);
    return make_error("landmark file " + quoted(path) + ": unknown format (expected .pts or .ljson)");
}

Result<void> write_pts(const std::filesystem::path& path, const LandmarkPoints& points) {
    std::ostringstream out;
    out << "version: 1\nn_points: " << kLandmarkCount << "\n{\n";
    char line[96];
    for (const glm::dvec2& p : points) {
        std::snprintf(line, sizeof line, "%.6f %.6f\n", p.x + 0.5, p.y + 0.5);
        out << line;
    }
    out << "}\n";
    return io::write_file_atomic(path, out.str());
}

}  // namespace headon::landmarks
