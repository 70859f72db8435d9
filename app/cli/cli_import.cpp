// kinframe-cli import keraal|uiprmd DIR --out SESSION: a session from a dataset's own files.

#include "cli_common.h"

#include "kinframe/io/keraal_import.h"
#include "kinframe/io/motion.h"
#include "kinframe/io/readers.h"
#include "kinframe/io/recording.h"
#include "kinframe/io/session.h"
#include "kinframe/io/session_init.h"
#include "kinframe/io/text.h"
#include "kinframe/io/uiprmd_import.h"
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

} // namespace

void addImportCommand(CLI::App& app, Commands& commands) {
    struct Args {
        std::string keraalDir, keraalOut, uiprmdDir, uiprmdOut;
        bool keraalForce = false, uiprmdForce = false;
    };
    auto a = std::make_shared<Args>();
    auto& keraalDir = a->keraalDir;
    auto& keraalOut = a->keraalOut;
    auto& keraalForce = a->keraalForce;
    auto& uiprmdDir = a->uiprmdDir;
    auto& uiprmdOut = a->uiprmdOut;
    auto& uiprmdForce = a->uiprmdForce;
    auto* import = app.add_subcommand("import", "Make a session from a dataset's own files");
    auto* importKeraal = import->add_subcommand(
        "keraal", "Pair the KERAAL Kinect and Vicon files of a folder into a session");
    importKeraal->add_option("DIR", keraalDir, "Folder of G<g>-Kinect-… and G<g>-Vicon-… files")
        ->required();
    importKeraal->add_option("--out", keraalOut, "Session folder to write session.json into")
        ->required();
    importKeraal->add_flag("--force", keraalForce, "Replace an existing session.json");
    auto* importUiPrmd = import->add_subcommand(
        "uiprmd", "Make a session of the UI-PRMD Kinect and Vicon files of a folder");
    importUiPrmd
        ->add_option("DIR", uiprmdDir,
                     "Folder with Kinect/Positions, Kinect/Angles and Vicon/Positions")
        ->required();
    importUiPrmd->add_option("--out", uiprmdOut, "Session folder to write session.json into")
        ->required();
    importUiPrmd->add_flag("--force", uiprmdForce, "Replace an existing session.json");
    import->require_subcommand(1);
    commands.push_back({importKeraal, [a] {
                            return runImportKeraal(a->keraalDir, a->keraalOut, a->keraalForce);
                        }});
    commands.push_back({importUiPrmd, [a] {
                            return runImportUiPrmd(a->uiprmdDir, a->uiprmdOut, a->uiprmdForce);
                        }});
}

} // namespace kinframe::cli
