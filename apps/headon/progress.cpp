#include "apps/headon/progress.h"

#include <unistd.h>

#include <cstdarg>

namespace headon::cli {

Progress::Progress(std::string label, size_t total, std::FILE* out, std::optional<bool> terminal)
    : m_label(std::move(label)), m_total(total), m_out(out),
      m_terminal(terminal.value_or(::isatty(::fileno(out)) == 1)) {}

Progress::~Progress() { end_line(); }

bool Progress::due(size_t done, std::chrono::steady_clock::time_point now) {
    const bool last = m_total && done >= m_total;
    if (last || !m_last_print) return true;
    const auto since = now - *m_last_print;
    if (m_terminal) return since >= std::chrono::milliseconds(100);
    if (since >= std::chrono::seconds(m_total ? 30 : 10)) return true;
    return m_total && long(done * 10 / m_total) > m_printed_tenth;
}

void Progress::update(size_t done, const char* format, ...) {
    const auto now = std::chrono::steady_clock::now();
    if (!due(done, now)) return;
    m_last_print = now;
    if (m_total) m_printed_tenth = long(done * 10 / m_total);

    std::string line = m_label + " " + std::to_string(done);
    if (m_total) line += "/" + std::to_string(m_total);
    if (format) {
        char details[256];
        va_list list;
        va_start(list, format);
        std::vsnprintf(details, sizeof(details), format, list);
        va_end(list);
        line += " ";
        line += details;
    }
    const bool last = m_total && done >= m_total;
    if (m_terminal) {
        // Spaces over what a longer previous line left behind.
        const size_t width = line.size();
        if (width < m_drawn_width) line.append(m_drawn_width - width, ' ');
        m_drawn_width = width;
        std::fprintf(m_out, "\r%s", line.c_str());
        m_line_open = true;
        if (last) end_line();
    } else {
        std::fprintf(m_out, "%s\n", line.c_str());
    }
    std::fflush(m_out);
}

void Progress::end_line() {
    if (!m_line_open) return;
    std::fputc('\n', m_out);
    std::fflush(m_out);
    m_line_open = false;
    m_drawn_width = 0;
}

}  // namespace headon::cli
