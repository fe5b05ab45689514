#pragma once
// `headon play --show`: the played frames in a window (OpenCV highgui), colour and depth side by
// side, depth colour-mapped over a fixed 0.4–4 m so frames compare by eye. Needs a display
// (X11 or Wayland, e.g. Xvfb); q or Esc in the window ends playback.
#include <memory>
#include <string>

#include "engine/capture/frame_queue.h"
#include "engine/util/result.h"

namespace headon::cli {

class PlayWindow {
public:
    // Errors: no display (neither DISPLAY nor WAYLAND_DISPLAY is set), highgui refusing the window.
    static Result<std::unique_ptr<PlayWindow>> open(const std::string& title, double depth_unit_m);
    ~PlayWindow();

    // Draws the frame and handles window events; false once the user asked to stop.
    bool show(const capture::CapturedFrame& frame);
    uint64_t shown() const { return m_shown; }

private:
    PlayWindow(std::string title, double depth_unit_m) : m_title(std::move(title)), m_depth_unit_m(depth_unit_m) {}

    std::string m_title;
    double m_depth_unit_m;
    uint64_t m_shown = 0;
};

}  // namespace headon::cli
