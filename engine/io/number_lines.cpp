#include "engine/io/number_lines.h"

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <system_error>

#include "engine/util/quoted.h"

namespace headon::io {

std::optional<std::vector<double>> parse_number_line(std::string_view text, std::string* bad_token) {
    std::istringstream tokens{std::string(text)};
    std::vector<double> numbers;
    std::string token;
    while (tokens >> token) {
        double value = 0;
        const char* end = token.data() + token.size();
        const auto [ptr, err] = std::from_chars(token.data(), end, value);
        if (err != std::errc() || ptr != end || !std::isfinite(value)) {
            if (bad_token) *bad_token = token;
            return std::nullopt;
        }
        numbers.push_back(value);
    }
    return numbers;
}

Result<std::vector<NumberLine>> read_number_lines(const std::filesystem::path& path, const char* what) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec))
        return make_error(std::string(what) + " " + quoted(path) + ": no such file");
    std::ifstream in(path);
    if (!in) return make_error(std::string(what) + " " + quoted(path) + ": cannot open for reading");
    std::vector<NumberLine> lines;
    std::string text;
    for (int number = 1; std::getline(in, text); ++number) {
        const size_t first = text.find_first_not_of(" \t\r");
        if (first == std::string::npos || text[first] == '#') continue;
        NumberLine line;
        line.line = number;
        std::string token;
        auto numbers = parse_number_line(text, &token);
        if (!numbers)
            return make_error(std::string(what) + " " + quoted(path) + ", line " + std::to_string(number) + ": '" +
                              token + "' is not a finite number");
        line.numbers = std::move(*numbers);
        lines.push_back(std::move(line));
    }
    if (in.bad()) return make_error(std::string(what) + " " + quoted(path) + ": read error");
    return lines;
}

Result<std::vector<double>> read_numbers(const std::filesystem::path& path, const char* what) {
    auto lines = read_number_lines(path, what);
    if (!lines) return lines.error();
    std::vector<double> numbers;
    for (const NumberLine& line : *lines) numbers.insert(numbers.end(), line.numbers.begin(), line.numbers.end());
    return numbers;
}

}  // namespace headon::io
