#pragma once
// What kinframe-cli video and snapshot share (kinframe-cli-render only): the camera presets by
// name and one trial prepared for display.

#include "kinframe/pipeline/session_data.h"
#include "kinframe/scene/scene.h"
#include "kinframe/scene/trial_scene.h"

#include <memory>
#include <optional>
#include <string>

namespace kinframe::cli {

/// --camera front|side|top|oblique (already checked by CLI11).
scene::CameraPreset parseCamera(const std::string& name);

/// One trial of a session (with its subject's static trial), prepared for display.
struct OneTrial {
    std::shared_ptr<pipeline::SessionData> data;
    scene::TrialView view;
};

/// The trial SUBJECT/MOVEMENT/REPETITION prepared, or nullopt after saying why on stderr.
std::optional<OneTrial> prepareOneTrial(const std::string& folder, const std::string& subject,
                                        const std::string& movement, int repetition,
                                        const char* command);

} // namespace kinframe::cli
