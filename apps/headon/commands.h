#pragma once
// Subcommands of the `headon` tool and the small argument parser they share.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace headon::cli {

// The values a number option accepts: min .. max, both included unless min_excluded ("a depth cut
// above the 0.1 m near cut"). The unit is printed with the range when a value is refused.
struct NumberRange {
    double min, max;
    bool min_excluded = false;
    const char* unit = "";
    static NumberRange closed(double min, double max, const char* unit = "") { return {min, max, false, unit}; }
    static NumberRange above(double min, double max, const char* unit = "") { return {min, max, true, unit}; }
};

enum class NumberCheck { ok, not_a_number, out_of_range };

// The one parser behind every numeric option: the whole text must be a finite number (or, for the
// integer forms, a decimal integer) inside the range; no leading spaces or '+'. out_of_range is a
// well-formed number outside it, overflow and a minus sign on an unsigned value included.
NumberCheck parse_number(const std::string& text, const NumberRange& range, double& value);
NumberCheck parse_integer(const std::string& text, int64_t min, int64_t max, int64_t& value);
NumberCheck parse_unsigned(const std::string& text, uint64_t min, uint64_t max, uint64_t& value);

// "--name value" and "--flag" options; every option must be consumed or it is reported. A number
// option that is not a number or outside its range is reported at once, naming the option, the
// text and the range; failed() is then true, open_gpu() opens nothing and finish() returns false,
// so the command exits with status 2 before any work.
class Args {
public:
    // `command` names the subcommand in messages ("reconstruct", "bench").
    Args(int argc, char** argv, std::string command = "");
    std::optional<std::string> value(const std::string& name);
    bool flag(const std::string& name);
    // Absent (or refused): nullopt, or the fallback.
    std::optional<double> number(const std::string& name, const NumberRange& range);
    double number(const std::string& name, double fallback, const NumberRange& range);
    std::optional<int64_t> integer(const std::string& name, int64_t min, int64_t max);
    int integer(const std::string& name, int fallback, int min, int max);
    std::optional<uint64_t> unsigned_integer(const std::string& name, uint64_t min, uint64_t max);
    // The first unconsumed argument that is not an option (call after every value()).
    std::optional<std::string> positional();
    // Prints unknown options and returns false if any are left.
    bool finish(const char* command);
    bool failed() const { return m_failed; }

private:
    void refuse(const std::string& name, const std::string& text, NumberCheck why, const std::string& expected);

    std::string m_command;
    std::vector<std::string> m_items;
    std::vector<bool> m_used;
    bool m_failed = false;
};

int run_devices(Args& args);
int run_conformance(Args& args);
int run_odometry(Args& args);
int run_bench(Args& args);
int run_model(Args& args);
int run_convert(Args& args);
int run_reconstruct(Args& args);  // TSDF reconstruction (issue 5)
int run_synth(Args& args), run_bench_synth(Args& args);  // synthetic studio (issue 4)
int run_bench_tsdf(Args& args), run_bench_render(Args& args);  // TSDF against Open3D (issue 5), VBR against OpenCV (issue 10)
int run_bench_poisson(Args& args);  // Poisson blend against OpenCV (issue 12, bench_poisson.cpp)
int run_record(Args& args), run_play(Args& args), run_fakenect_dump(Args& args), run_bench_capture(Args& args);  // capture (issue 3)
int run_landmarks(Args& args);  // 68 facial landmarks and their NME (issue 9, item 1)
int run_fit_face(Args& args);   // landmarks lifted to the proxy, the face model fitted (issue 9, items 2–3)
int run_segment(Args& args);    // space-time foreground segmentation (issue 9, item 7)
int run_eyes(Args& args);       // eye calibration: head poses, gaze classes, eye textures (issue 9, item 8)
int run_transfer(Args& args);   // blendshapes and region masks carried onto the proxy (issue 9, item 4)
int run_skeleton(Args& args);   // joints placed, skinning weights and part masks on the proxy (issue 9, item 5)
int run_calibrate(Args& args);  // the rig bundle from the calibration recordings (issue 9, item 9)
int run_rig(Args& args);        // `rig inspect RIGDIR`: summary and pictures of a rig bundle
int run_render(Args& args);     // the target re-rendered from its rig (issue 10)
int run_eval(Args& args);       // `eval render`: self-reenactment against a synthetic actor's frames
int run_eval_gaze(Args& args);  // `eval gaze`: gaze and blinks against the studio's truth (issue 11, item 3)
int run_eval_torso(Args& args); // `eval torso`: the source's torso tracker against the truth (issue 11, item 2)
int run_params(Args& args);     // the studio's ground truth → render parameters (issue 10, item 3)
int run_track(Args& args);      // source tracking (issue 11): face pose and expression per frame
int run_reenact(Args& args);        // reenactment (issue 12): the rig's target does what the source does
int run_eval_reenact(Args& args);   // `eval reenact`: self- and cross-reenactment measured (issue 12, item 5)
int run_bench_reenact(Args& args);  // the paper's Table 1 (issue 12, item 3, bench_reenact.cpp)
int run_demo(Args& args);           // the README's main job: calibrate, reenact, write the videos (issue 12, item 6)
void print_capture_devices();

}  // namespace headon::cli
