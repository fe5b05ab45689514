#pragma once
// A path as error messages show it: in single quotes, so an empty or space-padded name is visible.
#include <filesystem>
#include <string>

namespace headon {

inline std::string quoted(const std::filesystem::path& path) { return "'" + path.string() + "'"; }

}  // namespace headon
