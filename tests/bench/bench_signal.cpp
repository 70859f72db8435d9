// Gap filling and wavelet filtering of one coordinate, and the signal step of a whole trial:
// 62 markers × 3 × 1000 samples (MB) + 2 Kinects × 25 joints × 3 × 300 samples.

#include "kinframe/signal/gaps.h"
#include "kinframe/signal/wavelet.h"

#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

using namespace kinframe;

namespace {

struct PointData {
    std::vector<double> t;
    std::vector<double> xyz;
    std::vector<unsigned char> missing;
};

PointData makePoint(size_t n, double rateHz, int seed) {
    PointData p;
    p.t.resize(n);
    p.xyz.resize(3 * n);
    p.missing.assign(n, 0);
    for (size_t k = 0; k < n; ++k) {
        p.t[k] = static_cast<double>(k) / rateHz;
        for (size_t c = 0; c < 3; ++c) {
            p.xyz[3 * k + c] =
                std::sin(0.9 * p.t[k] + seed + static_cast<double>(c)) + 0.001 * std::sin(37.0 * k);
        }
    }
    // Two gaps of 20 samples.
    for (size_t k = n / 4; k < n / 4 + 20; ++k) {
        p.missing[k] = 1;
    }
    for (size_t k = n / 2; k < n / 2 + 20; ++k) {
        p.missing[k] = 1;
    }
    return p;
}

void processPoint(PointData& p, const WaveletFilter& filter, std::vector<double>& column) {
    auto report = fillPointGaps(p.t, p.xyz, p.missing, "P");
    benchmark::DoNotOptimize(report);
    const size_t n = p.t.size();
    column.resize(n);
    for (size_t c = 0; c < 3; ++c) {
        for (size_t k = 0; k < n; ++k) {
            column[k] = p.xyz[3 * k + c];
        }
        auto y = applyWaveletFilter(column, filter);
        benchmark::DoNotOptimize(y);
    }
}

void BM_GapFillAndWaveletOneCoordinate(benchmark::State& state) {
    const PointData base = makePoint(1000, 100.0, 1);
    std::vector<double> column(1000);
    for (auto _ : state) {
        PointData p = base;
        auto report = fillPointGaps(p.t, p.xyz, p.missing, "P");
        for (size_t k = 0; k < 1000; ++k) {
            column[k] = p.xyz[3 * k];
        }
        auto y = applyWaveletFilter(column, {"db4", 3});
        benchmark::DoNotOptimize(y);
        benchmark::DoNotOptimize(report);
    }
}

void BM_SignalStepOfOneTrial(benchmark::State& state) {
    std::vector<PointData> mb, kinect;
    for (int i = 0; i < 62; ++i) {
        mb.push_back(makePoint(1000, 100.0, i));
    }
    for (int i = 0; i < 50; ++i) {
        kinect.push_back(makePoint(300, 30.0, i));
    }
    std::vector<double> column;
    for (auto _ : state) {
        auto m = mb;
        auto k = kinect;
        for (auto& p : m) {
            processPoint(p, {"db4", 3}, column);
        }
        for (auto& p : k) {
            processPoint(p, {"db4", 6}, column);
        }
    }
    state.SetLabel("one trial (aim < 5 ms)");
}

} // namespace

BENCHMARK(BM_GapFillAndWaveletOneCoordinate)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SignalStepOfOneTrial)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();

namespace {
void BM_WaveletOnly(benchmark::State& state) {
    std::vector<double> x(static_cast<size_t>(state.range(0)));
    for (size_t k = 0; k < x.size(); ++k) {
        x[k] = std::sin(0.01 * static_cast<double>(k));
    }
    for (auto _ : state) {
        auto y = applyWaveletFilter(x, {"db4", static_cast<int>(state.range(1))});
        benchmark::DoNotOptimize(y);
    }
}
void BM_GapFillOnly(benchmark::State& state) {
    const PointData base = makePoint(static_cast<size_t>(state.range(0)), 100.0, 1);
    for (auto _ : state) {
        PointData p = base;
        auto report = fillPointGaps(p.t, p.xyz, p.missing, "P");
        benchmark::DoNotOptimize(report);
    }
}
} // namespace
BENCHMARK(BM_WaveletOnly)->Args({1000, 3})->Args({300, 6})->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_GapFillOnly)->Arg(1000)->Arg(300)->Unit(benchmark::kMicrosecond);
