// kinframe-cli merge PART... --out DIR: the exports of a whole session from the part folders of a
// sharded `process`.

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

#include "kinframe/pipeline/cohort_stream.h"
#include "kinframe/pipeline/trial_cache.h"

#include <chrono>

namespace kinframe::cli {

namespace {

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
        auto text = util::readWholeFile(file);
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

} // namespace

void addMergeCommand(CLI::App& app, Commands& commands) {
    struct Args {
        std::vector<std::string> mergeParts;
        ProcessArgs mergeArgs;
    };
    auto a = std::make_shared<Args>();
    auto& [mergeParts, mergeArgs] = *a;
    auto* merge = app.add_subcommand(
        "merge", "Combine the part folders of a sharded `process` into the session's exports");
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
    commands.push_back({merge, [a] {
                            auto& [mergeParts, mergeArgs] = *a;
                            return runMerge(mergeParts, mergeArgs);
                        }});
}

} // namespace kinframe::cli
