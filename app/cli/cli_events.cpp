// kinframe-cli events auto SESSION: proposes events for every trial that has none.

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
    // proposed events is reported and its events are not written. The preparation is kept in
    // the prepared-trial cache, under the signature `process` will look for, so that the run
    // after this one reads it instead of preparing every trial again.
    if (!proposedKeys.empty()) {
        pipeline::ProcessingOptions options = pipeline::makeProcessingOptions(*edits);
        options.useCache = true;
        auto checked = pipeline::prepareSession(*session, *edits, options, true);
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

} // namespace

void addEventsCommand(CLI::App& app, Commands& commands) {
    struct Args {
        std::string eventsSession;
    };
    auto a = std::make_shared<Args>();
    auto& eventsSession = a->eventsSession;
    auto* events = app.add_subcommand("events", "Synchronisation events");
    auto* eventsAuto = events->add_subcommand(
        "auto", "Propose events for every trial that has none (kinframe.json)");
    eventsAuto->add_option("SESSION", eventsSession, "Session folder")->required();
    events->require_subcommand(1);
    commands.push_back({eventsAuto, [a] {
                            auto& eventsSession = a->eventsSession;
                            return runEventsAuto(eventsSession);
                        }});
}

} // namespace kinframe::cli
