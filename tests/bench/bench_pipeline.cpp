// Recomputing the cohort after one segment's setting changes (aim: under 100 ms for the
// 28-subject cohort), cold (a setting not yet computed) and warm (cached), as medians. The
// session comes from KINFRAME_BENCH_SESSION (scripts/bench.sh makes it).

#include "bench_main.h"
#include "kinframe/io/session.h"
#include "kinframe/pipeline/analysis.h"

#include <benchmark/benchmark.h>

#include <cstdlib>

using namespace kinframe;

namespace {

struct Fixture {
    std::shared_ptr<const pipeline::SessionData> data;
    std::unique_ptr<pipeline::Analysis> analysis;
    pipeline::AnalysisSettings settings;
};

Fixture* getFixture() {
    static Fixture* f = [] {
        const char* path = std::getenv("KINFRAME_BENCH_SESSION");
        if (path == nullptr) {
            return static_cast<Fixture*>(nullptr);
        }
        auto session = io::loadSession(path);
        if (!session) {
            return static_cast<Fixture*>(nullptr);
        }
        auto data = pipeline::prepareSession(*session, {}, {});
        if (!data) {
            return static_cast<Fixture*>(nullptr);
        }
        auto* fx = new Fixture;
        fx->data = std::make_shared<const pipeline::SessionData>(std::move(*data));
        fx->analysis = std::make_unique<pipeline::Analysis>(fx->data);
        fx->settings = pipeline::makeAnalysisSettings(fx->data->model, {});
        fx->analysis->recompute(fx->settings);
        return fx;
    }();
    return f;
}

// What a user waits for after choosing a setting not used before: the frames and angles of that
// segment computed anew for every trial, then the tables. Each repetition is one recompute to a
// (method, alignment, branch) combination of R_leg never used before in this run; the median of
// the repetitions is the figure.
void BM_RecomputeAfterANewSetting(benchmark::State& state) {
    Fixture* f = getFixture();
    if (f == nullptr) {
        state.SkipWithError(
            "set KINFRAME_BENCH_SESSION to a session folder (scripts/bench.sh does)");
        return;
    }
    static int next = 0; // across repetitions: never the same combination twice
    const size_t leg = static_cast<size_t>(*f->data->model.findSegment("R_leg"));
    const Method methods[] = {Method::HH, Method::EB, Method::SP,
                              Method::SF, Method::PM, Method::PT};
    const AlignMode aligns[] = {AlignMode::Off, AlignMode::Static, AlignMode::Quadrant};
    const BranchMode branches[] = {BranchMode::Exact, BranchMode::None, BranchMode::Thesis};
    for (auto _ : state) {
        const int i = next++;
        f->settings.selected[leg] = {methods[i % 6], aligns[(i / 6) % 3], branches[(i / 18) % 3]};
        f->analysis->recompute(f->settings);
    }
    state.counters["trials"] = static_cast<double>(f->data->trials.size());
    state.SetLabel("cold: a setting not cached (aim < 100 ms)");
}

// The window's case (kinframe --benchmark): R_forearm given a method it has not had, at its
// alignment and branch mode, so that the method's frames exist already (its fixed row) and
// only the "selected" row and the tables change; then every trial's selected series looked up
// as the window's snapshot does.
void BM_MethodChangeOfOneSegment(benchmark::State& state) {
    Fixture* f = getFixture();
    if (f == nullptr) {
        state.SkipWithError("set KINFRAME_BENCH_SESSION");
        return;
    }
    static int next = 0;
    const size_t forearm = static_cast<size_t>(*f->data->model.findSegment("R_forearm"));
    const Method methods[] = {Method::EB, Method::HH, Method::SP, Method::SF,
                              Method::PM, Method::PT, Method::KS, Method::TP};
    for (auto _ : state) {
        f->settings.selected[forearm].method = methods[next++ % 8];
        f->analysis->recompute(f->settings);
        for (size_t t = 0; t < f->data->trials.size(); ++t) {
            for (size_t j = 0; j < f->data->model.joints.size(); ++j) {
                benchmark::DoNotOptimize(f->analysis->getJointSeries(t, "selected", j));
            }
        }
    }
    state.SetLabel("a method not chosen before, its frames computed (aim < 100 ms)");
}

// Going back and forth between two settings already computed: cache hits, for comparison.
void BM_RecomputeBetweenTwoCachedSettings(benchmark::State& state) {
    Fixture* f = getFixture();
    if (f == nullptr) {
        state.SkipWithError("set KINFRAME_BENCH_SESSION");
        return;
    }
    const size_t thigh = static_cast<size_t>(*f->data->model.findSegment("R_thigh"));
    f->settings.selected[thigh].method = Method::EB;
    f->analysis->recompute(f->settings);
    f->settings.selected[thigh].method = Method::HH;
    f->analysis->recompute(f->settings); // both cached from here on, untimed
    bool flip = false;
    for (auto _ : state) {
        f->settings.selected[thigh].method = flip ? Method::HH : Method::EB;
        flip = !flip;
        f->analysis->recompute(f->settings);
    }
    state.SetLabel("warm: both settings cached");
}

} // namespace

BENCHMARK(BM_RecomputeAfterANewSetting)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->Repetitions(9)
    ->ReportAggregatesOnly(true);
BENCHMARK(BM_MethodChangeOfOneSegment)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->Repetitions(7)
    ->ReportAggregatesOnly(true);
BENCHMARK(BM_RecomputeBetweenTwoCachedSettings)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->Repetitions(9)
    ->ReportAggregatesOnly(true);
