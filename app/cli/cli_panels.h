#pragma once
// `kinframe-cli plot`: one of the analysis panels of a trial drawn offscreen by the widgets the
// main window shows (kinframe/widgets/Panels.h), without the window or its controller.

#include "cli_requests.h"

#include "kinframe/io/session.h"
#include "kinframe/widgets/Report.h"

#include <functional>
#include <string>
#include <vector>

namespace kinframe::cli {

/// Processes the session, draws the panel of the trial and writes the picture. Needs a
/// QApplication. Returns 0, or 1 with a message on stderr.
int drawPanel(const io::Session& session, const io::Edits& edits, const PanelRequest& r);

/// `kinframe-cli report`: processes the session and writes the PDF report, one progress line
/// per page unless quiet. Needs a QApplication. Returns 0, or 1 with a message on stderr.
int writeReportFile(const io::Session& session, const io::Edits& edits,
                    const ReportRequest& request, bool quiet);

/// plot and report: the session and its edits loaded, then draw under an offscreen
/// QApplication (without the two lines of Qt's that every offscreen drawing printed).
int runWithPanels(const std::string& folder, const char* command, char** argv,
                  const std::function<int(const io::Session&, const io::Edits&)>& draw);

} // namespace kinframe::cli
