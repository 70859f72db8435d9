#pragma once
// The KinFrame main window: wires the session controller, the 3D view, the timeline, the
// methods panel and the tabs (DESIGN.md, "The GUI").

#include "SessionController.h"
#include "kinframe/scene/trial_scene.h"

#include <QMainWindow>
#include <QString>
#include <QTimer>

class QComboBox;
class QLabel;
class QMessageBox;
class QProgressBar;
class QPushButton;
class QSlider;
class QTableWidget;
class QTabWidget;
class QToolButton;
class QTreeWidget;
class QMenu;

namespace kinframe::widgets {
class VtkView;
class Timeline;
} // namespace kinframe::widgets

namespace kinframe::app {

class PlaybackBar;
class SyncTab;
class AnglesTab;
class StatsTab;
class AgreementTab;
class QualityTab;

class MainWindow : public QMainWindow {
    Q_OBJECT
  public:
    explicit MainWindow(QWidget* parent = nullptr);
    ~MainWindow() override;

    /// Opens a session folder (loading runs in the background).
    void openSession(const QString& path);
    /// File ▸ New session from folder…: the wizard, then the session it wrote is opened.
    /// Returns whether a session was created.
    bool runNewSessionWizard(const QString& folder = {});
    [[nodiscard]] SessionController* getController() { return m_controller; }
    /// Selects a trial by index (the tree follows).
    void selectTrial(int index);
    [[nodiscard]] int getSelectedTrial() const { return m_trial; }
    /// The 3D view's trial data (data is null when no trial is shown).
    [[nodiscard]] const scene::TrialView& getTrialView() const { return m_view3d; }
    /// Selects a bottom tab by title (Sync, Angles, Statistics, Quality).
    void showTab(const QString& title);
    /// Panels, for tests that drive the window as a user does.
    [[nodiscard]] SyncTab* getSyncTab() const { return m_sync; }
    [[nodiscard]] AnglesTab* getAnglesTab() const { return m_angles; }
    [[nodiscard]] AgreementTab* getAgreementTab() const { return m_agreement; }
    [[nodiscard]] QTableWidget* getMethodsTable() const { return m_methods; }
    /// The last failure to open or prepare a session, whole (a non-modal message; nullptr
    /// before any).
    [[nodiscard]] QMessageBox* getFailureMessage() const { return m_failure; }
    [[nodiscard]] PlaybackBar* getPlayback() const { return m_playback; }
    /// Settings ▸ Learned model…: the LM row from the model file at path (empty: none), an
    /// undoable edit of kinframe.json's learned_model. A file that is no model is refused:
    /// why goes into *error when given, else into a message box; returns whether it was taken.
    bool setLearnedModel(const QString& path, QString* error = nullptr);
    /// Edit ▸ Exclude / include this trial (and the tree's context menu): an undoable edit of
    /// kinframe.json's excluded.trials.
    void toggleTrialExcluded(int trial);
    /// The session tree's context menu for a trial (built when asked; for tests).
    [[nodiscard]] class QMenu* makeTrialMenu(int trial);
    /// Help ▸ Keyboard shortcuts: the text it shows.
    [[nodiscard]] static QString getShortcutsText();
    [[nodiscard]] QTreeWidget* getTree() const { return m_tree; }

  protected:
    void closeEvent(class QCloseEvent* e) override;
    void keyPressEvent(class QKeyEvent* e) override;

  private:
    friend void buildMainMenus(MainWindow& w); // Menus.cpp
    QWidget* buildCentre();
    void buildDocks();
    void onLoaded();
    void onAnalysisUpdated();
    void fillTree();
    void fitTreeDock();
    void fillMethods();
    void syncMethods();
    void onMethodEdited(int row);
    void recommend();
    void updateScene();
    void clearTrialView();
    void addRecent(const QString& path);

    SessionController* m_controller = nullptr;
    widgets::VtkView* m_view = nullptr;
    QTreeWidget* m_tree = nullptr;
    QTableWidget* m_methods = nullptr;
    QTabWidget* m_tabs = nullptr;
    SyncTab* m_sync = nullptr;
    AnglesTab* m_angles = nullptr;
    StatsTab* m_stats = nullptr;
    AgreementTab* m_agreement = nullptr;
    QualityTab* m_quality = nullptr;
    PlaybackBar* m_playback = nullptr;
    QProgressBar* m_progress = nullptr;
    /// The session's settings, always shown (status bar, right): the Euler sequence, filter,
    /// wavelet and levels, cluster fit and band the curves and tables are computed with.
    QLabel* m_settingsLabel = nullptr;
    QPushButton* m_cancel = nullptr;
    QMessageBox* m_failure = nullptr;
    QMenu* m_recentMenu = nullptr;
    int m_trial = -1;
    double m_time = 0.0;
    scene::TrialView m_view3d;
    std::shared_ptr<const pipeline::SessionData> m_viewData; // what m_view3d points into
    std::weak_ptr<const pipeline::SessionData> m_treeData;   // the data the tree was filled from
    scene::TrialSceneOptions m_sceneOptions;
    bool m_fillingMethods = false;
};

} // namespace kinframe::app
