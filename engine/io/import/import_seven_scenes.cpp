// Microsoft 7-Scenes (through seven_scenes.h): frame-NNNNNN.{depth.png,color.jpg,pose.txt}.
//  - Timestamps: none in the dataset; frame id / 30 Hz (the Kinect v1 rate), so gaps stay visible.
//  - Depth: uint16 mm PNG copied; intrinsics from camera-intrinsics.txt (or 7-Scenes' published
//    585, 585, 320, 240), cx, cy + 0.5.
//  - Colour: the JPEG bytes copied (bit-exact). The colour camera is a second, uncalibrated Kinect
//    camera: its intrinsics and depth_to_color are unknown (null), as the dataset says.
//  - Ground truth: pose.txt, camera-to-world of the depth camera (KinectFusion), unchanged.
#include <system_error>

#include "engine/io/import/import_common.h"
#include "engine/io/seven_scenes.h"

namespace headon::io {

Result<std::unique_ptr<Importer>> open_seven_scenes_importer(const std::filesystem::path& src,
                                                             const ImportOptions& options) {
    auto sequence = open_seven_scenes(src);
    if (!sequence) return sequence.error();
    std::vector<std::string> notes;
    std::error_code ec;

    SequenceInfo info;
    info.sensor = "Microsoft Kinect v1 (7-Scenes)";
    DepthStream depth;
    depth.width = sequence->intrinsics.width;
    depth.height = sequence->intrinsics.height;
    depth.unit_m = 0.001;
    CameraCalibration calibration;
    calibration.pinhole = sequence->intrinsics;  // already +0.5 (seven_scenes.h)
    depth.calibration = calibration;
    info.depth = depth;
    if (sequence->intrinsics_defaulted) notes.push_back("no camera-intrinsics.txt: 7-Scenes' published 585, 585, 320, 240");

    const int first_id = sequence->frame_ids.front();
    const bool with_color = std::filesystem::is_regular_file(color_path(*sequence, first_id), ec);
    if (with_color) {
        ColorStream color;
        if (auto ok = import::stream_size_from(color_path(*sequence, first_id), color.width, color.height); !ok)
            return ok.error();
        info.color = color;  // intrinsics unknown: 7-Scenes' colour camera is uncalibrated
        notes.push_back("colour intrinsics and depth-to-colour extrinsics unknown (7-Scenes' cameras are not calibrated)");
    } else {
        notes.push_back("no colour images: depth only");
    }
    import::apply_color_override(info, options, notes);
    info.provenance = {{"importer", "7scenes"},
                       {"source", std::filesystem::absolute(src, ec).string()},
                       {"timestamps", "frame id / 30 Hz (the dataset has none)"}};

    std::vector<WriterFrame> frames;
    bool any_pose = false;
    for (int id : sequence->frame_ids) {
        if (options.max_frames && frames.size() >= *options.max_frames) break;  // skips reading unused poses
        WriterFrame f;
        f.timestamp_us = import::nominal_timestamp_us(id, 30.0);
        f.depth = depth_path(*sequence, id);
        if (with_color) {
            const auto color = color_path(*sequence, id);
            if (!std::filesystem::is_regular_file(color, ec))
                return make_error("7-Scenes frame " + std::to_string(id) + ": " + quoted(color) +
                                  " is missing (the first frame has colour)");
            f.color = color;
        }
        const auto pose = pose_path(*sequence, id);
        if (std::filesystem::is_regular_file(pose, ec)) {
            auto m = read_pose_matrix(pose);
            if (!m) return m.error();
            f.groundtruth.camera_to_world = *m;
            any_pose = true;
        }
        frames.push_back(std::move(f));
    }
    if (any_pose)
        info.groundtruth_description = {
            {"camera_to_world", "7-Scenes pose.txt: depth camera to world, metres, from KinectFusion tracking"}};
    if (options.max_frames && frames.size() < sequence->frame_ids.size())
        notes.push_back("kept the first " + std::to_string(frames.size()) + " of " +
                        std::to_string(sequence->frame_ids.size()) + " frames (--max-frames)");
    ImportOptions rest = options;
    rest.max_frames.reset();  // applied above
    return std::unique_ptr<Importer>(
        std::make_unique<import::ListImporter>(std::move(info), std::move(frames), std::move(notes), rest));
}

}  // namespace headon::io
