// kinframe-cli report SESSION --out FILE.pdf: the PDF report, drawn by kinframe-cli-render.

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

void addReportCommand([[maybe_unused]] CLI::App& app, [[maybe_unused]] Commands& commands,
                      [[maybe_unused]] const Context& ctx) {
#if defined(KINFRAME_WITH_PANELS) || defined(KINFRAME_RENDER_HELPER)
    struct Args {
        ReportRequest ro;
        std::string reportSession;
        bool reportQuiet = false;
    };
    auto a = std::make_shared<Args>();
    auto& ro = a->ro;
    auto& reportSession = a->reportSession;
    auto& reportQuiet = a->reportQuiet;
    auto* report = app.add_subcommand(
        "report", "Write a PDF report: session, settings, recommendation, a page per movement");
    report->add_option("SESSION", reportSession, "Session folder")->required();
    report->add_option("--out", ro.out, "Output .pdf")
        ->required()
        ->check(makeExtensionCheck({".pdf"}));
    report->add_option("--subject", ro.subject, "One subject's curves (default: the cohort)");
    report->add_option("--movement", ro.movement, "Only this movement's page");
    report->add_flag("--quiet", reportQuiet, "Print nothing but errors");
#ifdef KINFRAME_RENDER_HELPER
    commands.push_back({report, [a, ctx] {
                            static_cast<void>(
                                a); // the options write into it until the command line is parsed
                            return runRenderHelper(ctx.argv);
                        }});
#else
    commands.push_back({report, [a, ctx] {
                            return runWithPanels(
                                a->reportSession, "report", ctx.argv,
                                [a](const io::Session& session, const io::Edits& edits) {
                                    return writeReportFile(session, edits, a->ro, a->reportQuiet);
                                });
                        }});
#endif
#endif
}

} // namespace kinframe::cli
