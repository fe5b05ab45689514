#include "engine/capture/v4l2_device_double.h"

#include <fcntl.h>
#include <sys/mman.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>

namespace headon::capture {

namespace {

// Bytes per line and image size a driver reports for each format (MJPEG: an upper bound).
void fill_sizes(v4l2_pix_format& pix) {
    switch (pix.pixelformat) {
        case V4L2_PIX_FMT_YUYV:
        case V4L2_PIX_FMT_Z16:
            pix.bytesperline = pix.width * 2;
            pix.sizeimage = pix.bytesperline * pix.height;
            break;
        case V4L2_PIX_FMT_NV12:
            pix.bytesperline = pix.width;
            pix.sizeimage = pix.width * pix.height * 3 / 2;
            break;
        default:  // compressed
            pix.bytesperline = 0;
            pix.sizeimage = pix.width * pix.height * 2;
            break;
    }
    pix.field = V4L2_FIELD_NONE;
    pix.colorspace = pix.pixelformat == V4L2_PIX_FMT_MJPEG ? V4L2_COLORSPACE_JPEG
                     : pix.pixelformat == V4L2_PIX_FMT_Z16 ? V4L2_COLORSPACE_RAW
                                                           : V4L2_COLORSPACE_SRGB;
}

uint32_t page_round(uint32_t n) { return (n + 4095u) & ~4095u; }

}  // namespace

struct V4l2DeviceDouble::Buffer {
    std::vector<uint8_t> memory;
    enum class State { user, queued, done } state = State::user;
    uint32_t bytesused = 0;
    int64_t timestamp_us = 0;
    uint32_t sequence = 0;
    int mapped = 0;
};

struct V4l2DeviceDouble::Device {
    V4l2DoubleDevice config;
    bool unplugged = false;
    v4l2_pix_format pix{};
    uint32_t fps_num = 1, fps_den = 30;
    std::vector<Buffer> buffers;
    std::deque<uint32_t> queued, done;
    int owner = -1;  // file handle that allocated the buffers
    bool streaming = false;
    int open_handles = 0;
    uint64_t produced = 0, dropped = 0, eagain = 0;
    uint32_t sequence = 0;

