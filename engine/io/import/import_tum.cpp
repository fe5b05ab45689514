// TUM RGB-D (https://cvg.cit.tum.de/data/datasets/rgbd-dataset): SRC/rgb.txt, SRC/depth.txt,
// optional SRC/groundtruth.txt, images where the index files say (rgb/T.png, depth/T.png).
//  - Frames: rgb/depth pairs associated as TUM's associate.py does (tum_association.h); the frame
//    time is the colour image's, the depth image's own time is kept as depth_timestamp_us.
//  - Intrinsics: TUM's published default for every sequence, fx = fy = 525, cx = 319.5, cy = 239.5
//    (integer centres), for both streams: the OpenNI driver registered depth to colour and removed
//    the distortion, so depth_to_color is the identity. --color-intrinsics replaces them.
//  - Depth: 16-bit PNG at 5000 units per metre, copied unchanged with unit_m = 0.0002.
//  - Ground truth: groundtruth.txt (camera-to-world of the colour camera, motion capture) at each
//    frame's time, interpolated or nearest within --groundtruth-tolerance (tum_association.h).
//  - Missing images (index files without the image archive, as in ../shared): an error naming the
//    first missing file, or with skip_missing the frames that exist (see ImportOptions).
//    A listed "rgb/T.png" that is absent is also looked for as "rgb_T.png" in SRC, the flattened
//    name single-frame excerpts use.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <system_error>

#include "engine/io/image_probe.h"
#include "engine/io/import/import_common.h"
#include "engine/io/import/tum_association.h"
#include "engine/io/tum_trajectory.h"

