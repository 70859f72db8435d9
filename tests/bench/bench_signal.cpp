// Gap filling and wavelet filtering of one coordinate, and the signal step of a whole trial with
// the pipeline's own preparation and default settings.

#include "bench_main.h"
#include "kinframe/io/recording.h"
#include "kinframe/model/body_model.h"
#include "kinframe/pipeline/session_data.h"
#include "kinframe/signal/gaps.h"
#include "kinframe/signal/wavelet.h"
#include "streams.h"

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

// The signal step of one real-sized trial as the pipeline runs it, default settings: the MB
// recording (62 markers, 100 Hz) gap-filled and filtered (db4 level 3) with its derived points,
// and both Kinect recordings (25 joints, ~30 Hz with jitter and dropped frames) gap-filled,
// resampled to 100 Hz and filtered (db4 level 5). Files are read once, outside the timing.
void BM_SignalStepOfOneTrial(benchmark::State& state) {
    const std::string dir =
        std::string(KINFRAME_SAMPLE_SESSIONS_DIR) + "/mini/S01/elbow_flexion/1/";
    auto model = loadBodyModel(getDefaultModelsDir(), "thesis");
    auto mb = io::readRecording(dir + "mb.tsv");
    auto k1 = io::readRecording(dir + "kinect1.csv");
    auto k2 = io::readRecording(dir + "kinect2.csv");
    if (!model || !mb || !k1 || !k2) {
        state.SkipWithError("the committed mini session is needed");
        return;
    }
    const pipeline::ProcessingOptions options; // the defaults
    std::vector<bool> present;
    for (auto _ : state) {
        pipeline::TrialQuality q;
        auto a = pipeline::detail::prepareMb(*mb, *model, {}, options, q, false, present);
        auto b = pipeline::detail::prepareKinect(*k1, options, q);
        auto c = pipeline::detail::prepareKinect(*k2, options, q);
        if (!a || !b || !c) {
            state.SkipWithError("preparation failed");
            return;
        }
        benchmark::DoNotOptimize(a);
        benchmark::DoNotOptimize(b);
        benchmark::DoNotOptimize(c);
    }
    state.counters["mb_samples"] = static_cast<double>(mb->frameCount());
    state.counters["kinect_samples"] = static_cast<double>(k1->frameCount() + k2->frameCount());
    state.SetLabel("one trial, default levels, Kinect resampling included (aim < 5 ms)");
}

} // namespace

BENCHMARK(BM_GapFillAndWaveletOneCoordinate)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SignalStepOfOneTrial)->Unit(benchmark::kMillisecond);
