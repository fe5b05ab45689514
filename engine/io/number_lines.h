#pragma once
// Small whitespace-separated number files (7-Scenes poses and intrinsics, Redwood trajectories, Biwi
// calibration): one tokeniser for every reader, so they agree on comments and on what a number is.
// Blank lines and lines starting with '#' are skipped; numbers are parsed with from_chars (the locale
// cannot turn "0.5" into 0) and must be finite. Errors name the file and the line.
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "engine/util/result.h"

namespace headon::io {

struct NumberLine {
    int line = 0;  // 1-based line number in the file
    std::vector<double> numbers;
};

// `what` names the file's role in messages ("pose file", "Biwi depth intrinsics").
Result<std::vector<NumberLine>> read_number_lines(const std::filesystem::path& path, const char* what);

// One line's whitespace-separated numbers by the same rule, for readers of formats that mix number
// lines with other lines (.pts headers); nullopt naming the offending token in `bad_token`.
std::optional<std::vector<double>> parse_number_line(std::string_view text, std::string* bad_token = nullptr);

// All numbers of the file in order, lines joined.
Result<std::vector<double>> read_numbers(const std::filesystem::path& path, const char* what);

}  // namespace headon::io