namespace headon::io {
namespace {


constexpr double kTumUnitM = 1.0 / 5000.0;

std::optional<std::filesystem::path> resolve(const std::filesystem::path& root, const std::string& name) {
    std::error_code ec;
    const std::filesystem::path listed = root / name;
    if (std::filesystem::is_regular_file(listed, ec)) return listed;
    std::string flat = name;
    std::replace(flat.begin(), flat.end(), '/', '_');
    const std::filesystem::path flattened = root / flat;
    if (flat != name && std::filesystem::is_regular_file(flattened, ec)) return flattened;
    return std::nullopt;
}

// The ROS bag named in the index header ("# file: 'rgbd_dataset_freiburg3_sitting_xyz.bag'").
std::string bag_name(const std::filesystem::path& index) {
    std::ifstream in(index);
    std::string line;
    for (int i = 0; i < 5 && std::getline(in, line); ++i) {
        const size_t at = line.find("file: '");
        if (line.starts_with("#") && at != std::string::npos) {
            const size_t begin = at + 7, end = line.find('\'', begin);
            if (end != std::string::npos) return line.substr(begin, end - begin);
        }
    }
    return {};
}

struct Pair {
    int64_t color_us = 0, depth_us = 0;
    std::optional<std::filesystem::path> color, depth;
    std::string color_name, depth_name;
};

}  // namespace

Result<std::unique_ptr<Importer>> open_tum_importer(const std::filesystem::path& src, const ImportOptions& options) {
    std::error_code ec;
    if (!std::filesystem::is_directory(src, ec)) return make_error("TUM dataset " + quoted(src) + ": no such directory");
    auto rgb = import::read_tum_index(src / "rgb.txt");
    if (!rgb) return rgb.error();
    auto depth = import::read_tum_index(src / "depth.txt");
    if (!depth) return depth.error();
    if (rgb->empty()) return make_error("TUM index " + quoted(src / "rgb.txt") + ": no entries");
    if (depth->empty()) return make_error("TUM index " + quoted(src / "depth.txt") + ": no entries");

    std::vector<int64_t> rgb_us, depth_us;
    for (const auto& e : *rgb) rgb_us.push_back(e.timestamp_us);
    for (const auto& e : *depth) depth_us.push_back(e.timestamp_us);
    const int64_t max_difference_us = std::llround(options.max_difference_s * 1e6);
    const auto associations = import::associate(rgb_us, depth_us, max_difference_us);
    if (associations.empty())
        return make_error("TUM dataset " + quoted(src) + ": no rgb.txt/depth.txt pair within " +
                          import::format_number(options.max_difference_s) + " s (--max-difference)");

    std::vector<Pair> pairs;
    size_t missing_color = 0, missing_depth = 0;
    std::string first_missing;
    for (const auto& a : associations) {
        Pair p;
        p.color_us = (*rgb)[a.first].timestamp_us;
        p.depth_us = (*depth)[a.second].timestamp_us;
        p.color_name = (*rgb)[a.first].file;
        p.depth_name = (*depth)[a.second].file;
        p.color = resolve(src, p.color_name);
        p.depth = resolve(src, p.depth_name);
        if (!p.color && first_missing.empty()) first_missing = (src / p.color_name).string();
        if (!p.depth && first_missing.empty()) first_missing = (src / p.depth_name).string();
        missing_color += !p.color;
        missing_depth += !p.depth;
        pairs.push_back(std::move(p));
    }
    std::vector<std::string> notes;
    notes.push_back(std::to_string(associations.size()) + " rgb/depth pairs associated from " +
                    std::to_string(rgb->size()) + " colour and " + std::to_string(depth->size()) +
                    " depth entries (max difference " + import::format_number(options.max_difference_s) + " s)");
    const bool keep_color = missing_color < pairs.size(), keep_depth = missing_depth < pairs.size();
    if (missing_color || missing_depth) {
        if (!options.skip_missing)
            return make_error("TUM dataset " + quoted(src) + ": " + std::to_string(missing_color) + " colour and " +
                              std::to_string(missing_depth) + " depth images of the " + std::to_string(pairs.size()) +
                              " associated pairs are missing (first: '" + first_missing +
                              "'); pass --skip-missing to import the frames that exist");
        if (!keep_color) notes.push_back("no colour image exists: the sequence has no colour stream");
        if (!keep_depth) notes.push_back("no depth image exists: the sequence has no depth stream");
    }
    std::vector<Pair> kept;
    for (Pair& p : pairs)
        if ((!keep_color || p.color) && (!keep_depth || p.depth)) kept.push_back(std::move(p));
    if (kept.empty())
        return make_error("TUM dataset " + quoted(src) + ": no associated pair has both its images (first missing: '" +
                          first_missing + "')");
    if (kept.size() < pairs.size())
        notes.push_back("skipped " + std::to_string(pairs.size() - kept.size()) + " of " + std::to_string(pairs.size()) +
                        " pairs whose images are missing (--skip-missing)");

    SequenceInfo info;
    const std::string bag = bag_name(src / "rgb.txt");
    info.sensor = "TUM RGB-D" + (bag.empty() ? std::string() : " (" + bag + ")");
    if (keep_color) {
        ColorStream c;
        if (auto ok = import::stream_size_from(*kept.front().color, c.width, c.height); !ok) return ok.error();
        c.calibration = import::integer_centre_calibration(525.0, 525.0, 319.5, 239.5, c.width, c.height);
        info.color = c;
    }
    if (keep_depth) {
        DepthStream d;
        if (auto ok = import::stream_size_from(*kept.front().depth, d.width, d.height); !ok) return ok.error();
        d.unit_m = kTumUnitM;
        d.calibration = import::integer_centre_calibration(525.0, 525.0, 319.5, 239.5, d.width, d.height);
        info.depth = d;
    }
    if (keep_color && keep_depth) info.depth_to_color = glm::dmat4(1.0);  // registered by the OpenNI driver
    import::apply_color_override(info, options, notes);
    if (options.color_intrinsics && info.depth && info.color) info.depth->calibration = info.color->calibration;
    info.provenance = {{"importer", "tum"},
                       {"source", std::filesystem::absolute(src, ec).string()},
                       {"association_max_difference_s", options.max_difference_s},
                       {"intrinsics", "TUM default (525, 525, 319.5, 239.5 with integer pixel centres), registered"}};

    std::vector<TumPose> trajectory;
    const std::filesystem::path gt_path = src / "groundtruth.txt";
    if (std::filesystem::is_regular_file(gt_path, ec)) {
        auto poses = read_tum_trajectory(gt_path);
        if (!poses) return poses.error();
        trajectory = std::move(*poses);
        std::stable_sort(trajectory.begin(), trajectory.end(),
                         [](const TumPose& x, const TumPose& y) { return x.timestamp < y.timestamp; });
        info.groundtruth_description = {
            {"camera_to_world", "TUM motion capture (groundtruth.txt): the colour camera's optical centre and "
                                "orientation in the motion-capture world, metres; interpolated between the samples "
                                "within " + import::format_number(options.groundtruth_tolerance_s) +
                                " s of the frame time, else the nearest sample within it"}};
    } else {
        notes.push_back("no groundtruth.txt: no camera poses");
    }

    std::vector<WriterFrame> frames;
    size_t with_pose = 0;
    for (const Pair& p : kept) {
        WriterFrame f;
        f.timestamp_us = keep_color ? p.color_us : p.depth_us;
        if (keep_color && keep_depth && p.depth_us != p.color_us) f.depth_timestamp_us = p.depth_us;
        if (keep_color) f.color = *p.color;
        if (keep_depth) f.depth = *p.depth;
        f.groundtruth.camera_to_world =
            import::lookup_pose(trajectory, double(f.timestamp_us) * 1e-6, options.groundtruth_tolerance_s);
        with_pose += bool(f.groundtruth.camera_to_world);
        frames.push_back(std::move(f));
    }
    if (!trajectory.empty())
        notes.push_back(std::to_string(with_pose) + " of " + std::to_string(frames.size()) +
                        " frames have a ground-truth pose (tolerance " +
                        import::format_number(options.groundtruth_tolerance_s) + " s)");
    return std::unique_ptr<Importer>(
        std::make_unique<import::ListImporter>(std::move(info), std::move(frames), std::move(notes), options));
}

}  // namespace headon::io
