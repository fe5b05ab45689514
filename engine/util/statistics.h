#pragma once
// Order statistics used by every report (evaluation, benchmarks, capture statistics): one definition
// each, so two tables that both say "median" mean the same number.
//   median:   the middle value; for an even count, the mean of the two middle values.
//   quantile: nearest rank, the smallest value with at least q·n values at or below it
//             (q = 0.5 is the lower middle value, q = 1 the maximum).
// Both return 0 for an empty list, which callers print as "no data" where it matters.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

namespace headon {

inline double median(std::vector<double> values) {
    if (values.empty()) return 0;
    const size_t mid = values.size() / 2;
    std::nth_element(values.begin(), values.begin() + long(mid), values.end());
    const double upper = values[mid];
    if (values.size() % 2 != 0) return upper;
    return 0.5 * (upper + *std::max_element(values.begin(), values.begin() + long(mid)));
}

inline double quantile(std::vector<double> values, double q) {
    if (values.empty()) return 0;
    const double rank = std::ceil(std::clamp(q, 0.0, 1.0) * double(values.size()));
    const size_t index = std::min(values.size() - 1, size_t(std::max(rank, 1.0)) - 1);
    std::nth_element(values.begin(), values.begin() + long(index), values.end());
    return values[index];
}

inline double mean(const std::vector<double>& values) {
    if (values.empty()) return 0;
    double sum = 0;
    for (double v : values) sum += v;
    return sum / double(values.size());
}

}  // namespace headon