    int mapped_count() const {
        int n = 0;
        for (const Buffer& b : buffers) n += b.mapped;
        return n;
    }
    const V4l2DoubleFormat* format(uint32_t fourcc) const {
        for (const auto& f : config.formats)
            if (f.pixelformat == fourcc) return &f;
        return nullptr;
    }
    // The spec's adjustment: an unknown format becomes the first one, the size the nearest listed.
    v4l2_pix_format adjust(v4l2_pix_format want) const {
        const V4l2DoubleFormat* f = format(want.pixelformat);
        if (!f) f = &config.formats.front();
        v4l2_pix_format out{};
        out.pixelformat = f->pixelformat;
        uint64_t best = UINT64_MAX;
        for (auto [w, h] : f->sizes) {
            const int64_t dw = int64_t(w) - int64_t(want.width), dh = int64_t(h) - int64_t(want.height);
            const auto d = uint64_t(dw * dw + dh * dh);
            if (d < best) best = d, out.width = w, out.height = h;
        }
        fill_sizes(out);
        return out;
    }
    uint32_t nearest_fps(uint32_t num, uint32_t den) const {
        const V4l2DoubleFormat* f = format(pix.pixelformat);
        const double want = num ? double(den) / double(num) : 1e9;
        uint32_t best = f->fps.front();
        for (uint32_t fps : f->fps)
            if (std::abs(double(fps) - want) < std::abs(double(best) - want)) best = fps;
        return best;
    }
};

V4l2DeviceDouble::V4l2DeviceDouble(std::vector<V4l2DoubleDevice> devices) {
    for (auto& d : devices) {
        const std::string path = d.path;
        m_configs[path] = d;
        auto device = std::make_shared<Device>();
        device->config = std::move(d);
        device->pix = device->adjust(v4l2_pix_format{.width = 0xffffffffu, .height = 0xffffffffu,
                                                     .pixelformat = device->config.formats.front().pixelformat});
        device->fps_den = device->config.formats.front().fps.front();
        m_devices[path] = std::move(device);
    }
}

V4l2DeviceDouble::~V4l2DeviceDouble() = default;

int V4l2DeviceDouble::fail(int error) const {
    errno = error;
    return -1;
}

std::shared_ptr<V4l2DeviceDouble::Device> V4l2DeviceDouble::find(const std::string& path) const {
    auto it = m_devices.find(path);
    return it == m_devices.end() ? nullptr : it->second;
}

std::vector<std::string> V4l2DeviceDouble::list_devices() {
    std::lock_guard lock(m_mutex);
    std::vector<std::string> out;
    for (const auto& [path, device] : m_devices) out.push_back(path);
    return out;
}

int V4l2DeviceDouble::open(const char* path, int flags) {
    std::lock_guard lock(m_mutex);
    auto device = find(path);
    if (!device) return fail(ENOENT);
    if ((flags & O_ACCMODE) == O_WRONLY) return fail(EINVAL);
    const int fd = m_next_fd++;
    m_handles[fd] = Handle{device, (flags & O_NONBLOCK) != 0};
    ++device->open_handles;
    return fd;
}

int V4l2DeviceDouble::close(int fd) {
    std::lock_guard lock(m_mutex);
    auto it = m_handles.find(fd);
    if (it == m_handles.end()) return fail(EBADF);
    Device& d = *it->second.device;
    --d.open_handles;
    if (d.owner == fd) {
        // Closing the owner stops streaming and frees the buffers not mapped (the kernel frees
        // mapped pages at munmap).
        d.streaming = false;
        d.owner = -1;
        d.queued.clear();
        d.done.clear();
        if (d.mapped_count() == 0) d.buffers.clear();
    }
    m_handles.erase(it);
    m_changed.notify_all();
    return 0;
}

void* V4l2DeviceDouble::mmap(void*, size_t length, int prot, int flags, int fd, off_t offset) {
    std::lock_guard lock(m_mutex);
    auto it = m_handles.find(fd);
    if (it == m_handles.end()) return errno = EBADF, MAP_FAILED;
    Device& d = *it->second.device;
    if (d.unplugged) return errno = ENODEV, MAP_FAILED;
    if (!(flags & MAP_SHARED) || !(prot & PROT_READ)) return errno = EINVAL, MAP_FAILED;
    for (uint32_t i = 0; i < d.buffers.size(); ++i) {
        if (off_t(i) * off_t(d.buffers[i].memory.size()) != offset) continue;
        if (length == 0 || length > d.buffers[i].memory.size()) return errno = EINVAL, MAP_FAILED;
        ++d.buffers[i].mapped;
        void* p = d.buffers[i].memory.data();
        m_mappings[p] = Mapping{it->second.device, i, length};
        return p;
    }
    return errno = EINVAL, MAP_FAILED;
}

int V4l2DeviceDouble::munmap(void* addr, size_t length) {
    std::lock_guard lock(m_mutex);
    auto it = m_mappings.find(addr);
    if (it == m_mappings.end() || it->second.length != length) return fail(EINVAL);
    Device& d = *it->second.device;
    --d.buffers[it->second.buffer].mapped;
    m_mappings.erase(it);
    if (d.owner < 0 && d.mapped_count() == 0) d.buffers.clear();
    return 0;
}

int V4l2DeviceDouble::poll(struct pollfd* fds, nfds_t nfds, int timeout_ms) {
    std::unique_lock lock(m_mutex);
    auto evaluate = [&]() {
        int ready = 0;
        for (nfds_t i = 0; i < nfds; ++i) {
            fds[i].revents = 0;
            auto it = m_handles.find(fds[i].fd);
            if (it == m_handles.end()) {
                fds[i].revents = POLLNVAL;
            } else {
                const Device& d = *it->second.device;
                if (d.unplugged) fds[i].revents = POLLERR | POLLHUP | POLLPRI;
                else if (!d.streaming || d.owner != fds[i].fd) fds[i].revents = POLLERR;
                else if (!d.done.empty()) fds[i].revents = short(fds[i].events & (POLLIN | POLLRDNORM));
            }
            ready += fds[i].revents != 0;
        }
        return ready;
    };
    int ready = evaluate();
    if (ready || timeout_ms == 0) return ready;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms < 0 ? 3'600'000 : timeout_ms);
    while (!(ready = evaluate())) {
        if (m_changed.wait_until(lock, deadline) == std::cv_status::timeout) return evaluate();
    }
    return ready;
}

