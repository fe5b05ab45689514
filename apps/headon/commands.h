#pragma once
// Subcommands of the `headon` tool and the small argument parser they share.
#include <optional>
#include <string>
#include <vector>

namespace headon::cli {

// "--name value" and "--flag" options; every option must be consumed or it is reported.
class Args {
public:
    Args(int argc, char** argv);
    std::optional<std::string> value(const std::string& name);
    bool flag(const std::string& name);
    int integer(const std::string& name, int fallback);
    // The first unconsumed argument that is not an option (call after every value()).
    std::optional<std::string> positional();
    // Prints unknown options and returns false if any are left.
    bool finish(const char* command);
    bool failed() const { return m_failed; }

private:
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
int run_bench_tsdf(Args& args);  // TSDF against Open3D (issue 5, bench_tsdf.cpp)
int run_record(Args& args), run_play(Args& args), run_fakenect_dump(Args& args), run_bench_capture(Args& args);  // capture (issue 3)
int run_landmarks(Args& args);  // 68 facial landmarks and their NME (issue 9, item 1)
void print_capture_devices();

}  // namespace headon::cli
