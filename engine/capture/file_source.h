#pragma once
// file:DIR — a sequence folder (engine/io/sequence.h) — or file:CLIP.mp4 — a video OpenCV can
// decode (colour only) — played back as a capture source:
//   ?pace=realtime (default)  each frame is handed over when its timestamp comes due relative to
//                             the first (arrival_us = that moment, so decoding counts as latency,
//                             as a camera's MJPEG decode does); a slow consumer loses frames.
//   ?pace=fast                as fast as the consumer takes them, no frame dropped (the source
//                             waits when the queue is full); arrival_us = when reading began.
//   ?loop=1                   start over at the end (realtime only makes sense then); timestamps
//                             keep increasing by the sequence's length plus one frame interval.
//   ?frames=N                 only the first N frames.
// Frames keep the file's timestamps (µs) and depth its stored units (SourceInfo::depth_unit_m),
// so recording a file source writes the same depth values back (record → play is bit-exact).
// Float-metre (EXR) depth is handed out in millimetres, rounded (info().notes says so).
#include <memory>

#include "engine/capture/source.h"

namespace headon::capture {

// Errors: no such folder or file, a folder that is not a sequence (open_sequence's message), a
// video OpenCV cannot open, an unknown option.
Result<std::unique_ptr<CaptureSource>> open_file_source(const SourceSpec& spec);

}  // namespace headon::capture