int V4l2DeviceDouble::ioctl(int fd, unsigned long request, void* arg) {
    std::unique_lock lock(m_mutex);
    auto it = m_handles.find(fd);
    if (it == m_handles.end()) return fail(EBADF);
    Handle handle = it->second;  // copy: the map may change while a blocking DQBUF waits
    if (handle.device->unplugged) return fail(ENODEV);
    if (!arg) return fail(EFAULT);
    return do_ioctl(fd, handle, request, arg, lock);
}

int V4l2DeviceDouble::do_ioctl(int caller, Handle& handle, unsigned long request, void* arg, std::unique_lock<std::mutex>& lock) {
    Device& d = *handle.device;
    auto owner_check = [&](int who) { return d.owner < 0 || d.owner == who; };
    switch (request) {
        case VIDIOC_QUERYCAP: {
            auto* cap = static_cast<v4l2_capability*>(arg);
            std::memset(cap, 0, sizeof(*cap));
            std::strncpy(reinterpret_cast<char*>(cap->driver), "headon-double", sizeof(cap->driver) - 1);
            std::strncpy(reinterpret_cast<char*>(cap->card), d.config.card.c_str(), sizeof(cap->card) - 1);
            std::strncpy(reinterpret_cast<char*>(cap->bus_info), d.config.bus_info.c_str(), sizeof(cap->bus_info) - 1);
            cap->version = (6u << 16) | (1u << 8);
            cap->device_caps = d.config.video_capture ? (V4L2_CAP_VIDEO_CAPTURE | V4L2_CAP_STREAMING) : V4L2_CAP_META_CAPTURE;
            cap->capabilities = V4L2_CAP_VIDEO_CAPTURE | V4L2_CAP_META_CAPTURE | V4L2_CAP_STREAMING | V4L2_CAP_DEVICE_CAPS;
            return 0;
        }
        case VIDIOC_ENUM_FMT: {
            auto* f = static_cast<v4l2_fmtdesc*>(arg);
            if (f->type != V4L2_BUF_TYPE_VIDEO_CAPTURE || !d.config.video_capture) return fail(EINVAL);
            if (f->index >= d.config.formats.size()) return fail(EINVAL);
            const V4l2DoubleFormat& fmt = d.config.formats[f->index];
            const uint32_t index = f->index;
            std::memset(f, 0, sizeof(*f));
            f->index = index;
            f->type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
            f->pixelformat = fmt.pixelformat;
            f->flags = fmt.pixelformat == V4L2_PIX_FMT_MJPEG ? V4L2_FMT_FLAG_COMPRESSED : 0;
            std::strncpy(reinterpret_cast<char*>(f->description), fmt.description.c_str(), sizeof(f->description) - 1);
            return 0;
        }
        case VIDIOC_ENUM_FRAMESIZES: {
            auto* s = static_cast<v4l2_frmsizeenum*>(arg);
            const V4l2DoubleFormat* fmt = d.format(s->pixel_format);
            if (!fmt || s->index >= fmt->sizes.size()) return fail(EINVAL);
            s->type = V4L2_FRMSIZE_TYPE_DISCRETE;
            s->discrete.width = fmt->sizes[s->index].first;
            s->discrete.height = fmt->sizes[s->index].second;
            return 0;
        }
        case VIDIOC_ENUM_FRAMEINTERVALS: {
            auto* iv = static_cast<v4l2_frmivalenum*>(arg);
            const V4l2DoubleFormat* fmt = d.format(iv->pixel_format);
            if (!fmt || iv->index >= fmt->fps.size()) return fail(EINVAL);
            if (std::find(fmt->sizes.begin(), fmt->sizes.end(), std::pair{iv->width, iv->height}) == fmt->sizes.end())
                return fail(EINVAL);
            iv->type = V4L2_FRMIVAL_TYPE_DISCRETE;
            iv->discrete.numerator = 1;
            iv->discrete.denominator = fmt->fps[iv->index];
            return 0;
        }
        case VIDIOC_G_FMT: {
            auto* f = static_cast<v4l2_format*>(arg);
            if (f->type != V4L2_BUF_TYPE_VIDEO_CAPTURE) return fail(EINVAL);
            f->fmt.pix = d.pix;
            return 0;
        }
        case VIDIOC_TRY_FMT:
        case VIDIOC_S_FMT: {
            auto* f = static_cast<v4l2_format*>(arg);
            if (f->type != V4L2_BUF_TYPE_VIDEO_CAPTURE || !d.config.video_capture) return fail(EINVAL);
            const v4l2_pix_format adjusted = d.adjust(f->fmt.pix);
            if (request == VIDIOC_S_FMT) {
                if (!d.buffers.empty() || d.streaming) return fail(EBUSY);
                d.pix = adjusted;
                // A new format resets the interval to the format's first (as UVC does).
                d.fps_num = 1;
                d.fps_den = d.nearest_fps(d.fps_num, d.fps_den);
            }
            f->fmt.pix = adjusted;
            return 0;
        }
        case VIDIOC_G_PARM:
        case VIDIOC_S_PARM: {
            auto* p = static_cast<v4l2_streamparm*>(arg);
            if (p->type != V4L2_BUF_TYPE_VIDEO_CAPTURE) return fail(EINVAL);
            if (request == VIDIOC_S_PARM) {
                if (d.streaming) return fail(EBUSY);
                d.fps_num = 1;
                d.fps_den = d.nearest_fps(p->parm.capture.timeperframe.numerator, p->parm.capture.timeperframe.denominator);
            }
            std::memset(&p->parm, 0, sizeof(p->parm));
            p->parm.capture.capability = V4L2_CAP_TIMEPERFRAME;
            p->parm.capture.timeperframe.numerator = d.fps_num;
            p->parm.capture.timeperframe.denominator = d.fps_den;
            return 0;
        }
        case VIDIOC_REQBUFS: {
            auto* r = static_cast<v4l2_requestbuffers*>(arg);
            if (r->type != V4L2_BUF_TYPE_VIDEO_CAPTURE) return fail(EINVAL);
            if (r->memory != V4L2_MEMORY_MMAP) return fail(EINVAL);  // this device offers MMAP only
            if (!owner_check(caller)) return fail(EBUSY);
            if (d.streaming || d.mapped_count() > 0) return fail(EBUSY);
            d.buffers.clear();
            d.queued.clear();
            d.done.clear();
            if (r->count == 0) {
                d.owner = -1;
                return 0;
            }
            r->count = std::clamp<uint32_t>(r->count, 2, d.config.max_buffers);
            d.buffers.resize(r->count);
            for (Buffer& b : d.buffers) b.memory.assign(page_round(d.pix.sizeimage), 0);
            d.owner = caller;
            r->capabilities = V4L2_BUF_CAP_SUPPORTS_MMAP;
            return 0;
        }
        case VIDIOC_QUERYBUF:
        case VIDIOC_QBUF:
        case VIDIOC_DQBUF: {
            auto* b = static_cast<v4l2_buffer*>(arg);
            if (b->type != V4L2_BUF_TYPE_VIDEO_CAPTURE || b->memory != V4L2_MEMORY_MMAP) return fail(EINVAL);
            if (d.owner != caller) return fail(d.owner < 0 ? EINVAL : EBUSY);
            auto describe = [&](uint32_t i) {
                const Buffer& buf = d.buffers[i];
                std::memset(b, 0, sizeof(*b));
                b->index = i;
                b->type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
                b->memory = V4L2_MEMORY_MMAP;
                b->length = uint32_t(buf.memory.size());
                b->m.offset = i * uint32_t(buf.memory.size());
                b->field = V4L2_FIELD_NONE;
                b->flags = V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC | V4L2_BUF_FLAG_TSTAMP_SRC_EOF |
                           (buf.mapped ? V4L2_BUF_FLAG_MAPPED : 0) |
                           (buf.state == Buffer::State::queued ? V4L2_BUF_FLAG_QUEUED : 0) |
                           (buf.state == Buffer::State::done ? V4L2_BUF_FLAG_DONE : 0);
                b->bytesused = buf.bytesused;
                b->sequence = buf.sequence;
                b->timestamp.tv_sec = buf.timestamp_us / 1'000'000;
                b->timestamp.tv_usec = buf.timestamp_us % 1'000'000;
            };
            if (request == VIDIOC_QUERYBUF) {
                if (b->index >= d.buffers.size()) return fail(EINVAL);
                describe(b->index);
                return 0;
            }
            if (request == VIDIOC_QBUF) {
                if (b->index >= d.buffers.size() || d.buffers[b->index].state != Buffer::State::user) return fail(EINVAL);
                d.buffers[b->index].state = Buffer::State::queued;
                d.queued.push_back(b->index);
                describe(b->index);
                m_changed.notify_all();
                return 0;
            }
            // DQBUF
            if (!d.streaming) return fail(EINVAL);
            if (d.done.empty()) {
                if (handle.nonblocking) {
                    ++d.eagain;
                    return fail(EAGAIN);
                }
                auto device = handle.device;
                m_changed.wait(lock, [&] { return !device->done.empty() || device->unplugged || !device->streaming; });
                if (d.unplugged) return fail(ENODEV);
                if (!d.streaming) return fail(EINVAL);
            }
            const uint32_t i = d.done.front();
            d.done.pop_front();
            d.buffers[i].state = Buffer::State::user;
            describe(i);
            return 0;
        }
        case VIDIOC_STREAMON:
        case VIDIOC_STREAMOFF: {
            if (*static_cast<int*>(arg) != V4L2_BUF_TYPE_VIDEO_CAPTURE) return fail(EINVAL);
            if (d.owner != caller) return fail(d.owner < 0 ? EINVAL : EBUSY);
            if (request == VIDIOC_STREAMON) {
                if (d.buffers.empty()) return fail(EINVAL);
                d.streaming = true;
            } else {
                d.streaming = false;
                for (Buffer& buf : d.buffers) buf.state = Buffer::State::user;
                d.queued.clear();
                d.done.clear();
            }
            m_changed.notify_all();
            return 0;
        }
        default:
            return fail(ENOTTY);
    }
}

