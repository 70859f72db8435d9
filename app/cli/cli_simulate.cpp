// kinframe-cli simulate --out DIR: a synthetic session with ground truth (SIMULATOR.md).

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

#include "kinframe/sim/simulator.h"

namespace kinframe::cli {

void addSimulateCommand(CLI::App& app, Commands& commands) {
    struct Args {
        sim::SimulationOptions simOptions;
        std::string simPreset;
        bool simQuiet = false;
    };
    auto a = std::make_shared<Args>();
    auto& [simOptions, simPreset, simQuiet] = *a;
    auto* sim = app.add_subcommand("simulate", "Write a synthetic session with ground truth");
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
    sim->add_flag("--quiet", simQuiet, "Print nothing but errors");
    commands.push_back({sim, [a, sim] {
                            auto& [simOptions, simPreset, simQuiet] = *a;
                            if (!simPreset.empty()) {
                                auto preset = kinframe::sim::makePreset(simPreset);
                                if (!preset) {
                                    std::cerr << "kinframe-cli simulate: " << preset.error().str()
                                              << '\n';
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
                        }});
}

} // namespace kinframe::cli
