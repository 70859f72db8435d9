#pragma once
// Offscreen pictures of the GUI's panels (`kinframe-cli plot`) and the GUI's own timings
// (`kinframe --benchmark`), drawn by the very widgets the window shows.

#include <QString>
#include <string>

namespace kinframe::app {

struct PanelRequest {
    std::string session;
    std::string subject;
    std::string movement;
    int repetition = 1;
    std::string panel = "angles"; // angles, sync, statistics
    int width = 1200;
    int height = 400;
    std::string out; // .png or .svg
};

/// Loads the session, draws one panel for the trial and writes the picture. Needs a
/// QApplication. Returns 0, or 1 with a message on stderr.
int renderPanel(const PanelRequest& r);

/// Opens a session in a main window and prints: open → first rendered frame, method change →
/// updated plots, and offscreen playback frames per second at 1280×720. Needs a QApplication.
int runGuiBenchmark(const QString& session);

} // namespace kinframe::app