bool V4l2DeviceDouble::deliver(const std::string& path, const std::vector<uint8_t>& bytes, int64_t timestamp_us) {
    std::lock_guard lock(m_mutex);
    auto device = find(path);
    if (!device || device->unplugged || !device->streaming) return false;
    Device& d = *device;
    ++d.produced;
    const uint32_t sequence = d.sequence++;
    if (d.queued.empty()) {
        ++d.dropped;
        return false;
    }
    const uint32_t i = d.queued.front();
    d.queued.pop_front();
    Buffer& b = d.buffers[i];
    b.bytesused = uint32_t(std::min(bytes.size(), b.memory.size()));
    std::memcpy(b.memory.data(), bytes.data(), b.bytesused);
    b.timestamp_us = timestamp_us;
    b.sequence = sequence;
    b.state = Buffer::State::done;
    d.done.push_back(i);
    m_changed.notify_all();
    return true;
}

bool V4l2DeviceDouble::wait_for_queued_buffer(const std::string& path, int timeout_ms) {
    std::unique_lock lock(m_mutex);
    return m_changed.wait_for(lock, std::chrono::milliseconds(timeout_ms), [&] {
        auto device = find(path);
        return device && device->streaming && !device->queued.empty();
    });
}

void V4l2DeviceDouble::unplug(const std::string& path) {
    std::lock_guard lock(m_mutex);
    auto it = m_devices.find(path);
    if (it == m_devices.end()) return;
    it->second->unplugged = true;
    it->second->streaming = false;
    m_devices.erase(it);  // the node disappears; open handles keep the Device alive
    m_changed.notify_all();
}

