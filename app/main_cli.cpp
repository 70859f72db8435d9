// kinframe-cli: batch processing and offscreen pictures, without a window.

#include "kinframe/io/atomic_file.h"
#include "kinframe/io/keraal.h"
#include "kinframe/io/motion.h"
#include "kinframe/io/readers.h"
#include "kinframe/io/recording.h"
#include "kinframe/io/session.h"
#include "kinframe/io/session_init.h"
#include "kinframe/io/text.h"
#include "kinframe/io/uiprmd.h"
#include "kinframe/learn/learned.h"
#include "kinframe/model/body_model.h"
#include "kinframe/pipeline/analysis.h"
#include "kinframe/pipeline/cohort_stream.h"
#include "kinframe/pipeline/exports.h"
#include "kinframe/pipeline/trial_cache.h"
#include "kinframe/sim/simulator.h"
#include "kinframe/util/allocator.h"
#include "kinframe/version.h"

#include "allocator.h"

#include <nlohmann/json.hpp>

#include "cli_requests.h"
#include "cli_train.h"
#ifdef KINFRAME_WITH_PANELS
#include "cli_panels.h"

#include <QApplication>
#endif
#ifdef KINFRAME_WITH_SCENE
#include "kinframe/scene/scene.h"
#include "kinframe/scene/trial_scene.h"
#endif

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <unistd.h>
#include <variant>

namespace {

// "1280x720" → width, height; false when malformed.
[[maybe_unused]] bool parseSize(const std::string& s, int& w, int& h) {
    const auto x = s.find('x');
    if (x == std::string::npos) {
        return false;
    }
    try {
        size_t used = 0;
        w = std::stoi(s.substr(0, x), &used);
        if (used != x) {
            return false;
        }
        const std::string hs = s.substr(x + 1);
        h = std::stoi(hs, &used);
        return used == hs.size();
    } catch (const std::exception&) {
        return false;
    }
}

} // namespace

// A session and its edits, or nullopt after printing what is wrong ("kinframe-cli COMMAND: …").
std::optional<std::pair<kinframe::io::Session, kinframe::io::Edits>>
loadSessionAndEdits(const std::string& folder, const std::string& command) {
    auto session = kinframe::io::loadSession(folder);
    if (!session) {
        std::cerr << "kinframe-cli " << command << ": " << session.error().str() << '\n';
        return std::nullopt;
    }
    auto edits = kinframe::io::loadEdits(session->getEditsPath());
    if (!edits) {
        std::cerr << "kinframe-cli " << command << ": " << edits.error().str() << '\n';
        return std::nullopt;
    }
    return std::make_pair(std::move(*session), std::move(*edits));
}

// Progress on a terminal as a bar, otherwise as plain lines.
kinframe::pipeline::ProgressFn makeProgress(bool quiet) {
    if (quiet) {
        return {};
    }
    const bool tty = ::isatty(STDERR_FILENO) != 0;
    return [tty](size_t done, size_t total, const std::string& what) {
        if (tty) {
            const int width = 40;
            const int filled = static_cast<int>(width * done / std::max<size_t>(total, 1));
            std::fprintf(stderr, "\r[%s%s] %zu/%zu %-40.40s",
                         std::string(static_cast<size_t>(filled), '#').c_str(),
                         std::string(static_cast<size_t>(width - filled), '.').c_str(), done, total,
                         what.c_str());
            if (done == total) {
                std::fprintf(stderr, "\n");
            }
        } else {
            std::fprintf(stderr, "processed %zu/%zu %s\n", done, total, what.c_str());
        }
    };
}

double peakRssMb() {
    std::ifstream f("/proc/self/status");
    std::string line;
    while (std::getline(f, line)) {
        if (line.rfind("VmHWM:", 0) == 0) {
            return std::stod(line.substr(6)) / 1024.0;
        }
    }
    return 0.0;
}

struct ProcessArgs {
    std::string session;
    std::string out;
    std::vector<std::string> methods;
    std::string filter;
    std::string band;
    std::string euler;
    int jobs = 0;
    // Empty or 0: the session's settings (kinframe.json), else this run's override.
    std::string wavelet;
    int mbLevel = 0;
    int kinectLevel = 0;
    std::string clusterFit;
    std::string butterworthCutoff; // "auto" or Hz; empty: the session's
    std::string learnedModel;      // the LM row's model; empty: the session's (learned_model)
    bool saveSettings = false;     // write this run's settings into kinframe.json
    bool keepGoing = false;
    bool quiet = false;
    bool timing = false;
    bool noCache = false;
    bool noTwistRepair = false;
    bool wholeCohort = false; // analyse every movement at once (not movement by movement)
    std::string shard;        // "I/N"

    // What a part records so that merge analyses as a single run would.
    [[nodiscard]] nlohmann::json toJson() const {
        return {{"methods", methods},
                {"filter", filter},
                {"band", band},
                {"euler", euler},
                {"wavelet", wavelet},
                {"mb_level", mbLevel},
                {"kinect_level", kinectLevel},
                {"cluster_fit", clusterFit},
                {"butterworth_cutoff", butterworthCutoff},
                {"learned_model", learnedModel},
                {"keep_going", keepGoing},
                {"no_twist_repair", noTwistRepair}};
    }
    void fromJson(const nlohmann::json& j) {
        methods = j.at("methods").get<std::vector<std::string>>();
        filter = j.at("filter");
        band = j.at("band");
        euler = j.at("euler");
        wavelet = j.at("wavelet");
        mbLevel = j.at("mb_level");
        kinectLevel = j.at("kinect_level");
        clusterFit = j.at("cluster_fit");
        butterworthCutoff = j.value("butterworth_cutoff", "");
        learnedModel = j.value("learned_model", "");
        keepGoing = j.at("keep_going");
        noTwistRepair = j.value("no_twist_repair", false);
    }
};

// The session, its edits with the command line's changes, and the processing options.
struct ProcessSetup {
    kinframe::io::Session session;
    kinframe::io::Edits edits;
    kinframe::pipeline::ProcessingOptions options;
};

