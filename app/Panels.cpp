#include "Panels.h"

#include "kinframe/pipeline/exports.h"
#include "kinframe/pipeline/session_data.h"
#include "kinframe/widgets/CurvePlot.h"

#include <QComboBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QListWidget>
#include <QPushButton>
#include <QTableWidget>
#include <QVBoxLayout>

#include <cmath>

namespace kinframe::app {

namespace {
const char* const kAxisLabels[3] = {"about ξ (flexion/extension)", "about ζ (int./ext. rotation)",
                                    "about η (abduction/adduction)"};

int analysedJoint(const SessionController& c, int trial) {
    const auto* d = c.getData();
    const auto& mv =
        d->movements[static_cast<size_t>(d->trials[static_cast<size_t>(trial)].movementIndex)];
    return d->model.findJoint(mv.joint).value_or(0);
}

void fillJoints(QComboBox* box, const SessionController& c) {
    box->clear();
    box->addItem(QObject::tr("analysed joint"), -1);
    for (size_t j = 0; j < c.getData()->model.joints.size(); ++j) {
        box->addItem(QString::fromStdString(c.getData()->model.joints[j].name),
                     static_cast<int>(j));
    }
}
} // namespace

// --- Sync --------------------------------------------------------------------------------------

SyncTab::SyncTab(SessionController* c, QWidget* parent) : QWidget(parent), m_c(c) {
    auto* layout = new QVBoxLayout(this);
    auto* bar = new QHBoxLayout;
    auto* detect = new QPushButton(tr("Auto-detect events"));
    m_choice = new QLabel;
    m_override = new QComboBox;
    m_override->addItems({tr("Kinect: automatic choice"), tr("Kinect 1"), tr("Kinect 2")});
    bar->addWidget(detect);
    bar->addWidget(m_choice, 1);
    bar->addWidget(m_override);
    layout->addLayout(bar);
    auto* plots = new QHBoxLayout;
    for (int s = 0; s < 3; ++s) {
        auto* p = new widgets::CurvePlot;
        p->setAxisTitles(tr("time (s, own clock)"), tr("position (m)"));
        connect(p, &widgets::CurvePlot::eventMoved, this,
                [this, s](int i, double x) { onEventMoved(s, i, x); });
        plots->addWidget(p);
        m_plots.push_back(p);
    }
    layout->addLayout(plots, 1);
    connect(detect, &QPushButton::clicked, this, &SyncTab::autoDetect);
    connect(m_override, qOverload<int>(&QComboBox::activated), this, &SyncTab::overrideKinect);
}

void SyncTab::showTrial(int trial) {
    m_trial = trial;
    const auto* d = m_c->getData();
    if (d == nullptr || trial < 0) {
        return;
    }
    const auto traces = makeSyncTraces(*m_c, static_cast<size_t>(trial));
    for (size_t i = 0; i < m_plots.size(); ++i) {
        m_plots[i]->setVisible(i < traces.size());
        if (i >= traces.size()) {
            continue;
        }
        const auto& tr = traces[i];
        m_plots[i]->setTitle(tr.name);
        m_plots[i]->setCurves({{tr.name,
                                i == 0 ? QColor(110, 110, 115) : QColor(230, 130, 30),
                                tr.t,
                                tr.v,
                                {},
                                false}});
        m_plots[i]->setEventLines({tr.startS, tr.endS}, true);
    }
    const auto& t = d->trials[static_cast<size_t>(trial)];
    QString corr;
    for (size_t k = 0; k < t.kinectCorrelation.size(); ++k) {
        corr += tr("  Kinect %1: r = %2").arg(k + 1).arg(t.kinectCorrelation[k], 0, 'f', 3);
    }
    m_choice->setText(tr("Chosen: Kinect %1%2 · events %3%4")
                          .arg(t.chosenKinect + 1)
                          .arg(t.choiceOverridden ? tr(" (override)") : QString())
                          .arg(t.eventsAuto ? tr("proposed automatically") : tr("marked"))
                          .arg(corr));
    const auto it = m_c->getEdits().kinectChoice.find(t.key);
    m_override->setCurrentIndex(
        it == m_c->getEdits().kinectChoice.end() ? 0 : (it->second == "kinect1" ? 1 : 2));
}

void SyncTab::onEventMoved(int stream, int index, double x) {
    const auto* d = m_c->getData();
    if (d == nullptr || m_trial < 0) {
        return;
    }
    const auto& t = d->trials[static_cast<size_t>(m_trial)];
    io::Edits e = m_c->getEdits();
    io::TrialEvents ev;
    ev.mb = t.mbEvents;
    ev.kinect1 =
        t.kinectEvents.size() > 0 ? std::optional<EventPair>(t.kinectEvents[0]) : std::nullopt;
    ev.kinect2 =
        t.kinectEvents.size() > 1 ? std::optional<EventPair>(t.kinectEvents[1]) : std::nullopt;
    ev.source = "manual";
    std::optional<EventPair>& target = stream == 0 ? ev.mb : stream == 1 ? ev.kinect1 : ev.kinect2;
    if (!target) {
        return;
    }
    (index == 0 ? target->startS : target->endS) = x;
    if (!(target->endS > target->startS + 0.05)) {
        showTrial(m_trial); // refuse an end before the start: redraw the old lines
        return;
    }
    e.events[t.key] = ev;
    m_c->applyEdits(e, tr("Move %1 event of %2")
                           .arg(index == 0 ? tr("start") : tr("end"))
                           .arg(QString::fromStdString(t.key)));
}

void SyncTab::autoDetect() {
    const auto* d = m_c->getData();
    if (d == nullptr || m_trial < 0) {
        return;
    }
    io::Edits e = m_c->getEdits();
    e.events.erase(d->trials[static_cast<size_t>(m_trial)].key); // absent events are proposed
    m_c->applyEdits(e, tr("Auto-detect events"));
}

void SyncTab::overrideKinect(int index) {
    const auto* d = m_c->getData();
    if (d == nullptr || m_trial < 0) {
        return;
    }
    io::Edits e = m_c->getEdits();
    const std::string key = d->trials[static_cast<size_t>(m_trial)].key;
    if (index == 0) {
        e.kinectChoice.erase(key);
    } else {
        e.kinectChoice[key] = index == 1 ? "kinect1" : "kinect2";
    }
    m_c->applyEdits(e, tr("Choose the Kinect of %1").arg(QString::fromStdString(key)));
}

// --- Angles ------------------------------------------------------------------------------------

AnglesTab::AnglesTab(SessionController* c, QWidget* parent) : QWidget(parent), m_c(c) {
    auto* layout = new QHBoxLayout(this);
    auto* side = new QVBoxLayout;
    m_scope = new QComboBox;
    m_scope->addItems({tr("Cohort"), tr("Subject"), tr("Trial")});
    m_joint = new QComboBox;
    m_overlay = new QListWidget;
    m_overlay->setToolTip(
        tr("The first checked method is drawn with its band; others are overlaid"));
    for (const auto& r : pipeline::kMethodRows) {
        auto* item = new QListWidgetItem(QString::fromStdString(r), m_overlay);
        item->setCheckState(r == "selected" ? Qt::Checked : Qt::Unchecked);
    }
    side->addWidget(new QLabel(tr("Scope")));
    side->addWidget(m_scope);
    side->addWidget(new QLabel(tr("Joint")));
    side->addWidget(m_joint);
    side->addWidget(new QLabel(tr("Kinect methods")));
    side->addWidget(m_overlay, 1);
    layout->addLayout(side);
    for (int a = 0; a < 3; ++a) {
        auto* p = new widgets::CurvePlot;
        p->setTitle(tr(kAxisLabels[a]));
        p->setAxisTitles(tr("% of movement"), tr("angle (°)"));
        layout->addWidget(p, 1);
        m_plots.push_back(p);
    }
    connect(m_scope, qOverload<int>(&QComboBox::currentIndexChanged), this, &AnglesTab::refresh);
    connect(m_joint, qOverload<int>(&QComboBox::currentIndexChanged), this, &AnglesTab::refresh);
    connect(m_overlay, &QListWidget::itemChanged, this, &AnglesTab::refresh);
}

void AnglesTab::showTrial(int trial) {
    m_trial = trial;
    if (m_joint->count() == 0 && m_c->getData() != nullptr) {
        const QSignalBlocker block(m_joint);
        fillJoints(m_joint, *m_c);
    }
    refresh();
}

void AnglesTab::refresh() {
    if (m_c->getData() == nullptr || m_trial < 0) {
        return;
    }
    std::vector<std::string> rows;
    for (int i = 0; i < m_overlay->count(); ++i) {
        if (m_overlay->item(i)->checkState() == Qt::Checked) {
            rows.push_back(m_overlay->item(i)->text().toStdString());
        }
    }
    const int joint = m_joint->currentData().toInt() < 0 ? analysedJoint(*m_c, m_trial)
                                                         : m_joint->currentData().toInt();
    for (int a = 0; a < 3; ++a) {
        m_plots[static_cast<size_t>(a)]->setCurves(
            makeAngleCurves(*m_c, static_cast<size_t>(m_trial),
                            static_cast<Scope>(m_scope->currentIndex()), joint, a, rows));
    }
}

// --- Statistics --------------------------------------------------------------------------------

StatsTab::StatsTab(SessionController* c, QWidget* parent) : QWidget(parent), m_c(c) {
    auto* layout = new QVBoxLayout(this);
    auto* bar = new QHBoxLayout;
    m_title = new QLabel;
    m_joint = new QComboBox;
    bar->addWidget(m_title, 1);
    bar->addWidget(new QLabel(tr("Joint")));
    bar->addWidget(m_joint);
    layout->addLayout(bar);
    m_table = new QTableWidget;
    m_table->setEditTriggers(QAbstractItemView::NoEditTriggers);
    layout->addWidget(m_table, 1);
    connect(m_joint, qOverload<int>(&QComboBox::currentIndexChanged), this, &StatsTab::refresh);
}

void StatsTab::showTrial(int trial) {
    m_trial = trial;
    if (m_joint->count() == 0 && m_c->getData() != nullptr) {
        const QSignalBlocker block(m_joint);
        fillJoints(m_joint, *m_c);
    }
    refresh();
}

void StatsTab::refresh() {
    const auto* d = m_c->getData();
    if (d == nullptr || m_trial < 0) {
        return;
    }
    const auto& t = d->trials[static_cast<size_t>(m_trial)];
    const int joint = m_joint->currentData().toInt() < 0 ? analysedJoint(*m_c, m_trial)
                                                         : m_joint->currentData().toInt();
    m_title->setText(
        tr("%1 — %2: Pearson r and RMSE (°), mean ± SD over subjects")
            .arg(QString::fromStdString(d->movements[static_cast<size_t>(t.movementIndex)].name))
            .arg(QString::fromStdString(d->model.joints[static_cast<size_t>(joint)].name)));
    const auto& rows = pipeline::kMethodRows;
    m_table->clear();
    m_table->setRowCount(static_cast<int>(rows.size()));
    m_table->setColumnCount(7);
    m_table->setHorizontalHeaderLabels(
        {tr("r ξ"), tr("r ζ"), tr("r η"), tr("RMSE ξ"), tr("RMSE ζ"), tr("RMSE η"), tr("n")});
    std::array<double, 3> bestR{-2, -2, -2};
    std::array<int, 3> bestRow{-1, -1, -1};
    for (const auto& s : m_c->getSnapshot().tables.stats) {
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
        m_table->setItem(
            r, 3 + s.axis,
            new QTableWidgetItem(QString::fromStdString(pipeline::formatMeanSd(s.rmse, 1))));
        m_table->setItem(r, 6, new QTableWidgetItem(QString::number(s.r.n)));
        if (s.method != "selected" && std::isfinite(s.r.mean) &&
            s.r.mean > bestR[static_cast<size_t>(s.axis)]) {
            bestR[static_cast<size_t>(s.axis)] = s.r.mean;
            bestRow[static_cast<size_t>(s.axis)] = r;
        }
    }
    for (int a = 0; a < 3; ++a) {
        if (auto* item = bestRow[static_cast<size_t>(a)] >= 0
                             ? m_table->item(bestRow[static_cast<size_t>(a)], a)
                             : nullptr) {
            item->setBackground(getAxisColor(a).lighter(170));
            QFont f = item->font();
            f.setBold(true);
            item->setFont(f);
        }
    }
    m_table->resizeColumnsToContents();
}

QString StatsTab::toCsv() const {
    QString out = QStringLiteral("method");
    for (int c = 0; c < m_table->columnCount(); ++c) {
        out += QLatin1Char(',') + m_table->horizontalHeaderItem(c)->text();
    }
    out += QLatin1Char('\n');
    for (int r = 0; r < m_table->rowCount(); ++r) {
        out += m_table->verticalHeaderItem(r) ? m_table->verticalHeaderItem(r)->text() : QString();
        for (int c = 0; c < m_table->columnCount(); ++c) {
            out += QStringLiteral(",\"") +
                   (m_table->item(r, c) ? m_table->item(r, c)->text() : QString()) +
                   QLatin1Char('"');
        }
        out += QLatin1Char('\n');
    }
    return out;
}

// --- Quality -----------------------------------------------------------------------------------

QualityTab::QualityTab(SessionController* c, QWidget* parent) : QWidget(parent), m_c(c) {
    auto* layout = new QVBoxLayout(this);
    m_table = new QTableWidget;
    m_table->setEditTriggers(QAbstractItemView::NoEditTriggers);
    layout->addWidget(m_table);
}

void QualityTab::refresh() {
    const auto* d = m_c->getData();
    if (d == nullptr) {
        return;
    }
    const auto& snap = m_c->getSnapshot();
    m_table->clear();
    m_table->setRowCount(static_cast<int>(d->trials.size()));
    m_table->setColumnCount(9);
    m_table->setHorizontalHeaderLabels({tr("trial"), tr("MB filled"), tr("Kinect filled"),
                                        tr("inferred"), tr("long gaps"), tr("ill-conditioned"),
                                        tr("branch switches"), tr("gimbal"), tr("warnings")});
    for (size_t i = 0; i < d->trials.size(); ++i) {
        const auto& t = d->trials[i];
        const int r = static_cast<int>(i);
        const auto& q = i < snap.kinectQuality.size() ? snap.kinectQuality[i] : FrameQuality{};
        QString warnings;
        for (const auto& w : t.quality.warnings) {
            warnings += QString::fromStdString(w) + QStringLiteral("; ");
        }
        for (const auto& g : t.quality.longGaps) {
            warnings += QString::fromStdString(g) + QStringLiteral("; ");
        }
        const QString cells[] = {QString::fromStdString(t.key),
                                 QString::number(t.quality.mbSamplesFilled),
                                 QString::number(t.quality.kinectSamplesFilled),
                                 QString::number(t.quality.kinectInferred),
                                 QString::number(t.quality.longGaps.size()),
                                 QString::number(q.illConditioned),
                                 QString::number(q.branchSwitches),
                                 QString::number(i < snap.mbGimbal.size() ? snap.mbGimbal[i] : 0),
                                 warnings};
        for (int c = 0; c < 9; ++c) {
            m_table->setItem(r, c, new QTableWidgetItem(cells[c]));
        }
    }
    m_table->resizeColumnsToContents();
}

} // namespace kinframe::app
