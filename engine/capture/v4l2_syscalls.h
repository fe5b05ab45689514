#pragma once
// The system calls the V4L2 source makes, behind one seam so it can be tested without a kernel
// driver (this machine has no /dev/video*, no vivid, no v4l2loopback): the real implementation
// calls the kernel, V4l2DeviceDouble (v4l2_device_double.h) is an in-process device that follows
// the V4L2 specification. The signatures and error convention are POSIX's: -1 (MAP_FAILED for
// mmap) and errno set.
#include <poll.h>
#include <sys/types.h>

#include <string>
#include <vector>

namespace headon::capture {

class V4l2Syscalls {
public:
    virtual ~V4l2Syscalls() = default;
    virtual int open(const char* path, int flags) = 0;
    virtual int close(int fd) = 0;
    virtual int ioctl(int fd, unsigned long request, void* arg) = 0;
    virtual void* mmap(void* addr, size_t length, int prot, int flags, int fd, off_t offset) = 0;
    virtual int munmap(void* addr, size_t length) = 0;
    virtual int poll(struct pollfd* fds, nfds_t nfds, int timeout_ms) = 0;
    // The device nodes to enumerate (/dev/video*, sorted by number).
    virtual std::vector<std::string> list_devices() = 0;
};

// The kernel's calls (a process-wide instance).
V4l2Syscalls& kernel_v4l2_syscalls();

// ioctl retried on EINTR, as every V4L2 client must.
int xioctl(V4l2Syscalls& sys, int fd, unsigned long request, void* arg);

}  // namespace headon::capture
