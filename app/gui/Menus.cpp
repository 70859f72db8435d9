// The main window's menus: File (open, recent, exports), Edit (undo, redo, exclusion), Settings
// (band, Euler sequence, filter), View (camera presets, what the 3D view shows) and Help.

#include "Menus.h"
#include "SessionMapsDialog.h"

#include "MainWindow.h"
#include "Panels.h"
#include "Views.h"
#include "kinframe/geometry/euler.h"
#include "kinframe/model/movements.h"
#include "kinframe/scene/trial_scene.h"
#include "kinframe/version.h"
#include "kinframe/widgets/Panels.h"
#include "kinframe/widgets/Report.h"
#include "kinframe/widgets/VtkView.h"

#include <QAction>
#include <QActionGroup>
#include <QApplication>
#include <QDialog>
#include <QFile>
#include <QFileDialog>
#include <QFileInfo>
#include <QMenu>
#include <QMenuBar>
#include <QMessageBox>
#include <QProgressDialog>
#include <QSettings>
#include <QStatusBar>
#include <QTextBrowser>
#include <QUndoStack>
#include <QVBoxLayout>

#include <algorithm>
#include <functional>

namespace kinframe::app {

namespace {

QString qs(const std::string& s) {
    return QString::fromStdString(s);
}

// One picture per plot, the path's base name followed by each suffix: angles_xi.png, ….
void exportPlots(QWidget* parent, const QString& title, const QString& defaultName,
                 const std::vector<widgets::CurvePlot*>& plots,
                 const std::vector<QString>& suffixes) {
    const QString path = QFileDialog::getSaveFileName(parent, title, defaultName,
                                                      MainWindow::tr("PNG (*.png);;SVG (*.svg)"));
    if (path.isEmpty()) {
        return;
    }
    for (size_t i = 0; i < plots.size() && i < suffixes.size(); ++i) {
        const QString name = QFileInfo(path).path() + QLatin1Char('/') +
                             QFileInfo(path).completeBaseName() + QLatin1Char('_') + suffixes[i] +
                             QLatin1Char('.') + QFileInfo(path).suffix();
        widgets::saveWidgetPicture(plots[i], name);
    }
}

// A table's CSV text into a file the user picks.
void exportTable(QWidget* parent, const QString& title, const QString& defaultName,
                 const QString& csv) {
    const QString path =
        QFileDialog::getSaveFileName(parent, title, defaultName, MainWindow::tr("CSV (*.csv)"));
    QFile f(path);
    if (!path.isEmpty() && f.open(QIODevice::WriteOnly)) {
        f.write(csv.toUtf8());
    }
}

// The PDF report of the open session, page by page under a progress dialog that can cancel;
// the window keeps handling events between pages, and the file appears only when complete.
void exportReport(MainWindow* w) {
    SessionController* c = w->getController();
    if (c->getData() == nullptr) {
        return;
    }
    const QString path =
        QFileDialog::getSaveFileName(w, MainWindow::tr("Export report"),
                                     QStringLiteral("report.pdf"), MainWindow::tr("PDF (*.pdf)"));
    if (path.isEmpty()) {
        return;
    }
    QProgressDialog dialog(MainWindow::tr("Writing the report…"), MainWindow::tr("Cancel"), 0, 1,
                           w);
    dialog.setWindowModality(Qt::WindowModal);
    dialog.setMinimumDuration(0);
    widgets::ReportOptions o;
    o.out = path.toStdString();
    // Held for the whole report: its progress runs the event loop, where a recomputation that
    // ends replaces the controller's data and tables.
    const auto data = c->getSharedData();
    const auto tables = c->getSnapshot().tables;
    const auto written = widgets::writeReport(
        *data, *tables, makeAngleSource(*c), c->getEdits(), o, [&dialog](int page, int total) {
            dialog.setMaximum(total);
            dialog.setValue(page);
            dialog.setLabelText(MainWindow::tr("Writing page %1 of %2…").arg(page + 1).arg(total));
            QApplication::processEvents();
            return !dialog.wasCanceled();
        });
    dialog.reset();
    w->statusBar()->showMessage(
        written ? MainWindow::tr("Wrote %1").arg(path)
                : MainWindow::tr("Report not written: %1").arg(qs(written.error().str())));
}

} // namespace

void buildMainMenus(MainWindow& w) {
    MainWindow* self = &w;
    QMenu* file = self->menuBar()->addMenu(MainWindow::tr("&File"));
    QAction* open = file->addAction(MainWindow::tr("&Open session…"));
    open->setShortcut(QKeySequence::Open);
    QObject::connect(open, &QAction::triggered, self, [self] {
        const QString dir =
            QFileDialog::getExistingDirectory(self, MainWindow::tr("Open session folder"));
        if (!dir.isEmpty()) {
            self->openSession(dir);
        }
    });
    QObject::connect(file->addAction(MainWindow::tr("&New session from folder…")),
                     &QAction::triggered, self, [self] { self->runNewSessionWizard(); });
    self->m_recentMenu = file->addMenu(MainWindow::tr("Open &recent"));
    auto fillRecent = [self] {
        self->m_recentMenu->clear();
        for (const QString& p : QSettings().value(QStringLiteral("recent")).toStringList()) {
            QObject::connect(self->m_recentMenu->addAction(p), &QAction::triggered, self,
                             [self, p] { self->openSession(p); });
        }
    };
    QObject::connect(self->m_recentMenu, &QMenu::aboutToShow, self, fillRecent);
    file->addSeparator();
    QObject::connect(file->addAction(MainWindow::tr("Export statistics table (CSV)…")),
                     &QAction::triggered, self, [self] {
                         exportTable(self, MainWindow::tr("Export table"),
                                     QStringLiteral("stats.csv"), self->m_stats->toCsv());
                     });
    QObject::connect(
        file->addAction(MainWindow::tr("Export angle plots (PNG/SVG)…")), &QAction::triggered, self,
        [self] {
            exportPlots(self, MainWindow::tr("Export angle plots"), QStringLiteral("angles.png"),
                        self->m_angles->getPlots(),
                        {kAxisNames[0], kAxisNames[1], kAxisNames[2], QStringLiteral("geodesic")});
        });
    QObject::connect(file->addAction(MainWindow::tr("Export agreement plots (PNG/SVG)…")),
                     &QAction::triggered, self, [self] {
                         exportPlots(self, MainWindow::tr("Export agreement plots"),
                                     QStringLiteral("agreement.png"), self->m_agreement->getPlots(),
                                     {QStringLiteral("bland_altman"), QStringLiteral("spm")});
                     });
    QObject::connect(file->addAction(MainWindow::tr("Export agreement table (CSV)…")),
                     &QAction::triggered, self, [self] {
                         exportTable(self, MainWindow::tr("Export agreement table"),
                                     QStringLiteral("agreement_table.csv"),
                                     self->m_agreement->toCsv());
                     });
    QObject::connect(file->addAction(MainWindow::tr("Export report (PDF)…")), &QAction::triggered,
                     self, [self] { exportReport(self); });
    QObject::connect(file->addAction(MainWindow::tr("Export 3D view (PNG)…")), &QAction::triggered,
                     self, [self] {
                         const QString path = QFileDialog::getSaveFileName(
                             self, MainWindow::tr("Export 3D view"), QStringLiteral("view.png"),
                             MainWindow::tr("PNG (*.png)"));
                         if (!path.isEmpty()) {
                             self->m_view->grabFramebuffer().save(path);
                         }
                     });
    QObject::connect(
        file->addAction(MainWindow::tr("Export playback (MP4)…")), &QAction::triggered, self,
        [self] {
            if (self->m_view3d.data == nullptr) {
                return;
            }
            const QString path = QFileDialog::getSaveFileName(
                self, MainWindow::tr("Export playback"), QStringLiteral("trial.mp4"),
                MainWindow::tr("MP4 (*.mp4)"));
            if (path.isEmpty()) {
                return;
            }
            // Frame by frame on the GUI thread (VTK and Qt draw there), events handled between
            // frames: the window stays usable, and Cancel leaves no file.
            // The trial as it is now, kept alive while events may change what the window shows.
            const scene::TrialView view = self->m_view3d;
            const auto keep = self->m_viewData;
            QProgressDialog dialog(MainWindow::tr("Rendering the playback…"),
                                   MainWindow::tr("Cancel"), 0, 100, self);
            dialog.setWindowModality(Qt::WindowModal);
            dialog.setMinimumDuration(300);
            const auto st = scene::writeTrialVideo(view, 1280, 720, scene::CameraPreset::Oblique,
                                                   self->m_sceneOptions, path.toStdString(),
                                                   nullptr, [&dialog](size_t done, size_t total) {
                                                       dialog.setMaximum(static_cast<int>(total));
                                                       dialog.setValue(static_cast<int>(done));
                                                       QApplication::processEvents();
                                                       return !dialog.wasCanceled();
                                                   });
            dialog.reset();
            self->statusBar()->showMessage(
                st ? MainWindow::tr("Wrote %1").arg(path)
                   : MainWindow::tr("Video not written: %1").arg(qs(st.error().str())));
        });
    file->addSeparator();
    QAction* quit = file->addAction(MainWindow::tr("&Quit"));
    quit->setShortcut(QKeySequence::Quit);
    QObject::connect(quit, &QAction::triggered, self, &QWidget::close);

    QMenu* edit = self->menuBar()->addMenu(MainWindow::tr("&Edit"));
    QAction* undo =
        self->m_controller->getUndoStack()->createUndoAction(self, MainWindow::tr("&Undo"));
    undo->setShortcut(QKeySequence::Undo);
    QAction* redo =
        self->m_controller->getUndoStack()->createRedoAction(self, MainWindow::tr("&Redo"));
    redo->setShortcut(QKeySequence::Redo);
    edit->addAction(undo);
    edit->addAction(redo);
    QObject::connect(
        edit->addAction(MainWindow::tr("Exclude / include the subject of this trial")),
        &QAction::triggered, self, [self] {
            const auto* d = self->m_controller->getData();
            if (d == nullptr || self->m_trial < 0) {
                return;
            }
            io::Edits e = self->m_controller->getEdits();
            const std::string id = d->trials[static_cast<size_t>(self->m_trial)].subject;
            auto& ex = e.excludedSubjects;
            const auto it = std::find(ex.begin(), ex.end(), id);
            it == ex.end() ? ex.push_back(id) : static_cast<void>(ex.erase(it));
            self->m_controller->applyEdits(e, MainWindow::tr("Exclude/include %1").arg(qs(id)));
        });

    QAction* excludeTrial = edit->addAction(MainWindow::tr("Exclude / include this trial"));
    excludeTrial->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_E));
    QObject::connect(excludeTrial, &QAction::triggered, self,
                     [self] { self->toggleTrialExcluded(self->m_trial); });
    edit->addSeparator();
    // session.json's maps, as the new-session wizard edits them; the body check's swap is one
    // button; undone like every edit (the session reloads each way).
    QObject::connect(edit->addAction(MainWindow::tr("Bodies and marker map…")), &QAction::triggered,
                     self, [self] {
                         if (self->m_controller->getData() == nullptr) {
                             return;
                         }
                         auto* dialog =
                             new SessionMapsDialog(self->m_controller, self->m_trial, self);
                         dialog->setAttribute(Qt::WA_DeleteOnClose);
                         dialog->open();
                     });

    // Session settings (kinframe.json "settings"), undoable like every edit.
    QMenu* settingsMenu = self->menuBar()->addMenu(MainWindow::tr("&Settings"));
    QMenu* band = settingsMenu->addMenu(MainWindow::tr("SD band"));
    QMenu* euler = settingsMenu->addMenu(MainWindow::tr("Euler/Cardan sequence"));
    QMenu* filter = settingsMenu->addMenu(MainWindow::tr("Low-pass filter"));
    QMenu* wavelet = settingsMenu->addMenu(MainWindow::tr("Wavelet"));
    QMenu* mbLevel = settingsMenu->addMenu(MainWindow::tr("Marker wavelet level"));
    QMenu* kinectLevel = settingsMenu->addMenu(MainWindow::tr("Kinect wavelet level"));
    QMenu* clusterFit = settingsMenu->addMenu(MainWindow::tr("Cluster fit"));
    QMenu* cutoff = settingsMenu->addMenu(MainWindow::tr("Butterworth cut-off"));
    auto editSettings = [self](const std::function<void(io::Settings&)>& change,
                               const QString& text) {
        if (self->m_controller->getData() == nullptr) {
            return;
        }
        io::Edits e = self->m_controller->getEdits();
        change(e.settings);
        self->m_controller->applyEdits(e, text);
    };
    const std::pair<QString, BandMode> bands[] = {
        {MainWindow::tr("Mean of the subjects' SD curves (thesis)"), BandMode::Thesis},
        {MainWindow::tr("SD of the subject means (between)"), BandMode::Between}};
    for (const auto& [name, mode] : bands) {
        const BandMode m = mode;
        QAction* a = band->addAction(name);
        a->setData(static_cast<int>(m));
        QObject::connect(a, &QAction::triggered, self, [editSettings, m] {
            editSettings([m](io::Settings& s) { s.band = m; }, QObject::tr("SD band"));
        });
    }
    for (const auto& seq : makeAllEulerSequences()) {
        const std::string name = seq.name();
        QAction* a = euler->addAction(qs(name));
        a->setData(qs(name));
        QObject::connect(a, &QAction::triggered, self, [editSettings, name] {
            editSettings([name](io::Settings& s) { s.euler = name; },
                         QObject::tr("Euler sequence %1").arg(qs(name)));
        });
    }
    for (const char* f : {"wavelet", "butterworth"}) {
        const std::string name = f;
        QAction* a = filter->addAction(qs(name));
        a->setData(qs(name));
        QObject::connect(a, &QAction::triggered, self, [editSettings, name] {
            editSettings([name](io::Settings& s) { s.filter = name; },
                         QObject::tr("Filter %1").arg(qs(name)));
        });
    }
    for (int n = 1; n <= 10; ++n) {
        const std::string name = "db" + std::to_string(n);
        QAction* a = wavelet->addAction(qs(name));
        a->setData(qs(name));
        QObject::connect(a, &QAction::triggered, self, [editSettings, name] {
            editSettings([name](io::Settings& s) { s.wavelet = name; },
                         QObject::tr("Wavelet %1").arg(qs(name)));
        });
    }
    // Every level the session files and the command line accept (one range for all).
    for (int level = io::kMinWaveletLevel; level <= io::kMaxWaveletLevel; ++level) {
        QAction* m = mbLevel->addAction(QString::number(level));
        m->setData(level);
        QObject::connect(m, &QAction::triggered, self, [editSettings, level] {
            editSettings([level](io::Settings& s) { s.mbLevel = level; },
                         QObject::tr("Marker wavelet level %1").arg(level));
        });
        QAction* k = kinectLevel->addAction(QString::number(level));
        k->setData(level);
        QObject::connect(k, &QAction::triggered, self, [editSettings, level] {
            editSettings([level](io::Settings& s) { s.kinectLevel = level; },
                         QObject::tr("Kinect wavelet level %1").arg(level));
        });
    }
    const std::pair<QString, const char*> fits[] = {
        {MainWindow::tr("basis3 (the seed's three-marker basis)"), "basis3"},
        {MainWindow::tr("svd (every visible marker)"), "svd"}};
    for (const auto& [label, id] : fits) {
        const std::string name = id;
        QAction* a = clusterFit->addAction(label);
        a->setData(qs(name));
        QObject::connect(a, &QAction::triggered, self, [editSettings, name] {
            editSettings([name](io::Settings& s) { s.clusterFit = name; },
                         QObject::tr("Cluster fit %1").arg(qs(name)));
        });
    }
    // "auto": Winter's residual analysis per series; else a fixed cut-off (with the Butterworth
    // filter; settings.butterworth_cutoff_hz).
    const auto cutoffLabel = [](double hz) {
        return hz > 0 ? MainWindow::tr("%1 Hz").arg(hz)
                      : MainWindow::tr("auto (residual analysis)");
    };
    for (double hz : {0.0, 3.0, 4.0, 6.0, 8.0, 10.0, 12.0}) {
        QAction* a = cutoff->addAction(cutoffLabel(hz));
        a->setData(hz);
        QObject::connect(a, &QAction::triggered, self, [editSettings, hz, cutoffLabel] {
            editSettings([hz](io::Settings& s) { s.butterworthCutoffHz = hz; },
                         QObject::tr("Butterworth cut-off %1").arg(cutoffLabel(hz)));
        });
    }
    // Every submenu shows its current choice checked, from the edits of the moment it opens:
    // the action whose value (its data) is the setting's, never by its translated title.
    using Getter = std::function<QVariant(const io::Settings&)>;
    const std::pair<QMenu*, Getter> menus[] = {
        {band, [](const io::Settings& s) { return QVariant(static_cast<int>(s.band)); }},
        {euler, [](const io::Settings& s) { return QVariant(qs(s.euler)); }},
        {filter, [](const io::Settings& s) { return QVariant(qs(s.filter)); }},
        {wavelet, [](const io::Settings& s) { return QVariant(qs(s.wavelet)); }},
        {mbLevel, [](const io::Settings& s) { return QVariant(s.mbLevel); }},
        {kinectLevel, [](const io::Settings& s) { return QVariant(s.kinectLevel); }},
        {clusterFit, [](const io::Settings& s) { return QVariant(qs(s.clusterFit)); }},
        {cutoff, [](const io::Settings& s) { return QVariant(s.butterworthCutoffHz); }}};
    for (const auto& [menuOf, getOf] : menus) {
        QMenu* menu = menuOf;
        const Getter get = getOf;
        auto* group = new QActionGroup(menu);
        group->setExclusive(true);
        for (QAction* a : menu->actions()) {
            a->setCheckable(true);
            group->addAction(a);
        }
        QObject::connect(menu, &QMenu::aboutToShow, menu, [self, menu, get] {
            const QVariant now = get(self->m_controller->getEdits().settings);
            for (QAction* a : menu->actions()) {
                a->setChecked(a->data() == now);
            }
        });
    }

    // LM's model (kinframe-cli train; settings.learned_model).
    settingsMenu->addSeparator();
    QAction* learned = settingsMenu->addAction(MainWindow::tr("Learned model…"));
    learned->setObjectName(QStringLiteral("learnedModelAction"));
    QObject::connect(learned, &QAction::triggered, self, [self] {
        if (self->m_controller->getData() == nullptr) {
            return;
        }
        const QString path =
            QFileDialog::getOpenFileName(self, MainWindow::tr("Learned model (kinframe-cli train)"),
                                         qs(self->m_controller->getData()->session.folder),
                                         MainWindow::tr("KinFrame learned model (*.json)"));
        if (!path.isEmpty()) {
            self->setLearnedModel(path);
        }
    });
    QAction* noLearned = settingsMenu->addAction(MainWindow::tr("No learned model"));
    QObject::connect(noLearned, &QAction::triggered, self, [self] { self->setLearnedModel({}); });
    QObject::connect(settingsMenu, &QMenu::aboutToShow, settingsMenu, [self, learned, noLearned] {
        const std::string& now = self->m_controller->getEdits().settings.learnedModel;
        learned->setText(
            now.empty() ? MainWindow::tr("Learned model…")
                        : MainWindow::tr("Learned model: %1…").arg(QFileInfo(qs(now)).fileName()));
        noLearned->setEnabled(!now.empty());
    });

    QMenu* view = self->menuBar()->addMenu(MainWindow::tr("&View"));
    const std::pair<QString, scene::CameraPreset> presets[] = {
        {MainWindow::tr("Front (1)"), scene::CameraPreset::Front},
        {MainWindow::tr("Side (2)"), scene::CameraPreset::Side},
        {MainWindow::tr("Top (3)"), scene::CameraPreset::Top},
        {MainWindow::tr("Oblique (0)"), scene::CameraPreset::Oblique}};
    for (const auto& [name, preset] : presets) {
        const scene::CameraPreset p = preset;
        QObject::connect(view->addAction(name), &QAction::triggered, self,
                         [self, p] { self->m_view->setCameraPreset(p); });
    }
    view->addSeparator();
    auto toggle = [self, view](const QString& name, const QString& key, bool& flag) {
        flag = QSettings().value(QStringLiteral("view/") + key, flag).toBool();
        QAction* a = view->addAction(name);
        a->setCheckable(true);
        a->setChecked(flag);
        QObject::connect(a, &QAction::toggled, self, [self, key, &flag](bool on) {
            flag = on;
            QSettings().setValue(QStringLiteral("view/") + key, on);
            self->updateScene();
        });
    };
    toggle(MainWindow::tr("Frame triads"), QStringLiteral("triads"),
           self->m_sceneOptions.showTriads);
    toggle(MainWindow::tr("Markers"), QStringLiteral("markers"), self->m_sceneOptions.showMarkers);
    toggle(MainWindow::tr("Side by side"), QStringLiteral("sideBySide"),
           self->m_sceneOptions.sideBySide);

    QMenu* help = self->menuBar()->addMenu(MainWindow::tr("&Help"));
    QObject::connect(help->addAction(MainWindow::tr("&Keyboard shortcuts")), &QAction::triggered,
                     self, [self] {
                         QMessageBox box(self);
                         box.setWindowTitle(MainWindow::tr("Keyboard shortcuts"));
                         box.setText(MainWindow::getShortcutsText());
                         box.exec();
                     });
    QObject::connect(help->addAction(MainWindow::tr("&User guide")), &QAction::triggered, self,
                     [self] { showUserGuide(self); });
    QObject::connect(
        help->addAction(MainWindow::tr("&About KinFrame")), &QAction::triggered, self, [self] {
            QMessageBox::about(
                self, MainWindow::tr("About KinFrame"),
                MainWindow::tr(
                    "KinFrame %1\nKinect segment frames against a marker-based reference.")
                    .arg(QString::fromLatin1(kVersion)));
        });
}

QString getUserGuidePath() {
    return QStringLiteral(KINFRAME_RESOURCES_DIR "/../README.md");
}

void showUserGuide(QWidget* parent) {
    auto* dialog = new QDialog(parent);
    dialog->setAttribute(Qt::WA_DeleteOnClose);
    dialog->setObjectName(QStringLiteral("userGuide"));
    dialog->setWindowTitle(MainWindow::tr("KinFrame user guide"));
    auto* layout = new QVBoxLayout(dialog);
    auto* browser = new QTextBrowser;
    QFile f(getUserGuidePath());
    if (f.open(QIODevice::ReadOnly)) {
        browser->setSearchPaths({QFileInfo(f).absolutePath()});
        browser->setMarkdown(QString::fromUtf8(f.readAll()));
    } else {
        browser->setPlainText(
            MainWindow::tr("The user guide (README.md) is not at %1.").arg(getUserGuidePath()));
    }
    browser->setOpenExternalLinks(true);
    layout->addWidget(browser);
    dialog->resize(900, 700);
    dialog->show();
}

} // namespace kinframe::app
