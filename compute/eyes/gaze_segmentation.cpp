#include "compute/eyes/gaze_segmentation.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "engine/util/statistics.h"

namespace headon::eyes {

namespace {

using Frames = std::vector<std::vector<float>>;

double squared_distance(const std::vector<float>& a, const std::vector<float>& b) {
    double s = 0;
    for (size_t j = 0; j < a.size(); ++j) {
        const double d = double(a[j]) - double(b[j]);
        s += d * d;
    }
    return s;
}

// Per-pixel median of the member frames (the mean of the middle pair for an even count, as median()).
std::vector<float> pixel_median(const Frames& frames, const std::vector<size_t>& members) {
    const size_t dims = frames[members.front()].size();
    std::vector<float> out(dims), column(members.size());
    for (size_t j = 0; j < dims; ++j) {
        for (size_t m = 0; m < members.size(); ++m) column[m] = frames[members[m]][j];
        const size_t mid = column.size() / 2;
        std::nth_element(column.begin(), column.begin() + long(mid), column.end());
        float value = column[mid];
        if (column.size() % 2 == 0) value = 0.5f * (value + *std::max_element(column.begin(), column.begin() + long(mid)));
        out[j] = value;
    }
    return out;
}

// ⟨x − m, c − m⟩ / |c − m|²: how far x has gone from m toward c.
double projection(const std::vector<float>& x, const std::vector<float>& m, const std::vector<float>& c) {
    double dot = 0, norm = 0;
    for (size_t j = 0; j < x.size(); ++j) {
        const double dc = double(c[j]) - double(m[j]);
        dot += (double(x[j]) - double(m[j])) * dc;
        norm += dc * dc;
    }
    return norm > 0 ? dot / norm : 0.0;
}

}  // namespace

std::vector<size_t> piecewise_constant_splits(const Frames& frames, const std::vector<float>& weights, int segments) {
    const size_t n = frames.size();
    if (segments < 1) throw std::invalid_argument("segment count must be at least 1");
    if (weights.size() != n) throw std::invalid_argument("one weight per frame is needed");
    const size_t dims = n ? frames[0].size() : 0;
    // Prefix sums of w, w·x and w·|x|², so a segment's cost Σ w|x − μ|² = Σw|x|² − |Σwx|²/Σw is O(dims).
    std::vector<double> sum_w(n + 1, 0.0), sum_sq(n + 1, 0.0);
    std::vector<std::vector<double>> sum_x(n + 1, std::vector<double>(dims, 0.0));
    size_t weighted = 0;
    for (size_t i = 0; i < n; ++i) {
        const double w = weights[i];
        weighted += w > 0;
        sum_w[i + 1] = sum_w[i] + w;
        double sq = 0;
        for (size_t j = 0; j < dims; ++j) {
            sum_x[i + 1][j] = sum_x[i][j] + w * frames[i][j];
            sq += double(frames[i][j]) * frames[i][j];
        }
        sum_sq[i + 1] = sum_sq[i] + w * sq;
    }
    if (weighted < size_t(segments))
        throw std::invalid_argument(std::to_string(weighted) + " frames with weight for " + std::to_string(segments) +
                                    " segments");
    constexpr double inf = std::numeric_limits<double>::infinity();
    // cost[a][b]: the segment of frames [a, b); infinite without a weighted frame.
    std::vector<std::vector<double>> cost(n + 1, std::vector<double>(n + 1, inf));
    for (size_t a = 0; a < n; ++a)
        for (size_t b = a + 1; b <= n; ++b) {
            const double w = sum_w[b] - sum_w[a];
            if (w <= 0) continue;
            double norm = 0;
            for (size_t j = 0; j < dims; ++j) {
                const double s = sum_x[b][j] - sum_x[a][j];
                norm += s * s;
            }
            cost[a][b] = std::max(0.0, (sum_sq[b] - sum_sq[a]) - norm / w);
        }
    // best[k][b]: the cheapest split of [0, b) into k + 1 segments; from[k][b] its last segment's start.
    std::vector<std::vector<double>> best(size_t(segments), std::vector<double>(n + 1, inf));
    std::vector<std::vector<size_t>> from(size_t(segments), std::vector<size_t>(n + 1, 0));
    for (size_t b = 1; b <= n; ++b) best[0][b] = cost[0][b];
    for (size_t k = 1; k < size_t(segments); ++k)
        for (size_t b = k + 1; b <= n; ++b)
            for (size_t a = k; a < b; ++a) {
                const double c = best[k - 1][a] + cost[a][b];
                if (c < best[k][b]) best[k][b] = c, from[k][b] = a;
            }
    std::vector<size_t> starts(size_t(segments), 0);
    size_t end = n;
    for (size_t k = size_t(segments); k-- > 1;) {
        starts[k] = from[k][end];
        end = starts[k];
    }
    return starts;
}

GazeSegmentation segment_gaze(const Frames& frames, double fps, const GazeSegmentationParams& params) {
    const size_t n = frames.size();
    if (n == 0) throw std::invalid_argument("no frames");
    for (const auto& f : frames)
        if (f.size() != frames[0].size() || f.empty()) throw std::invalid_argument("appearance vectors differ in length");
    if (!(fps > 0)) throw std::invalid_argument("fps must be positive");
    const int k_count = params.fixations;

    // 1. Each frame's open-eye reference: the temporal median around it.
    const long half = std::max(1L, std::lround(params.median_window_s * fps));
    Frames reference(n);
    std::vector<double> departure(n);
    for (size_t i = 0; i < n; ++i) {
        std::vector<size_t> members;
        for (long j = std::max(0L, long(i) - half); j <= std::min(long(n) - 1, long(i) + half); ++j) members.push_back(size_t(j));
        reference[i] = pixel_median(frames, members);
        departure[i] = squared_distance(frames[i], reference[i]);
    }
    GazeSegmentation out;
    out.closure.assign(n, 0.0);
    const size_t candidate = size_t(std::max_element(departure.begin(), departure.end()) - departure.begin());
    const double typical = median(departure);
    out.blinks_found = departure[candidate] > params.blink_departure_ratio * std::max(typical, 1e-12);
    if (out.blinks_found) {
        // The closed eye looks the same whatever the gaze: its median over every near-closed frame.
        std::vector<float> direction_end(frames[candidate]);
        std::vector<size_t> near_closed;
        for (size_t i = 0; i < n; ++i)
            if (projection(frames[i], reference[i], direction_end) > 0.75) near_closed.push_back(i);
        const std::vector<float> closed = pixel_median(frames, near_closed);
        for (size_t i = 0; i < n; ++i) out.closure[i] = projection(frames[i], reference[i], closed);
    }

    // 2. The fixation segments over the frames with open eyes.
    // A frame next to one whose lid moves is left out too: at a blink's edges the lid has barely
    // begun to move (closure < open_closure), yet that already outweighs a 10° gaze step.
    std::vector<float> weights(n, 1.f);
    for (size_t i = 0; i < n; ++i)
        if (out.closure[i] > params.open_closure)
            for (long j = long(i) - params.blink_margin_frames; j <= long(i) + params.blink_margin_frames; ++j)
                if (j >= 0 && j < long(n)) weights[size_t(j)] = 0.f;
    out.segment_start = piecewise_constant_splits(frames, weights, k_count);
    for (float w : weights) out.lid_still.push_back(w > 0);
    // A split next to frames the fit did not see (a blink at a saccade) could lie anywhere in that
    // run at the same cost; the saccade's moment is unknown, so the run is shared half and half.
    for (size_t k = 1; k < out.segment_start.size(); ++k) {
        size_t lo = out.segment_start[k], hi = out.segment_start[k];
        while (lo > out.segment_start[k - 1] + 1 && weights[lo - 1] <= 0) --lo;
        while (hi < n && weights[hi] <= 0) ++hi;
        if (lo < hi) out.segment_start[k] = (lo + hi + 1) / 2;
    }
    out.segment.assign(n, 0);
    for (int k = 0; k < k_count; ++k) {
        const size_t end = k + 1 < k_count ? out.segment_start[size_t(k) + 1] : n;
        for (size_t i = out.segment_start[size_t(k)]; i < end; ++i) out.segment[i] = k;
    }
    // Segment means of the open frames, for the transition test.
    Frames means(size_t(k_count), std::vector<float>(frames[0].size(), 0.f));
    std::vector<double> counts(size_t(k_count), 0.0);
    for (size_t i = 0; i < n; ++i) {
        if (weights[i] <= 0) continue;
        auto& m = means[size_t(out.segment[i])];
        for (size_t j = 0; j < m.size(); ++j) m[j] += frames[i][j];
        counts[size_t(out.segment[i])] += 1;
    }
    for (int k = 0; k < k_count; ++k)
        for (float& v : means[size_t(k)]) v = float(v / std::max(1.0, counts[size_t(k)]));

    out.labels.assign(n, 0);
    for (size_t i = 0; i < n; ++i) {
        const int k = out.segment[i];
        if (out.closure[i] > params.closed_closure) {
            out.labels[i] = k_count;
            continue;
        }
        out.labels[i] = k;
        if (weights[i] <= 0) continue;  // the lid, not the gaze, moves it
        // Next to a split: a frame gone more than a quarter of the way from its own segment's mean
        // toward the neighbour's is mid-saccade. Measured along the line between the two means, so
        // the sensor noise (spread over every pixel) hardly enters.
        for (int other : {k - 1, k + 1}) {
            if (other < 0 || other >= k_count) continue;
            const size_t boundary = out.segment_start[size_t(std::max(k, other))];
            if (std::labs(long(i) - long(boundary)) > 1) continue;
            if (projection(frames[i], means[size_t(k)], means[size_t(other)]) > params.transition_fraction)
                out.labels[i] = k_transition;
        }
    }
    return out;
}

}  // namespace headon::eyes
