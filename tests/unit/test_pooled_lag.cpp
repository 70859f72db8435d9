// The lag of a segmented session's repetition (findPooledLag, README "A real cohort"): on
// channels built here with a known shift, constant offsets between the systems (distances
// measured between different points of the same joints) and gaps, the pooled r finds the
// shift; the minimum overlap keeps a short edge that happens to correlate from winning.

#include "kinframe/signal/sync.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

using namespace kinframe;

namespace {

// A smooth movement: one hump and a slower drift, different per channel.
double movement(int c, double t) {
    return (0.05 + 0.02 * c) * std::exp(-std::pow((t - 1.4) / 0.45, 2)) + 0.01 * c * std::sin(t);
}

} // namespace

TEST(PooledLag, FindsAKnownShiftDespiteOffsetsAndGaps) {
    for (const int shift : {-83, -20, 0, 37, 120}) {
        std::vector<std::vector<double>> a, b;
        for (int c = 0; c < 6; ++c) {
            std::vector<double> x(280), y(260);
            for (size_t i = 0; i < x.size(); ++i) {
                x[i] = 0.3 + movement(c, static_cast<double>(i) / 100.0);
            }
            // b[i + shift] is the instant of a[i]: b(t) = a(t − shift), with another offset.
            for (size_t j = 0; j < y.size(); ++j) {
                const double t = (static_cast<double>(j) - shift) / 100.0;
                y[j] = 0.1 * c - 0.2 + movement(c, t) + 0.001 * std::sin(37.0 * j + c);
            }
            if (c == 2) {
                for (size_t i = 100; i < 130; ++i) {
                    x[i] = NAN; // a gap in one system
                }
            }
            a.push_back(x);
            b.push_back(y);
        }
        const PooledLag pl = findPooledLag(a, b, 150, 100);
        ASSERT_TRUE(std::isfinite(pl.correlation)) << shift;
        EXPECT_EQ(pl.lag, shift);
        EXPECT_GT(pl.correlation, 0.99) << shift;
        EXPECT_EQ(pl.overlap, static_cast<size_t>(std::min<long>(280, 260 - shift) -
                                                  std::max<long>(0, -shift)));
    }
}

TEST(PooledLag, AShortEdgeDoesNotWinAgainstTheMinimumOverlap) {
    // a rises then falls; b is a's fall only at the start, then flat noise: paired at the edge
    // (a's end with b's start) they correlate perfectly over 40 samples.
    std::vector<double> x(200), y(200);
    for (size_t i = 0; i < 200; ++i) {
        x[i] = std::sin(M_PI * static_cast<double>(i) / 199.0);
    }
    for (size_t i = 0; i < 200; ++i) {
        y[i] = i < 40 ? x[160 + i] : 0.001 * std::sin(11.0 * static_cast<double>(i));
    }
    const std::vector<std::vector<double>> a{x}, b{y};
    const PooledLag edge = findPooledLag(a, b, 170, 30);
    EXPECT_LE(edge.lag, -150); // the edge, where a's end lies on b's start
    EXPECT_GT(edge.correlation, 0.99);
    const PooledLag wide = findPooledLag(a, b, 170, 160);
    EXPECT_GE(wide.overlap, 160u);
    EXPECT_GT(wide.lag, -150);
    // Nothing defined: flat or too short.
    const std::vector<std::vector<double>> flat{std::vector<double>(200, 1.0)};
    EXPECT_FALSE(std::isfinite(findPooledLag(flat, b, 10, 50).correlation));
    EXPECT_FALSE(std::isfinite(findPooledLag(a, b, 10, 500).correlation));
}
