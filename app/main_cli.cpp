// kinframe-cli: batch processing and offscreen pictures, without a window.

#include "kinframe/io/recording.h"
#include "kinframe/sim/simulator.h"
#include "kinframe/version.h"

#include <nlohmann/json.hpp>

#ifdef KINFRAME_WITH_SCENE
#include "kinframe/scene/scene.h"
#endif

#include <CLI/CLI.hpp>

#include <cstdio>
#include <iostream>
#include <string>

namespace {

// "1280x720" → width, height; false when malformed.
bool parseSize(const std::string& s, int& w, int& h) {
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

}  // namespace

// `info FILE [--json]`: what a recording holds.
int runInfo(const std::string& file, bool asJson) {
    auto rec = kinframe::io::readRecording(file);
    if (!rec) {
        std::cerr << "kinframe-cli info: " << rec.error().str() << '\n';
        return 1;
    }
    const auto& r = *rec;
    const double duration = r.times.empty() ? 0.0 : r.times.back() - r.times.front();
    if (asJson) {
        nlohmann::json j;
        j["file"] = file;
        j["format"] = r.format;
        j["rate_hz"] = r.rateHz;
        j["frames"] = r.frameCount();
        j["first_frame"] = r.firstFrame;
        j["duration_s"] = duration;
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
        j["warnings"] = r.warnings;
        if (!r.sensor.empty()) {
            j["sensor"] = r.sensor;
        }
        std::cout << j.dump(2) << '\n';
        return 0;
    }
    std::cout << file << '\n'
              << "  format    " << r.format << '\n'
              << "  rate      " << r.rateHz << " Hz\n"
              << "  frames    " << r.frameCount() << " (first " << r.firstFrame << ", " << duration << " s)\n"
              << "  labels    " << r.labelCount() << '\n';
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
    for (const auto& w : r.warnings) {
        std::cout << "  warning   " << w << '\n';
    }
    return 0;
}

int main(int argc, char** argv) {
    CLI::App app{"kinframe-cli: Kinect segment frames against a marker-based reference, "
                 "batch processing and offscreen pictures."};
    app.set_version_flag("--version", std::string("kinframe-cli ") + kinframe::kVersion);
    app.require_subcommand(1);

    auto* info = app.add_subcommand("info", "Print what a recording holds: format, rate, frames, labels, "
                                            "missing samples, events, warnings");
    std::string infoFile;
    bool infoJson = false;
    info->add_option("FILE", infoFile, "A QTM TSV, C3D, TRC or Kinect recording")->required();
    info->add_flag("--json", infoJson, "Print JSON");

    auto* sim = app.add_subcommand("simulate", "Write a synthetic session with ground truth");
    kinframe::sim::SimulationOptions simOptions;
    std::string simPreset;
    sim->add_option("--out", simOptions.outDir, "Output session folder")->required();
    sim->add_option("--preset", simPreset, "demo (2 subjects x 10 movements x 5) or mini");
    sim->add_option("--subjects", simOptions.subjects, "Number of subjects")->check(CLI::Range(1, 200));
    sim->add_option("--seed", simOptions.seed, "Random seed (same seed, same bytes)");
    sim->add_option("--repetitions", simOptions.repetitions, "Repetitions per movement")->check(CLI::Range(1, 20));
    sim->add_option("--movements", simOptions.movements, "Movement ids (default: all ten)");
    sim->add_flag("--ideal", simOptions.ideal, "No noise, artefacts, misplacement, gaps or Kinect errors");
    bool simQuiet = false;
    sim->add_flag("--quiet", simQuiet, "Print nothing but errors");

#ifdef KINFRAME_WITH_SCENE
    auto* snap = app.add_subcommand("snapshot", "Render a picture of the 3D view offscreen (PNG)");
    bool demoScene = false;
    std::string out;
    std::string size = "800x600";
    std::string camera = "oblique";
    snap->add_flag("--demo-scene", demoScene, "Render the fixed demo scene (grid, axes, figure)");
    snap->add_option("--out", out, "Output PNG file")->required();
    snap->add_option("--size", size, "Image size WxH")->capture_default_str();
    snap->add_option("--camera", camera, "Camera preset: front, side, top, oblique")
        ->capture_default_str()
        ->check(CLI::IsMember({"front", "side", "top", "oblique"}));
#endif

    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        const int code = app.exit(e);
        return code == 0 ? 0 : 2;
    }

    if (info->parsed()) {
        return runInfo(infoFile, infoJson);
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
            simOptions.progress = [](const std::string& dir) { std::cout << "wrote " << dir << '\n'; };
        }
        const auto st = kinframe::sim::simulateSession(simOptions);
        if (!st) {
            std::cerr << "kinframe-cli simulate: " << st.error().str() << '\n';
            return 1;
        }
        return 0;
    }
#ifdef KINFRAME_WITH_SCENE
    if (snap->parsed()) {
        int w = 0;
        int h = 0;
        if (!parseSize(size, w, h)) {
            std::cerr << "kinframe-cli snapshot: --size expects WxH, found " << size << '\n';
            return 2;
        }
        if (!demoScene) {
            std::cerr << "kinframe-cli snapshot: give --demo-scene (session snapshots need a "
                         "session reader, not built yet)\n";
            return 2;
        }
        using kinframe::scene::CameraPreset;
        const CameraPreset preset = camera == "front" ? CameraPreset::Front
                                    : camera == "side" ? CameraPreset::Side
                                    : camera == "top"  ? CameraPreset::Top
                                                       : CameraPreset::Oblique;
        const auto status =
            kinframe::scene::renderToPng(kinframe::scene::makeDemoScene(), preset, w, h, out);
        if (!status) {
            std::cerr << "kinframe-cli snapshot: " << status.error().str() << '\n';
            return 1;
        }
        return 0;
    }
#endif
    return 0;
}
