// kinframe-cli process SESSION --out DIR: the whole pipeline and its exports; with --shard I/N,
// only the subjects of shard I, prepared into a part folder for `merge`.

#include "cli_common.h"

#include "kinframe/io/motion.h"
#include "kinframe/io/readers.h"
#include "kinframe/io/recording.h"
#include "kinframe/io/session.h"
#include "kinframe/io/session_init.h"
#include "kinframe/io/text.h"
#include "kinframe/model/body_model.h"
#include "kinframe/pipeline/analysis.h"
#include "kinframe/pipeline/exports.h"
#include "kinframe/util/files.h"

#include <nlohmann/json.hpp>

#include "cli_process.h"

#include "kinframe/version.h"
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <string>

#include "kinframe/learn/learned.h"
#include "kinframe/pipeline/cohort_stream.h"
#include "kinframe/pipeline/trial_cache.h"

#include <chrono>
#include <variant>

namespace kinframe::cli {

std::variant<ProcessSetup, int> setupProcess(const ProcessArgs& a, const char* command) {
    using namespace kinframe;
    auto loaded = loadSessionAndEdits(a.session, command);
    if (!loaded) {
        return 1;
    }
    ProcessSetup setup{std::move(loaded->first), std::move(loaded->second), {}};
    const io::Session* session = &setup.session;
    io::Edits* edits = &setup.edits;
    auto model = loadBodyModel(getDefaultModelsDir(), session->model);
    if (!model) {
        std::cerr << "kinframe-cli " << command << ": " << model.error().str() << '\n';
        return 1;
    }
    std::vector<std::string> segmentNames;
    for (const auto& sd : model->segments) {
        segmentNames.push_back(sd.name);
    }
    for (const auto& m : a.methods) {
        if (auto st = edits->setMethodAssignment(m, segmentNames, session->model); !st) {
            std::cerr << "kinframe-cli " << command << ": " << st.error().message << '\n';
            return 2;
        }
    }
    if (!a.band.empty()) {
        edits->settings.band = a.band == "between" ? BandMode::Between : BandMode::Thesis;
    }
    if (!a.euler.empty()) {
        if (!findEulerSequence(a.euler)) {
            std::cerr << "kinframe-cli " << command
                      << ": --euler expects one of the 12 sequences (e.g. ZYX), found " << a.euler
                      << '\n';
            return 2;
        }
        edits->settings.euler = a.euler;
    }
    if (a.noTwistRepair) {
        edits->settings.ksTwistRepair = false;
    }
    if (!a.learnedModel.empty()) {
        edits->settings.learnedModel =
            std::filesystem::absolute(a.learnedModel).lexically_normal().string();
    }
    if (!edits->settings.learnedModel.empty()) {
        // A model that cannot be read is an error here, not an n/a row later.
        if (auto m = learn::loadModel(edits->settings.learnedModel); !m) {
            std::cerr << "kinframe-cli " << command << ": learned model: " << m.error().str()
                      << '\n';
            return 1;
        }
    }
    // LM without a learned model would silently leave the segment without frames.
    if (edits->settings.learnedModel.empty()) {
        for (const auto& [segment, st] : edits->methods) {
            if (st.method == Method::LM) {
                std::cerr << "kinframe-cli " << command << ": " << segment
                          << " uses LM, which needs a learned model (--learned-model FILE, or "
                             "kinframe.json settings.learned_model)\n";
                return 2;
            }
        }
    }
    pipeline::ProcessingOptions& options = setup.options;
    options = pipeline::makeProcessingOptions(*edits);
    if (!a.filter.empty()) {
        options.filter = a.filter;
    }
    options.jobs = a.jobs;
    // The wavelet, levels and cluster fit of the session's settings, unless given here.
    if (!a.wavelet.empty()) {
        options.mbWavelet.wavelet = a.wavelet;
        options.kinectWavelet.wavelet = a.wavelet;
    }
    if (a.mbLevel > 0) {
        options.mbWavelet.level = a.mbLevel;
    }
    if (a.kinectLevel > 0) {
        options.kinectWavelet.level = a.kinectLevel;
    }
    if (!a.clusterFit.empty()) {
        options.clusterFit = a.clusterFit == "svd" ? ClusterFit::Svd : ClusterFit::Basis3;
    }
    if (!a.butterworthCutoff.empty()) {
        double hz = 0;
        if (a.butterworthCutoff != "auto") {
            char* end = nullptr;
            hz = std::strtod(a.butterworthCutoff.c_str(), &end);
            if (end == a.butterworthCutoff.c_str() || *end != '\0' || !(hz > 0 && hz < 50)) {
                std::cerr << "kinframe-cli " << command
                          << ": --butterworth-cutoff expects auto or a cut-off in Hz below 50, "
                             "found "
                          << a.butterworthCutoff << '\n';
                return 2;
            }
        }
        options.butterworthCutoffHz = hz;
    }
    options.useCache = !a.noCache;
    if (a.saveSettings) {
        // This run's settings become the session's (kinframe.json, atomically); the rest of the
        // file (events, methods, exclusions, keys KinFrame does not know) stays as it is.
        auto onFile = io::loadEdits(session->getEditsPath());
        if (!onFile) {
            std::cerr << "kinframe-cli " << command << ": " << onFile.error().str() << '\n';
            return 1;
        }
        io::Settings& s = onFile->settings;
        s.filter = options.filter;
        s.wavelet = options.kinectWavelet.wavelet;
        s.mbLevel = options.mbWavelet.level;
        s.kinectLevel = options.kinectWavelet.level;
        s.clusterFit = options.clusterFit == ClusterFit::Svd ? "svd" : "basis3";
        s.butterworthCutoffHz = options.butterworthCutoffHz;
        s.euler = edits->settings.euler;
        s.band = edits->settings.band;
        s.ksTwistRepair = edits->settings.ksTwistRepair;
        s.learnedModel = edits->settings.learnedModel;
        if (auto st = io::saveEdits(*onFile, session->getEditsPath()); !st) {
            std::cerr << "kinframe-cli " << command << ": " << st.error().str() << '\n';
            return 1;
        }
        edits->settings = s;
    }
    return setup;
}

// The prepared data's cache warnings and failures, on stderr; for merge, what the parts lacked.
void reportPrepared(const kinframe::pipeline::SessionData& data, const char* command) {
    // Cache warnings ("PATH: ignored (REASON), prepared again"): three of one reason by name,
    // then how many more (a KinFrame of another version ignores every file of the session).
    std::map<std::string, size_t> perReason;
    for (const auto& w : data.cacheWarnings) {
        const size_t at = w.find(": ");
        const std::string reason = at == std::string::npos ? w : w.substr(at + 2);
        if (++perReason[reason] <= 3) {
            std::cerr << "kinframe-cli " << command << ": cache: " << w << '\n';
        }
    }
    for (const auto& [reason, n] : perReason) {
        if (n > 3) {
            std::cerr << "kinframe-cli " << command << ": cache: … and " << n - 3
                      << " more files: " << reason << '\n';
        }
    }
    for (const auto& f : data.failures) {
        std::cerr << "kinframe-cli " << command << ": " << f.key << ": " << f.error.str() << '\n';
    }
    if (std::string(command) == "merge" && data.cacheMisses > 0) {
        std::cerr << "kinframe-cli merge: " << data.cacheMisses
                  << " trials or statics were not in the parts (or their inputs changed since) "
                     "and were prepared again\n";
    }
}

// The closing lines: what was processed and, when asked, the timing line.
int reportProcessed(const ProcessArgs& a, const kinframe::pipeline::SessionData& d,
                    std::chrono::steady_clock::time_point t0, double prepareS, double analysisS,
                    double exportsS, const char* /*command*/, const char* tables) {
    if (!a.quiet) {
        std::cout << "processed " << d.trials.size() << " trials of " << d.subjects.size()
                  << " subjects into " << a.out << '\n';
    }
    if (a.timing) {
        const double total = secondsSince(t0);
        std::printf("wall %.2f s (load+prepare %.2f, analysis %.2f, exports %.2f); input %.1f MB, "
                    "%.1f MB/s; %.1f trials/s; cache %zu read, %zu prepared, analysis tables %s; "
                    "peak RSS %.0f MB\n",
                    total, prepareS, analysisS, exportsS, d.inputBytes / 1e6,
                    d.inputBytes / 1e6 / prepareS, static_cast<double>(d.trials.size()) / total,
                    d.cacheHits, d.cacheMisses, tables, peakRssMb());
    }
    return d.failures.empty() ? 0 : 1;
}

// Prepared data → analysis → exports, with the timing line when asked.
int analyseAndExport(const ProcessArgs& a, kinframe::pipeline::SessionData&& data,
                     const kinframe::io::Edits& edits, std::chrono::steady_clock::time_point t0,
                     double prepareS, const char* command) {
    using namespace kinframe;
    reportPrepared(data, command);
    const auto t1 = std::chrono::steady_clock::now();
    auto shared = std::make_shared<const pipeline::SessionData>(std::move(data));
    pipeline::Analysis analysis(shared);
    // The tables from the analysis cache when it has them for these data and settings (the
    // exports then compute only the per-trial series they write); else computed and saved.
    const auto settings = pipeline::makeAnalysisSettings(shared->model, edits);
    std::string cacheWarning;
    const bool tablesCached = analysis.adoptTables(
        settings, pipeline::loadCachedTables(*shared, settings, &cacheWarning));
    if (!cacheWarning.empty()) {
        std::cerr << "kinframe-cli " << command << ": cache: " << cacheWarning << '\n';
    }
    if (!tablesCached) {
        analysis.recompute(settings);
        if (auto st = pipeline::saveCachedTables(analysis); !st) {
            std::cerr << "kinframe-cli " << command << ": cache: " << st.error().str()
                      << ": not written\n";
        }
    }
    const double analysisS = secondsSince(t1);
    const auto t2 = std::chrono::steady_clock::now();
    if (auto st = pipeline::writeExports(analysis, a.out); !st) {
        std::cerr << "kinframe-cli " << command << ": " << st.error().str() << '\n';
        return 1;
    }
    return reportProcessed(a, *shared, t0, prepareS, analysisS, secondsSince(t2), command,
                           tablesCached ? "read" : "computed");
}

// The session prepared, analysed and exported: movement by movement (analyseByMovement: one
// movement's prepared trials in memory at a time), or the whole cohort at once when asked
// (--whole-cohort) or when the analysis cache holds tables (read when they are current).
// A trial that cannot be prepared stops the run unless --keep-going: say so, so that one damaged
// file does not silently cost every export.
void printPrepareError(const char* command, const kinframe::Error& e, bool keepGoing) {
    std::cerr << "kinframe-cli " << command << ": " << e.str() << '\n';
    const bool sessionWide = e.file.empty() ||
                             std::filesystem::path(e.file).filename() == "session.json" ||
                             std::filesystem::path(e.file).filename() == "kinframe.json";
    if (!keepGoing && !sessionWide) {
        std::cerr << "kinframe-cli " << command
                  << ": nothing written; --keep-going processes the other trials and writes "
                     "the exports without the ones that fail\n";
    }
}

int prepareAnalyseExport(const ProcessArgs& a, const ProcessSetup& ps,
                         std::chrono::steady_clock::time_point t0, const char* command) {
    using namespace kinframe;
    const std::string cacheDir =
        ps.options.cacheDir.empty() ? pipeline::getCacheDir(ps.session) : ps.options.cacheDir;
    std::error_code ec;
    if (a.wholeCohort || (ps.options.useCache &&
                          std::filesystem::exists(pipeline::getTablesCachePath(cacheDir), ec))) {
        auto data = pipeline::prepareSession(ps.session, ps.edits, ps.options, a.keepGoing,
                                             makeProgress(a.quiet));
        if (!data) {
            printPrepareError(command, data.error(), a.keepGoing);
            return 1;
        }
        return analyseAndExport(a, std::move(*data), ps.edits, t0, secondsSince(t0), command);
    }
    auto cohort = pipeline::analyseByMovement(ps.session, ps.edits, ps.options, a.keepGoing,
                                              makeProgress(a.quiet));
    if (!cohort) {
        printPrepareError(command, cohort.error(), a.keepGoing);
        return 1;
    }
    const double streamedS = secondsSince(t0);
    reportPrepared(cohort->data, command);
    if (auto st = pipeline::saveCachedTables(cohort->data, cohort->settings, cohort->tables); !st) {
        std::cerr << "kinframe-cli " << command << ": cache: " << st.error().str()
                  << ": not written\n";
    }
    const auto t2 = std::chrono::steady_clock::now();
    if (auto st = pipeline::writeExports(pipeline::makeExportSource(*cohort), a.out); !st) {
        std::cerr << "kinframe-cli " << command << ": " << st.error().str() << '\n';
        return 1;
    }
    return reportProcessed(a, cohort->data, t0, streamedS - cohort->analysisS, cohort->analysisS,
                           secondsSince(t2), command, "computed, movement by movement");
}

// `process SESSION --out DIR …`: the whole pipeline and its exports; with --shard I/N, only
// the subjects of shard I, prepared into the part folder DIR for `merge`.
int runProcess(const ProcessArgs& a) {
    using namespace kinframe;
    const auto t0 = std::chrono::steady_clock::now();
    auto setup = setupProcess(a, "process");
    if (std::holds_alternative<int>(setup)) {
        return std::get<int>(setup);
    }
    ProcessSetup& ps = std::get<ProcessSetup>(setup);
    int shardI = 0, shardN = 0;
    if (!a.shard.empty()) {
        char slash = 0;
        std::istringstream in(a.shard);
        if (!(in >> shardI >> slash >> shardN) || slash != '/' || !in.eof() || shardN < 1 ||
            shardI < 1 || shardI > shardN) {
            std::cerr << "kinframe-cli process: --shard expects I/N with 1 ≤ I ≤ N, found "
                      << a.shard << '\n';
            return 2;
        }
        // Shard I holds the subjects [⌊(I−1)·S/N⌋, ⌊I·S/N⌋) of the session's order.
        const size_t count = ps.session.subjects.size();
        const size_t lo = (static_cast<size_t>(shardI) - 1) * count / static_cast<size_t>(shardN);
        const size_t hi = static_cast<size_t>(shardI) * count / static_cast<size_t>(shardN);
        ps.session.subjects = std::vector<io::SubjectRef>(
            ps.session.subjects.begin() + static_cast<std::ptrdiff_t>(lo),
            ps.session.subjects.begin() + static_cast<std::ptrdiff_t>(hi));
        if (!a.noCache) {
            ps.options.extraCacheDirs = {pipeline::getCacheDir(ps.session)};
        }
        ps.options.useCache = true;
        ps.options.cacheDir = (std::filesystem::path(a.out) / "prepared").string();
    }
    if (shardN == 0) {
        return prepareAnalyseExport(a, ps, t0, "process");
    }
    auto data = pipeline::prepareSession(ps.session, ps.edits, ps.options, a.keepGoing,
                                         makeProgress(a.quiet));
    if (!data) {
        std::cerr << "kinframe-cli process: " << data.error().str() << '\n';
        return 1;
    }
    for (const auto& f : data->failures) {
        std::cerr << "kinframe-cli process: " << f.key << ": " << f.error.str() << '\n';
    }
    nlohmann::json part = {{"kinframe_part", 1},
                           {"kinframe_version", kVersion},
                           {"session", ps.session.folder},
                           {"shard", shardI},
                           {"shards", shardN},
                           {"arguments", a.toJson()}};
    nlohmann::json subjects = nlohmann::json::array();
    for (const auto& s : ps.session.subjects) {
        subjects.push_back(s.id);
    }
    part["subjects"] = subjects;
    if (auto st = util::writeFileAtomically((std::filesystem::path(a.out) / "part.json").string(),
                                            part.dump(1) + "\n");
        !st) {
        std::cerr << "kinframe-cli process: " << st.error().str() << '\n';
        return 1;
    }
    if (!a.quiet) {
        std::cout << "prepared " << data->trials.size() << " trials of " << data->subjects.size()
                  << " subjects (shard " << shardI << "/" << shardN << ") into " << a.out << '\n';
    }
    return data->failures.empty() ? 0 : 1;
}

void addProcessCommand(CLI::App& app, Commands& commands) {
    struct Args {
        ProcessArgs pa;
    };
    auto a = std::make_shared<Args>();
    auto& pa = a->pa;
    auto* proc =
        app.add_subcommand("process", "Run the whole pipeline on a session and write the exports");
    proc->add_option("SESSION", pa.session, "Session folder (or its session.json)")->required();
    proc->add_option("--out", pa.out,
                     "Output folder for curves, cohort, stats, ranking, quality, summary")
        ->required();
    proc->add_option("--method", pa.methods,
                     "SEGMENT=METHOD, e.g. R_thigh=EB or thigh=EB (repeatable); METHOD one of " +
                         kinframe::getMethodNames());
    proc->add_option("--filter", pa.filter, "wavelet (default) or butterworth")
        ->check(CLI::IsMember({"wavelet", "butterworth"}));
    proc->add_option("--band", pa.band,
                     "thesis (mean of subject SDs) or between (SD of subject means)")
        ->check(CLI::IsMember({"thesis", "between"}));
    proc->add_option("--euler", pa.euler, "Euler/Cardan sequence, default ZYX");
    proc->add_option(
        "--wavelet", pa.wavelet,
        "Daubechies wavelet db1 … db10 (default: kinframe.json settings.wavelet, db4)");
    proc->add_option("--mb-level", pa.mbLevel,
                     "Wavelet level for the marker data (default: settings.mb_level, 3)")
        ->check(CLI::Range(io::kMinWaveletLevel, io::kMaxWaveletLevel));
    proc->add_option("--kinect-level", pa.kinectLevel,
                     "Wavelet level for the Kinect data (default: settings.kinect_level, 5)")
        ->check(CLI::Range(io::kMinWaveletLevel, io::kMaxWaveletLevel));
    proc->add_option("--cluster-fit", pa.clusterFit,
                     "basis3 (the seed's 3-marker basis) or svd (all visible markers); default: "
                     "settings.cluster_fit")
        ->check(CLI::IsMember({"basis3", "svd"}));
    proc->add_option("--butterworth-cutoff", pa.butterworthCutoff,
                     "auto (residual analysis per series) or the cut-off in Hz, with --filter "
                     "butterworth (default: settings.butterworth_cutoff_hz)");
    proc->add_option("--learned-model", pa.learnedModel,
                     "A model written by `train`: adds the LM row (default: kinframe.json "
                     "settings.learned_model)");
    proc->add_flag("--save-settings", pa.saveSettings,
                   "Write this run's settings (filter, wavelet, levels, cut-off, cluster fit, "
                   "Euler, band, twist repair, learned model) into the session's kinframe.json");
    proc->add_option("--jobs", pa.jobs, "Worker threads (default: all cores)")
        ->check(CLI::Range(1, 256));
    proc->add_flag("--keep-going", pa.keepGoing,
                   "Process the other trials when one fails (exit 1 still)");
    proc->add_flag("--quiet", pa.quiet, "No progress output");
    proc->add_flag("--timing", pa.timing, "Print wall time, throughput and peak memory");
    proc->add_flag("--no-twist-repair", pa.noTwistRepair,
                   "KS as the SDK gives it: leave its twist flips (kinframe.json "
                   "settings.ks_twist_repair)");
    proc->add_flag("--no-cache", pa.noCache,
                   "Neither read nor write the prepared-trial cache (.kinframe-cache)");
    proc->add_flag("--whole-cohort", pa.wholeCohort,
                   "Prepare and analyse every movement at once (faster when the analysis is "
                   "cached, more memory) instead of one movement after the other");
    proc->add_option("--shard", pa.shard,
                     "I/N: prepare only the subjects of shard I of N into the part folder --out "
                     "(then `merge`)");
    commands.push_back({proc, [a] {
                            auto& pa = a->pa;
                            return runProcess(pa);
                        }});
}

} // namespace kinframe::cli
