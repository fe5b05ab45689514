#pragma once
// The one progress line of a long loop (frames fused, rendered, recorded, converted) on stderr.
// On a terminal the line is redrawn in place ('\r', at most ten times a second) and ended with a
// newline at the last step. Anywhere else (CI logs, pipes, files) a line is printed at the first
// step, at each tenth of the way, at least every 30 s and at the last step, so that a log keeps
// about a dozen lines per loop instead of one per frame.
#include <chrono>
#include <cstdio>
#include <optional>
#include <string>

namespace headon::cli {

class Progress {
public:
    // Lines read "<label> <done>/<total>[ <details>]"; total 0: not known ("<label> <done>").
    // `terminal` unset: whether `out` is a terminal (isatty).
    Progress(std::string label, size_t total, std::FILE* out = stderr, std::optional<bool> terminal = std::nullopt);
    ~Progress();
    Progress(const Progress&) = delete;
    Progress& operator=(const Progress&) = delete;

    void set_total(size_t total) { m_total = total; }
    // Step `done` (1-based) is complete; the printf-style details follow the count.
    void update(size_t done, const char* format = nullptr, ...) __attribute__((format(printf, 3, 4)));
    // Ends a redrawn line so that a message printed next starts a line of its own (no-op otherwise).
    void end_line();

private:
    bool due(size_t done, std::chrono::steady_clock::time_point now);

    std::string m_label;
    size_t m_total;
    std::FILE* m_out;
    bool m_terminal;
    bool m_line_open = false;
    size_t m_drawn_width = 0;
    long m_printed_tenth = -1;
    std::optional<std::chrono::steady_clock::time_point> m_last_print;
};

}  // namespace headon::cli
