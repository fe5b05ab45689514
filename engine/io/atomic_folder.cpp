#include "engine/io/atomic_folder.h"

#include <random>
#include <string>

#include <unistd.h>

#include "engine/util/quoted.h"

namespace headon::io {

namespace fs = std::filesystem;

namespace {

fs::path sibling(const fs::path& dir, const char* tag) {
    return dir.parent_path() / ("." + dir.filename().string() + "." + tag + "-" + std::to_string(::getpid()) + "-" +
                                std::to_string(std::random_device{}()));
}

}  // namespace

Result<AtomicFolder> AtomicFolder::create(const fs::path& dir_in, const Replaceable& replaceable) {
    // A trailing slash would make filename() empty and the partial folder land inside DIR.
    const fs::path dir = dir_in.filename().empty() ? dir_in.parent_path() : dir_in;
    std::error_code ec;
    const fs::path parent = dir.parent_path().empty() ? fs::path(".") : dir.parent_path();
    if (!fs::is_directory(parent, ec)) return make_error("the folder " + quoted(parent) + " does not exist");
    if (fs::exists(dir, ec)) {
        const bool empty = fs::is_directory(dir, ec) && fs::is_empty(dir, ec);
        if (!empty && !(replaceable && replaceable(dir))) return make_error(quoted(dir) + " exists and is not replaceable by this command");
    }
    AtomicFolder folder(dir, sibling(dir, "partial"));
    fs::create_directories(folder.m_partial, ec);
    if (ec) return make_error("cannot create " + quoted(folder.m_partial) + ": " + ec.message());
    folder.m_active = true;
    return folder;
}

AtomicFolder::AtomicFolder(AtomicFolder&& other) noexcept
    : m_target(std::move(other.m_target)), m_partial(std::move(other.m_partial)), m_active(other.m_active) {
    other.m_active = false;
}

AtomicFolder::~AtomicFolder() {
    if (!m_active) return;
    std::error_code ec;
    fs::remove_all(m_partial, ec);
}

Result<void> AtomicFolder::publish() {
    if (!m_active) return make_error("the folder " + quoted(m_target) + " was already published");
    std::error_code ec;
    fs::path old;
    if (fs::exists(m_target, ec)) {
        old = sibling(m_target, "old");
        fs::rename(m_target, old, ec);
        if (ec) return make_error("cannot move the old " + quoted(m_target) + " aside: " + ec.message());
    }
    fs::rename(m_partial, m_target, ec);
    if (ec) {
        const std::string reason = ec.message();
        if (!old.empty()) fs::rename(old, m_target, ec);
        return make_error("cannot rename " + quoted(m_partial) + " to " + quoted(m_target) + ": " + reason);
    }
    m_active = false;
    if (!old.empty()) fs::remove_all(old, ec);
    return {};
}

}  // namespace headon::io
