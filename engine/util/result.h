#pragma once
// Result type for fallible set-up (per-frame calls that "cannot fail" abort instead, vk_check.h):
// a value, or a reason (and the VkResult when Vulkan said no). C++20 has no std::expected, so this
// is the small subset the engine uses.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string>
#include <utility>

namespace headon {

struct Error {
    std::string reason;
    int32_t vk_result = 0;  // VkResult, 0 (VK_SUCCESS) when the failure is not Vulkan's
};

template <class T>
class [[nodiscard]] Result {
public:
    Result(T value) : m_value(std::move(value)) {}
    Result(Error error) : m_error(std::move(error)) {}

    bool ok() const { return m_value.has_value(); }
    explicit operator bool() const { return ok(); }
    T& value() { check(); return *m_value; }
    const T& value() const { check(); return *m_value; }
    T* operator->() { return &value(); }
    T& operator*() { return value(); }
    const Error& error() const { return m_error; }

private:
    void check() const {
        if (!m_value) {
            std::fprintf(stderr, "headon: fatal: used a failed result: %s\n", m_error.reason.c_str());
            std::abort();
        }
    }
    std::optional<T> m_value;
    Error m_error;
};

template <>
class [[nodiscard]] Result<void> {
public:
    Result() = default;
    Result(Error error) : m_error(std::move(error)), m_ok(false) {}
    bool ok() const { return m_ok; }
    explicit operator bool() const { return ok(); }
    const Error& error() const { return m_error; }

private:
    Error m_error;
    bool m_ok = true;
};

inline Error make_error(std::string reason, int32_t vk_result = 0) { return Error{std::move(reason), vk_result}; }

}  // namespace headon
