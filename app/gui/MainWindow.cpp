#include "MainWindow.h"
#include "NewSessionWizard.h"

#include "Menus.h"
#include "Playback.h"
#include "SessionMapsDialog.h"

#include "Panels.h"
#include "kinframe/geometry/euler.h"
#include "kinframe/geometry/methods.h"
#include "kinframe/learn/learned.h"
#include "kinframe/version.h"
#include "kinframe/widgets/CurvePlot.h"
#include "kinframe/widgets/Timeline.h"
#include "kinframe/widgets/VtkView.h"

#include <QAction>
#include <QApplication>
#include <QCloseEvent>
#include <QComboBox>
#include <QDesktopServices>
#include <QDockWidget>
#include <QElapsedTimer>
#include <QFile>
#include <QFileDialog>
#include <QFileInfo>
#include <QGuiApplication>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QKeyEvent>
#include <QLabel>
#include <QMenu>
#include <QMenuBar>
#include <QMessageBox>
#include <QProgressBar>
#include <QPushButton>
#include <QScreen>
#include <QScrollBar>
#include <QSettings>
#include <QSlider>
#include <QStandardItemModel>
#include <QStatusBar>
#include <QStyle>
#include <QSvgGenerator>
#include <QTabWidget>
#include <QTableWidget>
#include <QToolButton>
#include <QTreeWidget>
#include <QTreeWidgetItemIterator>
#include <QUrl>
#include <QVBoxLayout>
#include <functional>

