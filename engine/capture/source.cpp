#include "engine/capture/source.h"

#include <chrono>
#include <cstdlib>

#include "engine/capture/file_source.h"
#include "engine/capture/kinect_source.h"
#include "engine/capture/openni_source.h"
#include "engine/capture/v4l2_source.h"

namespace headon::capture {

int64_t steady_now_us() {
    return std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::steady_clock::now().time_since_epoch())
        .count();
}

const char* state_name(SourceState state) {
    switch (state) {
        case SourceState::idle: return "idle";
        case SourceState::running: return "running";
        case SourceState::reconnecting: return "reconnecting";
        case SourceState::ended: return "ended";
        case SourceState::failed: return "failed";
    }
    return "?";
}

Result<SourceSpec> parse_source_spec(const std::string& text) {
    const auto colon = text.find(':');
    if (colon == std::string::npos || colon == 0)
        return make_error("source '" + text + "': expected KIND:LOCATION (v4l2:/dev/video0, kinect:0, openni:0, file:DIR)");
    SourceSpec spec;
    spec.kind = text.substr(0, colon);
    std::string rest = text.substr(colon + 1);
    if (spec.kind != "v4l2" && spec.kind != "kinect" && spec.kind != "openni" && spec.kind != "file")
        return make_error("source '" + text + "': unknown kind '" + spec.kind + "' (v4l2, kinect, openni, file)");
    const auto question = rest.find('?');
    spec.location = rest.substr(0, question);
    if (spec.location.empty()) return make_error("source '" + text + "': empty location after '" + spec.kind + ":'");
    if (question != std::string::npos) {
        std::string query = rest.substr(question + 1);
        size_t start = 0;
        while (start <= query.size()) {
            const size_t amp = query.find('&', start);
            const std::string item = query.substr(start, amp == std::string::npos ? std::string::npos : amp - start);
            const size_t eq = item.find('=');
            if (item.empty() || eq == std::string::npos || eq == 0 || eq + 1 == item.size())
                return make_error("source '" + text + "': option '" + item + "' is not KEY=VALUE");
            spec.options[item.substr(0, eq)] = item.substr(eq + 1);
            if (amp == std::string::npos) break;
            start = amp + 1;
        }
    }
    return spec;
}

Result<void> check_known_options(const SourceSpec& spec, std::initializer_list<const char*> known) {
    for (const auto& [key, value] : spec.options) {
        bool found = false;
        std::string names;
        for (const char* k : known) {
            found = found || key == k;
            names += names.empty() ? k : std::string(", ") + k;
        }
        if (!found)
            return make_error(spec.kind + ":" + spec.location + ": unknown option '" + key + "'" +
                              (names.empty() ? " (this source takes none)" : " (known: " + names + ")"));
    }
    return {};
}

Result<int> int_option(const SourceSpec& spec, const std::string& key, int fallback, int min_value, int max_value) {
    auto it = spec.options.find(key);
    if (it == spec.options.end()) return fallback;
    char* end = nullptr;
    const long v = std::strtol(it->second.c_str(), &end, 10);
    if (!end || *end || v < min_value || v > max_value)
        return make_error(spec.kind + ":" + spec.location + ": option " + key + "=" + it->second + " is not an integer in [" +
                          std::to_string(min_value) + ", " + std::to_string(max_value) + "]");
    return int(v);
}

Result<std::unique_ptr<CaptureSource>> open_source(const std::string& text, const SourceOpenOptions& options) {
    auto spec = parse_source_spec(text);
    if (!spec) return spec.error();
    if (spec->kind == "file") return open_file_source(*spec);
    if (spec->kind == "v4l2") return open_v4l2_source(*spec, kernel_v4l2_syscalls(), options);
    if (spec->kind == "kinect") return open_kinect_source(*spec, options);
    return open_openni_source(*spec, options);
}

}  // namespace headon::capture
