#pragma once
// The GUI's own timings (`kinframe --benchmark`), measured on the main window.

#include <QString>
#include <string>

namespace kinframe::app {

/// Opens a session in a main window and prints: open → first rendered frame, method change →
/// updated plots, and offscreen playback frames per second at 1280×720. Needs a QApplication.
int runGuiBenchmark(const QString& session);

} // namespace kinframe::app
