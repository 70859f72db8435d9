// Reader throughput (QTM TSV, Kinect CSV and C3D) and the peak memory of reading a large TSV.
// The TSV is generated into the working folder (the build tree) on first use.

#include "bench_main.h"
#include "kinframe/io/recording.h"

#include <benchmark/benchmark.h>
#include <tbb/task_arena.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

using namespace kinframe;

namespace {

std::string makeTsv(size_t frames, const std::string& path) {
    if (std::filesystem::exists(path)) {
        return path;
    }
    io::Recording r;
    r.rateHz = 100;
    for (int j = 0; j < 62; ++j) {
        r.labels.push_back("M" + std::to_string(j));
    }
    for (size_t k = 0; k < frames; ++k) {
        r.times.push_back(static_cast<double>(k) / 100.0);
        for (int j = 0; j < 62; ++j) {
            r.samples.push_back(
                Vec3(0.5 + 0.001 * j + 1e-5 * static_cast<double>(k), -0.25 + 0.002 * j, 1.2));
            r.missing.push_back(0);
        }
    }
    if (!io::writeQtmTsv(r, path).ok()) {
        std::abort();
    }
    return path;
}

double peakRssBytes() {
    std::ifstream f("/proc/self/status");
    std::string line;
    while (std::getline(f, line)) {
        if (line.rfind("VmHWM:", 0) == 0) {
            return std::stod(line.substr(6)) * 1024.0;
        }
    }
    return 0;
}

// Reading a 100 MB QTM TSV file: on every core (each block's rows in two halves on two
// threads), and in an arena of one thread, the speed per core.
void qtmTsvThroughput(benchmark::State& state, int threads, const char* label) {
    const std::string path = makeTsv(60000, "bench_60k.tsv"); // about 100 MB
    const auto bytes = static_cast<int64_t>(std::filesystem::file_size(path));
    tbb::task_arena arena(threads);
    for (auto _ : state) {
        arena.execute([&] {
            auto r = io::readQtmTsv(path);
            if (!r) {
                state.SkipWithError(r.error().str().c_str());
            }
            benchmark::DoNotOptimize(r);
        });
    }
    state.SetBytesProcessed(state.iterations() * bytes);
    state.SetLabel(label);
}

void BM_QtmTsvThroughput(benchmark::State& state) {
    qtmTsvThroughput(state, tbb::this_task_arena::max_concurrency(),
                     "MB/s = bytes_per_second, every core of this machine");
}

void BM_QtmTsvThroughputOneCore(benchmark::State& state) {
    qtmTsvThroughput(state, 1, "MB/s = bytes_per_second, one core (aim >= 500 MB/s per core)");
}

// The KinFrame Kinect CSV reader (one thread per file): the committed mini session's Kinect
// recordings (25 joints with states and SDK orientations, about 0.3 MB each), read in turn.
void BM_KinectCsvThroughput(benchmark::State& state) {
    std::vector<std::string> paths;
    int64_t bytes = 0;
    for (const auto& e : std::filesystem::recursive_directory_iterator(
             std::string(KINFRAME_SAMPLE_SESSIONS_DIR) + "/mini")) {
        const std::string name = e.path().filename().string();
        if (name.rfind("kinect", 0) == 0 && e.path().extension() == ".csv" &&
            e.path().parent_path().filename() != "static") {
            paths.push_back(e.path().string());
            bytes += static_cast<int64_t>(e.file_size());
        }
    }
    if (paths.empty()) {
        state.SkipWithError("the committed mini session is needed");
        return;
    }
    for (auto _ : state) {
        for (const std::string& p : paths) {
            auto r = io::readKinectCsv(p);
            if (!r) {
                state.SkipWithError(r.error().str().c_str());
                return;
            }
            benchmark::DoNotOptimize(r);
        }
    }
    state.SetBytesProcessed(state.iterations() * bytes);
    state.counters["files"] = static_cast<double>(paths.size());
    state.SetLabel("MB/s = bytes_per_second, one core");
}

void BM_C3dThroughput(benchmark::State& state) {
    const char* dir = std::getenv("KINFRAME_REAL_SAMPLES_DIR");
    const std::string path =
        std::string(dir ? dir : "../shared/real_samples") + "/c3d/ezc3d_Qualisys.c3d";
    if (!std::filesystem::exists(path)) {
        state.SkipWithError(("no C3D sample at " + path).c_str());
        return;
    }
    const auto bytes = static_cast<int64_t>(std::filesystem::file_size(path));
    for (auto _ : state) {
        auto r = io::readC3d(path);
        benchmark::DoNotOptimize(r);
    }
    state.SetBytesProcessed(state.iterations() * bytes);
}

// Peak memory over decoded size for one large read (KINFRAME_BENCH_TSV_FRAMES, default 600k ≈ 1
// GB).
void BM_LargeTsvPeakMemory(benchmark::State& state) {
    const char* env = std::getenv("KINFRAME_BENCH_TSV_FRAMES");
    const size_t frames = env ? std::strtoul(env, nullptr, 10) : 600000;
    const std::string path = "bench_large_" + std::to_string(frames) + ".tsv";
    if (!std::filesystem::exists(path)) {
        // Writing the file would count in the peak: write it, and measure on the next run.
        makeTsv(frames, path);
        state.SkipWithError("generated the TSV; run again to measure (scripts/bench.sh does)");
        return;
    }
    double decoded = 0;
    for (auto _ : state) {
        auto r = io::readQtmTsv(path);
        decoded = static_cast<double>(r->samples.size() * sizeof(Vec3) + r->missing.size() +
                                      r->times.size() * 8);
        benchmark::DoNotOptimize(r);
    }
    state.counters["file_MB"] = static_cast<double>(std::filesystem::file_size(path)) / 1e6;
    state.counters["decoded_MB"] = decoded / 1e6;
    state.counters["peak_rss_MB"] = peakRssBytes() / 1e6;
    // Meaningful when this benchmark runs alone (--benchmark_filter=LargeTsv), as bench.sh does.
    state.counters["peak_over_decoded"] = peakRssBytes() / decoded;
    state.SetLabel("aim peak_over_decoded <= 1.5 (run alone)");
}

} // namespace

BENCHMARK(BM_QtmTsvThroughput)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_QtmTsvThroughputOneCore)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_KinectCsvThroughput)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_C3dThroughput)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_LargeTsvPeakMemory)->Unit(benchmark::kMillisecond)->Iterations(1);
