#pragma once
// Records a capture source into a sequence folder (engine/io/sequence_writer.h) — what
// `headon record` runs. The writer is atomic: the folder appears only complete. When the device
// disappears mid-stream (the source gives up reconnecting and closes its queue with an error), the
// frames already recorded are still finished into a valid sequence and the result says the device
// was lost, so the caller can exit non-zero without losing anything.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>

#include "engine/capture/frame_queue.h"
#include "engine/capture/source.h"
#include "engine/io/sequence.h"

namespace headon::capture {

struct RecordOptions {
    std::optional<uint64_t> frames;   // stop after this many frames
    std::optional<double> seconds;    // or after this long (wall clock); neither: until the source ends
    bool overwrite = false;
    size_t queue_capacity = 8;        // frames buffered while the disk is busy; older ones are dropped
    std::function<void(uint64_t frames, const FrameQueueStats& stats)> progress;  // after each frame
};

struct RecordResult {
    uint64_t frames = 0;              // written to the folder
    FrameQueueStats queue;
    SourceStatus source;
    bool device_lost = false;         // the source failed mid-stream (frames up to then are kept)
    std::string end_reason;           // why recording stopped
    double seconds = 0;
};

// The sequence header for a source's streams (sensor, sizes, intrinsics, units, provenance).
io::SequenceInfo sequence_info_for(const SourceInfo& info);

// Errors (nothing written): the output cannot be created, the source cannot start, a frame the
// writer refuses, a failed write, or a device lost before the first frame. A device lost later is
// not an error: the result has device_lost set and the folder holds the frames recorded.
Result<RecordResult> record_sequence(CaptureSource& source, const std::filesystem::path& out, const RecordOptions& options);

}  // namespace headon::capture
