#include "kinframe/widgets/Panels.h"

#include "kinframe/pipeline/exports.h"
#include "kinframe/pipeline/statistics.h"
#include "kinframe/scene/scene.h"

#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QPainter>
#include <QSplitter>
#include <QSvgGenerator>
#include <QTableWidget>
#include <QVBoxLayout>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>

namespace kinframe::widgets {

namespace {
const char* const kAxisLabels[3] = {"about ξ (flexion/extension)", "about ζ (int./ext. rotation)",
                                    "about η (abduction/adduction)"};
const QColor kReference(110, 110, 115);
const QColor kOverlay[] = {QColor(140, 60, 160), QColor(200, 120, 20), QColor(20, 150, 150),
                           QColor(120, 120, 20), QColor(200, 60, 120), QColor(60, 90, 200),
                           QColor(90, 160, 60),  QColor(120, 80, 40)};
} // namespace

QColor getAxisColor(int axis) {
    const scene::Color c = axis == 0   ? scene::kXiColor
                           : axis == 1 ? scene::kZetaColor
                                       : scene::kEtaColor;
    return QColor::fromRgbF(static_cast<float>(c.r), static_cast<float>(c.g),
                            static_cast<float>(c.b));
}

bool saveWidgetPicture(QWidget* widget, const QString& path) {
    if (path.endsWith(QStringLiteral(".svg"))) {
        QSvgGenerator svg;
        svg.setFileName(path);
        svg.setSize(widget->size());
        svg.setViewBox(widget->rect());
        QPainter painter(&svg);
        widget->render(&painter);
        return painter.end();
    }
    if (path.endsWith(QStringLiteral(".jpg"), Qt::CaseInsensitive) ||
        path.endsWith(QStringLiteral(".jpeg"), Qt::CaseInsensitive)) {
        return widget->grab().save(path, "JPG", 92);
    }
    return widget->grab().save(path, "PNG");
}

int getAnalysedJoint(const pipeline::SessionData& d, size_t trial) {
    const auto& mv = d.movements[static_cast<size_t>(d.trials[trial].movementIndex)];
    return d.model.findJoint(mv.joint).value_or(0);
}

QString formatRowName(const pipeline::SessionData& d, const AngleSource& source,
                      const std::string& row, int joint) {
    const QString name = QString::fromStdString(row);
    if (row != "selected" || joint < 0 || static_cast<size_t>(joint) >= d.model.joints.size()) {
        return name;
    }
    const auto& j = d.model.joints[static_cast<size_t>(joint)];
    const auto method = [&](int seg) {
        return seg >= 0 && static_cast<size_t>(seg) < source.selected.size()
                   ? source.selected[static_cast<size_t>(seg)]
                   : std::string();
    };
    const std::string p = method(j.parent), c = method(j.child);
    if (p.empty() || c.empty()) {
        return name;
    }
    if (p == c) {
        return QObject::tr("selected (%1)").arg(QString::fromStdString(p));
    }
    return QObject::tr("selected (%1 %2 · %3 %4)")
        .arg(QString::fromStdString(d.model.segments[static_cast<size_t>(j.parent)].name),
             QString::fromStdString(p),
             QString::fromStdString(d.model.segments[static_cast<size_t>(j.child)].name),
             QString::fromStdString(c));
}

QString formatTrialCount(size_t n) {
    return n == 1 ? QObject::tr(" (n = 1 trial)") : QObject::tr(" (n = %1 trials)").arg(n);
}

namespace {
// A curve's legend note when some of its trials have an angle jump (> 90° between two
// consecutive samples: a change of Euler branch or a flip, not a movement).
QString jumpNote(int trials) {
    return trials > 0 ? QObject::tr(" ⚠ angle jump (%n trial(s))", nullptr, trials) : QString();
}
} // namespace

std::vector<PlotCurve> makeAngleCurves(const pipeline::SessionData& d,
                                       const pipeline::CohortTables& tables,
                                       const AngleSource& source, BandMode band, size_t trial,
                                       pipeline::Scope scope, int joint, int axis,
                                       const std::vector<std::string>& rows) {
    std::vector<PlotCurve> out;
    if (trial >= d.trials.size()) {
        return out;
    }
    const auto& t = d.trials[trial];
    std::vector<double> x(101);
    for (int p = 0; p <= 100; ++p) {
        x[static_cast<size_t>(p)] = p;
    }
    auto add = [&](const QString& name, const QColor& color, const MeanSdCurve& m, bool dashed) {
        out.push_back({name, color, x, m.mean, m.sd, dashed});
    };
    auto rowColor = [&](size_t r) { return r == 0 ? getAxisColor(axis) : kOverlay[r % 8]; };
    if (scope == pipeline::Scope::Cohort) {
        const QString bandName = band == BandMode::Thesis
                                     ? QStringLiteral("band: mean of subject SDs")
                                     : QStringLiteral("band: SD of subject means");
        for (const auto& row : tables.curves) {
            // The MB band over the subjects of the method shown first (its cell's subjects).
            if (row.movement == t.movementIndex && row.joint == joint && row.axis == axis &&
                row.system == "mb" && !rows.empty() && row.method == rows[0]) {
                add(QObject::tr("MB (n = %1, %2)").arg(row.curve.n).arg(bandName), kReference,
                    row.curve, false);
            }
        }
        for (size_t r = 0; r < rows.size(); ++r) {
            int jumps = 0; // the row's trials with an angle jump on this axis (stats.csv)
            for (const auto& s : tables.stats) {
                if (s.movement == t.movementIndex && s.joint == joint && s.axis == axis &&
                    s.method == rows[r]) {
                    jumps = s.jumpTrials;
                }
            }
            for (const auto& row : tables.curves) {
                if (row.movement == t.movementIndex && row.joint == joint && row.axis == axis &&
                    row.system == "kinect" && row.method == rows[r]) {
                    add(formatRowName(d, source, rows[r], joint) + jumpNote(jumps), rowColor(r),
                        row.curve, r > 0);
                }
            }
        }
        return out;
    }
    const std::vector<size_t> trials = pipeline::selectScopeTrials(d, trial, scope);
    std::vector<const std::vector<double>*> mb;
    for (size_t i : trials) {
        mb.push_back(source.mb(i));
    }
    add(QStringLiteral("MB") + formatTrialCount(mb.size()), kReference,
        pipeline::calcScopeCurve(mb, joint, axis), false);
    for (size_t r = 0; r < rows.size(); ++r) {
        std::vector<const std::vector<double>*> k;
        int jumps = 0;
        for (size_t i : trials) {
            k.push_back(source.kinect(i, rows[r], joint));
            jumps +=
                k.back() != nullptr && hasAngleJump(std::span<const double>(
                                           k.back()->data() + static_cast<size_t>(axis) * 101, 101))
                    ? 1
                    : 0;
        }
        add(formatRowName(d, source, rows[r], joint) + jumpNote(jumps), rowColor(r),
            pipeline::calcScopeCurveAt(k, static_cast<size_t>(axis) * 101), r > 0);
    }
    return out;
}

std::vector<PlotCurve> makeGeodesicCurves(const pipeline::SessionData& d, const AngleSource& source,
                                          size_t trial, pipeline::Scope scope, int joint,
                                          const std::vector<std::string>& rows) {
    std::vector<PlotCurve> out;
    if (trial >= d.trials.size() || joint < 0) {
        return out;
    }
    std::vector<double> x(101);
    for (int p = 0; p <= 100; ++p) {
        x[static_cast<size_t>(p)] = p;
    }
    // Over the scope's trials (the cohort scope: every trial of the movement).
    const std::vector<size_t> trials = pipeline::selectScopeTrials(d, trial, scope);
    for (size_t r = 0; r < rows.size(); ++r) {
        std::vector<const std::vector<double>*> g;
        for (size_t i : trials) {
            g.push_back(source.kinect(i, rows[r], joint));
        }
        // As for the angles: a single trial has no band.
        const MeanSdCurve m = pipeline::calcScopeCurveAt(g, 3 * 101);
        out.push_back({formatRowName(d, source, rows[r], joint) + formatTrialCount(trials.size()),
                       r == 0 ? QColor(150, 60, 160) : kOverlay[r % 8], x, m.mean, m.sd, r > 0});
    }
    return out;
}

AnglePlots::AnglePlots(QWidget* parent) : QWidget(parent) {
    auto* layout = new QHBoxLayout(this);
    layout->setContentsMargins(0, 0, 0, 0);
    for (int a = 0; a < 3; ++a) {
        auto* p = new CurvePlot;
        p->setTitle(tr(kAxisLabels[a]));
        p->setAxisTitles(tr("% of movement"), tr("angle (°)"));
        layout->addWidget(p, 1);
        m_plots.push_back(p);
    }
    // The geodesic error of the joint: the angle of R_mbᵀ R_kinect, free of any decomposition.
    auto* g = new CurvePlot;
    g->setTitle(tr("geodesic error"));
    g->setAxisTitles(tr("% of movement"), tr("error (°)"));
    g->setYFloor(0.0); // an angle between two rotations is never negative
    layout->addWidget(g, 1);
    m_plots.push_back(g);
    for (CurvePlot* p : m_plots) {
        connect(p, &CurvePlot::seekRequested, this, &AnglePlots::seekRequested);
    }
}

void AnglePlots::setCursorPercent(double pct) {
    for (CurvePlot* p : m_plots) {
        p->setTimeCursor(pct);
    }
}

void AnglePlots::show(const pipeline::SessionData& d, const pipeline::CohortTables& tables,
                      const AngleSource& source, BandMode band, size_t trial, pipeline::Scope scope,
                      int joint, const std::vector<std::string>& rows) {
    for (int a = 0; a < 3; ++a) {
        m_plots[static_cast<size_t>(a)]->setCurves(
            makeAngleCurves(d, tables, source, band, trial, scope, joint, a, rows));
    }
    m_plots[3]->setCurves(makeGeodesicCurves(d, source, trial, scope, joint, rows));
}

SyncPlots::SyncPlots(QWidget* parent) : QWidget(parent) {
    auto* layout = new QHBoxLayout(this);
    layout->setContentsMargins(0, 0, 0, 0);
    for (int s = 0; s < 3; ++s) {
        auto* p = new CurvePlot;
        p->setAxisTitles(tr("time (s, own clock)"), tr("position (m)"));
        connect(p, &CurvePlot::eventMoved, this,
                [this, s](int i, double x) { emit eventMoved(s, i, x); });
        connect(p, &CurvePlot::seekRequested, this, [this, s](double x) {
            emit seekRequested(mapToMbTime(static_cast<size_t>(s), x));
        });
        layout->addWidget(p);
        m_plots.push_back(p);
    }
}

void SyncPlots::show(const std::vector<pipeline::SyncTrace>& traces) {
    for (size_t i = 0; i < m_plots.size(); ++i) {
        m_plots[i]->setVisible(i < traces.size());
        if (i >= traces.size()) {
            continue;
        }
        const auto& t = traces[i];
        const QString name =
            t.stream == "mb"
                ? (t.point.size() > 5 && t.point.ends_with(" body")
                       ? tr("MB %1").arg(QString::fromStdString(t.point))
                       : tr("MB %1 (centroid)").arg(QString::fromStdString(t.point)))
                : tr("%1 %2")
                      .arg(t.device.empty() ? tr("Kinect %1")
                                                  .arg(QString::fromStdString(t.stream.substr(
                                                      std::string("kinect").size())))
                                            : QString::fromStdString(t.device))
                      .arg(QString::fromStdString(t.point));
        m_plots[i]->setTitle(name);
        m_plots[i]->setCurves(
            {{name, i == 0 ? kReference : QColor(230, 130, 30), t.t, t.v, {}, false}});
        m_plots[i]->setEventLines({t.startS, t.endS}, true);
    }
}

namespace {
// Time t of the plot whose event lines are from as a time of the plot whose lines are to (t
// itself while either has no pair of lines).
double mapThroughLines(const std::vector<double>& from, const std::vector<double>& to, double t) {
    if (from.size() < 2 || to.size() < 2) {
        return t;
    }
    return mapThroughEvents({from[0], from[1]}, {to[0], to[1]}, t);
}
} // namespace

void SyncPlots::setPlaybackTime(double mbTimeS) {
    const std::vector<double> mb = m_plots[0]->getEventLines();
    for (CurvePlot* p : m_plots) {
        p->setTimeCursor(mapThroughLines(mb, p->getEventLines(), mbTimeS));
    }
}

double SyncPlots::mapToMbTime(size_t plot, double t) const {
    return plot == 0 || plot >= m_plots.size()
               ? t
               : mapThroughLines(m_plots[plot]->getEventLines(), m_plots[0]->getEventLines(), t);
}

StatsPanel::StatsPanel(QWidget* parent) : QWidget(parent) {
    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(6, 6, 6, 6);
    m_title = new QLabel;
    layout->addWidget(m_title);
    m_table = new QTableWidget;
    m_table->setEditTriggers(QAbstractItemView::NoEditTriggers);
    layout->addWidget(m_table, 1);
    m_recommendation = new QLabel;
    m_recommendation->setWordWrap(true);
    layout->addWidget(m_recommendation);
}

QString StatsPanel::getTitle() const {
    return m_title->text();
}

QString StatsPanel::getRecommendation() const {
    return m_recommendation->text();
}

void StatsPanel::show(const pipeline::SessionData& d, const pipeline::CohortTables& tables,
                      size_t trial, int joint) {
    if (trial >= d.trials.size()) {
        return;
    }
    const auto& t = d.trials[trial];
    // Why the joint may be n/a: a segment of it without its markers in some of the movement's
    // trials (quality.csv's unavailable_segments).
    QString unavailable;
    const auto& jd = d.model.joints[static_cast<size_t>(joint)];
    for (int seg : {jd.parent, jd.child}) {
        const auto s = static_cast<size_t>(seg);
        size_t count = 0;
        std::string why;
        for (const auto& o : d.trials) {
            if (o.movementIndex == t.movementIndex && s < o.unavailable.size() &&
                !o.unavailable[s].empty()) {
                ++count;
                why = o.unavailable[s];
            }
        }
        if (count > 0) {
            unavailable += tr(" — %1 unavailable (%2) in %3 trial(s)")
                               .arg(QString::fromStdString(d.model.segments[s].name),
                                    QString::fromStdString(why))
                               .arg(count);
        }
    }
    m_title->setText(
        tr("%1 — %2: Pearson r, RMSE and geodesic error (°), mean ± SD over subjects")
            .arg(QString::fromStdString(d.movements[static_cast<size_t>(t.movementIndex)].name))
            .arg(QString::fromStdString(jd.name)) +
        unavailable);
    // The method rows the tables have (LM only with a learned model), in their order.
    std::vector<std::string> rows;
    for (const std::string& row : pipeline::kMethodRows) {
        const bool present =
            std::any_of(tables.stats.begin(), tables.stats.end(), [&](const auto& s) {
                return s.movement == t.movementIndex && s.joint == joint && s.method == row;
            });
        if (present) {
            rows.push_back(row);
        }
    }
    m_table->clear();
    m_table->setRowCount(static_cast<int>(rows.size()));
    m_table->setColumnCount(8);
    m_table->setHorizontalHeaderLabels({tr("r ξ"), tr("r ζ"), tr("r η"), tr("RMSE ξ"), tr("RMSE ζ"),
                                        tr("RMSE η"), tr("n"), tr("geodesic")});
    // The "best" highlight: the ranking's rule (rankMethods) over the method rows on the
    // movement's primary axis: r, RMSE and the geodesic error together.
    const int primary =
        std::clamp(d.movements[static_cast<size_t>(t.movementIndex)].primaryAxis, 0, 2);
    static const char* const kSymbols[3] = {"ξ", "ζ", "η"};
    std::vector<MethodScore> scores;
    std::map<std::string, int> rowOf;
    for (const auto& s : tables.stats) {
        if (s.movement != t.movementIndex || s.joint != joint) {
            continue;
        }
        const int r =
            static_cast<int>(std::find(rows.begin(), rows.end(), s.method) - rows.begin());
        m_table->setVerticalHeaderItem(r, new QTableWidgetItem(QString::fromStdString(s.method)));
        auto* ri = new QTableWidgetItem(QString::fromStdString(pipeline::formatMeanSd(s.r, 2)));
        ri->setToolTip(QString::fromStdString(labelCorrelation(s.r.mean)) +
                       (s.r.excluded > 0
                            ? tr("; %1 subject(s) with r n/a left out").arg(s.r.excluded)
                            : QString()));
        m_table->setItem(r, s.axis, ri);
        auto* ei = new QTableWidgetItem(QString::fromStdString(pipeline::formatMeanSd(s.rmse, 1)) +
                                        (s.jumpTrials > 0 ? QStringLiteral(" ⚠") : QString()));
        if (s.jumpTrials > 0) {
            ei->setToolTip(tr("%1 trial(s) with an angle jump (> 90° between consecutive "
                              "samples): a change of Euler branch or a flip, not agreement")
                               .arg(s.jumpTrials));
        }
        m_table->setItem(r, 3 + s.axis, ei);
        if (s.axis == primary) { // n and the geodesic error of the movement's own axis's row
            m_table->setItem(r, 6, new QTableWidgetItem(QString::number(s.r.n)));
            auto* gi =
                new QTableWidgetItem(QString::fromStdString(pipeline::formatMeanSd(s.geo, 1)));
            gi->setToolTip(tr("geodesic error (°): the angle between the MB and Kinect relative "
                              "rotations of the joint, mean ± SD over the subjects of the %1 row")
                               .arg(QString::fromUtf8(kSymbols[primary])));
            m_table->setItem(r, 7, gi);
        }
        if (s.method != "selected" && s.axis == primary) {
            MethodScore m;
            m.method = s.method;
            m.meanR = s.r.n > 0 ? s.r.mean : NAN;
            m.meanRmse = s.rmse.n > 0 ? s.rmse.mean : NAN;
            m.meanGeo = s.geo.n > 0 ? s.geo.mean : NAN;
            scores.push_back(m);
            rowOf[s.method] = r;
        }
    }
    const auto ranked = rankMethods(scores);
    if (!ranked.empty() && ranked.front().rank == 1) {
        const int r = rowOf.at(ranked.front().method);
        for (int c : {primary, 3 + primary, 7}) {
            if (auto* item = m_table->item(r, c)) {
                item->setBackground(getAxisColor(primary).lighter(170));
                QFont f = item->font();
                f.setBold(true);
                item->setFont(f);
                item->setToolTip(item->toolTip() +
                                 tr("\nbest here: the lowest sum of ranks on r and RMSE (%1) "
                                    "and the geodesic error")
                                     .arg(QString::fromUtf8(kSymbols[primary])));
            }
        }
    }
    // The ranking's recommendation for the joint's child segment (ranking.csv, the report).
    QString recommendation;
    for (const auto& rr : tables.ranking) {
        if (rr.joint == jd.name && rr.movement.empty() && rr.recommended) {
            recommendation =
                tr("Recommended for %1: %2 (over the joint's movements: r %3, RMSE %4°, "
                   "geodesic %5°)")
                    .arg(QString::fromStdString(rr.segment), QString::fromStdString(rr.method))
                    .arg(rr.meanR, 0, 'f', 3)
                    .arg(rr.meanRmse, 0, 'f', 1)
                    .arg(rr.meanGeo, 0, 'f', 1);
        }
    }
    m_recommendation->setText(recommendation);
    m_table->resizeColumnsToContents();
}

QString formatTableCsv(const QTableWidget& table, const QString& corner) {
    QString out = corner;
    for (int c = 0; c < table.columnCount(); ++c) {
        out += QLatin1Char(',') + table.horizontalHeaderItem(c)->text();
    }
    out += QLatin1Char('\n');
    for (int r = 0; r < table.rowCount(); ++r) {
        out += table.verticalHeaderItem(r) ? table.verticalHeaderItem(r)->text() : QString();
        for (int c = 0; c < table.columnCount(); ++c) {
            out += QStringLiteral(",\"") +
                   (table.item(r, c) ? table.item(r, c)->text() : QString()) + QLatin1Char('"');
        }
        out += QLatin1Char('\n');
    }
    return out;
}

QString StatsPanel::toCsv() const {
    return formatTableCsv(*m_table, QStringLiteral("method"));
}

std::vector<const pipeline::StatRow*> findStatRows(const pipeline::CohortTables& tables,
                                                   int movement, int joint, int axis,
                                                   const std::vector<std::string>& rows) {
    std::vector<const pipeline::StatRow*> out;
    for (const std::string& name : rows) {
        for (const auto& s : tables.stats) {
            if (s.movement == movement && s.joint == joint && s.axis == axis && s.method == name) {
                out.push_back(&s);
            }
        }
    }
    return out;
}

namespace {

QString formatValue(double v, int decimals) {
    return std::isfinite(v) ? QString::number(v, 'f', decimals) : QStringLiteral("n/a");
}

QString formatWithCi(double v, double lo, double hi, int decimals) {
    if (!std::isfinite(v)) {
        return QStringLiteral("n/a");
    }
    return QStringLiteral("%1 [%2, %3]")
        .arg(formatValue(v, decimals), formatValue(lo, decimals), formatValue(hi, decimals));
}

// A horizontal line across [x0, x1].
PlotCurve makeLevel(const QString& name, const QColor& color, double x0, double x1, double y,
                    bool dashed) {
    return {name, color, {x0, x1}, {y, y}, {}, dashed};
}

} // namespace

AgreementPanel::AgreementPanel(QWidget* parent) : QWidget(parent) {
    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(6, 6, 6, 6);
    m_title = new QLabel;
    m_title->setWordWrap(true);
    layout->addWidget(m_title);
    // The plots above the table; the user moves the divider.
    auto* split = new QSplitter(Qt::Vertical);
    auto* plotArea = new QWidget;
    auto* plots = new QHBoxLayout(plotArea);
    plots->setContentsMargins(0, 0, 0, 0);
    auto* ba = new CurvePlot;
    ba->setTitle(tr("Bland–Altman of ROM per subject (Kinect − MB)"));
    // The y title short enough for the plot's height ("Kinect − MB" is in the plot's title).
    ba->setAxisTitles(tr("mean of Kinect and MB ROM (°)"), tr("K − MB (°)"));
    auto* spm = new CurvePlot;
    spm->setTitle(tr("SPM{t} of Kinect − MB"));
    spm->setAxisTitles(tr("% of movement"), tr("SPM{t}"));
    plots->addWidget(ba, 1);
    plots->addWidget(spm, 1);
    m_plots = {ba, spm};
    split->addWidget(plotArea);
    m_table = new QTableWidget;
    m_table->setEditTriggers(QAbstractItemView::NoEditTriggers);
    split->addWidget(m_table);
    split->setStretchFactor(0, 3);
    split->setStretchFactor(1, 1);
    layout->addWidget(split, 1);
}

void AgreementPanel::show(const pipeline::SessionData& d, const pipeline::CohortTables& tables,
                          int movement, int joint, int axis, const std::vector<std::string>& rows,
                          const std::vector<std::string>& selected) {
    const auto found = findStatRows(tables, movement, joint, axis, rows);
    AngleSource names; // only the selected row's methods, for the legends
    names.selected = selected;
    // One line of title (the plots keep the height); how to read them is the tooltip's.
    m_title->setText(
        tr("%1 — %2 %3: agreement of Kinect with MB over subjects")
            .arg(QString::fromStdString(d.movements[static_cast<size_t>(movement)].name))
            .arg(QString::fromStdString(d.model.joints[static_cast<size_t>(joint)].name))
            .arg(tr(kAxisLabels[axis])));
    m_title->setToolTip(tr("Bland–Altman: bias (line) and 95 % limits of agreement (dashed). "
                           "SPM{t}: ±t* at α = 0.05 (dashed), supra-threshold clusters shaded."));

    std::vector<PlotCurve> ba, spm;
    for (size_t i = 0; i < found.size(); ++i) {
        const pipeline::StatRow& s = *found[i];
        const QColor color = i == 0 ? QColor(150, 60, 160) : kOverlay[i % 8];
        const QString name = formatRowName(d, names, s.method, joint);
        PlotCurve pts{name, color, {}, {}, {}, false, true};
        for (size_t k = 0; k < s.romKinect.size() && k < s.romMb.size(); ++k) {
            pts.x.push_back(0.5 * (s.romKinect[k] + s.romMb[k]));
            pts.mean.push_back(s.romKinect[k] - s.romMb[k]);
        }
        if (!pts.x.empty() && std::isfinite(s.rom.bias)) {
            const auto [lo, hi] = std::minmax_element(pts.x.begin(), pts.x.end());
            ba.push_back(makeLevel({}, color, *lo, *hi, s.rom.bias, false));
            ba.push_back(makeLevel({}, color, *lo, *hi, s.rom.loaLow, true));
            ba.push_back(makeLevel({}, color, *lo, *hi, s.rom.loaHigh, true));
        }
        ba.push_back(std::move(pts));
        if (s.spm.t.empty()) {
            continue;
        }
        PlotCurve t{
            tr("%1 (t* = %2)").arg(name).arg(s.spm.threshold, 0, 'f', 2), color, {}, s.spm.t, {}};
        for (size_t q = 0; q < s.spm.t.size(); ++q) {
            t.x.push_back(static_cast<double>(q) * 100.0 / static_cast<double>(s.spm.t.size() - 1));
        }
        for (const SpmCluster& c : s.spm.clusters) {
            // The region between the threshold and the curve, its ends at the crossings.
            PlotCurve shade{{}, color, {}, {}, {}, false, false, true};
            const double u = c.sign * s.spm.threshold;
            auto add = [&](double x, double y) {
                shade.x.push_back(x);
                shade.mean.push_back(0.5 * (y + u));
                shade.sd.push_back(0.5 * std::abs(y - u));
            };
            add(c.start, u);
            for (size_t q = 0; q < s.spm.t.size(); ++q) {
                if (static_cast<double>(q) > c.start && static_cast<double>(q) < c.end) {
                    add(static_cast<double>(q), s.spm.t[q]);
                }
            }
            add(c.end, u);
            spm.push_back(std::move(shade));
        }
        spm.push_back(makeLevel({}, color, 0, 100, s.spm.threshold, true));
        spm.push_back(makeLevel({}, color, 0, 100, -s.spm.threshold, true));
        spm.push_back(std::move(t));
    }
    // Below 3 subjects the figures are n/a: the plots say so across their area instead of
    // showing a lone point or empty axes.
    int subjects = 0;
    for (const pipeline::StatRow* s : found) {
        subjects = std::max(subjects, s->r.n);
    }
    const QString na =
        subjects < 3 ? tr("n/a: fewer than 3 subjects (n = %1)").arg(subjects) : QString();
    m_plots[0]->setCurves(na.isEmpty() ? ba : std::vector<PlotCurve>{});
    m_plots[1]->setCurves(na.isEmpty() ? spm : std::vector<PlotCurve>{});
    m_plots[0]->setTitle(tr("Bland–Altman of ROM per subject (Kinect − MB)") +
                         (na.isEmpty() ? QString() : QStringLiteral(" — ") + na));
    m_plots[1]->setTitle(tr("SPM{t} of Kinect − MB") +
                         (na.isEmpty() ? QString() : QStringLiteral(" — ") + na));
    for (CurvePlot* plot : m_plots) {
        plot->setPlaceholder(na);
    }

    m_table->clear();
    m_table->setRowCount(static_cast<int>(found.size()));
    m_table->setColumnCount(7);
    m_table->setHorizontalHeaderLabels({tr("n"), tr("ICC(2,1) [95 % CI]"), tr("ICC(3,1) [95 % CI]"),
                                        tr("ROM bias [LoA] (°)"), tr("curve bias [LoA] (°)"),
                                        tr("SPM t*"), tr("SPM clusters (% of movement, p)")});
    for (size_t i = 0; i < found.size(); ++i) {
        const pipeline::StatRow& s = *found[i];
        const int r = static_cast<int>(i);
        m_table->setVerticalHeaderItem(r, new QTableWidgetItem(QString::fromStdString(s.method)));
        QString clusters;
        for (const SpmCluster& c : s.spm.clusters) {
            clusters += (clusters.isEmpty() ? QString() : QStringLiteral("; ")) +
                        QStringLiteral("%1–%2 (p %3)")
                            .arg(c.start, 0, 'f', 0)
                            .arg(c.end, 0, 'f', 0)
                            .arg(c.p < 0.001 ? QStringLiteral("< 0.001")
                                             : QStringLiteral("= ") + QString::number(c.p, 'f', 3));
        }
        if (clusters.isEmpty()) {
            clusters = s.spm.t.empty() ? QStringLiteral("n/a") : tr("none");
        }
        const QString cells[] = {
            QString::number(s.rom.n),
            formatWithCi(s.romIcc.icc21.value, s.romIcc.icc21.ciLow, s.romIcc.icc21.ciHigh, 2),
            formatWithCi(s.romIcc.icc31.value, s.romIcc.icc31.ciLow, s.romIcc.icc31.ciHigh, 2),
            formatWithCi(s.rom.bias, s.rom.loaLow, s.rom.loaHigh, 1),
            formatWithCi(s.pooled.bias, s.pooled.loaLow, s.pooled.loaHigh, 1),
            formatValue(s.spm.threshold, 2),
            clusters};
        for (int c = 0; c < 7; ++c) {
            m_table->setItem(r, c, new QTableWidgetItem(cells[c]));
        }
    }
    m_table->resizeColumnsToContents();
    // The rows shown up to about two (the report's one always) before the plots take the rest.
    int h = m_table->horizontalHeader()->sizeHint().height() + 2 * m_table->frameWidth() + 2;
    for (int r = 0; r < m_table->rowCount(); ++r) {
        h += m_table->rowHeight(r);
    }
    m_table->setMinimumHeight(std::min(h, 100)); // more rows scroll: the plots keep their height
}

QString AgreementPanel::toCsv() const {
    return formatTableCsv(*m_table, QStringLiteral("method"));
}

} // namespace kinframe::widgets
