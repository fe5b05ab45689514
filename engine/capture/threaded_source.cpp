#include "engine/capture/threaded_source.h"

#include "engine/capture/frame_queue.h"

namespace headon::capture {

ThreadedSource::ThreadedSource(SourceInfo info, SourceOpenOptions options)
    : m_info(std::move(info)), m_options(options) {}

ThreadedSource::~ThreadedSource() {
    // By now the derived part is gone; a derived source that forgot stop() would have its run()
    // racing its destruction, so the thread must already be joined here.
    if (m_thread.joinable()) std::terminate();
}

Result<void> ThreadedSource::start(FrameQueue& queue) {
    std::lock_guard lock(m_mutex);
    if (m_thread.joinable()) return make_error(m_info.spec + ": already started");
    if (auto ok = before_start(); !ok) return ok;
    m_queue = &queue;
    m_stop = false;
    m_attempts_used = 0;
    m_status.state = SourceState::running;
    m_thread = std::thread([this] { run(); });
    return {};
}

void ThreadedSource::stop() {
    {
        std::lock_guard lock(m_mutex);
        if (!m_thread.joinable()) return;
        m_stop = true;
    }
    m_wake.notify_all();
    m_queue->close(m_info.spec + ": stopped", false);
    m_thread.join();
    after_stop();
}

SourceStatus ThreadedSource::status() const {
    std::lock_guard lock(m_mutex);
    return m_status;
}

bool ThreadedSource::stopping() const {
    std::lock_guard lock(m_mutex);
    return m_stop;
}

bool ThreadedSource::sleep_until(std::chrono::steady_clock::time_point until) {
    std::unique_lock lock(m_mutex);
    m_wake.wait_until(lock, until, [&] { return m_stop; });
    return !m_stop;
}

void ThreadedSource::set_state(SourceState state, const std::string& error) {
    std::lock_guard lock(m_mutex);
    m_status.state = state;
    m_status.error = error;
}

void ThreadedSource::update_status(const std::function<void(SourceStatus&)>& edit) {
    std::lock_guard lock(m_mutex);
    edit(m_status);
}

void ThreadedSource::finish(SourceState state, const std::string& reason) {
    set_state(state, state == SourceState::failed ? reason : std::string());
    m_queue->close(reason, state == SourceState::failed);
}

bool ThreadedSource::reconnect(const std::string& why, const std::function<std::string()>& reopen) {
    const int attempts = m_options.reconnect_attempts;
    std::string last;
    while (m_attempts_used < attempts) {
        ++m_attempts_used;
        set_state(SourceState::reconnecting,
                  why + "; reconnect attempt " + std::to_string(m_attempts_used) + " of " + std::to_string(attempts));
        if (!sleep_until(std::chrono::steady_clock::now() + std::chrono::milliseconds(m_options.reconnect_interval_ms)))
            return false;
        last = reopen();
        if (last.empty()) {
            update_status([](SourceStatus& s) {
                s.state = SourceState::running;
                s.error.clear();
                ++s.reconnects;
            });
            return true;
        }
    }
    finish(SourceState::failed, m_info.spec + ": device disconnected (" + why + "); " + std::to_string(attempts) +
                                    " reconnect attempts failed" + (last.empty() ? "" : " (last: " + last + ")"));
    return false;
}

}  // namespace headon::capture
