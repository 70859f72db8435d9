// kinframe-cli snapshot …: a picture of the 3D view (a trial's frame or the demo scene) rendered
// offscreen, by kinframe-cli-render.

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
#ifdef KINFRAME_WITH_SCENE
#include "cli_scene.h"
#endif

namespace kinframe::cli {

void addSnapshotCommand([[maybe_unused]] CLI::App& app, [[maybe_unused]] Commands& commands,
                        [[maybe_unused]] const Context& ctx) {
#if defined(KINFRAME_WITH_SCENE) || defined(KINFRAME_RENDER_HELPER)
    struct Args {
        bool demoScene = false;
        std::string out;
        std::string size = "800x600";
        std::string camera = "oblique";
        std::string snapSession, snapSubject, snapMovement;
        int snapTrial = 1;
        int snapFrame = 0;
        bool snapSideBySide = false;
    };
    auto a = std::make_shared<Args>();
    auto& [demoScene, out, size, camera, snapSession, snapSubject, snapMovement, snapTrial,
           snapFrame, snapSideBySide] = *a;
    auto* snap = app.add_subcommand("snapshot", "Render a picture of the 3D view offscreen (PNG)");
    snap->add_flag("--demo-scene", demoScene, "Render the fixed demo scene (grid, axes, figure)");
    snap->add_option("SESSION", snapSession,
                     "Session folder (the 3D view of one trial at one frame)");
    snap->add_option("--subject", snapSubject, "Subject id, e.g. S01");
    snap->add_option("--movement", snapMovement, "Movement id, e.g. elbow_flexion");
    snap->add_option("--trial", snapTrial, "Repetition number")->check(CLI::PositiveNumber);
    snap->add_option("--frame", snapFrame, "Marker-based frame (0-based, 100 Hz)")
        ->check(CLI::NonNegativeNumber);
    snap->add_flag("--side-by-side", snapSideBySide,
                   "Draw the Kinect skeleton beside the marker-based one");
    snap->add_option("--out", out, "Output PNG file")
        ->required()
        ->check(makeExtensionCheck({".png"}));
    snap->add_option("--size", size, "Image size WxH")->capture_default_str();
    snap->add_option("--camera", camera, "Camera preset: front, side, top, oblique")
        ->capture_default_str()
        ->check(CLI::IsMember({"front", "side", "top", "oblique"}));
#ifdef KINFRAME_RENDER_HELPER
    commands.push_back({snap, [a, ctx] {
                            static_cast<void>(
                                a); // the options write into it until the command line is parsed
                            return runRenderHelper(ctx.argv);
                        }});
#else
    commands.push_back(
        {snap, [a] {
             auto& [demoScene, out, size, camera, snapSession, snapSubject, snapMovement, snapTrial,
                    snapFrame, snapSideBySide] = *a;
             int w = 0;
             int h = 0;
             if (!parseSize(size, w, h)) {
                 std::cerr << "kinframe-cli snapshot: --size expects WxH, found " << size << '\n';
                 return 2;
             }
             if (!demoScene &&
                 (snapSession.empty() || snapSubject.empty() || snapMovement.empty())) {
                 std::cerr
                     << "kinframe-cli snapshot: give --demo-scene, or SESSION with --subject, "
                        "--movement, "
                        "--trial and --frame\n";
                 return 2;
             }
             const auto preset = parseCamera(camera);
             kinframe::scene::SceneContent content = kinframe::scene::makeDemoScene();
             if (!demoScene) {
                 auto one =
                     prepareOneTrial(snapSession, snapSubject, snapMovement, snapTrial, "snapshot");
                 if (!one) {
                     return 1;
                 }
                 const auto& t = one->data->trials.front();
                 if (static_cast<size_t>(snapFrame) >= t.mbFull.samples) {
                     std::cerr << "kinframe-cli snapshot: --frame " << snapFrame
                               << " is past the trial's " << t.mbFull.samples << " frames\n";
                     return 1;
                 }
                 kinframe::scene::TrialSceneOptions so;
                 so.sideBySide = snapSideBySide;
                 content = kinframe::scene::makeTrialScene(
                     one->view, t.mbFull.timeAt(static_cast<size_t>(snapFrame)), so);
             }
             const auto status = kinframe::scene::renderToPng(content, preset, w, h, out);
             if (!status) {
                 std::cerr << "kinframe-cli snapshot: " << status.error().str() << '\n';
                 return 1;
             }
             return 0;
         }});
#endif
#endif
}

} // namespace kinframe::cli