// Returns the setup, or the exit code (1 bad input, 2 usage) after printing why.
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
    for (const auto& m : a.methods) {
        const auto eq = m.find('=');
        const auto method = eq == std::string::npos ? std::nullopt : findMethod(m.substr(eq + 1));
        if (!method) {
            std::cerr << "kinframe-cli " << command << ": --method expects SEGMENT=METHOD ("
                      << getMethodNames() << "), found " << m << '\n';
            return 2;
        }
        // A segment of the session's model, or a side-less name (thigh) of one.
        const std::string segment = m.substr(0, eq);
        bool known = false;
        std::string names;
        for (const auto& sd : model->segments) {
            const auto us = sd.name.find('_');
            known = known || sd.name == segment ||
                    (us != std::string::npos && sd.name.substr(us + 1) == segment);
            names += " " + sd.name;
        }
        if (!known) {
            std::cerr << "kinframe-cli " << command << ": --method names an unknown segment \""
                      << segment << "\" (the " << session->model << " model has" << names << ")\n";
            return 2;
        }
        SegmentSettings st = edits->getSegmentSettings(m.substr(0, eq));
        st.method = *method;
        edits->methods[m.substr(0, eq)] = st;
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

double secondsSince(std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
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
            std::cerr << "kinframe-cli " << command << ": " << data.error().str() << '\n';
            return 1;
        }
        return analyseAndExport(a, std::move(*data), ps.edits, t0, secondsSince(t0), command);
    }
    auto cohort = pipeline::analyseByMovement(ps.session, ps.edits, ps.options, a.keepGoing,
                                              makeProgress(a.quiet));
    if (!cohort) {
        std::cerr << "kinframe-cli " << command << ": " << cohort.error().str() << '\n';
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
    if (auto st = io::writeFileAtomically((std::filesystem::path(a.out) / "part.json").string(),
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

// `merge PART... --out DIR`: the exports of the whole session from the parts of a sharded run,
// equal byte for byte to a single run's.
int runMerge(const std::vector<std::string>& parts, ProcessArgs a) {
    using namespace kinframe;
    const auto t0 = std::chrono::steady_clock::now();
    std::string session;
    int shards = 0;
    std::vector<int> seen;
    nlohmann::json arguments;
    for (const auto& p : parts) {
        const std::string file = (std::filesystem::path(p) / "part.json").string();
        auto text = io::readWholeFile(file);
        nlohmann::json j;
        try {
            if (!text) {
                throw std::runtime_error(text.error().message);
            }
            j = nlohmann::json::parse(*text);
            if (j.at("kinframe_part").get<int>() != 1) {
                throw std::runtime_error("an unknown part format");
            }
            if (session.empty()) {
                session = j.at("session");
                shards = j.at("shards");
                arguments = j.at("arguments");
            } else if (j.at("session") != session || j.at("shards") != shards ||
                       j.at("arguments") != arguments) {
                throw std::runtime_error("a part of another run (session, shard count or "
                                         "arguments differ from " +
                                         parts.front() + ")");
            }
            if (j.at("kinframe_version") != kVersion) {
                throw std::runtime_error("written by KinFrame " +
                                         j.at("kinframe_version").get<std::string>());
            }
            seen.push_back(j.at("shard"));
        } catch (const std::exception& e) {
            std::cerr << "kinframe-cli merge: " << file << ": " << e.what() << '\n';
            return 1;
        }
    }
    std::sort(seen.begin(), seen.end());
    for (int i = 1; i <= shards; ++i) {
        if (std::count(seen.begin(), seen.end(), i) != 1) {
            std::cerr << "kinframe-cli merge: shard " << i << "/" << shards
                      << (std::count(seen.begin(), seen.end(), i) == 0 ? " is missing"
                                                                       : " is given twice")
                      << '\n';
            return 1;
        }
    }
    a.fromJson(arguments);
    a.session = session;
    auto setup = setupProcess(a, "merge");
    if (std::holds_alternative<int>(setup)) {
        return std::get<int>(setup);
    }
    ProcessSetup& ps = std::get<ProcessSetup>(setup);
    ps.options.useCache = true;
    for (const auto& p : parts) {
        ps.options.extraCacheDirs.push_back((std::filesystem::path(p) / "prepared").string());
    }
    return prepareAnalyseExport(a, ps, t0, "merge");
}

// `events auto SESSION`: propose events for every trial that has none.
int runEventsAuto(const std::string& folder) {
    using namespace kinframe;
    auto loaded = loadSessionAndEdits(folder, "events auto");
    if (!loaded) {
        return 1;
    }
    const io::Session* session = &loaded->first;
    io::Edits* edits = &loaded->second;
    auto model = loadBodyModel(getDefaultModelsDir(), session->model);
    auto movements = session->movements.empty()
                         ? loadMovements(getDefaultMovementsPath())
                         : Result<std::vector<MovementDef>>(session->movements);
    if (!model || !movements) {
        std::cerr << "kinframe-cli events auto: "
                  << (!model ? model.error().str() : movements.error().str()) << '\n';
        return 1;
    }
    int proposed = 0;
    int failed = 0;
    std::vector<std::string> proposedKeys;
    for (const auto& s : session->subjects) {
        for (const auto& t : s.trials) {
            const std::string key = io::Session::makeTrialKey(s.id, t);
            if (edits->events.count(key) != 0) {
                continue;
            }
            auto ev = pipeline::proposeTrialEvents(*session, *model, *movements, s.id, t, {});
            if (!ev) {
                std::cerr << "kinframe-cli events auto: " << key << ": " << ev.error().str()
                          << '\n';
                ++failed;
                continue;
            }
            edits->events[key] = *ev;
            proposedKeys.push_back(key);
        }
    }
    // Each proposal checked as `process` will use it: a trial that cannot be prepared with its
    // proposed events is reported and its events are not written.
    if (!proposedKeys.empty()) {
        auto checked = pipeline::prepareSession(*session, *edits,
                                                pipeline::makeProcessingOptions(*edits), true);
        if (!checked) {
            std::cerr << "kinframe-cli events auto: " << checked.error().str() << '\n';
            return 1;
        }
        for (const auto& f : checked->failures) {
            if (std::find(proposedKeys.begin(), proposedKeys.end(), f.key) != proposedKeys.end()) {
                std::cerr << "kinframe-cli events auto: " << f.key
                          << ": cannot place the events (not written): " << f.error.str() << '\n';
                edits->events.erase(f.key);
                ++failed;
            }
        }
    }
    for (const auto& key : proposedKeys) {
        proposed += edits->events.count(key) != 0 ? 1 : 0;
    }
    if (auto st = io::saveEdits(*edits, session->getEditsPath()); !st) {
        std::cerr << "kinframe-cli events auto: " << st.error().str() << '\n';
        return 1;
    }
    std::cout << "proposed events for " << proposed << " trials in " << session->getEditsPath()
              << '\n';
    return failed == 0 ? 0 : 1;
}

// `info FILE [--json]`: what a recording holds.
// `convert`: any recording KinFrame reads, written in one of its formats.
int runConvert(const std::string& file, const std::string& to, const std::string& out) {
    namespace io = kinframe::io;
    auto rec = io::readRecording(file);
    if (!rec) {
        std::cerr << "kinframe-cli convert: " << rec.error().str() << '\n';
        return 1;
    }
    const bool kinectLike = rec->labels == io::getKinectJointNames();
    if (to == "kinect-csv" && !kinectLike) {
        std::cerr << "kinframe-cli convert: " << file << " is a " << rec->format << " recording of "
                  << rec->labelCount()
                  << " markers or bodies, not the 25 Kinect SDK joints: --to kinect-csv needs a "
                     "Kinect-like skeleton (use trc, c3d or qtm-tsv)\n";
        return 2;
    }
    if (rec->hasBodies() || rec->samples.empty()) {
        std::cerr << "kinframe-cli convert: " << file
                  << " holds 6-DoF bodies, not points: no point format can carry them\n";
        return 1;
    }
    kinframe::Status st = kinframe::Ok{};
    if (to == "kinect-csv") {
        st = io::writeKinectCsv(*rec, out);
    } else if (to == "trc") {
        st = io::writeTrc(*rec, out);
    } else if (to == "c3d") {
        st = io::writeC3d(*rec, out);
    } else {
        st = io::writeQtmTsv(*rec, out);
    }
    if (!st) {
        std::cerr << "kinframe-cli convert: " << st.error().str() << '\n';
        return 1;
    }
    std::cout << "wrote " << out << ": " << rec->frameCount() << " frames of " << rec->labelCount()
              << (kinectLike ? " Kinect joints" : " points") << " (" << rec->format << " → " << to
              << ")\n";
    return 0;
}

// `info` of an OpenSim storage: its coordinates, rows and times.
int runMotionInfo(const std::string& file, bool asJson) {
    auto t = kinframe::io::readMotionTable(file);
    if (!t) {
        std::cerr << "kinframe-cli info: " << t.error().str() << '\n';
        return 1;
    }
    const double duration = t->times.back() - t->times.front();
    const double rate = t->rowCount() > 1 ? static_cast<double>(t->rowCount() - 1) / duration : 0.0;
    if (asJson) {
        nlohmann::json j;
        j["file"] = kinframe::io::toUtf8(file);
        j["format"] = kinframe::io::sniffFormat(file);
        j["content"] = "joint angles";
        j["name"] = t->name;
        j["rate_hz"] = rate;
        j["frames"] = t->rowCount();
        j["duration_s"] = duration;
        j["in_degrees"] = t->inDegrees;
        j["columns"] = t->columns;
        std::cout << j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << '\n';
        return 0;
    }
    std::cout << file << '\n'
              << "  format    " << kinframe::io::sniffFormat(file) << " (" << t->name << ")\n"
              << "  rate      " << rate << " Hz\n"
              << "  frames    " << t->rowCount() << " (" << duration << " s)\n"
              << "  content   joint angles (" << (t->inDegrees ? "degrees" : "radians")
              << (kinframe::io::sniffFormat(file) == "opensim-storage" ? "; translations in m)\n"
                                                                       : ")\n")
              << "  columns   " << t->columns.size() << '\n';
    for (const auto& c : t->columns) {
        std::cout << "    " << c << '\n';
    }
    return 0;
}

// `export SESSION --trial KEY --to mot|sto --out FILE`: one trial's angles as OpenSim storage.
int runExport(const std::string& folder, const std::string& key, const std::string& to,
              const std::string& out) {
    using namespace kinframe;
    const std::string ext = std::filesystem::path(out).extension().string();
    if (ext != "." + to) {
        std::cerr << "kinframe-cli export: --out " << out << " does not end in ." << to << " (--to "
                  << to << ")\n";
        return 2;
    }
    auto loaded = loadSessionAndEdits(folder, "export");
    if (!loaded) {
        return 1;
    }
    const io::Edits& edits = loaded->second;
    const io::Session one =
        loaded->first.selectTrials([&key](const std::string& k) { return k == key; });
    if (one.subjects.empty()) {
        std::cerr << "kinframe-cli export: no trial " << key << " in " << folder
                  << " (SUBJECT/MOVEMENT/REPETITION, e.g. S01/knee_flexion/1)\n";
        return 1;
    }
    pipeline::ProcessingOptions po = pipeline::makeProcessingOptions(edits);
    po.useCache = true;
    po.keepFullRate = to == "c3d"; // the 100 Hz streams the C3D holds
    auto data = pipeline::prepareSession(one, edits, po);
    if (!data) {
        std::cerr << "kinframe-cli export: " << data.error().str() << '\n';
        return 1;
    }
    if (to == "c3d") {
        size_t i = data->trials.size();
        for (size_t k = 0; k < data->trials.size(); ++k) {
            i = data->trials[k].key == key ? k : i;
        }
        auto rec = i < data->trials.size()
                       ? pipeline::makeTrialRecording(*data, i)
                       : Result<io::Recording>(makeError(key + " was not prepared"));
        if (!rec) {
            std::cerr << "kinframe-cli export: " << rec.error().str() << '\n';
            return 1;
        }
        if (auto st = io::writeC3d(*rec, out); !st) {
            std::cerr << "kinframe-cli export: " << st.error().str() << '\n';
            return 1;
        }
        std::cout << "wrote " << out << ": " << key << " as C3D (" << rec->labels.size()
                  << " points, " << rec->frameCount() << " frames at 100 Hz)\n";
        return 0;
    }
    auto shared = std::make_shared<const pipeline::SessionData>(std::move(*data));
    pipeline::Analysis analysis(shared);
    analysis.recompute(pipeline::makeAnalysisSettings(shared->model, edits));
    size_t trial = shared->trials.size();
    for (size_t i = 0; i < shared->trials.size(); ++i) {
        trial = shared->trials[i].key == key ? i : trial;
    }
    if (trial == shared->trials.size()) {
        std::cerr << "kinframe-cli export: " << key << " was not prepared\n";
        return 1;
    }
    if (auto st = io::writeFileAtomically(out, pipeline::formatTrialStorage(analysis, trial));
        !st) {
        std::cerr << "kinframe-cli export: " << st.error().str() << '\n';
        return 1;
    }
    std::cout << "wrote " << out << ": the angles of " << key << " (" << to << ")\n";
    return 0;
}

int runInfo(const std::string& file, bool asJson) {
    if (const auto* entry = kinframe::io::findReader(kinframe::io::sniffFormat(file));
        entry != nullptr && entry->parseMotion) {
        return runMotionInfo(file, asJson);
    }
    auto rec = kinframe::io::readRecording(file);
    if (!rec) {
        std::cerr << "kinframe-cli info: " << rec.error().str() << '\n';
        return 1;
    }
    const auto& r = *rec;
    const double duration = r.times.empty() ? 0.0 : r.times.back() - r.times.front();
    // What each label carries: a position, and a joint orientation or a 6-DoF body.
    const char* content = r.hasBodies()         ? "6-DoF bodies (position and rotation)"
                          : r.hasOrientations() ? "positions and joint orientations"
                                                : "positions";
    std::vector<std::string> warnings = r.warnings;
    if (const std::string nominal = kinframe::io::describeNominalTimes(r); !nominal.empty()) {
        warnings.insert(warnings.begin(), nominal);
    }
    if (asJson) {
        nlohmann::json j;
        j["file"] = kinframe::io::toUtf8(file);
        j["format"] = r.format;
        j["rate_hz"] = r.rateHz;
        j["frames"] = r.frameCount();
        j["first_frame"] = r.firstFrame;
        j["duration_s"] = duration;
        j["content"] = content;
        j["labels"] = nlohmann::json::array();
        for (size_t i = 0; i < r.labelCount(); ++i) {
            nlohmann::json l;
            l["name"] = r.labels[i];
            l["missing"] = r.countMissing(i);
            j["labels"].push_back(l);
        }
        j["events"] = nlohmann::json::array();
        for (const auto& e : r.events) {
            j["events"].push_back({{"name", e.name}, {"time_s", e.timeS}});
        }
        j["warnings"] = warnings;
        if (!r.sensor.empty()) {
            j["sensor"] = r.sensor;
        }
        if (!r.tracker.empty()) {
            j["tracker"] = r.tracker;
            if (!r.trackerMatch.empty()) {
                j["tracker_match"] = r.trackerMatch;
            }
        }
        // Every text is UTF-8 by now (the readers decode); replace keeps a stray byte from ever
        // throwing.
        std::cout << j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << '\n';
        return 0;
    }
    std::cout << file << '\n'
              << "  format    " << r.format << '\n'
              << "  rate      " << r.rateHz << " Hz\n"
              << "  frames    " << r.frameCount() << " (first " << r.firstFrame << ", " << duration
              << " s)\n"
              << "  content   " << content << '\n';
    if (!r.tracker.empty()) {
        std::cout << "  tracker   " << (r.trackerMatch.empty() ? r.tracker : r.trackerMatch)
                  << '\n';
    }
    std::cout << "  labels    " << r.labelCount() << '\n';
    for (size_t i = 0; i < r.labelCount(); ++i) {
        const size_t miss = r.countMissing(i);
        std::cout << "    " << r.labels[i];
        if (miss > 0) {
            std::cout << "  (" << miss << " missing)";
        }
        std::cout << '\n';
    }
    for (const auto& e : r.events) {
        std::cout << "  event     " << e.name << " at " << e.timeS << " s\n";
    }
    for (const auto& w : warnings) {
        std::cout << "  warning   " << w << '\n';
    }
    return 0;
}

#ifdef KINFRAME_WITH_SCENE
// --camera front|side|top|oblique (already checked by CLI11).
kinframe::scene::CameraPreset parseCamera(const std::string& name) {
    using kinframe::scene::CameraPreset;
    return name == "front"  ? CameraPreset::Front
           : name == "side" ? CameraPreset::Side
           : name == "top"  ? CameraPreset::Top
                            : CameraPreset::Oblique;
}

// One trial of a session (with its subject's static trial), prepared for display.
struct OneTrial {
    std::shared_ptr<kinframe::pipeline::SessionData> data;
    kinframe::scene::TrialView view;
};

std::optional<OneTrial> prepareOneTrial(const std::string& folder, const std::string& subject,
                                        const std::string& movement, int repetition,
                                        const char* command) {
    using namespace kinframe;
    auto session = loadSessionAndEdits(folder, command);
    if (!session) {
        return std::nullopt;
    }
    const io::Edits* edits = &session->second;
    const std::string key = subject + "/" + movement + "/" + std::to_string(repetition);
    const io::Session one =
        session->first.selectTrials([&key](const std::string& k) { return k == key; });
    if (one.subjects.empty()) {
        std::cerr << "kinframe-cli " << command << ": no trial " << key << " in " << folder << '\n';
        return std::nullopt;
    }
    pipeline::ProcessingOptions po = pipeline::makeProcessingOptions(*edits);
    po.keepFullRate = true;
    auto data = pipeline::prepareSession(one, *edits, po);
    if (!data) {
        std::cerr << "kinframe-cli " << command << ": " << data.error().str() << '\n';
        return std::nullopt;
    }
    OneTrial out;
    out.data = std::make_shared<pipeline::SessionData>(std::move(*data));
    const auto settings = pipeline::makeAnalysisSettings(out.data->model, *edits);
    out.view = scene::makeTrialView(*out.data, 0, settings.selected);
    return out;
}
#endif

// Writes the session a dataset importer made; its notes and a summary line on stdout.
int writeImportedSession(const char* command, const kinframe::Result<kinframe::io::Session>& s,
                         const std::vector<std::string>& notes, const std::string& out,
                         const std::string& what) {
    namespace fs = std::filesystem;
    if (!s) {
        std::cerr << "kinframe-cli " << command << ": " << s.error().str() << '\n';
        return 1;
    }
    std::error_code ec;
    fs::create_directories(out, ec);
    if (auto st = kinframe::io::saveSession(*s); !st) {
        std::cerr << "kinframe-cli " << command << ": " << st.error().str() << '\n';
        return 1;
    }
    size_t trials = 0;
    for (const auto& sub : s->subjects) {
        trials += sub.trials.size();
    }
    for (const auto& n : notes) {
        std::cout << "note: " << n << '\n';
    }
    std::cout << "wrote " << s->folder << "/session.json: " << s->subjects.size() << " subject(s), "
              << trials << " trial(s), " << s->movements.size() << " " << what << '\n';
    return 0;
}

bool refuseExistingSession(const char* command, const std::string& out, bool force) {
    if (std::filesystem::exists(std::filesystem::path(out) / "session.json") && !force) {
        std::cerr << "kinframe-cli " << command << ": " << out
                  << "/session.json exists; --force replaces it\n";
        return true;
    }
    return false;
}

int runImportKeraal(const std::string& dir, const std::string& out, bool force) {
    if (refuseExistingSession("import keraal", out, force)) {
        return 1;
    }
    std::vector<std::string> notes;
    auto s = kinframe::io::makeKeraalSession(dir, out, &notes);
    return writeImportedSession(
        "import keraal", s, notes, out,
        "exercise(s); rates 60/30 Hz, bodies anchored at rest (no static trial)");
}

int runImportUiPrmd(const std::string& dir, const std::string& out, bool force) {
    if (refuseExistingSession("import uiprmd", out, force)) {
        return 1;
    }
    std::vector<std::string> notes;
    auto s = kinframe::io::makeUiPrmdSession(dir, out, &notes);
    const int rc = writeImportedSession("import uiprmd", s, notes, out,
                                        "movement(s); model plugin_gait, rates 100/30 Hz, "
                                        "segmented (the lag found per repetition), no static "
                                        "trial");
    if (rc != 0) {
        return rc;
    }
    // Plug-in Gait's angles (the reference UI-PRMD ships) are flexion, then abduction, then
    // rotation: the session's Euler sequence is ZXY in KinFrame's axes (the Settings menu and
    // --euler change it). A kinframe.json that exists is the user's: left as it is.
    const std::string editsPath = s->getEditsPath();
    if (std::filesystem::exists(editsPath)) {
        std::cout << "note: " << editsPath << " exists and is kept (its Euler sequence too)\n";
        return 0;
    }
    kinframe::io::Edits edits;
    edits.settings.euler = "ZXY";
    if (auto st = kinframe::io::saveEdits(edits, editsPath); !st) {
        std::cerr << "kinframe-cli import uiprmd: " << st.error().str() << '\n';
        return 1;
    }
    std::cout << "wrote " << editsPath << ": Euler sequence ZXY (flexion, abduction, rotation, "
              << "as Plug-in Gait)\n";
    return 0;
}

struct InitArgs {
    std::string folder, pattern, model = "thesis", out;
    bool strict = false, dryRun = false, force = false;
};

int runInit(const InitArgs& a) {
    namespace fs = std::filesystem;
    const std::string cmd = "kinframe-cli init: ";
    if (a.model != "thesis" && a.model != "isb") {
        std::cerr << cmd << "--model must be thesis or isb, not " << a.model << '\n';
        return 2;
    }
    // --out: the session folder, or its session.json.
    std::string sessionFolder = a.out.empty() ? a.folder : a.out;
    if (fs::path(sessionFolder).extension() == ".json") {
        if (fs::path(sessionFolder).filename() != "session.json") {
            std::cerr << cmd << "--out " << a.out
                      << ": a session's manifest is named session.json (or give its folder)\n";
            return 2;
        }
        sessionFolder = fs::path(sessionFolder).parent_path().string();
    }
    sessionFolder =
        fs::absolute(sessionFolder.empty() ? "." : sessionFolder).lexically_normal().string();
    if (!sessionFolder.empty() && sessionFolder.back() == '/') {
        sessionFolder.pop_back();
    }
    const std::string manifest = sessionFolder + "/session.json";
    if (!a.dryRun && !a.force && fs::exists(manifest)) {
        std::cerr << cmd << manifest << " exists; --force replaces it\n";
        return 1;
    }
    kinframe::io::InitOptions o;
    o.pattern = a.pattern;
    o.model = a.model;
    auto r = kinframe::io::scanRecordingsFolder(a.folder, o);
    if (!r) {
        std::cerr << cmd << r.error().str() << '\n';
        return 1;
    }
    std::cout << kinframe::io::formatInitReport(*r);
    const auto session =
        kinframe::io::makeInitSession(*r, sessionFolder, r->markers.getMarkerMap());
    if (session.subjects.empty()) {
        std::cerr << cmd << "no trial could be placed in " << a.folder
                  << " (a trial needs an MB file and a Kinect file of one subject, movement and "
                     "repetition)\n";
        return 1;
    }
    if (a.strict && r->countUnplaced() > 0) {
        std::cerr << cmd << r->countUnplaced()
                  << " file(s) not placed (--strict); nothing written\n";
        return 1;
    }
    if (a.dryRun) {
        std::cout << "\ndry run: " << manifest << " not written\n";
        return 0;
    }
    std::error_code ec;
    fs::create_directories(sessionFolder, ec);
    if (auto st = kinframe::io::saveSession(session); !st) {
        std::cerr << cmd << st.error().str() << '\n';
        return 1;
    }
    std::cout << "\nwrote " << manifest << ": " << session.subjects.size() << " subject(s), "
              << r->countTrials() << " trial(s)\n";
    return 0;
}

#ifdef KINFRAME_RENDER_HELPER
// plot, report, video and snapshot draw with Qt and VTK, which this executable does not load
// (loading their libraries would add a quarter of a second to every command): once their
// options are parsed, the command line is handed whole to kinframe-cli-render beside it, which
// draws. Returns only when it cannot be started.
int runRenderHelper(char** argv) {
    std::error_code ec;
    const auto self = std::filesystem::read_symlink("/proc/self/exe", ec);
    const std::string helper =
        ((ec ? std::filesystem::path(argv[0]) : self).parent_path() / KINFRAME_RENDER_HELPER)
            .string();
    std::cout.flush();
    ::execv(helper.c_str(), argv);
    std::cerr << "kinframe-cli: cannot start " << helper << ": " << std::strerror(errno) << '\n';
    return 1;
}
#endif

#ifdef KINFRAME_WITH_PANELS
// The offscreen platform's two warnings that say nothing to a user of plot and report
// ("QStandardPaths: XDG_RUNTIME_DIR not set, defaulting to …" and "This plugin does not
// support propagateSizeHints()"); every other message goes where it went.
QtMessageHandler gQtHandler = nullptr;
void dropOffscreenNoise(QtMsgType type, const QMessageLogContext& context, const QString& msg) {
    if (type == QtWarningMsg &&
        (msg.startsWith(QStringLiteral("QStandardPaths: XDG_RUNTIME_DIR not set")) ||
         msg == QStringLiteral("This plugin does not support propagateSizeHints()"))) {
        return;
    }
    if (gQtHandler != nullptr) {
        gQtHandler(type, context, msg);
    } else {
        std::fprintf(stderr, "%s\n", msg.toLocal8Bit().constData());
    }
}
#endif

// For a picture's or a document's --out: the name must say what the file will hold (a .jpg
// given PNG bytes is a lie a user finds later), in any case.
CLI::Validator makeExtensionCheck(std::vector<std::string> extensions) {
    std::string list;
    for (const auto& e : extensions) {
        list += (list.empty() ? "" : " or ") + e;
    }
    return CLI::Validator(
        [extensions, list](std::string& value) -> std::string {
            std::string lower = value;
            std::transform(lower.begin(), lower.end(), lower.begin(),
                           [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
            for (const auto& e : extensions) {
                if (lower.size() > e.size() &&
                    lower.compare(lower.size() - e.size(), e.size(), e) == 0) {
                    return "";
                }
            }
            return "expected a " + list + " file name, found \"" + value + "\"";
        },
        list);
}

int runCli(int argc, char** argv) {
    CLI::App app{"kinframe-cli: Kinect segment frames against a marker-based reference, "
                 "batch processing and offscreen pictures."};
    app.set_version_flag("--version", std::string("kinframe-cli ") + kinframe::kVersion +
                                          "\nallocator: " + kinframe::app::describeAllocator());
    app.require_subcommand(1);

    auto* info =
        app.add_subcommand("info", "Print what a recording holds: format, rate, frames, labels, "
                                   "missing samples, events, warnings");
    std::string infoFile;
    bool infoJson = false;
    info->add_option("FILE", infoFile, "A QTM TSV (3D or 6D), C3D, TRC, Kinect or Vicon recording")
        ->required();
    info->add_flag("--json", infoJson, "Print JSON");

    auto* proc =
        app.add_subcommand("process", "Run the whole pipeline on a session and write the exports");
    ProcessArgs pa;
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
        ->check(CLI::Range(1, 12));
    proc->add_option("--kinect-level", pa.kinectLevel,
                     "Wavelet level for the Kinect data (default: settings.kinect_level, 5)")
        ->check(CLI::Range(1, 12));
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

    TrainArgs trainArgs;
    CLI::App* trainCmd = nullptr;
    addTrainCommand(app, trainArgs, trainCmd);

    auto* merge = app.add_subcommand(
        "merge", "Combine the part folders of a sharded `process` into the session's exports");
    std::vector<std::string> mergeParts;
    ProcessArgs mergeArgs;
    merge->add_option("PART", mergeParts, "Part folders written by process --shard")
        ->required()
        ->check(CLI::ExistingDirectory);
    merge->add_option("--out", mergeArgs.out, "Output folder")->required();
    merge->add_option("--jobs", mergeArgs.jobs, "Worker threads (default: all cores)")
        ->check(CLI::Range(1, 256));
    merge->add_flag("--quiet", mergeArgs.quiet, "No progress output");
    merge->add_flag("--timing", mergeArgs.timing, "Print wall time and peak memory");
    merge->add_flag("--whole-cohort", mergeArgs.wholeCohort,
                    "Analyse every movement at once instead of one movement after the other");

    auto* events = app.add_subcommand("events", "Synchronisation events");
    auto* eventsAuto = events->add_subcommand(
        "auto", "Propose events for every trial that has none (kinframe.json)");
    std::string eventsSession;
    eventsAuto->add_option("SESSION", eventsSession, "Session folder")->required();
    events->require_subcommand(1);

    auto* init = app.add_subcommand(
        "init", "Make a session from a folder of recordings: find, place and pair every file");
    InitArgs ia;
    init->add_option("FOLDER", ia.folder,
                     "Folder of MB and Kinect recordings (searched recursively)")
        ->required();
    init->add_option("--pattern", ia.pattern,
                     "Path layout, e.g. {subject}/{movement}/{repetition}/{device} (placeholders "
                     "{subject} {movement} {repetition} {device}; * any text); default: the "
                     "common layouts");
    init->add_option("--model", ia.model, "Segment preset: thesis, isb or plugin_gait");
    init->add_option("--out", ia.out, "Session folder or its session.json (default: FOLDER)");
    init->add_flag("--strict", ia.strict, "Any file not placed is an error");
    init->add_flag("--dry-run", ia.dryRun, "Print what would be written; write nothing");
    init->add_flag("--force", ia.force, "Replace an existing session.json");

    auto* convert = app.add_subcommand(
        "convert", "Write any recording KinFrame reads in one of its formats (Kinect CSV, TRC, "
                   "C3D, QTM TSV)");
    std::string convertFile, convertTo, convertOut;
    convert->add_option("FILE", convertFile, "A recording (read by content, as info does)")
        ->required()
        ->check(CLI::ExistingFile);
    convert->add_option("--to", convertTo, "kinect-csv, trc, c3d or qtm-tsv")
        ->required()
        ->check(CLI::IsMember({"kinect-csv", "trc", "c3d", "qtm-tsv"}));
    convert->add_option("--out", convertOut, "The file to write")->required();

    auto* exportCmd = app.add_subcommand(
        "export", "Write one trial's angle curves as an OpenSim .mot/.sto (MB and every method)");
    std::string exportSession, exportTrial, exportTo, exportOut;
    exportCmd->add_option("SESSION", exportSession, "Session folder or its session.json")
        ->required();
    exportCmd->add_option("--trial", exportTrial, "The trial: SUBJECT/MOVEMENT/REPETITION")
        ->required();
    exportCmd
        ->add_option("--to", exportTo,
                     "mot or sto (the angle curves) or c3d (the markers and the Kinect joints)")
        ->required()
        ->check(CLI::IsMember({"mot", "sto", "c3d"}));
    exportCmd->add_option("--out", exportOut, "The file to write (.mot, .sto or .c3d)")->required();

    auto* import = app.add_subcommand("import", "Make a session from a dataset's own files");
    auto* importKeraal = import->add_subcommand(
        "keraal", "Pair the KERAAL Kinect and Vicon files of a folder into a session");
    std::string keraalDir, keraalOut;
    bool keraalForce = false;
    importKeraal->add_option("DIR", keraalDir, "Folder of G<g>-Kinect-… and G<g>-Vicon-… files")
        ->required();
    importKeraal->add_option("--out", keraalOut, "Session folder to write session.json into")
        ->required();
    importKeraal->add_flag("--force", keraalForce, "Replace an existing session.json");
    auto* importUiPrmd = import->add_subcommand(
        "uiprmd", "Make a session of the UI-PRMD Kinect and Vicon files of a folder");
    std::string uiprmdDir, uiprmdOut;
    bool uiprmdForce = false;
    importUiPrmd
        ->add_option("DIR", uiprmdDir,
                     "Folder with Kinect/Positions, Kinect/Angles and Vicon/Positions")
        ->required();
    importUiPrmd->add_option("--out", uiprmdOut, "Session folder to write session.json into")
        ->required();
    importUiPrmd->add_flag("--force", uiprmdForce, "Replace an existing session.json");
    import->require_subcommand(1);

    auto* sim = app.add_subcommand("simulate", "Write a synthetic session with ground truth");
    kinframe::sim::SimulationOptions simOptions;
    std::string simPreset;
    sim->add_option("--out", simOptions.outDir, "Output session folder")->required();
    sim->add_option("--preset", simPreset, "demo (2 subjects x 10 movements x 5) or mini");
    sim->add_option("--subjects", simOptions.subjects, "Number of subjects")
        ->check(CLI::Range(1, 200));
    sim->add_option("--seed", simOptions.seed, "Random seed (same seed, same bytes)");
    sim->add_option("--repetitions", simOptions.repetitions, "Repetitions per movement")
        ->check(CLI::Range(1, 20));
    sim->add_option("--movements", simOptions.movements, "Movement ids (default: all ten)");
    sim->add_flag("--ideal", simOptions.ideal,
                  "No noise, artefacts, misplacement, gaps or Kinect errors");
    sim->add_option("--tracker", simOptions.tracker,
                    "Markerless side: kinect_v2 (default), azure_kinect, body25b, halpe26, "
                    "coco17, opencap or blazepose33");
    bool simQuiet = false;
    sim->add_flag("--quiet", simQuiet, "Print nothing but errors");

#if defined(KINFRAME_WITH_PANELS) || defined(KINFRAME_RENDER_HELPER)
    auto* plot = app.add_subcommand("plot", "Draw a GUI panel of one trial offscreen (PNG or SVG)");
    kinframe::cli::PanelRequest pr;
    std::string plotSession;
    std::string plotSize = "1200x400";
    plot->add_option("SESSION", plotSession, "Session folder")->required();
    plot->add_option("--subject", pr.subject, "Subject id, e.g. S01")->required();
    plot->add_option("--movement", pr.movement, "Movement id")->required();
    plot->add_option("--trial", pr.repetition, "Repetition number")->check(CLI::PositiveNumber);
    plot->add_option("--panel", pr.panel, "angles, sync, statistics or agreement")
        ->check(CLI::IsMember({"angles", "sync", "statistics", "agreement"}))
        ->capture_default_str();
    plot->add_option("--axis", pr.axis, "Agreement panel: xi, zeta or eta")
        ->check(CLI::IsMember({"xi", "zeta", "eta"}))
        ->capture_default_str();
    plot->add_option("--rows", pr.rows,
                     "Angles and agreement panels: the method rows shown (default: selected)");
    plot->add_option("--scope", pr.scope,
                     "Angles panel: cohort (default), subject (its repetitions) or trial")
        ->check(CLI::IsMember({"cohort", "subject", "trial"}));
    plot->add_option("--joint", pr.joint,
                     "Angles, statistics and agreement panels: one of the joints the movement "
                     "analyses (default: its first)");
    plot->add_option("--size", plotSize, "Picture size WxH")->capture_default_str();
    plot->add_option("--out", pr.out, "Output .png or .svg")
        ->required()
        ->check(makeExtensionCheck({".png", ".svg"}));

    auto* report = app.add_subcommand(
        "report", "Write a PDF report: session, settings, recommendation, a page per movement");
    kinframe::cli::ReportRequest ro;
    std::string reportSession;
    bool reportQuiet = false;
    report->add_option("SESSION", reportSession, "Session folder")->required();
    report->add_option("--out", ro.out, "Output .pdf")
        ->required()
        ->check(makeExtensionCheck({".pdf"}));
    report->add_option("--subject", ro.subject, "One subject's curves (default: the cohort)");
    report->add_option("--movement", ro.movement, "Only this movement's page");
    report->add_flag("--quiet", reportQuiet, "Print nothing but errors");
#endif
#if defined(KINFRAME_WITH_SCENE) || defined(KINFRAME_RENDER_HELPER)
    auto* video = app.add_subcommand("video", "Render a trial's playback offscreen into an MP4");
    std::string vidSession, vidSubject, vidMovement, vidOut, vidSize = "1280x720",
                                                             vidCamera = "oblique";
    int vidTrial = 1;
    bool vidTiming = false;
    video->add_option("SESSION", vidSession, "Session folder")->required();
    video->add_option("--subject", vidSubject, "Subject id")->required();
    video->add_option("--movement", vidMovement, "Movement id")->required();
    video->add_option("--trial", vidTrial, "Repetition number")->check(CLI::PositiveNumber);
    video->add_option("--out", vidOut, "Output .mp4")
        ->required()
        ->check(makeExtensionCheck({".mp4"}));
    video->add_option("--size", vidSize, "Frame size WxH")->capture_default_str();
    video->add_option("--camera", vidCamera, "front, side, top, oblique")
        ->check(CLI::IsMember({"front", "side", "top", "oblique"}));
    video->add_flag("--timing", vidTiming, "Print the rendering rate");
#endif
#if defined(KINFRAME_WITH_SCENE) || defined(KINFRAME_RENDER_HELPER)
    auto* snap = app.add_subcommand("snapshot", "Render a picture of the 3D view offscreen (PNG)");
    bool demoScene = false;
    std::string out;
    std::string size = "800x600";
    std::string camera = "oblique";
    snap->add_flag("--demo-scene", demoScene, "Render the fixed demo scene (grid, axes, figure)");
    std::string snapSession, snapSubject, snapMovement;
    int snapTrial = 1;
    int snapFrame = 0;
    bool snapSideBySide = false;
    snap->add_option("SESSION", snapSession,
                     "Session folder (the 3D view of one trial at one frame)");
    snap->add_option("--subject", snapSubject, "Subject id, e.g. S01");
    snap->add_option("--movement", snapMovement, "Movement id, e.g. elbow_flexion");
    snap->add_option("--trial", snapTrial, "Repetition number")->check(CLI::PositiveNumber);
    snap->add_option("--frame", snapFrame, "Marker-based frame (0-based, 100 Hz)")
        ->check(CLI::NonNegativeNumber);
    snap->add_flag("--side-by-side", snapSideBySide,
                   "Draw the Kinect skeleton beside the marker-based one");
    snap->add_option("--out", out, "Output PNG file")
        ->required()
        ->check(makeExtensionCheck({".png"}));
    snap->add_option("--size", size, "Image size WxH")->capture_default_str();
    snap->add_option("--camera", camera, "Camera preset: front, side, top, oblique")
        ->capture_default_str()
        ->check(CLI::IsMember({"front", "side", "top", "oblique"}));
#endif

    // A first word that is neither an option nor a command: say which, and the commands.
    if (argc > 1 && argv[1][0] != '-') {
        std::string names;
        bool known = false;
        for (const CLI::App* sub : app.get_subcommands({})) {
            known = known || sub->get_name() == argv[1];
            names += (names.empty() ? "" : ", ") + sub->get_name();
        }
        if (!known) {
            std::cerr << "kinframe-cli: unknown command \"" << argv[1]
                      << "\" (the commands: " << names << "; kinframe-cli --help)\n";
            return 2;
        }
    }
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        const int code = app.exit(e);
        return code == 0 ? 0 : 2;
    }

    if (info->parsed()) {
        return runInfo(infoFile, infoJson);
    }
    if (trainCmd->parsed()) {
        return runTrain(trainArgs);
    }
    if (merge->parsed()) {
        return runMerge(mergeParts, mergeArgs);
    }
    if (proc->parsed()) {
        return runProcess(pa);
    }
    if (init->parsed()) {
        return runInit(ia);
    }
    if (convert->parsed()) {
        return runConvert(convertFile, convertTo, convertOut);
    }
    if (exportCmd->parsed()) {
        return runExport(exportSession, exportTrial, exportTo, exportOut);
    }
    if (importKeraal->parsed()) {
        return runImportKeraal(keraalDir, keraalOut, keraalForce);
    }
    if (importUiPrmd->parsed()) {
        return runImportUiPrmd(uiprmdDir, uiprmdOut, uiprmdForce);
    }
    if (eventsAuto->parsed()) {
        return runEventsAuto(eventsSession);
    }
    if (sim->parsed()) {
        if (!simPreset.empty()) {
            auto preset = kinframe::sim::makePreset(simPreset);
            if (!preset) {
                std::cerr << "kinframe-cli simulate: " << preset.error().str() << '\n';
                return 2;
            }
            // Explicit options override the preset's.
            auto o = *preset;
            o.outDir = simOptions.outDir;
            o.ideal = simOptions.ideal;
            o.tracker = simOptions.tracker;
            if (sim->count("--subjects") > 0) {
                o.subjects = simOptions.subjects;
            }
            if (sim->count("--seed") > 0) {
                o.seed = simOptions.seed;
            }
            if (sim->count("--repetitions") > 0) {
                o.repetitions = simOptions.repetitions;
            }
            if (sim->count("--movements") > 0) {
                o.movements = simOptions.movements;
            }
            simOptions = o;
        }
        if (!simQuiet) {
            simOptions.progress = [](const std::string& dir) {
                std::cout << "wrote " << dir << '\n';
            };
        }
        const auto st = kinframe::sim::simulateSession(simOptions);
        if (!st) {
            std::cerr << "kinframe-cli simulate: " << st.error().str() << '\n';
            return 1;
        }
        return 0;
    }
#ifdef KINFRAME_RENDER_HELPER
    if (plot->parsed() || report->parsed() || video->parsed() || snap->parsed()) {
        return runRenderHelper(argv);
    }
#endif
#ifdef KINFRAME_WITH_PANELS
    if (plot->parsed()) {
        int pw = 0;
        int ph = 0;
        if (!parseSize(plotSize, pw, ph) || pw < 100 || ph < 100) {
            std::cerr << "kinframe-cli plot: --size expects WxH of at least 100x100, found "
                      << plotSize << '\n';
            return 2;
        }
        pr.width = pw;
        pr.height = ph;
        if (!pr.joint.empty() && pr.panel == "sync") {
            std::cerr << "kinframe-cli plot: --joint applies to the angles, statistics and "
                         "agreement panels; the sync panel shows the representative points\n";
            return 2;
        }
    }
    // plot and report: the session and its edits, then the widgets under an offscreen
    // QApplication (without the two lines of Qt's that every offscreen drawing printed).
    auto withPanels = [&](const std::string& folder, const char* command, const auto& draw) {
        auto loaded = loadSessionAndEdits(folder, command);
        if (!loaded) {
            return 1;
        }
        qputenv("QT_QPA_PLATFORM", "offscreen");
        gQtHandler = qInstallMessageHandler(dropOffscreenNoise);
        int qargc = 1;
        QApplication qapp(qargc, argv);
        return draw(loaded->first, loaded->second);
    };
    if (plot->parsed()) {
        return withPanels(plotSession, "plot", [&](const auto& session, const auto& edits) {
            return kinframe::cli::drawPanel(session, edits, pr);
        });
    }
    if (report->parsed()) {
        return withPanels(reportSession, "report", [&](const auto& session, const auto& edits) {
            return kinframe::cli::writeReportFile(session, edits, ro, reportQuiet);
        });
    }
#endif
#ifdef KINFRAME_WITH_SCENE
    if (video->parsed()) {
        int vw = 0;
        int vh = 0;
        if (!parseSize(vidSize, vw, vh)) {
            std::cerr << "kinframe-cli video: --size expects WxH, found " << vidSize << '\n';
            return 2;
        }
        auto one = prepareOneTrial(vidSession, vidSubject, vidMovement, vidTrial, "video");
        if (!one) {
            return 1;
        }
        const auto preset = parseCamera(vidCamera);
        double fps = 0;
        const auto st =
            kinframe::scene::writeTrialVideo(one->view, vw, vh, preset, {}, vidOut, &fps);
        if (!st) {
            std::cerr << "kinframe-cli video: " << st.error().str() << '\n';
            return 1;
        }
        if (vidTiming) {
            std::printf("rendered and encoded %zu frames at %dx%d: %.1f frames/s\n",
                        one->data->trials.front().mbFull.samples, vw, vh, fps);
        }
        return 0;
    }
    if (snap->parsed()) {
        int w = 0;
        int h = 0;
        if (!parseSize(size, w, h)) {
            std::cerr << "kinframe-cli snapshot: --size expects WxH, found " << size << '\n';
            return 2;
        }
        if (!demoScene && (snapSession.empty() || snapSubject.empty() || snapMovement.empty())) {
            std::cerr << "kinframe-cli snapshot: give --demo-scene, or SESSION with --subject, "
                         "--movement, "
                         "--trial and --frame\n";
            return 2;
        }
        const auto preset = parseCamera(camera);
        kinframe::scene::SceneContent content = kinframe::scene::makeDemoScene();
        if (!demoScene) {
            auto one =
                prepareOneTrial(snapSession, snapSubject, snapMovement, snapTrial, "snapshot");
            if (!one) {
                return 1;
            }
            const auto& t = one->data->trials.front();
            if (static_cast<size_t>(snapFrame) >= t.mbFull.samples) {
                std::cerr << "kinframe-cli snapshot: --frame " << snapFrame
                          << " is past the trial's " << t.mbFull.samples << " frames\n";
                return 1;
            }
            kinframe::scene::TrialSceneOptions so;
            so.sideBySide = snapSideBySide;
            content = kinframe::scene::makeTrialScene(
                one->view, t.mbFull.timeAt(static_cast<size_t>(snapFrame)), so);
        }
        const auto status = kinframe::scene::renderToPng(content, preset, w, h, out);
        if (!status) {
            std::cerr << "kinframe-cli snapshot: " << status.error().str() << '\n';
            return 1;
        }
        return 0;
    }
#endif
    return 0;
}

// No exception ever escapes: an unexpected one ends with a message and exit 1, never a signal.
int main(int argc, char** argv) {
    kinframe::tuneAllocator();
    try {
        return runCli(argc, argv);
    } catch (const std::bad_alloc&) {
        std::cerr << "kinframe-cli: out of memory\n";
    } catch (const std::exception& e) {
        std::cerr << "kinframe-cli: unexpected error: " << e.what() << '\n';
    } catch (...) {
        std::cerr << "kinframe-cli: unexpected error\n";
    }
    return 1;
}