void V4l2DeviceDouble::replug(const std::string& path) {
    std::lock_guard lock(m_mutex);
    auto config = m_configs.find(path);
    if (config == m_configs.end() || m_devices.count(path)) return;
    auto device = std::make_shared<Device>();
    device->config = config->second;
    device->pix = device->adjust(v4l2_pix_format{.width = 0xffffffffu, .height = 0xffffffffu,
                                                 .pixelformat = device->config.formats.front().pixelformat});
    device->fps_den = device->config.formats.front().fps.front();
    m_devices[path] = std::move(device);
    m_changed.notify_all();
}

V4l2DeviceDouble::Observed V4l2DeviceDouble::observe(const std::string& path) const {
    std::lock_guard lock(m_mutex);
    Observed o;
    auto device = find(path);
    if (!device) return o;
    const Device& d = *device;
    o.present = true;
    o.streaming = d.streaming;
    o.pixelformat = d.pix.pixelformat;
    o.width = d.pix.width;
    o.height = d.pix.height;
    o.fps_numerator = d.fps_num;
    o.fps_denominator = d.fps_den;
    o.buffers = uint32_t(d.buffers.size());
    o.mapped = uint32_t(d.mapped_count());
    o.queued = uint32_t(d.queued.size());
    o.done = uint32_t(d.done.size());
    o.open_handles = d.open_handles;
    o.produced = d.produced;
    o.dropped_no_buffer = d.dropped;
    o.eagain = d.eagain;
    return o;
}

}  // namespace headon::capture