namespace kinframe::app {

namespace {
QString qs(const std::string& s) {
    return QString::fromStdString(s);
}
} // namespace

MainWindow::MainWindow(QWidget* parent)
    : QMainWindow(parent), m_controller(new SessionController(this)) {
    setWindowTitle(QStringLiteral("KinFrame"));
    setObjectName(QStringLiteral("KinFrameMainWindow"));
    setCentralWidget(buildCentre());
    buildDocks();
    buildMainMenus(*this);
    m_progress = new QProgressBar;
    m_progress->setMaximumWidth(240);
    m_progress->setVisible(false);
    m_cancel = new QPushButton(tr("Cancel"));
    m_cancel->setVisible(false);
    m_settingsLabel = new QLabel;
    m_settingsLabel->setObjectName(QStringLiteral("settingsLabel"));
    statusBar()->addPermanentWidget(m_settingsLabel);
    statusBar()->addPermanentWidget(m_progress);
    statusBar()->addPermanentWidget(m_cancel);
    // The settings stay in view: a change's message in the status bar is replaced by the
    // next one, this label only by the next change.
    connect(m_controller, &SessionController::analysisUpdated, this, [this] {
        const io::Settings& s = m_controller->getEdits().settings;
        m_settingsLabel->setText(
            tr("Euler %1 · %2 %3 (marker level %4, Kinect level %5) · cluster fit %6 · band %7")
                .arg(qs(s.euler))
                .arg(qs(s.filter))
                .arg(s.filter == "butterworth"
                         ? (s.butterworthCutoffHz > 0 ? tr("%1 Hz").arg(s.butterworthCutoffHz)
                                                      : tr("auto cut-off"))
                         : qs(s.wavelet))
                .arg(s.mbLevel)
                .arg(s.kinectLevel)
                .arg(qs(s.clusterFit))
                .arg(s.band == BandMode::Thesis ? tr("thesis") : tr("between")));
    });
    statusBar()->showMessage(tr("No session open. File ▸ Open session… to start."));
    connect(m_cancel, &QPushButton::clicked, m_controller, &SessionController::cancel);
    connect(m_controller, &SessionController::progress, this,
            [this](int done, int total, const QString& what) {
                // At most a few updates a second: each one repaints the window (software GL under
                // Xvfb).
                static QElapsedTimer lastUpdate;
                if (lastUpdate.isValid() && lastUpdate.elapsed() < 200 && done < total) {
                    return;
                }
                lastUpdate.start();
                m_progress->setRange(0, total);
                m_progress->setValue(done);
                statusBar()->showMessage(tr("Loading %1").arg(what));
            });
    connect(m_controller, &SessionController::busyChanged, this, [this](bool busy) {
        if (!busy) {
            m_progress->setVisible(false);
            m_cancel->setVisible(false);
            return;
        }
        // Short recomputations finish before the bar would appear (no flicker, no re-layout).
        QTimer::singleShot(300, this, [this] {
            if (m_controller->isBusy()) {
                m_progress->setRange(0, 0);
                m_progress->setVisible(true);
                m_cancel->setVisible(true);
            }
        });
    });
    connect(m_controller, &SessionController::failed, this, [this](const QString& msg) {
        // The session shown before stays open, under its own name (the title named the folder
        // being opened); the message says which one is still shown.
        const bool kept = m_controller->getData() != nullptr;
        setWindowTitle(
            kept ? tr("KinFrame — %1").arg(QFileInfo(m_controller->getFolder()).fileName())
                 : QStringLiteral("KinFrame"));
        // The status line cuts a long message (a broken kinframe.json's line and column): the
        // whole of it in a message that does not block the window, and as the line's tooltip.
        statusBar()->showMessage(
            kept ? tr("%1 — %2 is still open")
                       .arg(msg, QFileInfo(m_controller->getFolder()).fileName())
                 : msg);
        statusBar()->setToolTip(msg);
        if (m_failure == nullptr) {
            m_failure = new QMessageBox(QMessageBox::Warning, tr("Could not open the session"),
                                        QString(), QMessageBox::Ok, this);
            m_failure->setModal(false);
        }
        m_failure->setText(msg);
        m_failure->show();
    });
    connect(m_controller, &SessionController::preparationFailed, this, [this](const QString& msg) {
        statusBar()->showMessage(tr("Trial(s) left out, marked failed in the tree: %1").arg(msg));
    });
    connect(m_controller, &SessionController::saveFailed, this,
            [this](const QString& msg) { statusBar()->showMessage(tr("Not saved: %1").arg(msg)); });
    connect(m_controller, &SessionController::loaded, this, &MainWindow::onLoaded);
    connect(m_controller, &SessionController::analysisUpdated, this,
            &MainWindow::onAnalysisUpdated);
    // 1400 × 900, or what the screen has room for (a laptop's 1366 × 768): never larger than it.
    QSize size(1400, 900);
    if (const QScreen* screen = QGuiApplication::primaryScreen(); screen != nullptr) {
        size = size.boundedTo(screen->availableGeometry().size());
    }
    resize(size);
    QSettings settings;
    restoreGeometry(settings.value(QStringLiteral("window/geometry")).toByteArray());
    restoreState(settings.value(QStringLiteral("window/state")).toByteArray());
}

MainWindow::~MainWindow() = default;

QWidget* MainWindow::buildCentre() {
    auto* centre = new QWidget;
    auto* layout = new QVBoxLayout(centre);
    layout->setContentsMargins(0, 0, 0, 0);
    layout->setSpacing(0);
    m_view = new widgets::VtkView;
    m_view->setContent(scene::SceneContent{});
    m_view->setMinimumSize(320, 240);
    layout->addWidget(m_view, 1);
    m_playback = new PlaybackBar;
    layout->addWidget(m_playback);
    connect(m_playback, &PlaybackBar::timeChanged, this, [this](double t) {
        m_time = t;
        updateScene();
        // One time cursor: the Sync and Angles plots follow the playback.
        if (m_sync != nullptr) {
            m_sync->setPlaybackTime(t);
            m_angles->setPlaybackTime(t);
        }
    });
    return centre;
}

void MainWindow::buildDocks() {
    setDockNestingEnabled(true);
    auto* treeDock = new QDockWidget(tr("Session"), this);
    treeDock->setObjectName(QStringLiteral("sessionDock"));
    m_tree = new QTreeWidget;
    m_tree->setHeaderLabels(
        {tr("Subject / movement / trial"), tr("Events"), tr("Kinect"), tr("Quality")});
    m_tree->header()->setStretchLastSection(false);
    m_tree->header()->setSectionResizeMode(0, QHeaderView::Stretch); // until a session fills it
    for (int c = 1; c < 4; ++c) {
        m_tree->header()->setSectionResizeMode(c, QHeaderView::ResizeToContents);
    }
    treeDock->setWidget(m_tree);
    addDockWidget(Qt::LeftDockWidgetArea, treeDock);
    m_tree->setContextMenuPolicy(Qt::CustomContextMenu);
    connect(m_tree, &QWidget::customContextMenuRequested, this, [this](const QPoint& at) {
        QTreeWidgetItem* item = m_tree->itemAt(at);
        if (item == nullptr || !item->data(0, Qt::UserRole).isValid()) {
            return;
        }
        QMenu* menu = makeTrialMenu(item->data(0, Qt::UserRole).toInt());
        menu->setAttribute(Qt::WA_DeleteOnClose);
        menu->popup(m_tree->viewport()->mapToGlobal(at));
    });
    connect(m_tree, &QTreeWidget::currentItemChanged, this, [this](QTreeWidgetItem* item) {
        if (item != nullptr && item->data(0, Qt::UserRole).isValid()) {
            selectTrial(item->data(0, Qt::UserRole).toInt());
        }
    });

    auto* methodsDock = new QDockWidget(tr("Methods"), this);
    methodsDock->setObjectName(QStringLiteral("methodsDock"));
    auto* methodsBox = new QWidget;
    auto* mlayout = new QVBoxLayout(methodsBox);
    m_methods = new QTableWidget(0, 3);
    m_methods->setHorizontalHeaderLabels({tr("Method"), tr("Align"), tr("Branch")});
    m_methods->horizontalHeader()->setSectionResizeMode(QHeaderView::Stretch);
    m_methods->setEnabled(false);
    auto* recommendButton = new QPushButton(tr("Recommend"));
    recommendButton->setToolTip(tr("Give each segment the ranking's best method"));
    mlayout->addWidget(m_methods, 1);
    mlayout->addWidget(recommendButton);
    methodsDock->setWidget(methodsBox);
    addDockWidget(Qt::RightDockWidgetArea, methodsDock);
    connect(recommendButton, &QPushButton::clicked, this, &MainWindow::recommend);

    auto* tabsDock = new QDockWidget(tr("Analysis"), this);
    tabsDock->setObjectName(QStringLiteral("analysisDock"));
    m_tabs = new QTabWidget;
    m_sync = new SyncTab(m_controller);
    m_angles = new AnglesTab(m_controller);
    // Clicking a plot seeks the playback (and so the 3D view and every cursor).
    connect(m_sync, &SyncTab::seekRequested, m_playback, &PlaybackBar::setTime);
    connect(m_angles, &AnglesTab::seekRequested, m_playback, &PlaybackBar::setTime);
    m_stats = new StatsTab(m_controller);
    m_agreement = new AgreementTab(m_controller);
    m_quality = new QualityTab(m_controller);
    m_tabs->addTab(m_sync, tr("Sync"));
    m_tabs->addTab(m_angles, tr("Angles"));
    m_tabs->addTab(m_stats, tr("Statistics"));
    m_tabs->addTab(m_agreement, tr("Agreement"));
    m_tabs->addTab(m_quality, tr("Quality"));
    m_tabs->setMinimumHeight(200);
    tabsDock->setWidget(m_tabs);
    addDockWidget(Qt::BottomDockWidgetArea, tabsDock);
    resizeDocks({treeDock, methodsDock}, {280, 330}, Qt::Horizontal);
    resizeDocks({tabsDock}, {440}, Qt::Vertical); // the plots readable, the 3D view above
}

void MainWindow::openSession(const QString& path) {
    QFileInfo info(path);
    if (!info.exists()) {
        statusBar()->showMessage(tr("Session not found: %1").arg(path));
        return;
    }
    const QString folder = info.isDir() ? info.absoluteFilePath() : info.absolutePath();
    setWindowTitle(tr("KinFrame — %1").arg(QFileInfo(folder).fileName()));
    statusBar()->showMessage(tr("Loading %1 …").arg(folder));
    m_controller->open(folder);
}

bool MainWindow::runNewSessionWizard(const QString& folder) {
    NewSessionWizard wizard(this, folder);
    if (wizard.exec() != QDialog::Accepted || wizard.getWrittenManifest().isEmpty()) {
        return false;
    }
    openSession(QFileInfo(wizard.getWrittenManifest()).absolutePath());
    return true;
}

void MainWindow::addRecent(const QString& path) {
    QSettings s;
    QStringList recent = s.value(QStringLiteral("recent")).toStringList();
    recent.removeAll(path);
    recent.prepend(path);
    s.setValue(QStringLiteral("recent"), recent.mid(0, 8));
}

void MainWindow::onLoaded() {
    const auto* d = m_controller->getData();
    addRecent(m_controller->getFolder());
    QString msg = tr("%1: %2 subjects, %3 trials")
                      .arg(qs(d->session.name))
                      .arg(d->subjects.size())
                      .arg(d->trials.size());
    if (!d->failures.empty()) {
        msg += tr(" — %1 trial(s) could not be processed, first: %2")
                   .arg(d->failures.size())
                   .arg(qs(d->failures.front().error.str()));
    }
    statusBar()->showMessage(msg);
    fillMethods();
    // analysisUpdated() follows at once and draws the first trial. A view of the previous
    // session's trial is dropped (it keeps that session's data alive until then).
    m_trial = d->trials.empty() ? -1 : 0;
    if (m_trial < 0) {
        clearTrialView();
    }
}

void MainWindow::onAnalysisUpdated() {
    fillTree();
    syncMethods();
    const auto* d = m_controller->getData();
    if (d != nullptr && m_trial >= static_cast<int>(d->trials.size())) {
        m_trial = d->trials.empty() ? -1 : 0; // a trial left out after a failed re-preparation
    }
    if (m_trial < 0) {
        clearTrialView();
    } else {
        const int t = m_trial;
        m_trial = -1;
        selectTrial(t);
    }
    m_quality->refresh();
}

void MainWindow::fillTree() {
    const auto* d = m_controller->getData();
    // What the tree shows comes from the prepared data only (events, Kinect choice, flags):
    // a recomputation of the same data (a method change) leaves it as it is.
    if (d != nullptr && m_treeData.lock() == m_controller->getSharedData()) {
        return;
    }
    m_treeData = m_controller->getSharedData();
    const QSignalBlocker block(m_tree);
    m_tree->clear();
    if (d == nullptr) {
        return;
    }
    std::map<std::string, QTreeWidgetItem*> subjects, movements;
    // A trial whose synchronisation does not hold (sync_r below the threshold, or undefined).
    const auto syncBroken = [](const pipeline::PreparedTrial& t) {
        return !(t.syncR >= kSyncThreshold);
    };
    for (size_t i = 0; i < d->trials.size(); ++i) {
        const auto& t = d->trials[i];
        QTreeWidgetItem*& s = subjects[t.subject];
        if (s == nullptr) {
            s = new QTreeWidgetItem(m_tree, {qs(t.subject)});
            s->setExpanded(true);
        }
        QTreeWidgetItem*& m = movements[t.subject + "/" + t.movement];
        if (m == nullptr) {
            m = new QTreeWidgetItem(s,
                                    {qs(d->movements[static_cast<size_t>(t.movementIndex)].name)});
        }
        const bool warn = !t.quality.longGaps.empty() || !t.quality.warnings.empty();
        auto* item = new QTreeWidgetItem(
            m, {tr("repetition %1").arg(t.repetition), t.eventsAuto ? tr("auto") : tr("marked"),
                tr("K%1%2")
                    .arg(t.chosenKinect + 1)
                    .arg(t.choiceOverridden ? QStringLiteral("*") : QString()),
                t.excluded      ? tr("excluded")
                : syncBroken(t) ? tr("⚠ sync?")
                                : (warn ? tr("⚠ check") : tr("ok"))});
        item->setData(0, Qt::UserRole, static_cast<int>(i));
        if (syncBroken(t)) {
            item->setToolTip(3,
                             (std::isfinite(t.syncR)
                                  ? tr("sync_r %1 below %2")
                                        .arg(t.syncR, 0, 'f', 3)
                                        .arg(kSyncThreshold, 0, 'f', 2)
                                  : tr("sync_r n/a (a representative point does not move)")) +
                                 tr(": the events may not put both systems' movements on the same "
                                    "instants; check them on the Sync tab"));
        }
        if (static_cast<int>(i) == m_trial) {
            m_tree->setCurrentItem(item);
        }
    }
    for (const auto& f : d->failures) {
        auto* item = new QTreeWidgetItem(m_tree, {qs(f.key), tr("failed")});
        item->setToolTip(0, qs(f.error.str()));
    }
    fitTreeDock();
}

void MainWindow::fitTreeDock() {
    // Every column as wide as its contents, and the dock as wide as the columns (up to 40 % of
    // the window; beyond that the tree scrolls): no label is cut.
    m_tree->header()->setSectionResizeMode(0, QHeaderView::ResizeToContents);
    int need = 2 * m_tree->frameWidth() + m_tree->verticalScrollBar()->sizeHint().width() + 8;
    for (int c = 0; c < m_tree->columnCount(); ++c) {
        m_tree->resizeColumnToContents(c);
        need += m_tree->header()->sectionSize(c);
    }
    auto* dock = qobject_cast<QDockWidget*>(m_tree->parentWidget());
    if (dock != nullptr && dock->width() < need) {
        resizeDocks({dock}, {std::min(need, width() * 2 / 5)}, Qt::Horizontal);
    }
}

namespace {
// LM needs a learned model: without one it is shown but cannot be chosen (it would silently
// leave the segment without frames).
void enableLearnedMethod(QComboBox* box, bool haveModel) {
    auto* items = qobject_cast<QStandardItemModel*>(box->model());
    const int lm = box->findText(QStringLiteral("LM"));
    if (items == nullptr || lm < 0) {
        return;
    }
    QStandardItem* item = items->item(lm);
    item->setEnabled(haveModel);
    item->setToolTip(haveModel ? QObject::tr("learned correction of EB (the session's model)")
                               : QObject::tr("needs a learned model: Settings ▸ Learned model"));
}
} // namespace

void MainWindow::fillMethods() {
    const auto* d = m_controller->getData();
    if (d == nullptr) {
        return;
    }
    m_fillingMethods = true;
    const auto& model = d->model;
    m_methods->setRowCount(static_cast<int>(model.segments.size()));
    for (size_t s = 0; s < model.segments.size(); ++s) {
        const int r = static_cast<int>(s);
        const SegmentSettings st =
            m_controller->getEdits().getSegmentSettings(model.segments[s].name);
        m_methods->setVerticalHeaderItem(r, new QTableWidgetItem(qs(model.segments[s].name)));
        auto* method = new QComboBox;
        for (Method m : kAllMethods) {
            const MethodInfo& info = getMethodInfo(m);
            method->addItem(
                QString::fromLatin1(info.name.data(), static_cast<int>(info.name.size())));
            method->setItemData(
                method->count() - 1,
                QString::fromUtf8(info.title.data(), static_cast<int>(info.title.size())),
                Qt::ToolTipRole);
        }
        enableLearnedMethod(method, !m_controller->getEdits().settings.learnedModel.empty());
        method->setCurrentIndex(method->findText(QString::fromLatin1(
            toString(st.method).data(), static_cast<int>(toString(st.method).size()))));
        auto* align = new QComboBox;
        align->addItems(
            {QStringLiteral("off"), QStringLiteral("quadrant"), QStringLiteral("static")});
        align->setCurrentIndex(static_cast<int>(st.align));
        auto* branch = new QComboBox;
        branch->addItems(
            {QStringLiteral("none"), QStringLiteral("thesis"), QStringLiteral("exact")});
        branch->setCurrentIndex(static_cast<int>(st.branch));
        for (QComboBox* box : {method, align, branch}) {
            connect(box, qOverload<int>(&QComboBox::activated), this,
                    [this, r] { onMethodEdited(r); });
        }
        m_methods->setCellWidget(r, 0, method);
        m_methods->setCellWidget(r, 1, align);
        m_methods->setCellWidget(r, 2, branch);
    }
    m_methods->setEnabled(true);
    m_fillingMethods = false;
}

void MainWindow::syncMethods() {
    // The combos follow the edits (after undo/redo) without being rebuilt.
    const auto* d = m_controller->getData();
    if (d == nullptr || m_methods->rowCount() != static_cast<int>(d->model.segments.size())) {
        fillMethods();
        return;
    }
    for (size_t s = 0; s < d->model.segments.size(); ++s) {
        const SegmentSettings st =
            m_controller->getEdits().getSegmentSettings(d->model.segments[s].name);
        auto* methodBox = qobject_cast<QComboBox*>(m_methods->cellWidget(static_cast<int>(s), 0));
        enableLearnedMethod(methodBox, !m_controller->getEdits().settings.learnedModel.empty());
        const std::string_view name = toString(st.method);
        const int values[3] = {
            methodBox->findText(QString::fromLatin1(name.data(), static_cast<int>(name.size()))),
            static_cast<int>(st.align), static_cast<int>(st.branch)};
        for (int c = 0; c < 3; ++c) {
            auto* box = qobject_cast<QComboBox*>(m_methods->cellWidget(static_cast<int>(s), c));
            const QSignalBlocker block(box);
            box->setCurrentIndex(values[c]);
        }
    }
}

void MainWindow::onMethodEdited(int row) {
    if (m_fillingMethods) {
        return;
    }
    const auto* d = m_controller->getData();
    io::Edits e = m_controller->getEdits();
    const std::string seg = d->model.segments[static_cast<size_t>(row)].name;
    // The method by name, resolved as `process --method SEGMENT=METHOD` resolves it.
    std::vector<std::string> segments;
    for (const auto& sd : d->model.segments) {
        segments.push_back(sd.name);
    }
    const std::string method =
        qobject_cast<QComboBox*>(m_methods->cellWidget(row, 0))->currentText().toStdString();
    if (auto ok = e.setMethodAssignment(seg + "=" + method, segments, d->session.model); !ok) {
        statusBar()->showMessage(qs(ok.error().message));
        return;
    }
    SegmentSettings st = e.methods[seg];
    st.align = static_cast<AlignMode>(
        qobject_cast<QComboBox*>(m_methods->cellWidget(row, 1))->currentIndex());
    st.branch = static_cast<BranchMode>(
        qobject_cast<QComboBox*>(m_methods->cellWidget(row, 2))->currentIndex());
    e.methods[seg] = st;
    m_controller->applyEdits(
        e, tr("%1: %2").arg(qs(seg)).arg(QString::fromLatin1(toString(st.method).data())));
}

bool MainWindow::setLearnedModel(const QString& path, QString* error) {
    if (m_controller->getData() == nullptr) {
        return false;
    }
    io::Edits e = m_controller->getEdits();
    if (!path.isEmpty()) {
        const std::string abs = QFileInfo(path).absoluteFilePath().toStdString();
        auto model = learn::loadModel(abs);
        if (!model) {
            const QString why = tr("%1 is not a learned model KinFrame can use:\n%2")
                                    .arg(path, qs(model.error().str()));
            if (error != nullptr) {
                *error = why;
            } else {
                QMessageBox::warning(this, tr("Learned model"), why);
            }
            return false;
        }
        e.settings.learnedModel = abs;
    } else {
        e.settings.learnedModel.clear();
    }
    m_controller->applyEdits(e, path.isEmpty()
                                    ? tr("No learned model")
                                    : tr("Learned model %1").arg(QFileInfo(path).fileName()));
    return true;
}

void MainWindow::recommend() {
    const auto* d = m_controller->getData();
    if (d == nullptr) {
        return;
    }
    m_controller->applyEdits(pipeline::applyRecommendation(m_controller->getEdits(),
                                                           *m_controller->getSnapshot().tables),
                             tr("Recommend methods"));
}

void MainWindow::selectTrial(int index) {
    const auto* d = m_controller->getData();
    if (d == nullptr || index < 0 || index >= static_cast<int>(d->trials.size())) {
        return;
    }
    const bool same = index == m_trial;
    m_trial = index;
    {
        const QSignalBlocker block(m_tree);
        for (QTreeWidgetItemIterator it(m_tree); *it != nullptr; ++it) {
            if ((*it)->data(0, Qt::UserRole).isValid() &&
                (*it)->data(0, Qt::UserRole).toInt() == index) {
                m_tree->setCurrentItem(*it);
            }
        }
    }
    // The trial with its full-rate streams; what m_view3d points into stays alive.
    const auto [display, shown] = m_controller->getDisplayTrial(index);
    m_viewData = display;
    m_view3d = scene::makeTrialView(*display, shown, m_controller->getSnapshot().selected);
    m_playback->setTrial(display->trials[shown], same);
    m_sync->showTrial(index);
    m_angles->showTrial(index);
    m_stats->showTrial(index);
    m_agreement->showTrial(index);
}

void MainWindow::clearTrialView() {
    m_playback->clear();
    m_view3d = scene::TrialView{};
    m_viewData.reset();
    m_view->setContent(scene::SceneContent{});
}

void MainWindow::showTab(const QString& title) {
    for (int i = 0; i < m_tabs->count(); ++i) {
        if (m_tabs->tabText(i) == title) {
            m_tabs->setCurrentIndex(i);
        }
    }
}

void MainWindow::updateScene() {
    if (m_view3d.data != nullptr) {
        m_view->setContent(scene::makeTrialScene(m_view3d, m_time, m_sceneOptions));
    }
}

void MainWindow::toggleTrialExcluded(int trial) {
    const auto* d = m_controller->getData();
    if (d == nullptr || trial < 0 || static_cast<size_t>(trial) >= d->trials.size()) {
        return;
    }
    io::Edits e = m_controller->getEdits();
    const std::string key = d->trials[static_cast<size_t>(trial)].key;
    auto& ex = e.excludedTrials;
    const auto it = std::find(ex.begin(), ex.end(), key);
    const bool exclude = it == ex.end();
    exclude ? ex.push_back(key) : static_cast<void>(ex.erase(it));
    m_controller->applyEdits(e, (exclude ? tr("Exclude %1") : tr("Include %1")).arg(qs(key)));
}

QMenu* MainWindow::makeTrialMenu(int trial) {
    auto* menu = new QMenu(this);
    const auto* d = m_controller->getData();
    if (d == nullptr || trial < 0 || static_cast<size_t>(trial) >= d->trials.size()) {
        return menu;
    }
    const auto& t = d->trials[static_cast<size_t>(trial)];
    const auto& ex = m_controller->getEdits().excludedTrials;
    const bool excluded = std::find(ex.begin(), ex.end(), t.key) != ex.end();
    connect(menu->addAction(excluded ? tr("Include this trial") : tr("Exclude this trial")),
            &QAction::triggered, this, [this, trial] { toggleTrialExcluded(trial); });
    const auto& exs = m_controller->getEdits().excludedSubjects;
    const bool subjectOut = std::find(exs.begin(), exs.end(), t.subject) != exs.end();
    const std::string subject = t.subject;
    connect(
        menu->addAction(
            (subjectOut ? tr("Include subject %1") : tr("Exclude subject %1")).arg(qs(subject))),
        &QAction::triggered, this, [this, subject] {
            io::Edits e = m_controller->getEdits();
            auto& list = e.excludedSubjects;
            const auto it = std::find(list.begin(), list.end(), subject);
            it == list.end() ? list.push_back(subject) : static_cast<void>(list.erase(it));
            m_controller->applyEdits(e, tr("Exclude/include %1").arg(qs(subject)));
        });
    const std::string key = t.key;
    connect(menu->addAction(tr("Events auto for this trial")), &QAction::triggered, this,
            [this, key] {
                io::Edits e = m_controller->getEdits();
                e.events.erase(key); // absent events are proposed
                m_controller->applyEdits(e, tr("Events auto for %1").arg(qs(key)));
            });
    // The folder of the trial's marker file (else its first Kinect file).
    std::string file;
    for (const auto& s : d->session.subjects) {
        for (const auto& tr : s.trials) {
            if (io::Session::makeTrialKey(s.id, tr) == key) {
                file = !tr.mb.empty() ? tr.mb : (tr.kinect.empty() ? "" : tr.kinect.front());
            }
        }
    }
    QAction* open = menu->addAction(tr("Open the folder of its files"));
    open->setEnabled(!file.empty());
    const QString folder = QFileInfo(qs(file)).absolutePath();
    open->setData(folder);
    connect(open, &QAction::triggered, this,
            [folder] { QDesktopServices::openUrl(QUrl::fromLocalFile(folder)); });
    // Where the body check proposes a swap: the editor, its proposal ready to apply.
    const bool proposes =
        std::any_of(t.quality.warnings.begin(), t.quality.warnings.end(),
                    [](const std::string& w) { return pipeline::parseBodySwapWarning(w); });
    if (proposes || !d->session.bodies.empty()) {
        connect(menu->addAction(proposes ? tr("Fix the swapped bodies…")
                                         : tr("Bodies and marker map…")),
                &QAction::triggered, this, [this, trial] {
                    auto* dialog = new SessionMapsDialog(m_controller, trial, this);
                    dialog->setAttribute(Qt::WA_DeleteOnClose);
                    dialog->open();
                });
    }
    return menu;
}

QString MainWindow::getShortcutsText() {
    return tr("Space\tplay / pause\n"
              "← →\tone sample back / forward\n"
              "S\tstart event of the shown trial at the playback's time (and the chosen "
              "Kinect's at the same instant)\n"
              "E\tend event, the same way\n"
              "1 2 3 0\tcamera front, side, top, oblique\n"
              "Ctrl+E\texclude / include the shown trial\n"
              "Ctrl+Z, Ctrl+Shift+Z\tundo, redo\n"
              "Ctrl+O\topen a session\n"
              "Ctrl+Q\tquit");
}

void MainWindow::keyPressEvent(QKeyEvent* e) {
    if ((e->key() == Qt::Key_S || e->key() == Qt::Key_E) && e->modifiers() == Qt::NoModifier &&
        m_trial >= 0) {
        m_sync->setEventAt(e->key() == Qt::Key_S ? 0 : 1, m_playback->getTime());
    } else if (e->key() == Qt::Key_Space) {
        m_playback->togglePlay();
    } else if (e->key() == Qt::Key_Right || e->key() == Qt::Key_Left) {
        m_playback->step(e->key() == Qt::Key_Right ? 1 : -1);
    } else {
        QMainWindow::keyPressEvent(e);
    }
}

void MainWindow::closeEvent(QCloseEvent* e) {
    QSettings settings;
    settings.setValue(QStringLiteral("window/geometry"), saveGeometry());
    settings.setValue(QStringLiteral("window/state"), saveState());
    QMainWindow::closeEvent(e);
}

} // namespace kinframe::app
