// kinframe-cli export SESSION --trial KEY --to mot|sto|c3d --out FILE: one trial's angle curves
// as OpenSim storage, or its markers and Kinect joints as C3D.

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
    if (auto st = util::writeFileAtomically(out, pipeline::formatTrialStorage(analysis, trial));
        !st) {
        std::cerr << "kinframe-cli export: " << st.error().str() << '\n';
        return 1;
    }
    std::cout << "wrote " << out << ": the angles of " << key << " (" << to << ")\n";
    return 0;
}

} // namespace

void addExportCommand(CLI::App& app, Commands& commands) {
    struct Args {
        std::string exportSession;
        std::string exportTrial;
        std::string exportTo;
        std::string exportOut;
    };
    auto a = std::make_shared<Args>();
    auto& [exportSession, exportTrial, exportTo, exportOut] = *a;
    auto* exportCmd = app.add_subcommand(
        "export", "Write one trial's angle curves as an OpenSim .mot/.sto (MB and every method)");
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
    commands.push_back({exportCmd, [a] {
                            auto& [exportSession, exportTrial, exportTo, exportOut] = *a;
                            return runExport(exportSession, exportTrial, exportTo, exportOut);
                        }});
}

} // namespace kinframe::cli
