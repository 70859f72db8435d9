#pragma once
// The KinFrame main window: wires the panels of DESIGN.md ("The GUI") together.

#include <QMainWindow>
#include <QString>

class QSlider;
class QLabel;
class QTabWidget;
class QTreeWidget;
class QTableWidget;
class QToolButton;

namespace kinframe::widgets {
class VtkView;
}

namespace kinframe::app {

class MainWindow : public QMainWindow {
    Q_OBJECT
  public:
    explicit MainWindow(QWidget* parent = nullptr);

    /// Opens the session folder (or its session.json); reports problems in the status bar.
    void openSession(const QString& path);

  private:
    void buildMenus();
    QWidget* buildCentre();
    void buildDocks();

    widgets::VtkView* m_view = nullptr;
    QTreeWidget* m_sessionTree = nullptr;
    QTableWidget* m_methods = nullptr;
    QTabWidget* m_tabs = nullptr;
    QSlider* m_slider = nullptr;
    QLabel* m_timeLabel = nullptr;
    QToolButton* m_play = nullptr;
    QString m_sessionPath;
};

}  // namespace kinframe::app
