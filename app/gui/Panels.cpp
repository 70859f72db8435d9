#include "Panels.h"

#include "kinframe/io/skeleton.h"

#include "kinframe/pipeline/exports.h"
#include "kinframe/pipeline/session_data.h"
#include "kinframe/widgets/CurvePlot.h"
#include "kinframe/widgets/Panels.h"

#include <QComboBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QListWidget>
#include <QPushButton>
#include <QTableWidget>
#include <QVBoxLayout>

#include <array>

#include <algorithm>
#include <cmath>

namespace kinframe::app {

namespace {
int analysedJoint(const SessionController& c, int trial) {
    return widgets::getAnalysedJoint(*c.getData(), static_cast<size_t>(trial));
}

// The joints the trial's movement analyses (a joint it does not analyse has no curves to draw),
// after "analysed joint"; the choice is kept where the new movement analyses it too.
void fillJoints(QComboBox* box, const SessionController& c, int trial) {
    const auto* d = c.getData();
    const int was = box->currentData().isValid() ? box->currentData().toInt() : -1;
    box->clear();
    box->addItem(QObject::tr("analysed joint"), -1);
    if (d == nullptr || trial < 0 || static_cast<size_t>(trial) >= d->trials.size()) {
        return;
    }
    const auto& mv =
        d->movements[static_cast<size_t>(d->trials[static_cast<size_t>(trial)].movementIndex)];
    for (const std::string& name : mv.joints) {
        if (const auto j = d->model.findJoint(name)) {
            box->addItem(QString::fromStdString(name), *j);
        }
    }
    const int at = box->findData(was);
    box->setCurrentIndex(at >= 0 ? at : 0);
}
// The method rows as a checkable list, "selected" checked.
QListWidget* makeMethodList(const QString& tip) {
    auto* list = new QListWidget;
    list->setToolTip(tip);
    for (const auto& r : pipeline::kMethodRows) {
        auto* item = new QListWidgetItem(QString::fromStdString(r), list);
        item->setCheckState(r == "selected" ? Qt::Checked : Qt::Unchecked);
    }
    return list;
}

std::vector<std::string> getCheckedRows(const QListWidget* list) {
    std::vector<std::string> rows;
    for (int i = 0; i < list->count(); ++i) {
        if (list->item(i)->checkState() == Qt::Checked) {
            rows.push_back(list->item(i)->text().toStdString());
        }
    }
    return rows;
}

// A side column of labelled controls, then the list filling the rest.
QVBoxLayout* makeSideColumn(const std::vector<std::pair<QString, QWidget*>>& controls,
                            QListWidget* list) {
    auto* side = new QVBoxLayout;
    for (const auto& [label, w] : controls) {
        side->addWidget(new QLabel(label));
        side->addWidget(w);
    }
    side->addWidget(new QLabel(QObject::tr("Kinect methods")));
    side->addWidget(list, 1);
    return side;
}

// The joint in the box, or the trial's analysed joint.
int chosenJoint(const QComboBox* box, const SessionController& c, int trial) {
    return box->currentData().toInt() < 0 ? analysedJoint(c, trial) : box->currentData().toInt();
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
    // The events as typed times (s, each system's own clock); S and E set them at the cursor.
    auto* times = new QHBoxLayout;
    const QString labels[4] = {tr("MB start"), tr("MB end"), tr("Kinect start"), tr("Kinect end")};
    for (int f = 0; f < 4; ++f) {
        auto* box = new QDoubleSpinBox;
        box->setRange(-1e6, 1e6);
        box->setDecimals(3);
        box->setSingleStep(0.01);
        box->setSuffix(tr(" s"));
        box->setKeyboardTracking(false);
        box->setObjectName(QStringLiteral("eventTime%1").arg(f));
        box->setToolTip(tr("Type the event's time and press Enter (S and E set the start and "
                           "end at the playback's time)"));
        times->addWidget(new QLabel(labels[f]));
        times->addWidget(box);
        connect(box, &QDoubleSpinBox::editingFinished, this, [this, f] { onTimeTyped(f); });
        m_times.push_back(box);
    }
    times->addStretch(1);
    layout->addLayout(times);
    m_plots = new widgets::SyncPlots;
    connect(m_plots, &widgets::SyncPlots::eventMoved, this, &SyncTab::onEventMoved);
    connect(m_plots, &widgets::SyncPlots::seekRequested, this, &SyncTab::seekRequested);
    layout->addWidget(m_plots, 1);
    connect(detect, &QPushButton::clicked, this, &SyncTab::autoDetect);
    connect(m_override, qOverload<int>(&QComboBox::activated), this, &SyncTab::overrideKinect);
}

void SyncTab::showTrial(int trial) {
    m_trial = trial;
    const auto* d = m_c->getData();
    if (d == nullptr || trial < 0) {
        return;
    }
    const auto [display, shown] = m_c->getDisplayTrial(trial); // full-rate streams
    // Drawn again only for other streams or events: a method change leaves the traces as
    // they are (drawing them was most of the window's work after one).
    if (m_plotted.lock() != display || m_plottedTrial != shown) {
        m_plots->show(pipeline::makeSyncTraces(*display, shown));
        m_plotted = display;
        m_plottedTrial = shown;
    }
    const auto& t = d->trials[static_cast<size_t>(trial)];
    // The device by its tracker ("Azure Kinect 1") wherever the session is not a Kinect v2 one.
    const QString device = QString::fromStdString(io::getTrackerDeviceName(d->session.tracker));
    m_override->setItemText(0, tr("%1: automatic choice").arg(device));
    m_override->setItemText(1, tr("%1 1").arg(device));
    m_override->setItemText(2, tr("%1 2").arg(device));
    QString corr;
    for (size_t k = 0; k < t.kinectCorrelation.size(); ++k) {
        corr += tr("  %1 %2: r = %3").arg(device).arg(k + 1).arg(t.kinectCorrelation[k], 0, 'f', 3);
    }
    m_choice->setText(tr("Chosen: %1 %2%3 · events %4%5")
                          .arg(device)
                          .arg(t.chosenKinect + 1)
                          .arg(t.choiceOverridden ? tr(" (override)") : QString())
                          .arg(t.eventsAuto ? tr("proposed automatically") : tr("marked"))
                          .arg(corr));
    const EventPair* kinect = static_cast<size_t>(t.chosenKinect) < t.kinectEvents.size()
                                  ? &t.kinectEvents[static_cast<size_t>(t.chosenKinect)]
                                  : nullptr;
    const double values[4] = {t.mbEvents.startS, t.mbEvents.endS,
                              kinect != nullptr ? kinect->startS : NAN,
                              kinect != nullptr ? kinect->endS : NAN};
    for (int f = 0; f < 4; ++f) {
        const QSignalBlocker block(m_times[static_cast<size_t>(f)]);
        m_times[static_cast<size_t>(f)]->setEnabled(std::isfinite(values[f]));
        m_times[static_cast<size_t>(f)]->setValue(std::isfinite(values[f]) ? values[f] : 0.0);
    }
    m_times[2]->setPrefix(tr("K%1 ").arg(t.chosenKinect + 1));
    m_times[3]->setPrefix(tr("K%1 ").arg(t.chosenKinect + 1));
    const auto it = m_c->getEdits().kinectChoice.find(t.key);
    m_override->setCurrentIndex(
        it == m_c->getEdits().kinectChoice.end() ? 0 : (it->second == "kinect1" ? 1 : 2));
}

namespace {
// A trial's events as they are, marked as the user's (the start of an edit of one of them).
io::TrialEvents getManualEvents(const pipeline::PreparedTrial& t) {
    io::TrialEvents ev;
    ev.mb = t.mbEvents;
    ev.kinect1 =
        t.kinectEvents.size() > 0 ? std::optional<EventPair>(t.kinectEvents[0]) : std::nullopt;
    ev.kinect2 =
        t.kinectEvents.size() > 1 ? std::optional<EventPair>(t.kinectEvents[1]) : std::nullopt;
    ev.source = "manual";
    return ev;
}
} // namespace

void SyncTab::onEventMoved(int stream, int index, double x) {
    const auto* d = m_c->getData();
    if (d == nullptr || m_trial < 0) {
        return;
    }
    const auto& t = d->trials[static_cast<size_t>(m_trial)];
    io::Edits e = m_c->getEdits();
    io::TrialEvents ev = getManualEvents(t);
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

void SyncTab::setPlaybackTime(double t) {
    m_plots->setPlaybackTime(t);
}

void SyncTab::onTimeTyped(int f) {
    const auto* d = m_c->getData();
    if (d == nullptr || m_trial < 0) {
        return;
    }
    const auto& t = d->trials[static_cast<size_t>(m_trial)];
    const double v = m_times[static_cast<size_t>(f)]->value();
    const EventPair* now = f < 2 ? &t.mbEvents
                           : static_cast<size_t>(t.chosenKinect) < t.kinectEvents.size()
                               ? &t.kinectEvents[static_cast<size_t>(t.chosenKinect)]
                               : nullptr;
    if (now == nullptr || std::abs((f % 2 == 0 ? now->startS : now->endS) - v) < 5e-4) {
        return; // unchanged (the field shows 3 decimals)
    }
    onEventMoved(f < 2 ? 0 : 1 + t.chosenKinect, f % 2, v);
}

void SyncTab::setEventAt(int index, double time) {
    const auto* d = m_c->getData();
    if (d == nullptr || m_trial < 0) {
        return;
    }
    const auto& t = d->trials[static_cast<size_t>(m_trial)];
    io::TrialEvents ev = getManualEvents(t);
    (index == 0 ? ev.mb->startS : ev.mb->endS) = time;
    std::optional<EventPair>& k = t.chosenKinect == 0 ? ev.kinect1 : ev.kinect2;
    if (k) {
        (index == 0 ? k->startS : k->endS) = time + t.kinectLagS;
    }
    if (!(ev.mb->endS > ev.mb->startS + 0.05) || (k && !(k->endS > k->startS + 0.05))) {
        m_choice->setText(tr("%1 event at %2 s refused: the end must come after the start")
                              .arg(index == 0 ? tr("Start") : tr("End"))
                              .arg(time, 0, 'f', 3));
        return;
    }
    io::Edits e = m_c->getEdits();
    e.events[t.key] = ev;
    m_c->applyEdits(e, tr("Set %1 event of %2 at %3 s")
                           .arg(index == 0 ? tr("start") : tr("end"))
                           .arg(QString::fromStdString(t.key))
                           .arg(time, 0, 'f', 3));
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

const std::vector<widgets::CurvePlot*>& SyncTab::getPlots() const {
    return m_plots->getPlots();
}

// --- Angles ------------------------------------------------------------------------------------

AnglesTab::AnglesTab(SessionController* c, QWidget* parent) : QWidget(parent), m_c(c) {
    auto* layout = new QHBoxLayout(this);
    m_scope = new QComboBox;
    m_scope->addItems({tr("Cohort"), tr("Subject"), tr("Trial")});
    m_joint = new QComboBox;
    m_overlay =
        makeMethodList(tr("The first checked method is drawn with its band; others are overlaid"));
    layout->addLayout(makeSideColumn({{tr("Scope"), m_scope}, {tr("Joint"), m_joint}}, m_overlay));
    m_plots = new widgets::AnglePlots;
    layout->addWidget(m_plots, 1);
    connect(m_scope, qOverload<int>(&QComboBox::currentIndexChanged), this, &AnglesTab::refresh);
    connect(m_joint, qOverload<int>(&QComboBox::currentIndexChanged), this, &AnglesTab::refresh);
    connect(m_overlay, &QListWidget::itemChanged, this, &AnglesTab::refresh);
    connect(m_plots, &widgets::AnglePlots::seekRequested, this, [this](double pct) {
        const auto* d = m_c->getData();
        if (d != nullptr && m_trial >= 0) {
            const EventPair& ev = d->trials[static_cast<size_t>(m_trial)].mbEvents;
            emit seekRequested(ev.atPercent(std::clamp(pct, 0.0, 100.0)));
        }
    });
}

void AnglesTab::setPlaybackTime(double t) {
    m_time = t;
    const auto* d = m_c->getData();
    if (d == nullptr || m_trial < 0) {
        return;
    }
    const EventPair& ev = d->trials[static_cast<size_t>(m_trial)].mbEvents;
    m_plots->setCursorPercent(ev.toPercent(t));
}

void AnglesTab::showTrial(int trial) {
    m_trial = trial;
    if (m_c->getData() != nullptr) {
        const QSignalBlocker block(m_joint);
        fillJoints(m_joint, *m_c, trial);
    }
    refresh();
}

void AnglesTab::refresh() {
    if (m_c->getData() == nullptr || m_trial < 0) {
        return;
    }
    const std::vector<std::string> rows = getCheckedRows(m_overlay);
    const int joint = chosenJoint(m_joint, *m_c, m_trial);
    m_plots->show(*m_c->getData(), *m_c->getSnapshot().tables, makeAngleSource(*m_c),
                  m_c->getEdits().settings.band, static_cast<size_t>(m_trial),
                  static_cast<pipeline::Scope>(m_scope->currentIndex()), joint, rows);
    setPlaybackTime(m_time);
}

const std::vector<widgets::CurvePlot*>& AnglesTab::getPlots() const {
    return m_plots->getPlots();
}

// --- Statistics --------------------------------------------------------------------------------

StatsTab::StatsTab(SessionController* c, QWidget* parent) : QWidget(parent), m_c(c) {
    auto* layout = new QVBoxLayout(this);
    auto* bar = new QHBoxLayout;
    m_joint = new QComboBox;
    bar->addStretch(1);
    bar->addWidget(new QLabel(tr("Joint")));
    bar->addWidget(m_joint);
    layout->addLayout(bar);
    m_panel = new widgets::StatsPanel;
    layout->addWidget(m_panel, 1);
    connect(m_joint, qOverload<int>(&QComboBox::currentIndexChanged), this, &StatsTab::refresh);
}

void StatsTab::showTrial(int trial) {
    m_trial = trial;
    if (m_c->getData() != nullptr) {
        const QSignalBlocker block(m_joint);
        fillJoints(m_joint, *m_c, trial);
    }
    refresh();
}

void StatsTab::refresh() {
    const auto* d = m_c->getData();
    if (d == nullptr || m_trial < 0) {
        return;
    }
    m_panel->show(*d, *m_c->getSnapshot().tables, static_cast<size_t>(m_trial),
                  chosenJoint(m_joint, *m_c, m_trial));
}

QTableWidget* StatsTab::getTable() const {
    return m_panel->getTable();
}

QString StatsTab::toCsv() const {
    return m_panel->toCsv();
}

// --- Agreement ---------------------------------------------------------------------------------

AgreementTab::AgreementTab(SessionController* c, QWidget* parent) : QWidget(parent), m_c(c) {
    auto* layout = new QHBoxLayout(this);
    m_joint = new QComboBox;
    m_axis = new QComboBox;
    m_axis->addItems(
        {tr("ξ flexion/extension"), tr("ζ int./ext. rotation"), tr("η abduction/adduction")});
    m_rows = makeMethodList(tr("Methods compared side by side"));
    layout->addLayout(makeSideColumn({{tr("Joint"), m_joint}, {tr("Axis"), m_axis}}, m_rows));
    m_panel = new widgets::AgreementPanel;
    layout->addWidget(m_panel, 1);
    connect(m_joint, qOverload<int>(&QComboBox::currentIndexChanged), this, &AgreementTab::refresh);
    connect(m_axis, qOverload<int>(&QComboBox::currentIndexChanged), this, &AgreementTab::refresh);
    connect(m_rows, &QListWidget::itemChanged, this, &AgreementTab::refresh);
}

void AgreementTab::showTrial(int trial) {
    m_trial = trial;
    if (m_c->getData() != nullptr) {
        const QSignalBlocker block(m_joint);
        fillJoints(m_joint, *m_c, trial);
    }
    refresh();
}

void AgreementTab::setRows(const std::vector<std::string>& rows) {
    {
        const QSignalBlocker block(m_rows);
        for (int i = 0; i < m_rows->count(); ++i) {
            const bool on = std::find(rows.begin(), rows.end(),
                                      m_rows->item(i)->text().toStdString()) != rows.end();
            m_rows->item(i)->setCheckState(on ? Qt::Checked : Qt::Unchecked);
        }
    }
    refresh();
}

void AgreementTab::setAxis(int axis) {
    m_axis->setCurrentIndex(axis);
}

void AgreementTab::refresh() {
    const auto* d = m_c->getData();
    if (d == nullptr || m_trial < 0) {
        return;
    }
    const std::vector<std::string> rows = getCheckedRows(m_rows);
    const int joint = chosenJoint(m_joint, *m_c, m_trial);
    m_panel->show(*d, *m_c->getSnapshot().tables,
                  d->trials[static_cast<size_t>(m_trial)].movementIndex, joint,
                  m_axis->currentIndex(), rows, makeAngleSource(*m_c).selected);
}

const std::vector<widgets::CurvePlot*>& AgreementTab::getPlots() const {
    return m_panel->getPlots();
}

QTableWidget* AgreementTab::getTable() const {
    return m_panel->getTable();
}

QString AgreementTab::toCsv() const {
    return m_panel->toCsv();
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
    auto analysed = [&snap](size_t i) {
        const auto& q = i < snap.kinectQuality.size() ? snap.kinectQuality[i] : FrameQuality{};
        return std::array<QString, 3>{
            QString::number(q.illConditioned), QString::number(q.branchSwitches),
            QString::number(i < snap.mbGimbal.size() ? snap.mbGimbal[i] : 0)};
    };
    constexpr int kFirstAnalysed = 5; // the columns analysed() gives
    if (m_shown.lock() == m_c->getSharedData() &&
        m_table->rowCount() == static_cast<int>(d->trials.size())) {
        for (size_t i = 0; i < d->trials.size(); ++i) {
            const auto cells = analysed(i);
            for (int c = 0; c < 3; ++c) {
                QTableWidgetItem* item = m_table->item(static_cast<int>(i), kFirstAnalysed + c);
                if (item != nullptr && item->text() != cells[static_cast<size_t>(c)]) {
                    item->setText(cells[static_cast<size_t>(c)]);
                }
            }
        }
        return;
    }
    m_shown = m_c->getSharedData();
    m_table->clear();
    m_table->setRowCount(static_cast<int>(d->trials.size()));
    constexpr int kColumns = 13;
    m_table->setColumnCount(kColumns);
    m_table->setHorizontalHeaderLabels(
        {tr("trial"), tr("MB filled"), tr("Kinect filled"), tr("inferred"), tr("long gaps"),
         tr("ill-conditioned"), tr("branch switches"), tr("gimbal"), tr("sync r"), tr("lag (s)"),
         tr("registration (mm)"), tr("unavailable segments"), tr("warnings")});
    // Units (quality.csv's, README "Numbers a reviewer accepts").
    const QString units[] = {
        tr("subject/movement/repetition"),
        tr("marker samples filled: one marker in one frame of the recording, summed over markers"),
        tr("joint samples filled: one joint in one frame of the recording, summed over joints"),
        tr("joint samples the SDK marked inferred, treated as missing"),
        tr("gaps longer than 0.5 s (filled; named in the warnings)"),
        tr("segment frames (of 101 per segment) with an ill-conditioned definition, MB and "
           "Kinect"),
        tr("Kinect segment frames (of 101 per segment) where a method changed branch"),
        tr("normalised MB samples within 15° of the Euler sequence's singularity"),
        tr("sync_r: the representative points' correlation at the lag over the events (⚠ below "
           "0.8)"),
        tr("the Kinect's lag t_kinect − t_mb (s)"),
        tr("RMS distance of the Kinect joints from the MB joint centres after a rigid fit (mm; "
           "⚠ above 150)"),
        tr("segments without their markers: their joints are n/a"),
        tr("the trial's warnings and long gaps")};
    for (int c = 0; c < kColumns; ++c) {
        m_table->horizontalHeaderItem(c)->setToolTip(units[c]);
    }
    auto number = [](double v, int decimals) {
        return std::isfinite(v) ? QString::number(v, 'f', decimals) : QStringLiteral("n/a");
    };
    for (size_t i = 0; i < d->trials.size(); ++i) {
        const auto& t = d->trials[i];
        const int r = static_cast<int>(i);
        QString warnings;
        for (const auto& w : t.quality.warnings) {
            warnings += QString::fromStdString(w) + QStringLiteral("; ");
        }
        for (const auto& g : t.quality.longGaps) {
            warnings += QString::fromStdString(g) + QStringLiteral("; ");
        }
        for (const auto& n : t.quality.notes) {
            warnings += tr("note: ") + QString::fromStdString(n) + QStringLiteral("; ");
        }
        const QString unavailable =
            QString::fromStdString(pipeline::describeUnavailableSegments(d->model, t));
        const auto fromAnalysis = analysed(i);
        const QString cells[] = {QString::fromStdString(t.key),
                                 QString::number(t.quality.mbSamplesFilled),
                                 QString::number(t.quality.kinectSamplesFilled),
                                 QString::number(t.quality.kinectInferred),
                                 QString::number(t.quality.longGaps.size()),
                                 fromAnalysis[0],
                                 fromAnalysis[1],
                                 fromAnalysis[2],
                                 number(t.syncR, 3),
                                 number(t.kinectLagS, 3),
                                 number(t.registrationRmsMm, 0),
                                 unavailable,
                                 warnings};
        for (int c = 0; c < kColumns; ++c) {
            auto* item = new QTableWidgetItem(cells[c]);
            item->setToolTip(cells[c]); // the whole text where the column cuts it
            m_table->setItem(r, c, item);
        }
    }
    // Columns as wide as their contents, but no column wider than a third of the table: the
    // warnings' text is read whole in its tooltip.
    m_table->resizeColumnsToContents();
    for (int c = 0; c < kColumns; ++c) {
        m_table->setColumnWidth(c, std::min(m_table->columnWidth(c), 320));
    }
}

} // namespace kinframe::app
