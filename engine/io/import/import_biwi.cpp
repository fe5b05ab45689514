// Biwi Kinect Head Pose, as laid out in ../shared/data/rgbd/biwi_seq01:
//   SRC/<frames>/depth/frame_NNNNN.png (uint16 mm), SRC/<frames>/rgb/frame_NNNNN.png (8-bit RGB),
//   SRC/<frames>/depth_intrinsics_fx_fy_cx_cy.txt, SRC/*_gt_decoded.csv (head pose per original frame).
// SRC may also be the frames folder itself (then the CSV is looked for there and in its parent).
//  - Timestamps: none in the layout; original frame number / 30 Hz (nominal Kinect v1 rate).
//  - Frame numbers: local frame k is original frame k + frame_offset (default 3: the data README
//    says the five frames are most likely frames 3–7, unconfirmed). Recorded in provenance.
//  - Intrinsics: depth from the text file; colour from the published values of the sequence
//    (only sequence 01 is tabled here: 517.679, 517.679, 320, 240.5) or --color-intrinsics; both
//    with integer pixel centres, so cx, cy + 0.5. Depth→colour extrinsics unknown (null).
//  - Ground truth: head centre (mm → m, depth-camera frame) and the three angles unchanged, with
//    their convention named; no rotation matrix is derived because the convention is unconfirmed.
#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <system_error>

#include "engine/io/import/import_common.h"

