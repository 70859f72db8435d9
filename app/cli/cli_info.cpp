// kinframe-cli info FILE [--json]: what a recording holds (format, rate, frames, labels, missing
// samples, events, warnings); of an OpenSim storage, its coordinates, rows and times.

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
        j["notes"] = r.trackerNotes;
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
    for (const auto& n : r.trackerNotes) {
        std::cout << "  note      " << n << '\n';
    }
    return 0;
}

} // namespace

void addInfoCommand(CLI::App& app, Commands& commands) {
    struct Args {
        std::string infoFile;
        bool infoJson = false;
    };
    auto a = std::make_shared<Args>();
    auto& [infoFile, infoJson] = *a;
    auto* info =
        app.add_subcommand("info", "Print what a recording holds: format, rate, frames, labels, "
                                   "missing samples, events, warnings");
    info->add_option("FILE", infoFile, "A QTM TSV (3D or 6D), C3D, TRC, Kinect or Vicon recording")
        ->required();
    info->add_flag("--json", infoJson, "Print JSON");

    commands.push_back({info, [a] {
                            auto& [infoFile, infoJson] = *a;
                            return runInfo(infoFile, infoJson);
                        }});
}

} // namespace kinframe::cli
