#include "kinframe/widgets/CurvePlot.h"

#include <QAreaSeries>
#include <QChart>
#include <QFontMetrics>
#include <QGraphicsLineItem>
#include <QGraphicsRectItem>
#include <QGraphicsSimpleTextItem>
#include <QGraphicsTextItem>
#include <QLegend>
#include <QLegendMarker>
#include <QLineSeries>
#include <QMouseEvent>
#include <QPen>
#include <QRegularExpression>
#include <QScatterSeries>
#include <QTextDocument>
#include <QValueAxis>
#include <QWheelEvent>

#include "kinframe/util/ticks.h"

#include <algorithm>
#include <cmath>

namespace kinframe::widgets {

namespace {

// Ticks every step from 0 (labels with the decimals the step needs); the range is the ticks'
// when widen is set.
void applyNiceTicks(QValueAxis* axis, const NiceTicks& t, bool widen) {
    if (widen) {
        axis->setRange(t.lo - 1e-9 * t.step, t.hi + 1e-9 * t.step); // both end ticks drawn
    }
    axis->setTickType(QValueAxis::TicksDynamic);
    axis->setTickAnchor(0.0);
    axis->setTickInterval(t.step);
    const double frac = t.step - std::floor(t.step);
    const int decimals =
        frac < 1e-9 ? 0
                    : std::min(6, static_cast<int>(std::ceil(-std::log10(frac) - 1e-9)) +
                                      (std::abs(frac * 10 - std::round(frac * 10)) < 1e-9 ? 0 : 1));
    axis->setLabelFormat(QStringLiteral("%.") + QString::number(decimals) + QStringLiteral("f"));
}

} // namespace

namespace {
// The pixels a press may move and still be a click (a seek), not a pan.
constexpr double kClickSlop = 4.0;

// A curve's name without its notes, for the read-out ("TP ⚠ angle jump (1 trial)" → "TP").
QString shortName(const QString& name) {
    QString s = name;
    for (const QString& cut : {QStringLiteral(" ⚠"), QStringLiteral(" (")}) {
        const auto at = s.indexOf(cut);
        if (at > 0) {
            s.truncate(at);
        }
    }
    return s;
}

// The unit after a value, from an axis title ("angle (°)" → "°", "time (s, own clock)" → " s").
QString unitOf(const QString& title) {
    if (title.startsWith(QLatin1Char('%'))) {
        return QStringLiteral(" %");
    }
    const auto open = title.lastIndexOf(QLatin1Char('('));
    if (open < 0) {
        return {};
    }
    QString u = title.mid(open + 1);
    u.truncate(u.indexOf(QRegularExpression(QStringLiteral("[,)]"))));
    return u == QStringLiteral("°") ? u : QStringLiteral(" ") + u;
}

// The index of the sample of x nearest to v.
size_t nearestSample(const std::vector<double>& x, double v) {
    if (std::is_sorted(x.begin(), x.end())) {
        const auto it = std::lower_bound(x.begin(), x.end(), v);
        if (it == x.begin()) {
            return 0;
        }
        if (it == x.end()) {
            return x.size() - 1;
        }
        return (v - *(it - 1) <= *it - v) ? static_cast<size_t>(it - 1 - x.begin())
                                          : static_cast<size_t>(it - x.begin());
    }
    size_t best = 0;
    for (size_t i = 1; i < x.size(); ++i) {
        if (std::abs(x[i] - v) < std::abs(x[best] - v)) {
            best = i;
        }
    }
    return best;
}
} // namespace

CurvePlot::CurvePlot(QWidget* parent) : QChartView(parent), m_cursorX(NAN) {
    m_chart = new QChart;
    m_chart->legend()->hide(); // the plot's own legend (m_legend) wraps instead of cutting
    m_chart->setMargins(QMargins(4, 4, 4, 4));
    m_chart->setAnimationOptions(QChart::NoAnimation);
    m_x = new QValueAxis;
    m_y = new QValueAxis;
    m_chart->addAxis(m_x, Qt::AlignBottom);
    m_chart->addAxis(m_y, Qt::AlignLeft);
    setChart(m_chart);
    setRenderHint(QPainter::Antialiasing);
    setMinimumSize(220, 160);
    setDragMode(QGraphicsView::NoDrag);
    setRubberBand(QChartView::NoRubberBand);
    viewport()->setMouseTracking(true);

    m_legend = new QGraphicsTextItem(m_chart);
    m_legend->setZValue(20);
    m_cursor = new QGraphicsLineItem(m_chart);
    m_cursor->setPen(QPen(QColor(30, 30, 30, 200), 1.5));
    m_cursor->setZValue(30);
    m_cursor->hide();
    m_placeholder = new QGraphicsSimpleTextItem(m_chart);
    m_placeholder->setBrush(QColor(120, 120, 120));
    m_placeholder->setZValue(25);
    m_readoutBox = new QGraphicsRectItem(m_chart);
    m_readoutBox->setBrush(QColor(255, 255, 255, 235));
    m_readoutBox->setPen(QPen(QColor(150, 150, 150)));
    m_readoutBox->setZValue(40);
    m_readoutBox->hide();
    m_readout = new QGraphicsSimpleTextItem(m_readoutBox);
    connect(m_chart, &QChart::plotAreaChanged, this, [this] { updateOverlays(); });
}

void CurvePlot::setTitle(const QString& title) {
    m_chart->setTitle(title);
}

QString CurvePlot::getTitle() const {
    return m_chart->title();
}

void CurvePlot::setAxisTitles(const QString& x, const QString& y) {
    m_x->setTitleText(x);
    m_y->setTitleText(y);
}

void CurvePlot::setPlaceholder(const QString& text) {
    m_placeholderText = text;
    m_placeholder->setText(text);
    // No axes to read off where there is nothing to read.
    m_x->setVisible(text.isEmpty());
    m_y->setVisible(text.isEmpty());
    updateOverlays();
}

void CurvePlot::setYFloor(double floor) {
    m_yFloor = floor;
}

void CurvePlot::setCurves(const std::vector<PlotCurve>& curves) {
    m_chart->removeAllSeries();
    m_eventSeries.clear();
    m_curves = curves;
    double lo = 1e300, hi = -1e300, xlo = 1e300, xhi = -1e300;
    for (const PlotCurve& c : curves) {
        QXYSeries* line = nullptr;
        if (c.points) {
            auto* scatter = new QScatterSeries;
            scatter->setMarkerSize(8.0);
            scatter->setColor(c.color);
            scatter->setBorderColor(c.color.darker(130));
            line = scatter;
        } else {
            line = new QLineSeries;
            QPen pen(c.color, 2.0);
            if (c.dashed) {
                pen.setStyle(Qt::DashLine);
            }
            line->setPen(pen);
        }
        line->setName(c.name);
        QLineSeries* upper = nullptr;
        QLineSeries* lower = nullptr;
        if (!c.sd.empty()) {
            upper = new QLineSeries;
            lower = new QLineSeries;
        }
        for (size_t i = 0; i < c.mean.size() && i < c.x.size(); ++i) {
            if (!std::isfinite(c.mean[i])) {
                continue;
            }
            line->append(c.x[i], c.mean[i]);
            const double sd = (upper != nullptr && std::isfinite(c.sd[i])) ? c.sd[i] : 0.0;
            const double low = std::max(c.mean[i] - sd, m_yFloor);
            if (upper != nullptr) {
                upper->append(c.x[i], c.mean[i] + sd);
                lower->append(c.x[i], low);
            }
            lo = std::min(lo, low);
            hi = std::max(hi, c.mean[i] + sd);
            xlo = std::min(xlo, c.x[i]);
            xhi = std::max(xhi, c.x[i]);
        }
        if (upper != nullptr) {
            auto* band = new QAreaSeries(upper, lower);
            QColor fill = c.color;
            fill.setAlpha(60);
            band->setBrush(fill);
            band->setPen(Qt::NoPen);
            band->setName(c.name + QStringLiteral(" ± SD"));
            m_chart->addSeries(band);
            band->attachAxis(m_x);
            band->attachAxis(m_y);
        }
        if (c.bandOnly) {
            delete line;
            continue;
        }
        m_chart->addSeries(line);
        line->attachAxis(m_x);
        line->attachAxis(m_y);
    }
    if (lo > hi) {
        lo = 0;
        hi = 1;
        xlo = 0;
        xhi = 100;
    }
    const bool scatter =
        std::any_of(curves.begin(), curves.end(), [](const PlotCurve& c) { return c.points; });
    if (scatter) {
        // Markers at the data's extremes stay whole: room for half a marker above and below.
        const double pad = 0.06 * std::max(hi - lo, 1e-6);
        lo -= pad;
        hi += pad;
    }
    // Nice ticks: whole steps (multiples of 15 or 45 for degrees) from a multiple of the step.
    m_degrees = m_y->titleText().contains(QChar(0x00B0));
    const NiceTicks yt = calcNiceTicks(lo, hi, 4, m_degrees);
    applyNiceTicks(m_y, yt, true);
    // The x axis keeps the data's range (time from the first sample, 0-100 %), ticked at whole
    // steps from a multiple of the step.
    if (scatter) {
        // Markers at the data's extremes stay whole: widen to the ticks around them.
        const double pad = 0.04 * std::max(xhi - xlo, 1.0);
        applyNiceTicks(m_x, calcNiceTicks(xlo - pad, xhi + pad, 4, false), true);
    } else {
        applyNiceTicks(m_x, calcNiceTicks(xlo, xhi > xlo ? xhi : xlo + 1, 4, false), false);
        m_x->setRange(xlo, xhi > xlo ? xhi : xlo + 1);
    }
    m_home[0] = m_x->min();
    m_home[1] = m_x->max();
    m_home[2] = m_y->min();
    m_home[3] = m_y->max();
    m_zoomed = false;

    // The legend: every named curve, its line's colour and style before its name.
    m_legendEntries.clear();
    QString html;
    for (const PlotCurve& c : curves) {
        if (c.name.isEmpty() || c.bandOnly) {
            continue;
        }
        m_legendEntries << c.name;
        const QString swatch = c.points   ? QStringLiteral("●")
                               : c.dashed ? QStringLiteral("╍╍")
                                          : QStringLiteral("━━");
        QString name = c.name.toHtmlEscaped();
        if (name.size() < 32) {
            name.replace(QLatin1Char(' '), QStringLiteral("&nbsp;")); // short names never break
        }
        html += QStringLiteral("<span style=\"color:%1\">%2</span>&nbsp;%3 &nbsp;&nbsp; ")
                    .arg(c.color.name(), swatch, name);
    }
    m_legend->setHtml(html);
    m_legend->setVisible(!html.isEmpty());
    layOutLegend();
    redrawEvents();
    updateOverlays();
}

void CurvePlot::layOutLegend() {
    const double w = std::max(50.0, static_cast<double>(width()) - 20.0);
    m_legend->setTextWidth(w);
    const double h = m_legend->isVisible() ? m_legend->boundingRect().height() : 0.0;
    const QMargins margins(4, 4, 4, 6 + static_cast<int>(std::ceil(h)));
    if (m_chart->margins() != margins) {
        m_chart->setMargins(margins);
    }
    m_legend->setPos(10.0, static_cast<double>(height()) - h - 4.0);
}

bool CurvePlot::isLegendWhole() const {
    if (!m_legend->isVisible()) {
        return true;
    }
    const QRectF r = m_legend->mapRectToScene(m_legend->boundingRect());
    return m_legend->document()->idealWidth() <= m_legend->textWidth() + 0.5 && r.top() >= 0 &&
           r.bottom() <= static_cast<double>(height()) + 0.5 &&
           r.top() >= m_chart->plotArea().bottom();
}

void CurvePlot::resizeEvent(QResizeEvent* e) {
    QChartView::resizeEvent(e);
    layOutLegend();
    updateOverlays();
}

QPoint CurvePlot::mapToWidget(double x, double y) const {
    return mapFromScene(m_chart->mapToPosition(QPointF(x, y)));
}

std::pair<double, double> CurvePlot::getYRange() const {
    return {m_y->min(), m_y->max()};
}

std::pair<double, double> CurvePlot::getXRange() const {
    return {m_x->min(), m_x->max()};
}

void CurvePlot::setEventLines(const std::vector<double>& xs, bool editable) {
    m_events = xs;
    m_editable = editable;
    redrawEvents();
}

void CurvePlot::setTimeCursor(double x) {
    m_cursorX = x;
    updateOverlays();
}

void CurvePlot::updateOverlays() {
    const QRectF area = m_chart->plotArea();
    const bool inside = std::isfinite(m_cursorX) && m_cursorX >= m_x->min() &&
                        m_cursorX <= m_x->max() && area.width() > 0;
    m_cursor->setVisible(inside);
    if (inside) {
        const double px = m_chart->mapToPosition(QPointF(m_cursorX, m_y->min())).x();
        m_cursor->setLine(px, area.top(), px, area.bottom());
    }
    m_placeholder->setVisible(!m_placeholderText.isEmpty());
    if (!m_placeholderText.isEmpty()) {
        const QRectF r = m_placeholder->boundingRect();
        m_placeholder->setPos(area.center().x() - r.width() / 2,
                              area.center().y() - r.height() / 2);
    }
}

void CurvePlot::redrawEvents() {
    for (auto* s : m_eventSeries) {
        m_chart->removeSeries(s);
        delete s;
    }
    m_eventSeries.clear();
    for (size_t i = 0; i < m_events.size(); ++i) {
        auto* s = new QLineSeries;
        s->append(m_events[i], m_y->min());
        s->append(m_events[i], m_y->max());
        s->setPen(QPen(i == 0 ? QColor(20, 140, 60) : QColor(190, 40, 40), 2.0, Qt::DashLine));
        s->setName(i == 0 ? tr("start") : tr("end"));
        m_chart->addSeries(s);
        s->attachAxis(m_x);
        s->attachAxis(m_y);
        m_eventSeries.push_back(s);
    }
}

QString CurvePlot::formatReadout(double x) const {
    const QString xUnit = unitOf(m_x->titleText());
    const QString yUnit = unitOf(m_y->titleText());
    const bool percent = xUnit == QStringLiteral(" %");
    QStringList lines;
    for (const PlotCurve& c : m_curves) {
        if (c.name.isEmpty() || c.bandOnly || c.x.empty()) {
            continue;
        }
        const size_t i = nearestSample(c.x, x);
        if (i >= c.mean.size() || !std::isfinite(c.mean[i])) {
            lines << tr("%1: n/a").arg(shortName(c.name));
            continue;
        }
        const int decimals = std::abs(c.mean[i]) >= 10 || m_degrees ? 1 : 3;
        QString v = QString::number(c.mean[i], 'f', decimals);
        if (i < c.sd.size() && std::isfinite(c.sd[i])) {
            v += QStringLiteral(" ± ") + QString::number(c.sd[i], 'f', decimals);
        }
        // A scatter's point is read off at its own x (Bland–Altman: the mean of both ROMs).
        const QString at = c.points ? QStringLiteral(" at ") +
                                          QString::number(c.x[i], 'f', percent ? 0 : 2) + xUnit
                                    : QString();
        lines << QStringLiteral("%1: %2%3%4").arg(shortName(c.name), v, yUnit, at);
    }
    if (lines.isEmpty()) {
        return {};
    }
    return QString::number(x, 'f', percent ? 0 : 3) + xUnit + QLatin1Char('\n') +
           lines.join(QLatin1Char('\n'));
}

QString CurvePlot::getShownReadout() const {
    return m_readoutBox->isVisible() ? m_readout->text() : QString();
}

void CurvePlot::showReadout(const QPointF& at) {
    const QRectF area = m_chart->plotArea();
    const QString text = area.contains(at) ? formatReadout(m_chart->mapToValue(at).x()) : QString();
    m_readoutBox->setVisible(!text.isEmpty());
    if (text.isEmpty()) {
        return;
    }
    m_readout->setText(text);
    const QRectF r = m_readout->boundingRect();
    m_readout->setPos(4, 3);
    m_readoutBox->setRect(0, 0, r.width() + 8, r.height() + 6);
    // Beside the mouse, inside the plot area (to its left near the right edge).
    double x = at.x() + 14;
    if (x + r.width() + 8 > area.right()) {
        x = at.x() - 14 - r.width() - 8;
    }
    const double y = std::clamp(at.y() - r.height() / 2, area.top(),
                                std::max(area.top(), area.bottom() - r.height() - 6));
    m_readoutBox->setPos(std::max(area.left(), x), y);
}

void CurvePlot::setView(double xlo, double xhi, double ylo, double yhi) {
    if (!(xhi > xlo) || !(yhi > ylo)) {
        return;
    }
    applyNiceTicks(m_x, calcNiceTicks(xlo, xhi, 4, false), false);
    applyNiceTicks(m_y, calcNiceTicks(ylo, yhi, 4, m_degrees), false);
    m_x->setRange(xlo, xhi);
    m_y->setRange(ylo, yhi);
    m_zoomed = std::abs(xlo - m_home[0]) > 1e-9 || std::abs(xhi - m_home[1]) > 1e-9 ||
               std::abs(ylo - m_home[2]) > 1e-9 || std::abs(yhi - m_home[3]) > 1e-9;
    redrawEvents();
    updateOverlays();
}

void CurvePlot::zoomAbout(double x, double y, double factor) {
    setView(x + (m_x->min() - x) * factor, x + (m_x->max() - x) * factor,
            y + (m_y->min() - y) * factor, y + (m_y->max() - y) * factor);
}

void CurvePlot::resetView() {
    if (m_zoomed) {
        const std::vector<PlotCurve> curves = m_curves; // drawn again as first: range and ticks
        setCurves(curves);
    }
}

void CurvePlot::mousePressEvent(QMouseEvent* e) {
    if (e->button() != Qt::LeftButton) {
        QChartView::mousePressEvent(e);
        return;
    }
    if (m_editable) {
        const double x = m_chart->mapToValue(e->position()).x();
        const double tol = (m_x->max() - m_x->min()) * 0.03;
        for (size_t i = 0; i < m_events.size(); ++i) {
            if (std::abs(m_events[i] - x) < tol) {
                m_dragging = static_cast<int>(i);
                return;
            }
        }
    }
    m_pressed = true;
    m_panning = false;
    m_pressAt = m_lastAt = e->position();
}

void CurvePlot::mouseMoveEvent(QMouseEvent* e) {
    if (m_dragging >= 0) {
        m_events[static_cast<size_t>(m_dragging)] =
            std::clamp(m_chart->mapToValue(e->position()).x(), m_x->min(), m_x->max());
        redrawEvents();
        return;
    }
    if (m_pressed) {
        if (!m_panning && (e->position() - m_pressAt).manhattanLength() > kClickSlop) {
            m_panning = true;
        }
        if (m_panning) {
            const QPointF a = m_chart->mapToValue(m_lastAt);
            const QPointF b = m_chart->mapToValue(e->position());
            const double dx = a.x() - b.x(), dy = a.y() - b.y();
            setView(m_x->min() + dx, m_x->max() + dx, m_y->min() + dy, m_y->max() + dy);
            m_lastAt = e->position();
        }
        return;
    }
    showReadout(e->position());
    QChartView::mouseMoveEvent(e);
}

void CurvePlot::mouseReleaseEvent(QMouseEvent* e) {
    if (m_dragging >= 0) {
        const int i = m_dragging;
        m_dragging = -1;
        emit eventMoved(i, m_events[static_cast<size_t>(i)]);
        return;
    }
    if (m_pressed && e->button() == Qt::LeftButton) {
        m_pressed = false;
        if (!m_panning && m_chart->plotArea().contains(e->position())) {
            emit seekRequested(m_chart->mapToValue(e->position()).x());
        }
        m_panning = false;
        return;
    }
    QChartView::mouseReleaseEvent(e);
}

void CurvePlot::mouseDoubleClickEvent(QMouseEvent* e) {
    if (e->button() == Qt::LeftButton) {
        resetView();
        return;
    }
    QChartView::mouseDoubleClickEvent(e);
}

void CurvePlot::wheelEvent(QWheelEvent* e) {
    const double notches = e->angleDelta().y() / 120.0;
    if (notches == 0.0 || !m_chart->plotArea().contains(e->position())) {
        QChartView::wheelEvent(e);
        return;
    }
    const QPointF at = m_chart->mapToValue(e->position());
    zoomAbout(at.x(), at.y(), std::pow(0.8, notches));
    e->accept();
}

void CurvePlot::leaveEvent(QEvent* e) {
    m_readoutBox->hide();
    QChartView::leaveEvent(e);
}

} // namespace kinframe::widgets
