#pragma once
// The synthetic session generator (SIMULATOR.md): QTM TSV marker data, two Kinect streams,
// ground truth per trial and per subject, and the session manifest.

#include "kinframe/util/result.h"

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace kinframe::sim {

struct SimulationOptions {
    std::string outDir;
    int subjects = 1;
    uint64_t seed = 1;
    int repetitions = 5;
    std::vector<std::string> movements; // empty: all ten of METHODS.md §9
    bool ideal = false;                 // no noise, artefacts, misplacement, gaps or Kinect errors
    std::string name = "simulated";
    std::string model = "thesis";
    /// The markerless side's tracker (resources/skeletons): "kinect_v2" (the Kinect CSV), or
    /// azure_kinect (Azure Kinect CSV pair), body25b, halpe26, coco17, opencap (TRC) or
    /// blazepose33 (MediaPipe CSV), written in its own joints with its weaknesses.
    std::string tracker = "kinect_v2";
    std::function<void(const std::string&)> progress; // one line per trial written
};

/// The options of a named preset: "demo" (2 subjects × 10 movements × 5 + static) or "mini"
/// (1 subject × shoulder_flexion, elbow_flexion, knee_flexion × 2 + static).
Result<SimulationOptions> makePreset(const std::string& preset);

/// Writes a session into options.outDir (created if needed). Deterministic for a seed.
Status simulateSession(const SimulationOptions& options);

} // namespace kinframe::sim
