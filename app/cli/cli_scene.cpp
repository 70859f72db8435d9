#include "cli_scene.h"

#include "cli_common.h"

#include "kinframe/pipeline/analysis.h"

#include <iostream>

namespace kinframe::cli {

kinframe::scene::CameraPreset parseCamera(const std::string& name) {
    using kinframe::scene::CameraPreset;
    return name == "front"  ? CameraPreset::Front
           : name == "side" ? CameraPreset::Side
           : name == "top"  ? CameraPreset::Top
                            : CameraPreset::Oblique;
}

std::optional<OneTrial> prepareOneTrial(const std::string& folder, const std::string& subject,
                                        const std::string& movement, int repetition,
                                        const char* command) {
    using namespace kinframe;
    auto session = loadSessionAndEdits(folder, command);
    if (!session) {
        return std::nullopt;
    }
    const io::Edits* edits = &session->second;
    const std::string key = subject + "/" + movement + "/" + std::to_string(repetition);
    const io::Session one =
        session->first.selectTrials([&key](const std::string& k) { return k == key; });
    if (one.subjects.empty()) {
        std::cerr << "kinframe-cli " << command << ": no trial " << key << " in " << folder << '\n';
        return std::nullopt;
    }
    pipeline::ProcessingOptions po = pipeline::makeProcessingOptions(*edits);
    po.keepFullRate = true;
    auto data = pipeline::prepareSession(one, *edits, po);
    if (!data) {
        std::cerr << "kinframe-cli " << command << ": " << data.error().str() << '\n';
        return std::nullopt;
    }
    OneTrial out;
    out.data = std::make_shared<pipeline::SessionData>(std::move(*data));
    const auto settings = pipeline::makeAnalysisSettings(out.data->model, *edits);
    out.view = scene::makeTrialView(*out.data, 0, settings.selected);
    return out;
}
} // namespace kinframe::cli
