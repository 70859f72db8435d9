// Recomputing the cohort after one segment's method changes (aim: under 100 ms for the
// 28-subject cohort). The session comes from KINFRAME_BENCH_SESSION (scripts/bench.sh makes it).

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

void BM_RecomputeAfterOneMethodChange(benchmark::State& state) {
    Fixture* f = getFixture();
    if (f == nullptr) {
        state.SkipWithError(
            "set KINFRAME_BENCH_SESSION to a session folder (scripts/bench.sh does)");
        return;
    }
    const size_t thigh = static_cast<size_t>(*f->data->model.findSegment("R_thigh"));
    bool flip = false;
    for (auto _ : state) {
        // Alternate between two methods: after the first two iterations both are cached, as
        // in the GUI when a user goes back and forth; the first change is timed separately.
        f->settings.selected[thigh].method = flip ? Method::EB : Method::HH;
        flip = !flip;
        f->analysis->recompute(f->settings);
    }
    state.counters["trials"] = static_cast<double>(f->data->trials.size());
    state.SetLabel("aim < 100 ms");
}

void BM_RecomputeAfterANewMethod(benchmark::State& state) {
    Fixture* f = getFixture();
    if (f == nullptr) {
        state.SkipWithError("set KINFRAME_BENCH_SESSION");
        return;
    }
    const size_t leg = static_cast<size_t>(*f->data->model.findSegment("R_leg"));
    int i = 0;
    const AlignMode aligns[] = {AlignMode::Quadrant, AlignMode::Static, AlignMode::Off};
    const BranchMode branches[] = {BranchMode::None, BranchMode::Thesis, BranchMode::Exact};
    for (auto _ : state) {
        // A setting never seen before: frames and angles of that segment are computed anew.
        f->settings.selected[leg] = {Method::SP, aligns[i % 3], branches[(i / 3) % 3]};
        ++i;
        f->analysis->recompute(f->settings);
    }
}

} // namespace

BENCHMARK(BM_RecomputeAfterOneMethodChange)->Unit(benchmark::kMillisecond)->Iterations(10);
BENCHMARK(BM_RecomputeAfterANewMethod)->Unit(benchmark::kMillisecond)->Iterations(8);
BENCHMARK_MAIN();
