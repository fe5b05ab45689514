#pragma once
// A folder that appears whole or not at all (docs/formats.md, "Atomic writes"): everything is
// written into a hidden sibling ".NAME.partial-<pid>-<random>", and publish() renames it to NAME,
// moving an existing NAME aside first and removing it only after the new one is in place. Until
// publish() succeeds, destroying the object removes the partial folder and NAME is untouched.
// `replaceable` says which existing NAME may be replaced (e.g. only a folder holding rig.json), so
// a mistyped output path cannot delete someone's data; an empty folder always may be.
#include <filesystem>
#include <functional>

#include "engine/util/result.h"

namespace headon::io {

class AtomicFolder {
public:
    using Replaceable = std::function<bool(const std::filesystem::path& existing)>;
    // Errors: the parent folder does not exist, NAME exists and may not be replaced, cannot create.
    static Result<AtomicFolder> create(const std::filesystem::path& dir, const Replaceable& replaceable);
    AtomicFolder(AtomicFolder&& other) noexcept;
    AtomicFolder& operator=(AtomicFolder&&) = delete;
    AtomicFolder(const AtomicFolder&) = delete;
    ~AtomicFolder();

    const std::filesystem::path& partial() const { return m_partial; }  // write here
    const std::filesystem::path& target() const { return m_target; }
    Result<void> publish();

private:
    AtomicFolder(std::filesystem::path target, std::filesystem::path partial) : m_target(std::move(target)), m_partial(std::move(partial)) {}
    std::filesystem::path m_target, m_partial;
    bool m_active = false;
};

}  // namespace headon::io
