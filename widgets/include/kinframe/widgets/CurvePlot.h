#pragma once
// A plot of mean ± SD angle curves over 0-100 % of the movement (the Angles tab) or of
// trajectories over time with draggable event lines (the Sync tab). View state only.
//
// The mouse, as in Visual3D and Mokka: hovering reads the curves off under the mouse, a click
// seeks (seekRequested), the wheel zooms about the mouse, a drag pans, a double click resets.
// A time cursor (a vertical line) shows the playback's position. The legend is the plot's own,
// under the axes, and wraps instead of cutting its labels.

#include <QChartView>
#include <QColor>
#include <QString>
#include <QStringList>
#include <vector>

class QChart;
class QValueAxis;
class QLineSeries;
class QGraphicsLineItem;
class QGraphicsRectItem;
class QGraphicsSimpleTextItem;
class QGraphicsTextItem;

namespace kinframe::widgets {

/// One curve with an optional ± band.
struct PlotCurve {
    QString name;
    QColor color;
    std::vector<double> x;
    std::vector<double> mean;
    std::vector<double> sd; // empty: no band
    bool dashed = false;
    bool points = false;   // markers at the samples instead of a line (a scatter)
    bool bandOnly = false; // only the ± band, no line and no legend entry (a shaded region)
};

class CurvePlot : public QChartView {
    Q_OBJECT
  public:
    explicit CurvePlot(QWidget* parent = nullptr);

    void setTitle(const QString& title);
    [[nodiscard]] QString getTitle() const;
    void setAxisTitles(const QString& x, const QString& y);
    /// A lower bound of what the curves can be (an error is never below 0): bands and the
    /// axis stop there.
    void setYFloor(double floor);
    /// Replaces the curves (the view goes back to the whole data).
    void setCurves(const std::vector<PlotCurve>& curves);
    /// A message drawn across the plot area instead of data ("n/a: …"); empty: none.
    void setPlaceholder(const QString& text);
    [[nodiscard]] QString getPlaceholder() const { return m_placeholderText; }
    /// Vertical event lines at x positions (draggable when editable).
    void setEventLines(const std::vector<double>& xs, bool editable);
    [[nodiscard]] std::vector<double> getEventLines() const { return m_events; }
    /// The time cursor at x (NaN: hidden).
    void setTimeCursor(double x);
    [[nodiscard]] double getTimeCursor() const { return m_cursorX; }
    /// Widget position of a data point (for tests that drag the lines).
    [[nodiscard]] QPoint mapToWidget(double x, double y) const;
    /// The y and x ranges shown.
    [[nodiscard]] std::pair<double, double> getYRange() const;
    [[nodiscard]] std::pair<double, double> getXRange() const;
    /// The legend's entries, as drawn (a curve's name).
    [[nodiscard]] QStringList getLegendEntries() const { return m_legendEntries; }
    /// Whether the whole legend fits in the widget (no entry cut off).
    [[nodiscard]] bool isLegendWhole() const;
    /// The read-out of every named curve at x ("x: name value, …"), as hovering shows it.
    [[nodiscard]] QString formatReadout(double x) const;
    /// The read-out shown now (empty when the mouse is not over the plot area).
    [[nodiscard]] QString getShownReadout() const;
    /// Zooms by factor (< 1: in) about the data point (x, y).
    void zoomAbout(double x, double y, double factor);
    /// Back to the whole data.
    void resetView();
    [[nodiscard]] bool isZoomed() const { return m_zoomed; }

  signals:
    /// An event line was dragged to a new x and released.
    void eventMoved(int index, double x);
    /// The user clicked the plot at x (the window seeks there).
    void seekRequested(double x);

  protected:
    void mousePressEvent(QMouseEvent* e) override;
    void mouseMoveEvent(QMouseEvent* e) override;
    void mouseReleaseEvent(QMouseEvent* e) override;
    void mouseDoubleClickEvent(QMouseEvent* e) override;
    void wheelEvent(QWheelEvent* e) override;
    void leaveEvent(QEvent* e) override;
    void resizeEvent(QResizeEvent* e) override;

  private:
    void redrawEvents();
    void updateOverlays();
    void layOutLegend();
    void showReadout(const QPointF& at);
    void setView(double xlo, double xhi, double ylo, double yhi);
    QChart* m_chart = nullptr;
    QValueAxis* m_x = nullptr;
    QValueAxis* m_y = nullptr;
    std::vector<PlotCurve> m_curves;
    std::vector<double> m_events;
    std::vector<QLineSeries*> m_eventSeries;
    bool m_editable = false;
    int m_dragging = -1;
    // The whole data's view (the double click's), and whether another is shown.
    double m_home[4] = {0, 100, 0, 1};
    bool m_degrees = false;
    bool m_zoomed = false;
    double m_yFloor = -1e300;
    // A press that becomes a pan once it moves; a click (seek) when it does not.
    bool m_pressed = false;
    bool m_panning = false;
    QPointF m_pressAt, m_lastAt;
    double m_cursorX;
    QGraphicsLineItem* m_cursor = nullptr;
    QGraphicsTextItem* m_legend = nullptr;
    QStringList m_legendEntries;
    QGraphicsRectItem* m_readoutBox = nullptr;
    QGraphicsSimpleTextItem* m_readout = nullptr;
    QGraphicsSimpleTextItem* m_placeholder = nullptr;
    QString m_placeholderText;
};

} // namespace kinframe::widgets