namespace headon::io {
namespace {


constexpr int kDefaultFrameOffset = 3;
constexpr const char* kAnglesConvention =
    "Biwi: the three decoded angles in file order (commonly read as pitch, yaw, roll; convention unconfirmed)";

struct HeadRow {
    glm::dvec3 center_mm{0};
    glm::dvec3 angles_deg{0};
};

bool has_frames(const std::filesystem::path& dir) {
    std::error_code ec;
    return std::filesystem::is_directory(dir / "depth", ec) || std::filesystem::is_directory(dir / "rgb", ec);
}

Result<std::filesystem::path> find_frames_dir(const std::filesystem::path& src) {
    if (has_frames(src)) return src;
    std::vector<std::filesystem::path> found;
    std::error_code ec;
    for (std::filesystem::directory_iterator it(src, ec), end; !ec && it != end; it.increment(ec))
        if (it->is_directory(ec) && has_frames(it->path())) found.push_back(it->path());
    if (found.size() == 1) return found.front();
    if (found.empty()) return make_error("Biwi dataset " + quoted(src) + ": no depth/ or rgb/ folder in it nor in a sub-folder");
    return make_error("Biwi dataset " + quoted(src) + ": several sub-folders with depth/ or rgb/; name one");
}

// Frame number from "frame_00042.png"; -1 when the name is not of that form.
int frame_number(const std::filesystem::path& file) {
    static const std::regex pattern("frame_([0-9]+)\\.png");
    std::smatch m;
    const std::string name = file.filename().string();
    if (!std::regex_match(name, m, pattern)) return -1;
    return std::stoi(m[1].str());
}

Result<std::map<int, HeadRow>> read_head_csv(const std::filesystem::path& path) {
    std::ifstream in(path);
    if (!in) return make_error("Biwi ground truth " + quoted(path) + ": cannot open for reading");
    std::map<int, HeadRow> rows;
    std::string text;
    for (int line = 1; std::getline(in, text); ++line) {
        if (text.empty() || text[0] == '#' || text.find_first_not_of(" \t\r") == std::string::npos) continue;
        std::vector<double> values;
        std::stringstream cells(text);
        std::string cell;
        while (std::getline(cells, cell, ',')) {
            double v = 0;
            const size_t b = cell.find_first_not_of(" \t"), e = cell.find_last_not_of(" \t\r");
            const std::string t = b == std::string::npos ? "" : cell.substr(b, e - b + 1);
            const auto [ptr, err] = std::from_chars(t.data(), t.data() + t.size(), v);
            if (t.empty() || err != std::errc() || ptr != t.data() + t.size() || !std::isfinite(v))
                return make_error("Biwi ground truth " + quoted(path) + ", line " + std::to_string(line) + ": '" + t +
                                  "' is not a number");
            values.push_back(v);
        }
        if (values.size() != 7 || values[0] != std::floor(values[0]))
            return make_error("Biwi ground truth " + quoted(path) + ", line " + std::to_string(line) +
                              ": expected 'frame,center_x_mm,center_y_mm,center_z_mm,angle0,angle1,angle2'");
        rows[int(values[0])] = {{values[1], values[2], values[3]}, {values[4], values[5], values[6]}};
    }
    return rows;
}

std::optional<std::filesystem::path> find_csv(const std::filesystem::path& src, const std::filesystem::path& frames) {
    for (const auto& dir : {src, frames, frames.parent_path()}) {
        auto files = import::list_files(dir, {".csv"});
        for (const auto& f : files)
            if (f.filename().string().find("gt") != std::string::npos) return f;
    }
    return std::nullopt;
}

// Published RGB intrinsics per Biwi sequence (fx, fy, cx, cy, integer centres); only those we have.
std::optional<std::array<double, 4>> tabled_color_intrinsics(const std::filesystem::path& src,
                                                             const std::filesystem::path& frames) {
    static const std::regex pattern("seq0*([0-9]+)");
    for (const auto& dir : {src, frames}) {
        std::smatch m;
        const std::string name = dir.filename().string();
        if (std::regex_search(name, m, pattern) && std::stoi(m[1].str()) == 1)
            return std::array<double, 4>{517.679, 517.679, 320.0, 240.5};
    }
    return std::nullopt;
}

}  // namespace

Result<std::unique_ptr<Importer>> open_biwi_importer(const std::filesystem::path& src, const ImportOptions& options) {
    std::error_code ec;
    if (!std::filesystem::is_directory(src, ec)) return make_error("Biwi dataset " + quoted(src) + ": no such directory");
    auto frames_dir = find_frames_dir(src);
    if (!frames_dir) return frames_dir.error();
    std::vector<std::string> notes;
    const int offset = options.frame_offset.value_or(kDefaultFrameOffset);

    auto depth_files = import::list_files(*frames_dir / "depth", {".png"});
    if (depth_files.empty()) return make_error("Biwi dataset " + quoted(*frames_dir / "depth") + ": no depth PNG");
    const bool with_color = std::filesystem::is_directory(*frames_dir / "rgb", ec);

    SequenceInfo info;
    info.sensor = "Microsoft Kinect v1 (Biwi Kinect Head Pose)";
    DepthStream depth;
    if (auto ok = import::stream_size_from(depth_files.front(), depth.width, depth.height); !ok) return ok.error();
    const auto k_path = *frames_dir / "depth_intrinsics_fx_fy_cx_cy.txt";
    auto k_lines = read_number_lines(k_path, "Biwi depth intrinsics");
    if (!k_lines) return k_lines.error();
    std::vector<double> k;
    for (const auto& l : *k_lines) k.insert(k.end(), l.numbers.begin(), l.numbers.end());
    if (k.size() != 4 || k[0] <= 0 || k[1] <= 0)
        return make_error("Biwi depth intrinsics " + quoted(k_path) + ": expected 4 numbers fx fy cx cy with fx, fy > 0");
    depth.calibration = import::integer_centre_calibration(k[0], k[1], k[2], k[3], depth.width, depth.height);
    info.depth = depth;

    if (with_color) {
        ColorStream color;
        const auto first_color = *frames_dir / "rgb" / depth_files.front().filename();
        if (auto ok = import::stream_size_from(first_color, color.width, color.height); !ok) return ok.error();
        if (auto tabled = tabled_color_intrinsics(src, *frames_dir); tabled && !options.color_intrinsics) {
            const auto& c = *tabled;
            color.calibration = import::integer_centre_calibration(c[0], c[1], c[2], c[3], color.width, color.height);
            notes.push_back("colour intrinsics: Biwi sequence 01's published 517.679, 517.679, 320, 240.5");
        } else if (!options.color_intrinsics) {
            notes.push_back("colour intrinsics unknown for this sequence (pass --color-intrinsics fx,fy,cx,cy)");
        }
        info.color = color;
        notes.push_back("depth-to-colour extrinsics unknown (not published for this sequence)");
    }
    import::apply_color_override(info, options, notes);

    std::map<int, HeadRow> head;
    const auto csv = find_csv(src, *frames_dir);
    if (csv) {
        auto rows = read_head_csv(*csv);
        if (!rows) return rows.error();
        head = std::move(*rows);
        info.groundtruth_description = {
            {"head_pose", "Biwi head pose from " + csv->filename().string() +
                              ": centre of the head in the depth camera's frame (metres) and three angles in "
                              "degrees, unchanged; local frame k is original frame k + " + std::to_string(offset)}};
    } else {
        notes.push_back("no *_gt*.csv: no head poses");
    }
    info.provenance = {{"importer", "biwi"},
                       {"source", std::filesystem::absolute(src, ec).string()},
                       {"frame_offset", offset},
                       {"frame_offset_note", "local frame k = original frame k + frame_offset (default 3, unconfirmed)"},
                       {"timestamps", "original frame number / 30 Hz (nominal; the layout has none)"}};

    std::vector<WriterFrame> frames;
    size_t with_head = 0;
    for (const auto& file : depth_files) {
        const int local = frame_number(file);
        if (local < 0) return make_error("Biwi frame " + quoted(file) + ": name is not frame_NNNNN.png");
        WriterFrame f;
        f.timestamp_us = import::nominal_timestamp_us(local + offset, 30.0);
        f.depth = file;
        if (with_color) {
            const auto color = *frames_dir / "rgb" / file.filename();
            if (!std::filesystem::is_regular_file(color, ec))
                return make_error("Biwi frame " + quoted(file) + ": no colour image " + quoted(color));
            f.color = color;
        }
        if (auto it = head.find(local + offset); it != head.end()) {
            HeadPose pose;
            pose.camera = "depth";
            pose.center_m = it->second.center_mm / 1000.0;
            pose.angles_deg = it->second.angles_deg;
            pose.angles_convention = kAnglesConvention;
            f.groundtruth.head_pose = pose;
            ++with_head;
        }
        frames.push_back(std::move(f));
    }
    if (csv)
        notes.push_back(std::to_string(with_head) + " of " + std::to_string(frames.size()) +
                        " frames have a head pose (frame offset " + std::to_string(offset) + ")");
    return std::unique_ptr<Importer>(
        std::make_unique<import::ListImporter>(std::move(info), std::move(frames), std::move(notes), options));
}

}  // namespace headon::io
