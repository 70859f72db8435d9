#include "cli_panels.h"

#include "cli_common.h"

#include "kinframe/pipeline/analysis.h"
#include "kinframe/pipeline/session_data.h"
#include "kinframe/pipeline/views.h"
#include "kinframe/widgets/Panels.h"

#include <QApplication>

#include <cstdio>
#include <map>
#include <memory>

namespace kinframe::cli {

namespace {

// The session prepared and analysed with its edits, or nothing after saying why on stderr.
std::unique_ptr<pipeline::Analysis> analyse(const io::Session& session, const io::Edits& edits,
                                            const pipeline::ProcessingOptions& po,
                                            const char* command) {
    auto prepared = pipeline::prepareSession(session, edits, po);
    if (!prepared) {
        std::fprintf(stderr, "kinframe-cli %s: %s\n", command, prepared.error().str().c_str());
        return nullptr;
    }
    auto analysis = std::make_unique<pipeline::Analysis>(
        std::make_shared<const pipeline::SessionData>(std::move(*prepared)));
    analysis->recompute(pipeline::makeAnalysisSettings(analysis->getData().model, edits));
    return analysis;
}

} // namespace

int drawPanel(const io::Session& session, const io::Edits& edits, const PanelRequest& r) {
    pipeline::ProcessingOptions po = pipeline::makeProcessingOptions(edits);
    po.keepFullRate = r.panel == "sync"; // the Sync plots show the full-rate streams
    const auto analysed = analyse(session, edits, po, "plot");
    if (!analysed) {
        return 1;
    }
    const pipeline::Analysis& analysis = *analysed;
    const pipeline::SessionData* data = &analysis.getData();
    const std::string key = r.subject + "/" + r.movement + "/" + std::to_string(r.repetition);
    size_t trial = data->trials.size();
    for (size_t i = 0; i < data->trials.size(); ++i) {
        if (data->trials[i].key == key) {
            trial = i;
        }
    }
    if (trial == data->trials.size()) {
        std::fprintf(stderr, "kinframe-cli plot: no trial %s in %s\n", key.c_str(),
                     session.folder.c_str());
        return 1;
    }
    int joint = widgets::getAnalysedJoint(*data, trial);
    if (!r.joint.empty()) {
        // --joint: one of the joints the trial's movement analyses.
        const MovementDef& mv =
            data->movements[static_cast<size_t>(data->trials[trial].movementIndex)];
        const auto j = data->model.findJoint(r.joint);
        if (!j || !mv.analyses(r.joint)) {
            std::string list;
            for (const auto& name : mv.joints) {
                list += (list.empty() ? "" : ", ") + name;
            }
            std::fprintf(stderr,
                         "kinframe-cli plot: --joint %s: movement %s analyses %s, not this "
                         "joint\n",
                         r.joint.c_str(), mv.id.c_str(), list.c_str());
            return 2;
        }
        joint = *j;
    }
    std::unique_ptr<QWidget> panel;
    if (r.panel == "angles") {
        // The window's default view: cohort scope, the analysed joint, the "selected" row.
        const widgets::AngleSource source = widgets::makeAnalysisAngleSource(analysis);
        auto p = std::make_unique<widgets::AnglePlots>();
        const pipeline::Scope scope = r.scope == "trial"     ? pipeline::Scope::Trial
                                      : r.scope == "subject" ? pipeline::Scope::Subject
                                                             : pipeline::Scope::Cohort;
        p->show(*data, analysis.getTables(), source, edits.settings.band, trial, scope, joint,
                r.rows.empty() ? std::vector<std::string>{"selected"} : r.rows);
        panel = std::move(p);
    } else if (r.panel == "sync") {
        auto p = std::make_unique<widgets::SyncPlots>();
        p->show(pipeline::makeSyncTraces(*data, trial));
        panel = std::move(p);
    } else if (r.panel == "agreement") {
        auto p = std::make_unique<widgets::AgreementPanel>();
        const int axis = r.axis == "xi" ? 0 : r.axis == "zeta" ? 1 : 2;
        p->show(*data, analysis.getTables(), data->trials[trial].movementIndex, joint, axis,
                r.rows.empty() ? std::vector<std::string>{"selected"} : r.rows,
                widgets::makeAnalysisAngleSource(analysis).selected);
        panel = std::move(p);
    } else {
        auto p = std::make_unique<widgets::StatsPanel>();
        p->show(*data, analysis.getTables(), trial, joint);
        panel = std::move(p);
    }
    panel->resize(r.width, r.height);
    panel->show();
    QApplication::processEvents();
    if (!widgets::saveWidgetPicture(panel.get(), QString::fromStdString(r.out))) {
        std::fprintf(stderr, "kinframe-cli plot: could not write %s\n", r.out.c_str());
        return 1;
    }
    return 0;
}

int writeReportFile(const io::Session& session, const io::Edits& edits,
                    const ReportRequest& request, bool quiet) {
    widgets::ReportOptions options;
    options.subject = request.subject;
    options.movement = request.movement;
    options.out = request.out;
    const auto analysed = analyse(session, edits, pipeline::makeProcessingOptions(edits), "report");
    if (!analysed) {
        return 1;
    }
    const pipeline::Analysis& analysis = *analysed;
    const pipeline::SessionData* data = &analysis.getData();
    const auto figures = widgets::writeReport(*data, analysis.getTables(),
                                              widgets::makeAnalysisAngleSource(analysis), edits,
                                              options, [quiet](int page, int total) {
                                                  if (!quiet) {
                                                      std::printf("page %d/%d\n", page + 1, total);
                                                      std::fflush(stdout);
                                                  }
                                                  return true;
                                              });
    if (!figures) {
        std::fprintf(stderr, "kinframe-cli report: %s\n", figures.error().str().c_str());
        return 1;
    }
    if (!quiet) {
        std::printf("wrote %s (%d pages)\n", options.out.c_str(),
                    figures->empty() ? 0 : figures->back().page + 1);
    }
    return 0;
}

namespace {
// The offscreen platform's two warnings that say nothing to a user of plot and report
// ("QStandardPaths: XDG_RUNTIME_DIR not set, defaulting to …" and "This plugin does not
// support propagateSizeHints()"); every other message goes where it went.
QtMessageHandler gQtHandler = nullptr;
void dropOffscreenNoise(QtMsgType type, const QMessageLogContext& context, const QString& msg) {
    if (type == QtWarningMsg &&
        (msg.startsWith(QStringLiteral("QStandardPaths: XDG_RUNTIME_DIR not set")) ||
         msg == QStringLiteral("This plugin does not support propagateSizeHints()"))) {
        return;
    }
    if (gQtHandler != nullptr) {
        gQtHandler(type, context, msg);
    } else {
        std::fprintf(stderr, "%s\n", msg.toLocal8Bit().constData());
    }
}
} // namespace

int runWithPanels(const std::string& folder, const char* command, char** argv,
                  const std::function<int(const io::Session&, const io::Edits&)>& draw) {
    auto loaded = loadSessionAndEdits(folder, command);
    if (!loaded) {
        return 1;
    }
    qputenv("QT_QPA_PLATFORM", "offscreen");
    gQtHandler = qInstallMessageHandler(dropOffscreenNoise);
    int qargc = 1;
    QApplication qapp(qargc, argv);
    return draw(loaded->first, loaded->second);
}

} // namespace kinframe::cli
