// kinframe-cli plot SESSION …: one of the window's analysis panels of a trial, drawn offscreen
// (PNG or SVG) by kinframe-cli-render.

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

#include "cli_requests.h"
#ifdef KINFRAME_WITH_PANELS
#include "cli_panels.h"
#endif

namespace kinframe::cli {

void addPlotCommand([[maybe_unused]] CLI::App& app, [[maybe_unused]] Commands& commands,
                    [[maybe_unused]] const Context& ctx) {
#if defined(KINFRAME_WITH_PANELS) || defined(KINFRAME_RENDER_HELPER)
    struct Args {
        PanelRequest pr;
        std::string plotSession;
        std::string plotSize = "1200x400";
    };
    auto a = std::make_shared<Args>();
    auto& pr = a->pr;
    auto& plotSession = a->plotSession;
    auto& plotSize = a->plotSize;
    auto* plot = app.add_subcommand("plot", "Draw a GUI panel of one trial offscreen (PNG or SVG)");
    plot->add_option("SESSION", plotSession, "Session folder")->required();
    plot->add_option("--subject", pr.subject, "Subject id, e.g. S01")->required();
    plot->add_option("--movement", pr.movement, "Movement id")->required();
    plot->add_option("--trial", pr.repetition, "Repetition number")->check(CLI::PositiveNumber);
    plot->add_option("--panel", pr.panel, "angles, sync, statistics or agreement")
        ->check(CLI::IsMember({"angles", "sync", "statistics", "agreement"}))
        ->capture_default_str();
    plot->add_option("--axis", pr.axis, "Agreement panel: xi, zeta or eta")
        ->check(CLI::IsMember({"xi", "zeta", "eta"}))
        ->capture_default_str();
    plot->add_option("--rows", pr.rows,
                     "Angles and agreement panels: the method rows shown (default: selected)");
    plot->add_option("--scope", pr.scope,
                     "Angles panel: cohort (default), subject (its repetitions) or trial")
        ->check(CLI::IsMember({"cohort", "subject", "trial"}));
    plot->add_option("--joint", pr.joint,
                     "Angles, statistics and agreement panels: one of the joints the movement "
                     "analyses (default: its first)");
    plot->add_option("--size", plotSize, "Picture size WxH")->capture_default_str();
    plot->add_option("--out", pr.out, "Output .png, .svg or .jpg (.jpeg)")
        ->required()
        ->check(makeExtensionCheck({".png", ".svg", ".jpg", ".jpeg"}));
#ifdef KINFRAME_RENDER_HELPER
    commands.push_back({plot, [a, ctx] {
                            static_cast<void>(
                                a); // the options write into it until the command line is parsed
                            return runRenderHelper(ctx.argv);
                        }});
#else
    commands.push_back(
        {plot, [a, ctx] {
             auto& pr = a->pr;
             auto& plotSize = a->plotSize;
             int pw = 0;
             int ph = 0;
             if (!parseSize(plotSize, pw, ph) || pw < 100 || ph < 100) {
                 std::cerr << "kinframe-cli plot: --size expects WxH of at least 100x100, found "
                           << plotSize << '\n';
                 return 2;
             }
             pr.width = pw;
             pr.height = ph;
             if (!pr.joint.empty() && pr.panel == "sync") {
                 std::cerr << "kinframe-cli plot: --joint applies to the angles, statistics and "
                              "agreement panels; the sync panel shows the representative points\n";
                 return 2;
             }
             return runWithPanels(a->plotSession, "plot", ctx.argv,
                                  [&pr](const io::Session& session, const io::Edits& edits) {
                                      return drawPanel(session, edits, pr);
                                  });
         }});
#endif
#endif
}

} // namespace kinframe::cli
