#pragma once
// The bottom tabs of the main window: Sync, Angles, Statistics, Agreement, Quality. Each shows the
// controller's snapshot for the selected trial and turns user actions into edits.

#include "SessionController.h"
#include "Views.h"

#include <QDoubleSpinBox>
#include <QWidget>

#include <cmath>

class QComboBox;
class QLabel;
class QListWidget;
class QTableWidget;

namespace kinframe::widgets {
class AnglePlots;
class CurvePlot;
class StatsPanel;
class SyncPlots;
class AgreementPanel;
} // namespace kinframe::widgets

namespace kinframe::app {

class SyncTab : public QWidget {
    Q_OBJECT
  public:
    SyncTab(SessionController* c, QWidget* parent = nullptr);
    void showTrial(int trial);
    /// The MB, Kinect 1 and Kinect 2 plots (for tests).
    [[nodiscard]] const std::vector<widgets::CurvePlot*>& getPlots() const;
    /// The S and E keys: the start (index 0) or end (1) event of the shown trial at MB-clock
    /// time t, and the chosen Kinect's same event at t + the trial's lag, in one edit.
    void setEventAt(int index, double t);
    /// The typed times: MB start, MB end, chosen Kinect start, chosen Kinect end (for tests).
    [[nodiscard]] const std::vector<QDoubleSpinBox*>& getTimeFields() const { return m_times; }
    /// The time cursor at the playback's MB-clock time.
    void setPlaybackTime(double t);

  signals:
    /// A plot was clicked: seek the playback to MB-clock time t.
    void seekRequested(double t);

  private:
    void onEventMoved(int stream, int index, double x);
    /// One typed time (field f of getTimeFields) taken as its event's time.
    void onTimeTyped(int f);
    void autoDetect();
    void overrideKinect(int index);
    SessionController* m_c;
    int m_trial = -1;
    widgets::SyncPlots* m_plots = nullptr;
    // The full-rate data the plots were drawn from (they depend on nothing else).
    std::weak_ptr<const pipeline::SessionData> m_plotted;
    size_t m_plottedTrial = 0;
    QLabel* m_choice = nullptr;
    QComboBox* m_override = nullptr;
    std::vector<QDoubleSpinBox*> m_times;
};

class AnglesTab : public QWidget {
    Q_OBJECT
  public:
    AnglesTab(SessionController* c, QWidget* parent = nullptr);
    void showTrial(int trial);
    [[nodiscard]] const std::vector<widgets::CurvePlot*>& getPlots() const;
    /// The time cursor at the playback's MB-clock time, as % of the shown trial's movement.
    void setPlaybackTime(double t);

  signals:
    /// A plot was clicked: seek the playback to MB-clock time t.
    void seekRequested(double t);

  private:
    void refresh();
    SessionController* m_c;
    int m_trial = -1;
    double m_time = NAN;
    QComboBox* m_scope = nullptr;
    QComboBox* m_joint = nullptr;
    QListWidget* m_overlay = nullptr;
    widgets::AnglePlots* m_plots = nullptr;
};

class StatsTab : public QWidget {
    Q_OBJECT
  public:
    StatsTab(SessionController* c, QWidget* parent = nullptr);
    void showTrial(int trial);
    [[nodiscard]] QTableWidget* getTable() const;
    /// The table as CSV text.
    [[nodiscard]] QString toCsv() const;

  private:
    void refresh();
    SessionController* m_c;
    int m_trial = -1;
    QComboBox* m_joint = nullptr;
    widgets::StatsPanel* m_panel = nullptr;
};

/// Bland–Altman, SPM{t} and ICC of the trial's movement for a joint, an axis and the checked
/// method rows, side by side.
class AgreementTab : public QWidget {
    Q_OBJECT
  public:
    AgreementTab(SessionController* c, QWidget* parent = nullptr);
    void showTrial(int trial);
    /// The Bland–Altman and SPM plots.
    [[nodiscard]] const std::vector<widgets::CurvePlot*>& getPlots() const;
    [[nodiscard]] QTableWidget* getTable() const;
    [[nodiscard]] QString toCsv() const;
    /// Checks exactly these method rows (for tests and the command line).
    void setRows(const std::vector<std::string>& rows);
    void setAxis(int axis);

  private:
    void refresh();
    SessionController* m_c;
    int m_trial = -1;
    QComboBox* m_joint = nullptr;
    QComboBox* m_axis = nullptr;
    QListWidget* m_rows = nullptr;
    widgets::AgreementPanel* m_panel = nullptr;
};

class QualityTab : public QWidget {
    Q_OBJECT
  public:
    QualityTab(SessionController* c, QWidget* parent = nullptr);
    /// Fills the table for new data; after a recomputation of the same data only the columns
    /// that come from the analysis (ill-conditioned, branch switches, gimbal) are set again.
    void refresh();

  private:
    SessionController* m_c;
    QTableWidget* m_table = nullptr;
    std::weak_ptr<const pipeline::SessionData> m_shown; // the data the rows were built for
};

} // namespace kinframe::app
