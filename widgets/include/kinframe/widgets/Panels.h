#pragma once
// The analysis panels' drawing, shared by the main window's tabs and `kinframe-cli plot`: the
// three angle plots, the three Sync plots and the statistics table, each filled from core's
// results (the curves and rows are core's; these widgets only lay them out and colour them).

#include "kinframe/pipeline/analysis.h"
#include "kinframe/pipeline/views.h"
#include "kinframe/widgets/CurvePlot.h"

#include <QWidget>

#include <functional>
#include <string>
#include <vector>

class QLabel;
class QTableWidget;

namespace kinframe::widgets {

/// Colour of an axis (ξ blue, ζ green, η red); the reference is grey.
QColor getAxisColor(int axis);
/// Saves a widget as PNG, or as SVG when the path ends in .svg; false on failure.
bool saveWidgetPicture(QWidget* widget, const QString& path);
/// The joint a trial's movement analyses.
int getAnalysedJoint(const pipeline::SessionData& d, size_t trial);

/// Where per-trial angles come from (degrees): MB (joints × 3 axes × 101), and one joint of a
/// method row (its three angles, axis · 101 + p, then its geodesic error at 3 · 101 + p).
struct AngleSource {
    std::function<const std::vector<double>*(size_t trial)> mb;
    std::function<const std::vector<double>*(size_t trial, const std::string& row, int joint)>
        kinect;
    /// The method each segment of the model uses in the "selected" row (empty: not named).
    std::vector<std::string> selected;
};

/// A method row's name in a legend: "selected" says which method each segment of the joint
/// uses ("selected (R_thigh TP · R_leg EB)", one name when both use the same).
QString formatRowName(const pipeline::SessionData& d, const AngleSource& source,
                      const std::string& row, int joint);
/// " (n = 1 trial)", " (n = 4 trials)".
QString formatTrialCount(size_t n);

/// The curves of one axis: MB then each method row, over the scope around trial. Cohort scope
/// takes the tables' cohort curves (the MB band over the subjects of the first row's cell).
std::vector<PlotCurve> makeAngleCurves(const pipeline::SessionData& d,
                                       const pipeline::CohortTables& tables,
                                       const AngleSource& source, BandMode band, size_t trial,
                                       pipeline::Scope scope, int joint, int axis,
                                       const std::vector<std::string>& rows);

/// Three plots, about ξ, ζ and η.
class AnglePlots : public QWidget {
    Q_OBJECT
  public:
    explicit AnglePlots(QWidget* parent = nullptr);
    void show(const pipeline::SessionData& d, const pipeline::CohortTables& tables,
              const AngleSource& source, BandMode band, size_t trial, pipeline::Scope scope,
              int joint, const std::vector<std::string>& rows);
    [[nodiscard]] const std::vector<CurvePlot*>& getPlots() const { return m_plots; }
    /// The time cursor of every plot at pct % of the movement (NaN: hidden).
    void setCursorPercent(double pct);

  signals:
    /// A plot was clicked at pct % of the movement.
    void seekRequested(double pct);

  private:
    std::vector<CurvePlot*> m_plots;
};

/// The geodesic error curves (mean ± SD over the scope's trials) of each row, joint joint.
std::vector<PlotCurve> makeGeodesicCurves(const pipeline::SessionData& d, const AngleSource& source,
                                          size_t trial, pipeline::Scope scope, int joint,
                                          const std::vector<std::string>& rows);

/// One plot per stream (MB, Kinect 1, Kinect 2) with its draggable event lines.
class SyncPlots : public QWidget {
    Q_OBJECT
  public:
    explicit SyncPlots(QWidget* parent = nullptr);
    void show(const std::vector<pipeline::SyncTrace>& traces);
    [[nodiscard]] const std::vector<CurvePlot*>& getPlots() const { return m_plots; }
    /// The time cursor at MB-clock time t: on each Kinect's plot at its own clock's time,
    /// linear through the plots' event lines (the synchronisation as it stands).
    void setPlaybackTime(double mbTimeS);
    /// A plot's own-clock time as MB-clock time (through the event lines).
    [[nodiscard]] double mapToMbTime(size_t plot, double t) const;

  signals:
    /// An event line was dragged: stream 0 MB, 1-2 Kinect; index 0 start, 1 end.
    void eventMoved(int stream, int index, double x);
    /// A plot was clicked: seek to MB-clock time t.
    void seekRequested(double mbTimeS);

  private:
    std::vector<CurvePlot*> m_plots;
};

/// r and RMSE per method row and axis of one movement and joint, the best r per axis marked.
class StatsPanel : public QWidget {
    Q_OBJECT
  public:
    explicit StatsPanel(QWidget* parent = nullptr);
    void show(const pipeline::SessionData& d, const pipeline::CohortTables& tables, size_t trial,
              int joint);
    [[nodiscard]] QTableWidget* getTable() const { return m_table; }
    /// The title: movement, joint, and the joint's segments unavailable in its trials.
    [[nodiscard]] QString getTitle() const;
    /// The table as CSV text.
    [[nodiscard]] QString toCsv() const;
    /// The ranking's recommendation for the joint's child segment, with its scores ("" when
    /// nothing is recommended).
    [[nodiscard]] QString getRecommendation() const;

  private:
    QLabel* m_title = nullptr;
    QLabel* m_recommendation = nullptr;
    QTableWidget* m_table = nullptr;
};

/// Agreement of one movement, joint and axis for the given method rows, side by side: a
/// Bland–Altman plot of per-subject range of motion (difference vs mean, each row's bias and
/// limits of agreement), the SPM{t} curves with their ± critical thresholds and supra-threshold
/// clusters shaded, and a table of ICCs, Bland–Altman figures and clusters per row.
class AgreementPanel : public QWidget {
    Q_OBJECT
  public:
    explicit AgreementPanel(QWidget* parent = nullptr);
    /// selected: the method of each segment in the "selected" row (its legend names them).
    void show(const pipeline::SessionData& d, const pipeline::CohortTables& tables, int movement,
              int joint, int axis, const std::vector<std::string>& rows,
              const std::vector<std::string>& selected = {});
    /// The Bland–Altman and SPM plots.
    [[nodiscard]] const std::vector<CurvePlot*>& getPlots() const { return m_plots; }
    [[nodiscard]] QTableWidget* getTable() const { return m_table; }
    /// The table as CSV text.
    [[nodiscard]] QString toCsv() const;

  private:
    QLabel* m_title = nullptr;
    std::vector<CurvePlot*> m_plots;
    QTableWidget* m_table = nullptr;
};

/// The rows of the statistics table of one cell, in the order of rows (absent ones skipped).
std::vector<const pipeline::StatRow*> findStatRows(const pipeline::CohortTables& tables,
                                                   int movement, int joint, int axis,
                                                   const std::vector<std::string>& rows);

/// A table widget's cells as CSV: a header of its column titles, each row's header first.
QString formatTableCsv(const QTableWidget& table, const QString& corner);

} // namespace kinframe::widgets
