#pragma once
// The main window's menu bar.

class QString;
class QWidget;

namespace kinframe::app {

class MainWindow;

/// Builds the menus of the window (its undo stack, exports, settings, view and help).
void buildMainMenus(MainWindow& w);

/// Help ▸ User guide: the README, the user guide's text, in a window (non-modal).
void showUserGuide(QWidget* parent);
/// Where the user guide is read from.
QString getUserGuidePath();

} // namespace kinframe::app
