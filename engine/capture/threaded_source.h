#pragma once
// The part every capture source shares: one capture thread, its status, stopping and reconnecting.
// A source derives from ThreadedSource and writes only its loop (run) and the device-specific hooks;
// start/stop/status follow the contract of CaptureSource (source.h) the same way for all of them.
#include <chrono>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <string>
#include <thread>

#include "engine/capture/source.h"

namespace headon::capture {

class ThreadedSource : public CaptureSource {
public:
    explicit ThreadedSource(SourceInfo info, SourceOpenOptions options = {});
    // A derived source calls stop() in its own destructor: the thread calls its virtual run().
    ~ThreadedSource() override;

    const SourceInfo& info() const final { return m_info; }
    Result<void> start(FrameQueue& queue) final;
    // Wakes the thread, closes the queue (which also releases a push waiting for space) with
    // "stopped" unless the thread closed it first, joins, then calls after_stop().
    void stop() final;
    SourceStatus status() const final;

protected:
    // Runs on the caller's thread before the capture thread starts (start the device's streams).
    virtual Result<void> before_start() { return {}; }
    // The capture loop. Returns when stopping() says so or after finish().
    virtual void run() = 0;
    // Runs after the thread has ended (release the device).
    virtual void after_stop() {}

    bool stopping() const;
    // Sleeps until `until` (steady clock) unless stopped first; false when stopped.
    bool sleep_until(std::chrono::steady_clock::time_point until);
    void set_state(SourceState state, const std::string& error = {});
    // Edits the status under the lock (frame counters, errors survived).
    void update_status(const std::function<void(SourceStatus&)>& edit);
    // The end of the stream: the state, and the queue closed with `reason` (an error when failed).
    void finish(SourceState state, const std::string& reason);
    // The thread delivered a frame: the device works again, so a later loss gets all its attempts.
    void frame_delivered() { m_attempts_used = 0; }
    // After the device went away (`why`): waits reconnect_interval_ms and calls `reopen` (which
    // returns an empty string on success, else why it failed), up to reconnect_attempts times in
    // all since the last delivered frame. On giving up, finish(failed) with a message naming the
    // device and the last failure. False when it gave up or was stopped.
    bool reconnect(const std::string& why, const std::function<std::string()>& reopen);

    FrameQueue& queue() { return *m_queue; }
    SourceInfo& mutable_info() { return m_info; }
    const SourceOpenOptions& open_options() const { return m_options; }

private:
    SourceInfo m_info;
    SourceOpenOptions m_options;
    FrameQueue* m_queue = nullptr;
    mutable std::mutex m_mutex;
    std::condition_variable m_wake;
    bool m_stop = false;
    SourceStatus m_status;
    int m_attempts_used = 0;  // capture thread only
    std::thread m_thread;
};

}  // namespace headon::capture
