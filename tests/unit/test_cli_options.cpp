// The `headon` tool's number options and progress line (apps/headon/args.cpp, progress.cpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "apps/headon/commands.h"
#include "apps/headon/progress.h"

namespace headon::cli {
namespace {

// Args over a literal command line ("--voxel", "abc", ...).
struct CommandLine {
    explicit CommandLine(std::vector<std::string> words) : storage(std::move(words)) {
        for (auto& w : storage) argv.push_back(w.data());
    }
    Args args() { return Args(int(argv.size()), argv.data(), "test"); }
    std::vector<std::string> storage;
    std::vector<char*> argv;
};

const NumberRange k_voxel = NumberRange::closed(0.0005, 0.1, "m");

TEST(CliNumber, AcceptsWholeNumbersInsideTheRange) {
    double v = 0;
    EXPECT_EQ(parse_number("0.004", k_voxel, v), NumberCheck::ok);
    EXPECT_DOUBLE_EQ(v, 0.004);
    EXPECT_EQ(parse_number("4e-3", k_voxel, v), NumberCheck::ok);
    EXPECT_DOUBLE_EQ(v, 0.004);
    // Both ends of a closed range are allowed.
    EXPECT_EQ(parse_number("0.0005", k_voxel, v), NumberCheck::ok);
    EXPECT_EQ(parse_number("0.1", k_voxel, v), NumberCheck::ok);
}

TEST(CliNumber, RefusesJunkThatAtofWouldHaveTaken) {
    double v = 42;
    for (const char* text : {"abc", "0.01x", "", " 0.01", "0.01 ", "+0.01", "0,01", "inf", "nan", "0x1p-7"})
        EXPECT_EQ(parse_number(text, k_voxel, v), NumberCheck::not_a_number) << "'" << text << "'";
    EXPECT_EQ(v, 42) << "a refused value must not be written";
}

TEST(CliNumber, OutOfRangeIsReportedAsSuch) {
    double v = 0;
    EXPECT_EQ(parse_number("0.5", k_voxel, v), NumberCheck::out_of_range);
    EXPECT_EQ(parse_number("0", k_voxel, v), NumberCheck::out_of_range);
    EXPECT_EQ(parse_number("-1", NumberRange::above(0.1, 20), v), NumberCheck::out_of_range);
    EXPECT_EQ(parse_number("1e999", k_voxel, v), NumberCheck::out_of_range);
    // An excluded lower end: 0.1 itself is refused, anything above it is not.
    EXPECT_EQ(parse_number("0.1", NumberRange::above(0.1, 20), v), NumberCheck::out_of_range);
    EXPECT_EQ(parse_number("0.1001", NumberRange::above(0.1, 20), v), NumberCheck::ok);
}

TEST(CliInteger, WholeDecimalIntegersOnly) {
    int64_t v = 0;
    EXPECT_EQ(parse_integer("32768", 16, 32768, v), NumberCheck::ok);
    EXPECT_EQ(v, 32768);
    EXPECT_EQ(parse_integer("-3", -5, 5, v), NumberCheck::ok);
    EXPECT_EQ(v, -3);
    for (const char* text : {"1.5", "12abc", "abc", "", "1e3", " 7"})
        EXPECT_EQ(parse_integer(text, 0, 100000, v), NumberCheck::not_a_number) << "'" << text << "'";
    EXPECT_EQ(parse_integer("32769", 16, 32768, v), NumberCheck::out_of_range);
    EXPECT_EQ(parse_integer("15", 16, 32768, v), NumberCheck::out_of_range);
    EXPECT_EQ(parse_integer("99999999999999999999999", 0, 100, v), NumberCheck::out_of_range);
}

TEST(CliInteger, UnsignedTakesTheFull64BitsAndCallsMinusOutOfRange) {
    uint64_t v = 0;
    EXPECT_EQ(parse_unsigned("18446744073709551615", 0, UINT64_MAX, v), NumberCheck::ok);
    EXPECT_EQ(v, UINT64_MAX);
    EXPECT_EQ(parse_unsigned("18446744073709551616", 0, UINT64_MAX, v), NumberCheck::out_of_range);
    EXPECT_EQ(parse_unsigned("-5", 0, UINT64_MAX, v), NumberCheck::out_of_range);
    EXPECT_EQ(parse_unsigned("-x", 0, UINT64_MAX, v), NumberCheck::not_a_number);
}

TEST(CliArgs, RefusedValueFailsTheCommandAndFallsBack) {
    CommandLine line({"--voxel", "0.01x", "--frames", "20"});
    Args args = line.args();
    EXPECT_EQ(args.number("--voxel", 0.004, k_voxel), 0.004);
    EXPECT_TRUE(args.failed());
    EXPECT_EQ(args.integer("--frames", 300, 1, 100), 20);
    EXPECT_FALSE(args.finish("test")) << "a refused option must keep the command from running";
}

TEST(CliArgs, AbsentOptionsGiveTheFallbackOrNothing) {
    CommandLine line({"--voxel", "0.008"});
    Args args = line.args();
    EXPECT_EQ(args.number("--max-depth", 4.0, NumberRange::above(0.1, 20)), 4.0);
    EXPECT_FALSE(args.integer("--first", 0, 100).has_value());
    EXPECT_FALSE(args.unsigned_integer("--actor", 0, UINT64_MAX).has_value());
    EXPECT_EQ(args.number("--voxel", k_voxel), 0.008);
    EXPECT_TRUE(args.finish("test"));
}

TEST(CliArgs, NegativeNumbersAreValuesNotOptions) {
    CommandLine line({"--max-depth", "-1"});
    Args args = line.args();
    EXPECT_FALSE(args.number("--max-depth", NumberRange::above(0.1, 20)).has_value());
    EXPECT_TRUE(args.failed());
    EXPECT_FALSE(args.finish("test"));
}

// The progress line written to a temporary file, as a terminal or as a log.
std::string run_progress(bool terminal, size_t total, size_t steps) {
    std::FILE* out = std::tmpfile();
    {
        Progress progress("test: frame", total, out, terminal);
        for (size_t i = 1; i <= steps; ++i) progress.update(i, "(%zu)", i * 10);
    }
    std::string text;
    std::rewind(out);
    for (int c; (c = std::fgetc(out)) != EOF;) text += char(c);
    std::fclose(out);
    return text;
}

size_t count(const std::string& text, char c) { return size_t(std::count(text.begin(), text.end(), c)); }

TEST(CliProgress, ALogGetsAboutOneLinePerTenthNotOnePerFrame) {
    const std::string log = run_progress(false, 300, 300);
    EXPECT_EQ(count(log, '\r'), 0u);
    EXPECT_EQ(count(log, '\n'), 11u) << log;  // the first step, each tenth, the last one being the tenth tenth
    EXPECT_NE(log.find("test: frame 1/300 (10)\n"), std::string::npos) << log;
    EXPECT_NE(log.find("test: frame 30/300 (300)\n"), std::string::npos) << log;
    EXPECT_NE(log.find("test: frame 300/300 (3000)\n"), std::string::npos) << log;
}

TEST(CliProgress, ATerminalGetsOneRedrawnLineEndedOnce) {
    const std::string screen = run_progress(true, 300, 300);
    EXPECT_EQ(count(screen, '\n'), 1u) << "one line, ended at the last step";
    EXPECT_EQ(screen.back(), '\n');
    EXPECT_GE(count(screen, '\r'), 2u);  // the first step and the last, at least
    EXPECT_NE(screen.find("\rtest: frame 300/300 (3000)"), std::string::npos);
}

TEST(CliProgress, AnUnfinishedLineIsEndedBeforeOtherOutput) {
    const std::string screen = run_progress(true, 300, 5);  // stopped early, as on an error
    EXPECT_EQ(count(screen, '\n'), 1u) << "the destructor (or end_line) ends the open line";
    const std::string log = run_progress(false, 0, 5);  // unknown total: the first step only, within 10 s
    EXPECT_EQ(log, "test: frame 1 (10)\n");
}

}  // namespace
}  // namespace headon::cli
