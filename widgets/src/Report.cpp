#include "kinframe/widgets/Report.h"

#include "kinframe/io/skeleton.h"

#include "kinframe/pipeline/exports.h"
#include "kinframe/util/files.h"
#include "kinframe/version.h"
#include "kinframe/widgets/CurvePlot.h"

#include <QAbstractScrollArea>
#include <QAbstractTextDocumentLayout>
#include <QApplication>
#include <QBuffer>
#include <QDateTime>
#include <QHeaderView>
#include <QPageSize>
#include <QPainter>
#include <QPdfWriter>
#include <QSplitter>
#include <QSplitterHandle>
#include <QTableWidget>
#include <QTextDocument>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <memory>

namespace kinframe::widgets {

namespace {

// A4 in points; the writer's resolution is 72 dpi so that painter units are points.
constexpr double kPageW = 595.0, kPageH = 842.0, kMargin = 36.0;
constexpr double kContentW = kPageW - 2 * kMargin;
// Widgets are laid out at this many pixels per point, then scaled down onto the page.
constexpr double kWidgetScale = 1.8;

QString esc(const std::string& s) {
    return QString::fromStdString(s).toHtmlEscaped();
}

QString fixed(double v, int decimals) {
    return std::isfinite(v) ? QString::number(v, 'f', decimals) : QStringLiteral("n/a");
}

// Lays a top-level widget out offscreen at size (points), scroll bars off: paper shows all.
void layOut(QWidget& w, const QSizeF& size) {
    w.setAttribute(Qt::WA_DontShowOnScreen);
    for (auto* area : w.findChildren<QAbstractScrollArea*>()) {
        area->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
        area->setVerticalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
    }
    // A splitter's handle is a control of the screen (its grip's dots), not of paper.
    for (auto* split : w.findChildren<QSplitter*>()) {
        split->setHandleWidth(0);
        for (int i = 0; i < split->count(); ++i) {
            split->handle(i)->setVisible(false);
        }
    }
    w.resize(static_cast<int>(size.width() * kWidgetScale),
             static_cast<int>(size.height() * kWidgetScale));
    w.show();
    QApplication::processEvents();
}

// Draws a laid-out widget (or one of its children) into rect, scaled to points.
void paintWidget(QPainter& p, QWidget& w, const QRectF& rect) {
    p.save();
    p.translate(rect.topLeft());
    p.scale(1.0 / kWidgetScale, 1.0 / kWidgetScale);
    w.render(&p, QPoint(), QRegion(), QWidget::DrawChildren);
    p.restore();
}

void drawWidget(QPainter& p, QWidget& w, const QRectF& rect) {
    layOut(w, rect.size());
    paintWidget(p, w, rect);
}

// HTML drawn into a rectangle; returns the height it took.
double drawHtml(QPainter& p, const QString& html, const QPointF& at, double width) {
    QTextDocument doc;
    // Laid out with the metrics of the page it is drawn on: laid out for the screen (96 dpi)
    // and drawn at the PDF's 72, words outgrew their cells ("recommen ded") and the margins.
    doc.documentLayout()->setPaintDevice(p.device());
    doc.setDefaultFont(QFont(QStringLiteral("DejaVu Sans"), 9));
    doc.setHtml(html);
    doc.setTextWidth(width);
    p.save();
    p.translate(at);
    doc.drawContents(&p);
    p.restore();
    return doc.size().height();
}

QString settingsHtml(const pipeline::SessionData& d, const io::Edits& edits,
                     const ReportOptions& o) {
    size_t excluded = 0;
    for (const auto& t : d.trials) {
        excluded += t.excluded ? 1 : 0;
    }
    QString movements;
    for (const auto& m : d.movements) {
        movements += (movements.isEmpty() ? QString() : QStringLiteral(", ")) + esc(m.name);
    }
    QString html = QStringLiteral("<h2>KinFrame report — %1</h2>").arg(esc(d.session.name));
    html += QStringLiteral("<p>%1<br>KinFrame %2 · %3</p>")
                .arg(esc(d.session.folder), QString::fromLatin1(kVersion),
                     QDateTime::currentDateTime().toString(QStringLiteral("yyyy-MM-dd HH:mm")));
    html += QStringLiteral("<h3>Session</h3><table cellspacing=0 cellpadding=2>");
    auto row = [&html](const QString& k, const QString& v) {
        html += QStringLiteral("<tr><td><b>%1</b></td><td>%2</td></tr>").arg(k, v);
    };
    if (d.session.tracker != "kinect_v2") {
        row(QObject::tr("Markerless device"),
            QObject::tr("%1 (tracker %2; the files' kinect1, kinect2 are its two streams)")
                .arg(esc(io::getTrackerDeviceName(d.session.tracker)), esc(d.session.tracker)));
    }
    row(QObject::tr("Subjects"), QString::number(d.subjects.size()));
    row(QObject::tr("Trials"), QObject::tr("%1 (%2 excluded)").arg(d.trials.size()).arg(excluded));
    row(QObject::tr("Movements"), movements);
    row(QObject::tr("Curves"), o.subject.empty()
                                   ? QObject::tr("cohort: mean ± SD over subjects")
                                   : QObject::tr("subject %1: mean ± SD over its repetitions "
                                                 "(statistics over the cohort)")
                                         .arg(esc(o.subject)));
    html += QStringLiteral("</table><h3>Settings</h3><table cellspacing=0 cellpadding=2>");
    row(QObject::tr("Euler sequence"), esc(edits.settings.euler));
    {
        // The data's processing as run: the filter and its parameters, the cluster fit.
        const io::Settings& st = edits.settings;
        row(QObject::tr("Filter"),
            st.filter == "butterworth"
                ? QObject::tr("Butterworth, cut-off %1")
                      .arg(st.butterworthCutoffHz > 0
                               ? QObject::tr("%1 Hz").arg(st.butterworthCutoffHz)
                               : QObject::tr("by residual analysis (auto)"))
                : QObject::tr("wavelet %1, marker level %2, Kinect level %3")
                      .arg(esc(st.wavelet))
                      .arg(st.mbLevel)
                      .arg(st.kinectLevel));
        row(QObject::tr("Cluster fit"), esc(st.clusterFit));
        row(QObject::tr("KS twist repair"),
            st.ksTwistRepair ? QObject::tr("on") : QObject::tr("off"));
    }
    row(QObject::tr("SD band"), edits.settings.band == BandMode::Thesis
                                    ? QObject::tr("mean of the subjects' SD curves (thesis)")
                                    : QObject::tr("SD of the subject means"));
    QString methods;
    for (const auto& s : d.model.segments) {
        const SegmentSettings ss = edits.getSegmentSettings(s.name);
        methods += QStringLiteral("%1: %2%3")
                       .arg(esc(s.name), QString::fromLatin1(toString(ss.method).data()),
                            ss.align == AlignMode::Off
                                ? QString()
                                : QStringLiteral(" (align %1)").arg(toString(ss.align).data())) +
                   QStringLiteral("; ");
    }
    row(QObject::tr("Methods selected"), methods);
    row(QObject::tr("Learned model (LM)"),
        edits.settings.learnedModel.empty()
            ? QObject::tr("none")
            : esc(std::filesystem::path(edits.settings.learnedModel).filename().string()));
    html += QStringLiteral("</table>");
    return html;
}

QString recommendationHtml(const pipeline::SessionData& d, const pipeline::CohortTables& t,
                           const io::Edits& edits) {
    QString html = QObject::tr(
        "<h3>Recommendation per segment</h3><p>The methods of all segments chosen together over "
        "the kinematic tree: the lowest sum, over the joints where the reference moves at least "
        "10°, of each joint's score (the mean geodesic error of the pair of methods plus the "
        "RMSE on the movement's primary axis, °); scores within 1° count as equal. Score: the "
        "segment's share of that sum with each segment below at its best. Chosen in: the share "
        "of 200 bootstrap resamples of the subjects that choose the same method. Where no "
        "method agrees (a mean geodesic error above 60°) the selected method is kept; "
        "ranking.csv says why.</p>");
    html +=
        // Each column as wide as its longest word ("recommended" whole); the runner-up wraps.
        QStringLiteral("<div style=\"font-size:8pt\"><table border=1 cellspacing=0 "
                       "cellpadding=3 width=100%><tr>"
                       "<th width=\"11%\">segment</th><th width=\"12%\">joint</th>"
                       "<th width=\"14%\">recommended</th><th width=\"7%\">r</th>"
                       "<th width=\"9%\">RMSE (°)</th><th width=\"10%\">geodesic (°)</th>"
                       "<th width=\"9%\">score (°)</th><th width=\"9%\">chosen in</th>"
                       "<th width=\"19%\">runner-up (score)</th></tr>");
    std::map<std::string, std::vector<const pipeline::RankingRow*>> bySegment;
    for (const auto& r : t.ranking) {
        if (r.movement.empty()) {
            bySegment[r.segment].push_back(&r);
        }
    }
    for (const auto& s : d.model.segments) {
        const auto it = bySegment.find(s.name);
        if (it == bySegment.end()) {
            continue;
        }
        const pipeline::RankingRow* best = nullptr;
        const pipeline::RankingRow* second = nullptr;
        // The chosen method (the first of rank 1 when none is marked), then the runner-up:
        // the lowest score of the others.
        for (const auto* r : it->second) {
            if (r->recommended || (best == nullptr && r->rank == 1)) {
                best = r;
            }
        }
        for (const auto* r : it->second) {
            if (r != best && std::isfinite(r->score) &&
                (second == nullptr || r->score < second->score)) {
                second = r;
            }
        }
        if (best == nullptr) {
            continue;
        }
        // No method agrees (a mean geodesic error above 60°): none is recommended, the best
        // is shown as the runner-up is.
        const bool none =
            !best->recommended && best->note.find("no method agrees") != std::string::npos;
        const QString chosen =
            none ? QObject::tr("none agrees (%1 kept)")
                       .arg(QString::fromLatin1(
                           toString(edits.getSegmentSettings(s.name).method).data()))
                 : QStringLiteral("<b>%1</b>").arg(esc(best->method));
        const QString wins =
            std::isfinite(best->bootstrapWins)
                ? QStringLiteral("%1 %").arg(100.0 * best->bootstrapWins, 0, 'f', 0)
                : QStringLiteral("—");
        html +=
            QStringLiteral("<tr><td>%1</td><td>%2</td><td>%3</td><td>%4</td><td>%5</td>"
                           "<td>%6</td><td>%7</td><td>%8</td><td>%9</td></tr>")
                .arg(
                    esc(s.name), esc(best->joint), chosen, fixed(best->meanR, 3),
                    fixed(best->meanRmse, 1), fixed(best->meanGeo, 1), fixed(best->score, 1), wins,
                    none
                        ? QObject::tr("best: %1 (%2)").arg(esc(best->method), fixed(best->score, 1))
                    : second == nullptr ? QStringLiteral("—")
                                        : QStringLiteral("%1 (%2)").arg(esc(second->method),
                                                                        fixed(second->score, 1)));
    }
    html += QStringLiteral("</table></div>");
    return html;
}

// The trial that stands for a movement (and subject) on its page.
std::optional<size_t> findPageTrial(const pipeline::SessionData& d, int movement,
                                    const std::string& subject) {
    for (size_t i = 0; i < d.trials.size(); ++i) {
        const auto& t = d.trials[i];
        if (t.movementIndex == movement && !t.excluded &&
            (subject.empty() || t.subject == subject)) {
            return i;
        }
    }
    return std::nullopt;
}

} // namespace

AngleSource makeAnalysisAngleSource(const pipeline::Analysis& analysis) {
    AngleSource s;
    s.mb = [&analysis](size_t t) { return &analysis.getMbAngles(t); };
    // The analysis keeps each series it computes (in its cache) while it lives.
    s.kinect = [&analysis](size_t t, const std::string& row,
                           int joint) -> const std::vector<double>* {
        return joint < 0 ? nullptr
                         : analysis.getJointSeries(t, row, static_cast<size_t>(joint)).get();
    };
    for (const SegmentSettings& seg : analysis.getSettings().selected) {
        s.selected.emplace_back(toString(seg.method));
    }
    return s;
}

Result<std::vector<ReportFigure>> writeReport(const pipeline::SessionData& d,
                                              const pipeline::CohortTables& tables,
                                              const AngleSource& source, const io::Edits& edits,
                                              const ReportOptions& o,
                                              const std::function<bool(int, int)>& progress) {
    std::vector<int> movements;
    for (size_t m = 0; m < d.movements.size(); ++m) {
        if ((o.movement.empty() || d.movements[m].id == o.movement) &&
            findPageTrial(d, static_cast<int>(m), o.subject)) {
            movements.push_back(static_cast<int>(m));
        }
    }
    if (!o.subject.empty() && std::none_of(d.subjects.begin(), d.subjects.end(),
                                           [&](const auto& s) { return s.id == o.subject; })) {
        return makeError("no subject " + o.subject + " in the session", d.session.folder);
    }
    if (movements.empty()) {
        return makeError("no trial of " + (o.movement.empty() ? "any movement" : o.movement) +
                             (o.subject.empty() ? "" : " for " + o.subject) + " to report",
                         d.session.folder);
    }
    QBuffer buffer;
    buffer.open(QIODevice::WriteOnly);
    QPdfWriter pdf(&buffer);
    pdf.setPageSize(QPageSize(QPageSize::A4));
    pdf.setPageMargins(QMarginsF(0, 0, 0, 0));
    pdf.setResolution(72);
    pdf.setTitle(QStringLiteral("KinFrame report — ") + QString::fromStdString(d.session.name));
    pdf.setCreator(QStringLiteral("KinFrame ") + QString::fromLatin1(kVersion));
    QPainter p(&pdf);
    std::vector<ReportFigure> figures;
    // One page per movement and joint it analyses (its knees and its left side too), in the
    // movement's order of joints.
    std::vector<std::pair<int, int>> pages;
    for (const int m : movements) {
        for (const std::string& name : d.movements[static_cast<size_t>(m)].joints) {
            if (const auto j = d.model.findJoint(name)) {
                pages.emplace_back(m, *j);
            }
        }
    }
    const int total = 1 + static_cast<int>(pages.size());
    auto footer = [&](int page) {
        p.setFont(QFont(QStringLiteral("DejaVu Sans"), 7));
        p.setPen(QColor(110, 110, 110));
        p.drawText(QRectF(kMargin, kPageH - 28, kContentW, 14), Qt::AlignRight,
                   QObject::tr("KinFrame · %1 · page %2 of %3")
                       .arg(QString::fromStdString(d.session.name))
                       .arg(page + 1)
                       .arg(total));
        p.setPen(Qt::black);
    };

    // Page 1: the session, its settings and the recommendation.
    if (progress && !progress(0, total)) {
        p.end();
        return makeError("report cancelled", o.out);
    }
    double y = kMargin;
    const QRectF settingsTop(kMargin, y, kContentW, 0);
    y += drawHtml(p, settingsHtml(d, edits, o), {kMargin, y}, kContentW);
    figures.push_back({0, QStringLiteral("session and settings"),
                       QRectF(settingsTop.topLeft(), QPointF(kPageW - kMargin, y))});
    const double recTop = y + 6;
    y = recTop + drawHtml(p, recommendationHtml(d, tables, edits), {kMargin, recTop}, kContentW);
    figures.push_back({0, QStringLiteral("recommendation"),
                       QRectF(QPointF(kMargin, recTop), QPointF(kPageW - kMargin, y))});
    footer(0);

    for (size_t i = 0; i < pages.size(); ++i) {
        const int page = static_cast<int>(i) + 1;
        if (progress && !progress(page, total)) {
            p.end();
            return makeError("report cancelled", o.out);
        }
        pdf.newPage();
        const auto [m, joint] = pages[i];
        const size_t trial = *findPageTrial(d, m, o.subject);
        const auto& mv = d.movements[static_cast<size_t>(m)];
        y = kMargin;
        y += drawHtml(p,
                      QStringLiteral("<h2>%1 — %2</h2><p>%3, MB (grey) against the selected "
                                     "method, mean ± SD; the geodesic error is the angle "
                                     "between the two systems' joint rotations.</p>")
                          .arg(esc(mv.name), esc(d.model.joints[static_cast<size_t>(joint)].name),
                               o.subject.empty() ? QObject::tr("Cohort")
                                                 : QObject::tr("Subject %1").arg(esc(o.subject))),
                      {kMargin, y}, kContentW);
        // The three axes and the geodesic error, two by two.
        AnglePlots angles;
        angles.show(d, tables, source, edits.settings.band, trial,
                    o.subject.empty() ? pipeline::Scope::Cohort : pipeline::Scope::Subject, joint,
                    {"selected"});
        // Laid out as one row of four plots of the size each gets, then drawn two by two.
        const double plotW = kContentW / 2, plotH = 150;
        layOut(angles, QSizeF(4 * plotW, plotH));
        const char* const names[] = {"angles xi", "angles zeta", "angles eta", "geodesic error"};
        for (size_t k = 0; k < angles.getPlots().size() && k < 4; ++k) {
            const QRectF r(kMargin + static_cast<double>(k % 2) * plotW,
                           y + static_cast<double>(k / 2) * plotH, plotW - 4, plotH - 4);
            paintWidget(p, *angles.getPlots()[k], r);
            figures.push_back({page, QString::fromLatin1(names[k]), r});
        }
        y += 2 * plotH + 4;
        StatsPanel stats;
        stats.show(d, tables, trial, joint);
        // As tall as its rows need (LM, IK and selected below the fixed methods), laid out
        // once at the page's width to measure them.
        layOut(stats, QSizeF(kContentW, 600));
        const QTableWidget* table = stats.getTable();
        const int tableNeeds = table->horizontalHeader()->height() +
                               table->verticalHeader()->length() + 2 * table->frameWidth();
        const double statsH =
            static_cast<double>(stats.height() - table->height() + tableNeeds) / kWidgetScale;
        const QRectF statsRect(kMargin, y, kContentW, statsH);
        drawWidget(p, stats, statsRect);
        figures.push_back({page, QStringLiteral("statistics table"), statsRect});
        y += statsRect.height() + 4;
        AgreementPanel agreement;
        // About the movement's primary axis (m07's is η, not ξ).
        agreement.show(d, tables, m, joint, std::clamp(mv.primaryAxis, 0, 2), {"selected"},
                       source.selected);
        const QRectF agreementRect(kMargin, y, kContentW, kPageH - 34 - y);
        drawWidget(p, agreement, agreementRect);
        figures.push_back({page, QStringLiteral("agreement"), agreementRect});
        footer(page);
    }
    p.end();
    buffer.close();
    if (auto st = util::writeFileAtomically(
            o.out,
            std::string_view(buffer.data().constData(), static_cast<size_t>(buffer.data().size())));
        !st) {
        return st.error();
    }
    return figures;
}

} // namespace kinframe::widgets
