#pragma once
// kinframe-cli process: its arguments and the steps `merge` shares (cli_process.cpp).

#include "cli_common.h"

#include "kinframe/io/session.h"
#include "kinframe/pipeline/session_data.h"

#include <nlohmann/json.hpp>

#include <chrono>
#include <string>
#include <variant>
#include <vector>

namespace kinframe::cli {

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

/// Returns the setup, or the exit code (1 bad input, 2 usage) after printing why.
std::variant<ProcessSetup, int> setupProcess(const ProcessArgs& a, const char* command);
/// The prepared data's cache warnings and failures, on stderr; for merge, what the parts left.
void reportPrepared(const pipeline::SessionData& data, const char* command);
/// The session prepared, analysed and exported (movement by movement, or the whole cohort).
int prepareAnalyseExport(const ProcessArgs& a, const ProcessSetup& ps,
                         std::chrono::steady_clock::time_point t0, const char* command);

} // namespace kinframe::cli
