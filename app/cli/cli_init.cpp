// kinframe-cli init FOLDER: a session from a folder of recordings (every file found, placed and
// paired).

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

namespace kinframe::cli {

namespace {

struct InitArgs {
    std::string folder, pattern, model = "thesis", out;
    bool strict = false, dryRun = false, force = false, modelGiven = false;
};

int runInit(const InitArgs& a) {
    namespace fs = std::filesystem;
    const std::string cmd = "kinframe-cli init: ";
    const auto& presets = kinframe::io::getModelPresets();
    if (std::find(presets.begin(), presets.end(), a.model) == presets.end()) {
        std::cerr << cmd << "--model must be thesis, isb or plugin_gait, not " << a.model << '\n';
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
    o.proposeModel = !a.modelGiven;
    auto r = kinframe::io::scanRecordingsFolder(a.folder, o);
    if (!r) {
        std::cerr << cmd << r.error().str() << '\n';
        return 1;
    }
    if (auto model = loadBodyModel(getDefaultModelsDir(), r->model);
        model && !r->staticLabels.empty() &&
        r->unavailableSegments.size() >= model->segments.size()) {
        std::cout << kinframe::io::formatInitReport(*r);
        std::cerr << cmd << "no segment of model " << r->model
                  << " can be computed from these markers (every one lacks some: see the "
                     "marker map above); nothing written. --model chooses another preset, a "
                     "marker map in session.json maps other labels\n";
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

} // namespace

void addInitCommand(CLI::App& app, Commands& commands) {
    struct Args {
        InitArgs ia;
        CLI::Option* modelOption = nullptr;
    };
    auto a = std::make_shared<Args>();
    auto& ia = a->ia;
    auto* init = app.add_subcommand(
        "init", "Make a session from a folder of recordings: find, place and pair every file");
    init->add_option("FOLDER", ia.folder,
                     "Folder of MB and Kinect recordings (searched recursively)")
        ->required();
    init->add_option("--pattern", ia.pattern,
                     "Path layout, e.g. {subject}/{movement}/{repetition}/{device} (placeholders "
                     "{subject} {movement} {repetition} {device}; * any text); default: the "
                     "common layouts");
    a->modelOption = init->add_option(
        "--model", ia.model,
        "Segment preset: thesis, isb or plugin_gait (default: the one the labels fit best)");
    init->add_option("--out", ia.out, "Session folder or its session.json (default: FOLDER)");
    init->add_flag("--strict", ia.strict, "Any file not placed is an error");
    init->add_flag("--dry-run", ia.dryRun, "Print what would be written; write nothing");
    init->add_flag("--force", ia.force, "Replace an existing session.json");
    commands.push_back({init, [a] {
                            auto& ia = a->ia;
                            ia.modelGiven = a->modelOption->count() > 0;
                            return runInit(ia);
                        }});
}

} // namespace kinframe::cli
