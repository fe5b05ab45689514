#include "engine/capture/frame_queue.h"

#include <algorithm>
#include <cstdlib>

// GCC 12 reports the moved-from optional<ColorFrame> inside optional<CapturedFrame> as "maybe
// uninitialized" (a known false positive of nested optionals at -O2); the values are initialised.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"

namespace headon::capture {

int64_t CapturedFrame::arrival_us() const {
    int64_t a = color ? color->arrival_us : 0;
    if (depth) a = std::max(a, depth->arrival_us);
    return a;
}

FrameQueueOptions queue_options_for(const SourceInfo& info, size_t capacity) {
    return {.expect_color = info.has_color,
            .expect_depth = info.has_depth,
            .capacity = capacity,
            .max_pair_gap_us = info.pair_gap_us};
}

FrameQueue::FrameQueue(FrameQueueOptions options) : m_options(options) {
    m_options.capacity = std::max<size_t>(1, m_options.capacity);
    m_options.max_pending = std::max<size_t>(1, m_options.max_pending);
}

// Caller holds the lock. Forms nothing; only drops frames that can no longer pair: streams are
// monotonic, so a pending frame older than the other stream's newest frame minus the gap has missed
// every partner it could have had.
void FrameQueue::prune_pending() {
    const int64_t gap = m_options.max_pair_gap_us;
    while (!m_pending_color.empty() && m_latest_depth_us && m_pending_color.front().timestamp_us < *m_latest_depth_us - gap) {
        m_pending_color.pop_front();
        ++m_stats.unpaired;
    }
    while (!m_pending_depth.empty() && m_latest_color_us && m_pending_depth.front().timestamp_us < *m_latest_color_us - gap) {
        m_pending_depth.pop_front();
        ++m_stats.unpaired;
    }
    while (m_pending_color.size() > m_options.max_pending) m_pending_color.pop_front(), ++m_stats.unpaired;
    while (m_pending_depth.size() > m_options.max_pending) m_pending_depth.pop_front(), ++m_stats.unpaired;
}

bool FrameQueue::push_complete(CapturedFrame frame, bool wait_if_full, std::unique_lock<std::mutex>& lock) {
    if (frame.color && frame.depth) {
        const auto gap = uint64_t(std::llabs(frame.color->timestamp_us - frame.depth->timestamp_us));
        m_stats.max_pair_gap_seen_us = std::max(m_stats.max_pair_gap_seen_us, gap);
    }
    ++m_stats.completed;
    if (wait_if_full) {
        m_space_cv.wait(lock, [&] { return m_closed || m_ready.size() < m_options.capacity; });
        if (m_closed) return false;
    }
    while (m_ready.size() >= m_options.capacity) {
        m_ready.pop_front();
        ++m_stats.dropped;
    }
    frame.queued_us = steady_now_us();
    m_ready.push_back(std::move(frame));
    m_ready_cv.notify_one();
    return true;
}

// Pairing is symmetric; this template does it for either stream: `Own` is the pushed frame's
// type, `pending_other` the other stream's waiting frames.
template <class Own, class Other>
static std::optional<Other> take_partner(const Own& frame, std::deque<Other>& pending_other, int64_t gap,
                                         uint64_t& unpaired) {
    size_t best = pending_other.size();
    int64_t best_gap = gap + 1;
    for (size_t i = 0; i < pending_other.size(); ++i) {
        const int64_t g = std::llabs(pending_other[i].timestamp_us - frame.timestamp_us);
        if (g < best_gap) best_gap = g, best = i;
    }
    if (best == pending_other.size()) return std::nullopt;
    // Frames of the other stream older than the partner will never pair (ours are monotonic too).
    unpaired += best;
    Other partner = std::move(pending_other[best]);
    pending_other.erase(pending_other.begin(), pending_other.begin() + long(best) + 1);
    return partner;
}

bool FrameQueue::push_color(ColorFrame frame, bool wait_if_full) {
    std::unique_lock lock(m_mutex);
    if (m_closed) return false;
    ++m_stats.color_in;
    m_latest_color_us = frame.timestamp_us;
    if (!m_options.expect_depth) {
        CapturedFrame out;
        out.color = std::move(frame);
        return push_complete(std::move(out), wait_if_full, lock);
    }
    auto partner = take_partner(frame, m_pending_depth, m_options.max_pair_gap_us, m_stats.unpaired);
    if (!partner) {
        m_pending_color.push_back(std::move(frame));
        prune_pending();
        return true;
    }
    prune_pending();
    CapturedFrame out;
    out.color = std::move(frame);
    out.depth = std::move(*partner);
    return push_complete(std::move(out), wait_if_full, lock);
}

bool FrameQueue::push_depth(DepthFrame frame, bool wait_if_full) {
    std::unique_lock lock(m_mutex);
    if (m_closed) return false;
    ++m_stats.depth_in;
    m_latest_depth_us = frame.timestamp_us;
    if (!m_options.expect_color) {
        CapturedFrame out;
        out.depth = std::move(frame);
        return push_complete(std::move(out), wait_if_full, lock);
    }
    auto partner = take_partner(frame, m_pending_color, m_options.max_pair_gap_us, m_stats.unpaired);
    if (!partner) {
        m_pending_depth.push_back(std::move(frame));
        prune_pending();
        return true;
    }
    prune_pending();
    CapturedFrame out;
    out.color = std::move(*partner);
    out.depth = std::move(frame);
    return push_complete(std::move(out), wait_if_full, lock);
}

std::optional<CapturedFrame> FrameQueue::pop(std::chrono::milliseconds timeout) {
    std::unique_lock lock(m_mutex);
    m_ready_cv.wait_for(lock, timeout, [&] { return !m_ready.empty() || m_closed; });
    if (m_ready.empty()) return std::nullopt;
    std::optional<CapturedFrame> frame(std::in_place, std::move(m_ready.front()));
    m_ready.pop_front();
    ++m_stats.delivered;
    m_space_cv.notify_all();
    return frame;
}

void FrameQueue::close(const std::string& reason, bool error) {
    std::lock_guard lock(m_mutex);
    if (m_closed) return;
    m_closed = true;
    m_closed_error = error;
    m_closed_reason = reason;
    // Frames still waiting for a partner never get one now.
    m_stats.unpaired += m_pending_color.size() + m_pending_depth.size();
    m_pending_color.clear();
    m_pending_depth.clear();
    m_ready_cv.notify_all();
    m_space_cv.notify_all();
}

bool FrameQueue::closed() const {
    std::lock_guard lock(m_mutex);
    return m_closed;
}

bool FrameQueue::closed_with_error() const {
    std::lock_guard lock(m_mutex);
    return m_closed && m_closed_error;
}

std::string FrameQueue::closed_reason() const {
    std::lock_guard lock(m_mutex);
    return m_closed_reason;
}

FrameQueueStats FrameQueue::stats() const {
    std::lock_guard lock(m_mutex);
    return m_stats;
}

}  // namespace headon::capture
