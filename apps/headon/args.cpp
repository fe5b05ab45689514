#include <charconv>
#include <cmath>
#include <cstdio>
#include <string_view>
#include <type_traits>

#include "apps/headon/commands.h"

namespace headon::cli {

namespace {

bool all_digits(std::string_view text) {
    if (text.empty()) return false;
    for (char c : text)
        if (c < '0' || c > '9') return false;
    return true;
}

// The whole text as a T: from_chars takes no leading spaces or '+', and reports overflow.
template <class T>
NumberCheck parse_whole(const std::string& text, T& value) {
    const char* begin = text.data();
    const char* end = begin + text.size();
    const auto [stop, error] = std::from_chars(begin, end, value);
    if (stop != end || text.empty()) {
        // "-5" for an unsigned option is a number, just not an allowed one.
        if constexpr (std::is_unsigned_v<T>)
            if (text.size() > 1 && text[0] == '-' && all_digits(std::string_view(text).substr(1)))
                return NumberCheck::out_of_range;
        return NumberCheck::not_a_number;
    }
    if (error == std::errc::result_out_of_range) return NumberCheck::out_of_range;
    if (error != std::errc()) return NumberCheck::not_a_number;
    if constexpr (std::is_floating_point_v<T>)
        if (!std::isfinite(value)) return NumberCheck::not_a_number;  // "inf", "nan"
    return NumberCheck::ok;
}

template <class T>
NumberCheck parse_in(const std::string& text, T min, T max, T& value) {
    T parsed{};
    const NumberCheck check = parse_whole(text, parsed);
    if (check != NumberCheck::ok) return check;
    if (parsed < min || parsed > max) return NumberCheck::out_of_range;
    value = parsed;
    return NumberCheck::ok;
}

std::string describe(const NumberRange& range) {
    char text[128];
    std::snprintf(text, sizeof(text), "a number in %c%g, %g]%s%s", range.min_excluded ? '(' : '[', range.min, range.max,
                  *range.unit ? " " : "", range.unit);
    return text;
}

template <class T>
std::string describe_integers(T min, T max) {
    return "an integer in " + std::to_string(min) + " .. " + std::to_string(max);
}

}  // namespace

NumberCheck parse_number(const std::string& text, const NumberRange& range, double& value) {
    double parsed = 0;
    const NumberCheck check = parse_whole(text, parsed);
    if (check != NumberCheck::ok) return check;
    const bool above_min = range.min_excluded ? parsed > range.min : parsed >= range.min;
    if (!above_min || parsed > range.max) return NumberCheck::out_of_range;
    value = parsed;
    return NumberCheck::ok;
}

NumberCheck parse_integer(const std::string& text, int64_t min, int64_t max, int64_t& value) {
    return parse_in(text, min, max, value);
}

NumberCheck parse_unsigned(const std::string& text, uint64_t min, uint64_t max, uint64_t& value) {
    return parse_in(text, min, max, value);
}

Args::Args(int argc, char** argv, std::string command)
    : m_command(std::move(command)), m_items(argv, argv + argc), m_used(size_t(argc), false) {}

std::optional<std::string> Args::value(const std::string& name) {
    for (size_t i = 0; i < m_items.size(); ++i) {
        if (m_items[i] != name || m_used[i]) continue;
        m_used[i] = true;
        if (i + 1 >= m_items.size()) {
            std::fprintf(stderr, "headon%s%s: option %s needs a value\n", m_command.empty() ? "" : " ", m_command.c_str(),
                         name.c_str());
            m_failed = true;
            return std::nullopt;
        }
        m_used[i + 1] = true;
        return m_items[i + 1];
    }
    return std::nullopt;
}

bool Args::flag(const std::string& name) {
    for (size_t i = 0; i < m_items.size(); ++i) {
        if (m_items[i] == name && !m_used[i]) {
            m_used[i] = true;
            return true;
        }
    }
    return false;
}

void Args::refuse(const std::string& name, const std::string& text, NumberCheck why, const std::string& expected) {
    const bool integer = expected.starts_with("an integer");
    std::fprintf(stderr, "headon%s%s: %s '%s' is %s; expected %s\n", m_command.empty() ? "" : " ", m_command.c_str(),
                 name.c_str(), text.c_str(),
                 why == NumberCheck::out_of_range ? "out of range" : integer ? "not an integer" : "not a number",
                 expected.c_str());
    m_failed = true;
}

std::optional<double> Args::number(const std::string& name, const NumberRange& range) {
    auto text = value(name);
    if (!text) return std::nullopt;
    double v = 0;
    if (const NumberCheck check = parse_number(*text, range, v); check != NumberCheck::ok) {
        refuse(name, *text, check, describe(range));
        return std::nullopt;
    }
    return v;
}

double Args::number(const std::string& name, double fallback, const NumberRange& range) {
    return number(name, range).value_or(fallback);
}

std::optional<int64_t> Args::integer(const std::string& name, int64_t min, int64_t max) {
    auto text = value(name);
    if (!text) return std::nullopt;
    int64_t v = 0;
    if (const NumberCheck check = parse_integer(*text, min, max, v); check != NumberCheck::ok) {
        refuse(name, *text, check, describe_integers(min, max));
        return std::nullopt;
    }
    return v;
}

int Args::integer(const std::string& name, int fallback, int min, int max) {
    return int(integer(name, int64_t(min), int64_t(max)).value_or(fallback));
}

std::optional<uint64_t> Args::unsigned_integer(const std::string& name, uint64_t min, uint64_t max) {
    auto text = value(name);
    if (!text) return std::nullopt;
    uint64_t v = 0;
    if (const NumberCheck check = parse_unsigned(*text, min, max, v); check != NumberCheck::ok) {
        refuse(name, *text, check, describe_integers(min, max));
        return std::nullopt;
    }
    return v;
}

std::optional<std::string> Args::positional() {
    for (size_t i = 0; i < m_items.size(); ++i) {
        if (m_used[i] || m_items[i].starts_with("--")) continue;
        m_used[i] = true;
        return m_items[i];
    }
    return std::nullopt;
}

bool Args::finish(const char* command) {
    for (size_t i = 0; i < m_items.size(); ++i) {
        if (!m_used[i]) {
            std::fprintf(stderr, "headon %s: unknown option or argument '%s'\n", command, m_items[i].c_str());
            m_failed = true;
        }
    }
    return !m_failed;
}

}  // namespace headon::cli
