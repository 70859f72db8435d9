#pragma once
// The main window's menu bar.

namespace kinframe::app {

class MainWindow;

/// Builds the menus of the window (its undo stack, exports, settings, view and help).
void buildMainMenus(MainWindow& w);

} // namespace kinframe::app
