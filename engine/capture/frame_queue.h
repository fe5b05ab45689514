#pragma once
// The latest-frame queue between a capture thread and the frame loop (docs/capture.md).
//
// Capture threads push colour and depth frames as they arrive; the queue pairs them by timestamp
// (nearest partner within `max_pair_gap_us`) and keeps at most `capacity` complete frames for the
// consumer. When the consumer is slower than the camera the OLDEST complete frame is dropped and
// counted — a live pipeline wants the newest frame, never a growing backlog. A frame that finds no
// partner in time (its partner was lost, or the other stream is far ahead) is dropped and counted
// as unpaired. Sources that can wait (a file played as fast as possible) push with wait_if_full
// and are throttled instead, so nothing is dropped.
//
// close() marks the end (a file's end, a device that failed, stop()); pop() then returns what is
// left and afterwards nullopt, and closed_reason() tells why. Thread-safe: any number of producers,
// one consumer.
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <mutex>
#include <optional>
#include <string>

#include "engine/capture/source.h"

namespace headon::capture {

// What the consumer gets: colour, depth, or both (paired).
struct CapturedFrame {
    std::optional<ColorFrame> color;
    std::optional<DepthFrame> depth;
    // The colour timestamp when there is colour, else depth's.
    int64_t timestamp_us() const { return color ? color->timestamp_us : depth ? depth->timestamp_us : 0; }
    // When the frame became complete: the later arrival of its parts.
    int64_t arrival_us() const;
    // When it entered the consumer's queue (set by the queue).
    int64_t queued_us = 0;
};

struct FrameQueueOptions {
    bool expect_color = true;
    bool expect_depth = true;
    size_t capacity = 2;               // complete frames kept for the consumer (≥ 1)
    int64_t max_pair_gap_us = 16'667;  // half a frame at 30 Hz
    size_t max_pending = 8;            // unpaired frames kept per stream while waiting for a partner
};

// The streams a source delivers and the pairing gap it declares, `capacity` frames kept.
FrameQueueOptions queue_options_for(const SourceInfo& info, size_t capacity = 2);

struct FrameQueueStats {
    uint64_t color_in = 0, depth_in = 0;  // frames pushed
    uint64_t completed = 0;               // complete frames formed
    uint64_t delivered = 0;               // handed to the consumer by pop()
    uint64_t dropped = 0;                 // complete frames dropped because the consumer was slow
    uint64_t unpaired = 0;                // frames dropped without a partner
    uint64_t max_pair_gap_seen_us = 0;    // largest |colour − depth| among paired frames
};

class FrameQueue {
public:
    explicit FrameQueue(FrameQueueOptions options = {});

    // Producers. Pushes after close() are ignored (returns false).
    bool push_color(ColorFrame frame, bool wait_if_full = false);
    bool push_depth(DepthFrame frame, bool wait_if_full = false);

    // Consumer: the oldest complete frame kept, waiting up to `timeout`. nullopt on timeout, or
    // when closed and empty (then closed() is true).
    std::optional<CapturedFrame> pop(std::chrono::milliseconds timeout);

    // No more frames will come. The first call's reason is kept; `error` says whether it was a
    // failure (a device gone) or a normal end (end of file, stop()).
    void close(const std::string& reason, bool error);
    bool closed() const;
    bool closed_with_error() const;
    std::string closed_reason() const;

    FrameQueueStats stats() const;
    const FrameQueueOptions& options() const { return m_options; }

private:
    bool push_complete(CapturedFrame frame, bool wait_if_full, std::unique_lock<std::mutex>& lock);
    void prune_pending();

    FrameQueueOptions m_options;
    mutable std::mutex m_mutex;
    std::condition_variable m_ready_cv, m_space_cv;
    std::deque<CapturedFrame> m_ready;
    std::deque<ColorFrame> m_pending_color;
    std::deque<DepthFrame> m_pending_depth;
    std::optional<int64_t> m_latest_color_us, m_latest_depth_us;
    FrameQueueStats m_stats;
    bool m_closed = false, m_closed_error = false;
    std::string m_closed_reason;
};

}  // namespace headon::capture
