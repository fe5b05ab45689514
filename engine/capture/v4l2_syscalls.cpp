#include "engine/capture/v4l2_syscalls.h"

#include <fcntl.h>
#include <sys/ioctl.h>
#include <sys/mman.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <filesystem>

namespace headon::capture {
namespace {

class KernelSyscalls final : public V4l2Syscalls {
public:
    int open(const char* path, int flags) override { return ::open(path, flags); }
    int close(int fd) override { return ::close(fd); }
    int ioctl(int fd, unsigned long request, void* arg) override { return ::ioctl(fd, request, arg); }
    void* mmap(void* addr, size_t length, int prot, int flags, int fd, off_t offset) override {
        return ::mmap(addr, length, prot, flags, fd, offset);
    }
    int munmap(void* addr, size_t length) override { return ::munmap(addr, length); }
    int poll(struct pollfd* fds, nfds_t nfds, int timeout_ms) override { return ::poll(fds, nfds, timeout_ms); }
    std::vector<std::string> list_devices() override {
        std::vector<std::pair<int, std::string>> found;
        std::error_code ec;
        for (const auto& entry : std::filesystem::directory_iterator("/dev", ec)) {
            const std::string name = entry.path().filename().string();
            if (name.rfind("video", 0) != 0 || name.size() == 5) continue;
            const std::string digits = name.substr(5);
            if (!std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; })) continue;
            found.emplace_back(std::atoi(digits.c_str()), entry.path().string());
        }
        std::sort(found.begin(), found.end());
        std::vector<std::string> out;
        for (auto& [n, path] : found) out.push_back(path);
        return out;
    }
};

}  // namespace

V4l2Syscalls& kernel_v4l2_syscalls() {
    static KernelSyscalls instance;
    return instance;
}

int xioctl(V4l2Syscalls& sys, int fd, unsigned long request, void* arg) {
    int r;
    do {
        r = sys.ioctl(fd, request, arg);
    } while (r == -1 && errno == EINTR);
    return r;
}

}  // namespace headon::capture
