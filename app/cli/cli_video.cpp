// kinframe-cli video SESSION … --out FILE.mp4: a trial's playback rendered offscreen, by
// kinframe-cli-render.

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

void addVideoCommand([[maybe_unused]] CLI::App& app, [[maybe_unused]] Commands& commands,
                     [[maybe_unused]] const Context& ctx) {
#if defined(KINFRAME_WITH_SCENE) || defined(KINFRAME_RENDER_HELPER)
    struct Args {
        std::string vidSession, vidSubject, vidMovement, vidOut, vidSize = "1280x720",
                                                                 vidCamera = "oblique";
        int vidTrial = 1;
        bool vidTiming = false;
    };
    auto a = std::make_shared<Args>();
    auto& [vidSession, vidSubject, vidMovement, vidOut, vidSize, vidCamera, vidTrial, vidTiming] =
        *a;
    auto* video = app.add_subcommand("video", "Render a trial's playback offscreen into an MP4");
    video->add_option("SESSION", vidSession, "Session folder")->required();
    video->add_option("--subject", vidSubject, "Subject id")->required();
    video->add_option("--movement", vidMovement, "Movement id")->required();
    video->add_option("--trial", vidTrial, "Repetition number")->check(CLI::PositiveNumber);
    video->add_option("--out", vidOut, "Output .mp4")
        ->required()
        ->check(makeExtensionCheck({".mp4"}));
    video->add_option("--size", vidSize, "Frame size WxH")->capture_default_str();
    video->add_option("--camera", vidCamera, "front, side, top, oblique")
        ->check(CLI::IsMember({"front", "side", "top", "oblique"}));
    video->add_flag("--timing", vidTiming, "Print the rendering rate");
#ifdef KINFRAME_RENDER_HELPER
    commands.push_back({video, [a, ctx] {
                            static_cast<void>(
                                a); // the options write into it until the command line is parsed
                            return runRenderHelper(ctx.argv);
                        }});
#else
    commands.push_back(
        {video, [a] {
             auto& [vidSession, vidSubject, vidMovement, vidOut, vidSize, vidCamera, vidTrial,
                    vidTiming] = *a;
             int vw = 0;
             int vh = 0;
             if (!parseSize(vidSize, vw, vh)) {
                 std::cerr << "kinframe-cli video: --size expects WxH, found " << vidSize << '\n';
                 return 2;
             }
             auto one = prepareOneTrial(vidSession, vidSubject, vidMovement, vidTrial, "video");
             if (!one) {
                 return 1;
             }
             const auto preset = parseCamera(vidCamera);
             double fps = 0;
             const auto st =
                 kinframe::scene::writeTrialVideo(one->view, vw, vh, preset, {}, vidOut, &fps);
             if (!st) {
                 std::cerr << "kinframe-cli video: " << st.error().str() << '\n';
                 return 1;
             }
             if (vidTiming) {
                 std::printf("rendered and encoded %zu frames at %dx%d: %.1f frames/s\n",
                             one->data->trials.front().mbFull.samples, vw, vh, fps);
             }
             return 0;
         }});
#endif
#endif
}

} // namespace kinframe::cli
