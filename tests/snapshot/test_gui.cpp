// The GUI on a session (label widgets): interaction through the window and its controller,
// undo/redo, autosave and reopen; the main window on the mini session as a snapshot.

#include "MainWindow.h"
#include "Menus.h"
#include "NewSessionWizard.h"
#include "Panels.h"
#include "Playback.h"
#include "SessionController.h"
#include "SessionMapsDialog.h"
#include "gui_test_support.h"
#include "kinframe/io/keraal_import.h"
#include "kinframe/io/uiprmd_import.h"
#include "kinframe/learn/learned.h"
#include "kinframe/pipeline/learning.h"
#include "kinframe/scene/trial_scene.h"
#include "kinframe/sim/simulator.h"
#include "kinframe/util/files.h"
#include "simulated.h"
#include "snapshot.h"

#include "kinframe/widgets/CurvePlot.h"
#include "kinframe/widgets/Panels.h"
#include <QApplication>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFileInfo>
#include <QHeaderView>
#include <QLineEdit>
#include <QListWidget>
#include <QMenu>
#include <QMenuBar>
#include <QMessageBox>
#include <QMouseEvent>
#include <QPushButton>
#include <QSignalSpy>
#include <QSpinBox>
#include <QStandardItemModel>
#include <QStatusBar>
#include <QTableWidget>
#include <QTest>
#include <QTimer>
#include <QTreeWidget>
#include <QTreeWidgetItemIterator>
#include <QWheelEvent>
#include <QXYSeries>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>

using namespace kinframe;
namespace fs = std::filesystem;

namespace {

const std::string kTemp = KINFRAME_TEST_TEMP;

std::string copyMini(const std::string& name) {
    return test::copyMiniSession("gui", name);
}

// The demo session (2 subjects × 10 movements × 5), simulated once into the build folder.
std::string makeDemo() {
    const std::string dir = kTemp + "/gui/demo";
    if (!test::simulateOnce(*sim::makePreset("demo"), dir)) {
        return "";
    }
    fs::remove(dir + "/kinframe.json");
    return dir;
}

bool waitFor(QObject* obj, const char* signal, int ms = 120000) {
    QSignalSpy spy(obj, signal);
    return spy.wait(ms);
}

// Shows the window at the tests' size, opens dir in it and waits until it has loaded.
bool openInWindow(app::MainWindow& w, const std::string& dir) {
    w.resize(1280, 900);
    w.show();
    w.openSession(QString::fromStdString(dir));
    return waitFor(w.getController(), SIGNAL(loaded()));
}

double statOf(const app::SessionController& c, const std::string& movement,
              const std::string& joint, const std::string& method, int axis) {
    const auto* d = c.getData();
    for (const auto& s : c.getSnapshot().tables->stats) {
        if (d->movements[static_cast<size_t>(s.movement)].id == movement &&
            d->model.joints[static_cast<size_t>(s.joint)].name == joint && s.method == method &&
            s.axis == axis) {
            return s.rmse.mean;
        }
    }
    return NAN;
}

} // namespace

TEST(Gui, EditUndoRedoSaveReopenOnTheDemoSession) {
    const std::string dir = makeDemo();
    ASSERT_FALSE(dir.empty());
    app::MainWindow w;
    w.resize(1280, 800);
    w.show();
    auto* c = w.getController();
    w.openSession(QString::fromStdString(dir));
    ASSERT_TRUE(waitFor(c, SIGNAL(loaded())));
    ASSERT_NE(c->getData(), nullptr);
    ASSERT_EQ(c->getData()->trials.size(), 100u);

    // Select the first elbow-flexion trial through the window.
    int elbow = -1;
    for (size_t i = 0; i < c->getData()->trials.size(); ++i) {
        if (c->getData()->trials[i].key == "S01/elbow_flexion/1") {
            elbow = static_cast<int>(i);
        }
    }
    ASSERT_GE(elbow, 0);
    w.selectTrial(elbow);
    EXPECT_EQ(w.getSelectedTrial(), elbow);
    const auto original = c->getData()->trials[static_cast<size_t>(elbow)].mbEvents;
    // The timeline starts at the movement's start; the arrow keys step one 100 Hz sample.
    EXPECT_NEAR(w.getPlayback()->getTime(), original.startS, 1e-9);
    QTest::keyClick(&w, Qt::Key_Right);
    QTest::keyClick(&w, Qt::Key_Right);
    QTest::keyClick(&w, Qt::Key_Left);
    EXPECT_NEAR(w.getPlayback()->getTime(), original.startS + 0.01, 0.006);

    // Drag the MB start event 0.2 s to the right in the Sync tab, as a user does.
    w.showTab(QStringLiteral("Sync"));
    QTest::qWait(200);
    widgets::CurvePlot* plot = w.getSyncTab()->getPlots().front();
    const auto [ylo, yhi] = plot->getYRange();
    const double ymid = 0.5 * (ylo + yhi);
    const QPoint from = plot->mapToWidget(original.startS, ymid);
    const QPoint to = plot->mapToWidget(original.startS + 0.2, ymid);
    QTest::mousePress(plot->viewport(), Qt::LeftButton, Qt::NoModifier, from);
    QMouseEvent move(QEvent::MouseMove, QPointF(to), plot->viewport()->mapToGlobal(QPointF(to)),
                     Qt::NoButton, Qt::LeftButton, Qt::NoModifier);
    QApplication::sendEvent(plot->viewport(), &move);
    QTest::mouseRelease(plot->viewport(), Qt::LeftButton, Qt::NoModifier, to);
    ASSERT_TRUE(waitFor(c, SIGNAL(analysisUpdated())));
    const double dragged = c->getData()->trials[static_cast<size_t>(elbow)].mbEvents.startS;
    EXPECT_NEAR(dragged, original.startS + 0.2, 0.02); // within the pixel resolution of the plot
    EXPECT_FALSE(c->getData()->trials[static_cast<size_t>(elbow)].eventsAuto);
    // The tree follows the new data: the trial's events are now marked by hand.
    auto* tree = w.findChild<QTreeWidget*>();
    ASSERT_NE(tree, nullptr);
    QString eventsShown;
    for (QTreeWidgetItemIterator it(tree); *it != nullptr; ++it) {
        if ((*it)->data(0, Qt::UserRole).isValid() &&
            (*it)->data(0, Qt::UserRole).toInt() == elbow) {
            eventsShown = (*it)->text(1);
        }
    }
    EXPECT_EQ(eventsShown, QStringLiteral("marked"));
    EXPECT_EQ(c->getUndoStack()->count(), 1);

    // The Sync plot shows the moved event (drawn again for the re-prepared data), and after
    // Undo the original one.
    EXPECT_EQ(plot->getEventLines().front(), dragged);
    c->getUndoStack()->undo();
    ASSERT_TRUE(waitFor(c, SIGNAL(analysisUpdated())));
    EXPECT_NEAR(c->getData()->trials[static_cast<size_t>(elbow)].mbEvents.startS, original.startS,
                1e-12);
    EXPECT_NEAR(plot->getEventLines().front(), original.startS, 1e-12);
    c->getUndoStack()->redo();
    ASSERT_TRUE(waitFor(c, SIGNAL(analysisUpdated())));
    EXPECT_EQ(c->getData()->trials[static_cast<size_t>(elbow)].mbEvents.startS, dragged);

    // The Quality tab's analysed columns (ill-conditioned, branch switches, gimbal), per trial.
    QTableWidget* quality = nullptr;
    for (auto* t : w.findChildren<QTableWidget*>()) {
        if (t->columnCount() > 5 && t->horizontalHeaderItem(5) != nullptr &&
            t->horizontalHeaderItem(5)->text() == QStringLiteral("ill-conditioned")) {
            quality = t;
        }
    }
    ASSERT_NE(quality, nullptr);
    // sync_r, the lag and the registration RMS are shown per trial, and no column is wider
    // than 320 px (the warnings' column was 560 px of mostly nothing).
    ASSERT_GE(quality->columnCount(), 11);
    EXPECT_EQ(quality->horizontalHeaderItem(8)->text(), QStringLiteral("sync r"));
    EXPECT_EQ(quality->horizontalHeaderItem(10)->text(), QStringLiteral("registration (mm)"));
    {
        const auto& t0 = c->getData()->trials.at(0);
        EXPECT_EQ(quality->item(0, 9)->text(), QString::number(t0.kinectLagS, 'f', 3));
        EXPECT_EQ(quality->item(0, 8)->text(), std::isfinite(t0.syncR)
                                                   ? QString::number(t0.syncR, 'f', 3)
                                                   : QStringLiteral("n/a"));
    }
    for (int col = 0; col < quality->columnCount(); ++col) {
        EXPECT_LE(quality->columnWidth(col), 320) << col;
    }
    auto qualityShown = [quality] {
        std::vector<QString> v;
        for (int r = 0; r < quality->rowCount(); ++r) {
            for (int col = 5; col < 8; ++col) {
                v.push_back(quality->item(r, col)->text());
            }
        }
        return v;
    };
    auto qualityOfSnapshot = [c] {
        std::vector<QString> v;
        const auto& snap = c->getSnapshot();
        for (size_t i = 0; i < snap.kinectQuality.size(); ++i) {
            v.push_back(QString::number(snap.kinectQuality[i].illConditioned));
            v.push_back(QString::number(snap.kinectQuality[i].branchSwitches));
            v.push_back(QString::number(snap.mbGimbal[i]));
        }
        return v;
    };
    const std::vector<QString> qualityBefore = qualityShown();
    EXPECT_EQ(qualityBefore, qualityOfSnapshot());

    // Change the right forearm's method: the "selected" statistics of the elbow change.
    const double before = statOf(*c, "elbow_flexion", "R_elbow", "selected", 0);
    // Pick SF for R_forearm in the methods panel with the keyboard (TP → HH → EB → SP → SF).
    QTableWidget* methods = w.getMethodsTable();
    int forearmRow = -1;
    for (int r = 0; r < methods->rowCount(); ++r) {
        if (methods->verticalHeaderItem(r)->text() == QStringLiteral("R_forearm")) {
            forearmRow = r;
        }
    }
    ASSERT_GE(forearmRow, 0);
    auto* combo = qobject_cast<QComboBox*>(methods->cellWidget(forearmRow, 0));
    ASSERT_NE(combo, nullptr);
    combo->setFocus();
    for (int k = 0; k < 4; ++k) {
        QTest::keyClick(combo, Qt::Key_Down);
        if (k < 3) {
            ASSERT_TRUE(waitFor(c, SIGNAL(analysisUpdated())));
        }
        if (k == 0) {
            // HH's frames switch branches where TP's do not: the Quality tab shows the counts.
            EXPECT_NE(qualityOfSnapshot(), qualityBefore);
            EXPECT_EQ(qualityShown(), qualityOfSnapshot());
        }
    }
    EXPECT_EQ(c->getEdits().getSegmentSettings("R_forearm").method, Method::SF);
    ASSERT_TRUE(waitFor(c, SIGNAL(analysisUpdated())));
    const double after = statOf(*c, "elbow_flexion", "R_elbow", "selected", 0);
    EXPECT_NE(before, after);
    EXPECT_EQ(qualityShown(), qualityOfSnapshot()); // SF's counts (back to TP's)
    EXPECT_EQ(before, statOf(*c, "elbow_flexion", "R_elbow", "TP", 0)); // selected was all TP

    // Recommend: every segment takes the ranking's method, shown in its combo; Undo restores SF.
    const io::Edits expected =
        pipeline::applyRecommendation(c->getEdits(), *c->getSnapshot().tables);
    QPushButton* recommend = nullptr;
    for (auto* b : w.findChildren<QPushButton*>()) {
        if (b->text() == QStringLiteral("Recommend")) {
            recommend = b;
        }
    }
    ASSERT_NE(recommend, nullptr);
    QTest::mouseClick(recommend, Qt::LeftButton);
    ASSERT_TRUE(waitFor(c, SIGNAL(analysisUpdated())));
    EXPECT_EQ(c->getEdits().methods, expected.methods);
    // The applied method (the recommendation of the tables it was taken from; the ranking after
    // the change, with the parents moved, may recommend another).
    const std::string forearmMethod(toString(expected.getSegmentSettings("R_forearm").method));
    EXPECT_EQ(combo->currentText().toStdString(), forearmMethod);
    c->getUndoStack()->undo();
    ASSERT_TRUE(waitFor(c, SIGNAL(analysisUpdated())));
    EXPECT_EQ(c->getEdits().getSegmentSettings("R_forearm").method, Method::SF);
    EXPECT_EQ(statOf(*c, "elbow_flexion", "R_elbow", "selected", 0), after);

    // Saved atomically at every edit; reopening finds the same state.
    auto saved = io::loadEdits(dir + "/kinframe.json");
    ASSERT_TRUE(saved.ok()) << saved.error().str();
    EXPECT_EQ(*saved, c->getEdits());
    app::SessionController reopened;
    reopened.open(QString::fromStdString(dir));
    ASSERT_TRUE(waitFor(&reopened, SIGNAL(loaded())));
    EXPECT_EQ(reopened.getEdits(), c->getEdits());
    EXPECT_EQ(reopened.getData()->trials[static_cast<size_t>(elbow)].mbEvents.startS, dragged);
    EXPECT_EQ(statOf(reopened, "elbow_flexion", "R_elbow", "selected", 0), after);
}

// The Agreement tab on a 4-subject session: both plots drawn, one table row per checked method,
// and a method change reaches the "selected" row at once.
TEST(Gui, AgreementTabComparesMethodsAndFollowsAMethodChange) {
    sim::SimulationOptions o;
    o.subjects = 4;
    o.repetitions = 2;
    o.seed = 5;
    o.movements = {"knee_flexion"};
    o.name = "agreement";
    const std::string dir = kTemp + "/gui/agreement4";
    ASSERT_TRUE(test::simulateOnce(o, dir));
    fs::remove(dir + "/kinframe.json");
    app::MainWindow w;
    ASSERT_TRUE(openInWindow(w, dir));
    auto* c = w.getController();
    w.selectTrial(0);
    w.showTab(QStringLiteral("Agreement"));
    app::AgreementTab* tab = w.getAgreementTab();
    tab->setRows({"selected", "SF", "KS"});
    QTest::qWait(200);
    QTableWidget* table = tab->getTable();
    ASSERT_EQ(table->rowCount(), 3);
    auto rowOf = [table](const QString& name) {
        for (int r = 0; r < table->rowCount(); ++r) {
            if (table->verticalHeaderItem(r)->text() == name) {
                return r;
            }
        }
        return -1;
    };
    const int sel = rowOf(QStringLiteral("selected")), sf = rowOf(QStringLiteral("SF"));
    ASSERT_GE(sel, 0);
    ASSERT_GE(sf, 0);
    ASSERT_GE(rowOf(QStringLiteral("KS")), 0);
    for (auto* plot : tab->getPlots()) {
        EXPECT_GE(plot->chart()->series().size(), 3); // each row's points or curve, and lines
        EXPECT_TRUE(plot->getPlaceholder().isEmpty());
        EXPECT_TRUE(plot->isLegendWhole());
        // The y axis's title is whole: no longer than the plot area is high.
        auto* y = plot->chart()->axes(Qt::Vertical).front();
        EXPECT_LE(QFontMetrics(y->titleFont()).horizontalAdvance(y->titleText()),
                  plot->chart()->plotArea().height())
            << y->titleText().toStdString();
    }
    // Every Bland–Altman point whole: its centre at least a marker's radius inside the area.
    {
        auto* ba = tab->getPlots()[0];
        const QRectF area = ba->chart()->plotArea();
        int points = 0;
        for (auto* series : ba->chart()->series()) {
            if (series->type() != QAbstractSeries::SeriesTypeScatter) {
                continue;
            }
            for (const QPointF& p : static_cast<QXYSeries*>(series)->points()) {
                const QPointF at = ba->chart()->mapToPosition(p, series);
                EXPECT_GE(at.y(), area.top() + 4.0) << p.y();
                EXPECT_LE(at.y(), area.bottom() - 4.0) << p.y();
                ++points;
            }
        }
        EXPECT_EQ(points, 3 * 4); // three rows, four subjects
    }
    const QString sfIcc = table->item(sf, 1)->text();
    EXPECT_NE(sfIcc, QStringLiteral("n/a"));
    EXPECT_NE(table->item(sel, 1)->text(), sfIcc); // selected is TP here, not SF

    // SF for both segments of the knee: the "selected" row becomes SF's.
    io::Edits e = c->getEdits();
    e.methods["R_thigh"].method = Method::SF;
    e.methods["R_leg"].method = Method::SF;
    c->applyEdits(e, QStringLiteral("SF at the knee"));
    ASSERT_TRUE(waitFor(c, SIGNAL(analysisUpdated())));
    QTest::qWait(100);
    EXPECT_EQ(table->item(sel, 1)->text(), sfIcc);
    EXPECT_EQ(table->item(sel, 6)->text(), table->item(sf, 6)->text()); // the same clusters
    const QString csv = tab->toCsv();
    EXPECT_TRUE(csv.startsWith(QStringLiteral("method,n,ICC(2,1)"))) << csv.toStdString();
}

TEST(Gui, MainWindowOnTheMiniSessionMatchesBaseline) {
    const std::string dir = copyMini("snapshot");
    app::MainWindow w;
    w.resize(1280, 800);
    w.show();
    w.openSession(QString::fromStdString(dir));
    ASSERT_TRUE(waitFor(w.getController(), SIGNAL(loaded())));
    w.selectTrial(2);
    w.showTab(QStringLiteral("Angles"));
    QTest::qWait(800);
    const std::string out = kTemp + "/main_window_mini.png";
    ASSERT_TRUE(w.grab().save(QString::fromStdString(out)));
    const auto outcome =
        snapshot::checkSnapshot("main_window_mini", out, KINFRAME_BASELINES_DIR, kTemp);
    std::cout << outcome.message << '\n';
    EXPECT_TRUE(outcome.passed) << outcome.message;
}

int main(int argc, char** argv) {
    return kinframe::test::runGuiTests(argc, argv);
}

// File ▸ New session from folder… on a simulated folder without its session.json: every page
// in turn (and back once), one trial excluded, one marker set to none, Create; the session
// written is opened, with the right leg unavailable. The pages are saved as pictures (README).
TEST(Gui, NewSessionWizardTakesAFolderOfRecordingsToAnOpenedSession) {
    sim::SimulationOptions o;
    o.subjects = 2;
    o.repetitions = 2;
    o.seed = 9;
    o.movements = {"shoulder_flexion", "knee_flexion", "elbow_flexion"};
    o.name = "lab";
    const std::string dir = kTemp + "/gui/wizard_lab";
    ASSERT_TRUE(test::simulateOnce(o, dir));
    fs::remove(dir + "/session.json");
    fs::remove(dir + "/kinframe.json");
    app::MainWindow w;
    w.resize(1280, 900);
    w.show();
    const std::string shots = kTemp + "/gui/wizard_pages";
    fs::create_directories(shots);
    bool driven = false;
    QTimer::singleShot(300, [&] {
        auto* wiz = qobject_cast<app::NewSessionWizard*>(QApplication::activeModalWidget());
        if (wiz == nullptr) {
            ADD_FAILURE() << "the wizard did not open";
            return;
        }
        auto shot = [&](int n) {
            QTest::qWait(150);
            wiz->grab().save(
                QString::fromStdString(shots + "/wizard_" + std::to_string(n) + ".png"));
        };
        auto finish = [&] {
            driven = !::testing::Test::HasFailure();
            if (!driven) {
                wiz->reject();
            }
        };
        EXPECT_EQ(wiz->currentId(), app::NewSessionWizard::FolderPage);
        shot(1);
        wiz->next();
        EXPECT_EQ(wiz->currentId(), app::NewSessionWizard::TrialsPage);
        QTableWidget* trials = wiz->getTrialsTable();
        EXPECT_EQ(trials->rowCount(), 2 + 2 * 3 * 2);   // two statics, twelve trials
        trials->item(3, 4)->setCheckState(Qt::Checked); // exclude one trial
        shot(2);
        wiz->back();
        EXPECT_EQ(wiz->currentId(), app::NewSessionWizard::FolderPage);
        wiz->next();
        EXPECT_EQ(trials->item(3, 4)->checkState(), Qt::Checked); // the edit survived
        EXPECT_EQ(wiz->getUnplacedList()->count(), 1);            // "(every recording was placed)"
        wiz->next();
        EXPECT_EQ(wiz->currentId(), app::NewSessionWizard::ModelPage);
        shot(3);
        wiz->next();
        EXPECT_EQ(wiz->currentId(), app::NewSessionWizard::MarkersPage);
        QTableWidget* markers = wiz->getMarkersTable();
        EXPECT_EQ(markers->rowCount(), 62);
        auto rowOf = [markers](const QString& marker) {
            for (int r = 0; r < markers->rowCount(); ++r) {
                if (markers->item(r, 0)->text() == marker) {
                    return r;
                }
            }
            ADD_FAILURE() << "no row for " << marker.toStdString();
            return 0;
        };
        qobject_cast<QComboBox*>(markers->cellWidget(rowOf(QStringLiteral("RANKM")), 1))
            ->setCurrentIndex(0);
        EXPECT_EQ(wiz->getEditedMarkers().at("RANKM"), "");
        EXPECT_EQ(wiz->getEditedMarkers().at("RANKL"), "RANKL");
        markers->setCurrentCell(rowOf(QStringLiteral("RKNEL")), 0); // the preview: in orange
        shot(4);
        wiz->next();
        EXPECT_EQ(wiz->currentId(), app::NewSessionWizard::CreatePage);
        EXPECT_FALSE(fs::exists(dir + "/session.json")); // nothing written before Create
        shot(5);
        finish();
        if (driven) {
            wiz->button(QWizard::FinishButton)->click();
        }
    });
    QSignalSpy loaded(w.getController(), SIGNAL(loaded()));
    const bool created = w.runNewSessionWizard(QString::fromStdString(dir));
    ASSERT_TRUE(driven);
    ASSERT_TRUE(created);
    ASSERT_TRUE(loaded.wait(120000));
    const auto* d = w.getController()->getData();
    ASSERT_NE(d, nullptr);
    EXPECT_EQ(d->subjects.size(), 2U);
    // The excluded trial stays in the session, excluded in kinframe.json.
    EXPECT_EQ(d->trials.size(), 12U);
    EXPECT_EQ(
        std::count_if(d->trials.begin(), d->trials.end(), [](const auto& t) { return t.excluded; }),
        1);
    const auto edits = io::loadEdits(dir + "/kinframe.json");
    ASSERT_TRUE(edits) << edits.error().str();
    EXPECT_EQ(edits->excludedTrials, std::vector<std::string>{"S01/elbow_flexion/1"});
    EXPECT_EQ(d->session.markerMap.at("RANKM"), "");
    const auto leg = static_cast<size_t>(*d->model.findSegment("R_leg"));
    size_t knee = d->trials.size();
    for (size_t i = 0; i < d->trials.size(); ++i) {
        const auto& t = d->trials[i];
        ASSERT_EQ(t.unavailable.size(), d->model.segments.size());
        EXPECT_EQ(t.unavailable[leg], "no RANKM") << t.key;
        knee = t.movement == "knee_flexion" ? i : knee;
    }
    // The statistics say why the knee is n/a.
    ASSERT_LT(knee, d->trials.size());
    widgets::StatsPanel stats;
    stats.show(*d, *w.getController()->getSnapshot().tables, knee, *d->model.findJoint("R_knee"));
    EXPECT_TRUE(
        stats.getTitle().contains(QStringLiteral("R_leg unavailable (no RANKM) in 4 trial(s)")))
        << stats.getTitle().toStdString();
    EXPECT_EQ(stats.getTable()->item(0, 0)->text(), QStringLiteral("n/a"));
}

// The playback video (File ▸ Export playback): progress after every frame, Cancel leaves no
// file (neither the target nor the partial one), a whole video replaces its target only at the
// end.
TEST(Gui, PlaybackVideoReportsProgressAndACancelLeavesNoFile) {
    const std::string dir = copyMini("video_cancel");
    app::MainWindow w;
    ASSERT_TRUE(openInWindow(w, dir));
    w.selectTrial(0);
    const scene::TrialView& view = w.getTrialView();
    ASSERT_NE(view.data, nullptr);
    const size_t frames = view.data->trials[view.trial].mbFull.samples;
    ASSERT_GT(frames, 100U);
    const std::string out = kTemp + "/gui/video_cancel.mp4";
    fs::remove(out);
    size_t calls = 0;
    const auto cancelled = scene::writeTrialVideo(view, 160, 120, scene::CameraPreset::Front, {},
                                                  out, nullptr, [&](size_t done, size_t total) {
                                                      ++calls;
                                                      EXPECT_EQ(done, calls);
                                                      EXPECT_EQ(total, frames);
                                                      return done < 5;
                                                  });
    ASSERT_FALSE(cancelled);
    EXPECT_EQ(cancelled.error().message, "cancelled");
    EXPECT_EQ(calls, 5U);
    EXPECT_FALSE(fs::exists(out));
    EXPECT_FALSE(fs::exists(out + ".partial.mp4"));
    // An older file at the target stays whole until the new one is complete.
    ASSERT_TRUE(util::writeFileAtomically(out, "an older video"));
    calls = 0;
    const auto whole = scene::writeTrialVideo(
        view, 160, 120, scene::CameraPreset::Front, {}, out, nullptr, [&](size_t done, size_t) {
            ++calls;
            if (done == 3) {
                EXPECT_EQ(*util::readWholeFile(out), "an older video");
            }
            return true;
        });
    ASSERT_TRUE(whole) << whole.error().str();
    EXPECT_EQ(calls, frames);
    EXPECT_GT(fs::file_size(out), 1000U);
    EXPECT_FALSE(fs::exists(out + ".partial.mp4"));
}

// A file init could not place (an unknown movement name) is placed by hand on the trials page:
// select it, name the trial, Assign; the MB file and its Kinect partner make a new trial that
// the page accepts, and a second MB file for that trial is refused with the reason.
TEST(Gui, NewSessionWizardPlacesAFileByHand) {
    sim::SimulationOptions o;
    o.subjects = 1;
    o.repetitions = 1;
    o.seed = 4;
    o.movements = {"knee_flexion"};
    const std::string src = kTemp + "/gui/wizard_by_hand_src";
    ASSERT_TRUE(test::simulateOnce(o, src));
    const std::string dir = kTemp + "/gui/wizard_by_hand";
    fs::remove_all(dir);
    fs::copy(src, dir, fs::copy_options::recursive);
    fs::remove(dir + "/session.json");
    fs::create_directories(dir + "/extra");
    fs::copy_file(dir + "/S01/knee_flexion/1/mb.tsv", dir + "/extra/mystery_01.tsv");
    fs::copy_file(dir + "/S01/knee_flexion/1/kinect1.csv", dir + "/extra/mystery_01_K1.csv");
    fs::copy_file(dir + "/S01/knee_flexion/1/mb.tsv", dir + "/extra/mystery_02.tsv");
    app::NewSessionWizard wiz(nullptr, QString::fromStdString(dir));
    wiz.show();
    wiz.next();
    ASSERT_EQ(wiz.currentId(), app::NewSessionWizard::TrialsPage);
    QTableWidget* trials = wiz.getTrialsTable();
    QListWidget* unplaced = wiz.getUnplacedList();
    const int before = trials->rowCount();
    ASSERT_EQ(unplaced->count(), 3) << unplaced->item(0)->text().toStdString();
    auto assign = [&](const QString& file, int rep) {
        for (int i = 0; i < unplaced->count(); ++i) {
            if (unplaced->item(i)->text().startsWith(file)) {
                unplaced->setCurrentRow(i);
            }
        }
        ASSERT_TRUE(unplaced->currentItem()->text().startsWith(file));
        wiz.getAssignSubject()->setText(QStringLiteral("S01"));
        wiz.getAssignMovement()->setCurrentText(QStringLiteral("knee_flexion"));
        wiz.getAssignRepetition()->setValue(rep);
        wiz.getAssignButton()->click();
    };
    assign(QStringLiteral("extra/mystery_01.tsv"), 2);
    EXPECT_EQ(trials->rowCount(), before + 1);
    assign(QStringLiteral("extra/mystery_01_K1.csv"), 2);
    EXPECT_EQ(trials->rowCount(), before + 1);
    const int row = trials->rowCount() - 1;
    EXPECT_EQ(trials->item(row, 0)->text(), QStringLiteral("S01"));
    EXPECT_EQ(trials->item(row, 2)->text(), QStringLiteral("2"));
    EXPECT_EQ(trials->item(row, 5)->text(), QStringLiteral("extra/mystery_01.tsv"));
    EXPECT_EQ(trials->item(row, 6)->text(), QStringLiteral("extra/mystery_01_K1.csv"));
    EXPECT_EQ(unplaced->count(), 1);
    // The trial has its MB file: a second is refused (a message box, closed here), nothing moves.
    QTimer::singleShot(200, [] {
        if (auto* box = qobject_cast<QMessageBox*>(QApplication::activeModalWidget())) {
            box->accept();
        }
    });
    assign(QStringLiteral("extra/mystery_02.tsv"), 2);
    EXPECT_EQ(trials->rowCount(), before + 1);
    EXPECT_EQ(unplaced->count(), 1);
    wiz.next();
    EXPECT_EQ(wiz.currentId(), app::NewSessionWizard::ModelPage);
    wiz.reject();
}

// Settings ▸ Learned model…: a model file refused with the reason, a model taken (the LM row in
// the tables and in the methods' combos, chosen by name for a segment), the setting saved
// relative to the session, and undone.
TEST(Gui, ALearnedModelAddsTheLmRowAndASegmentCanUseIt) {
    sim::SimulationOptions o;
    o.subjects = 3;
    o.repetitions = 2;
    o.seed = 11;
    o.movements = {"knee_flexion"};
    o.name = "learned";
    const std::string dir = kTemp + "/gui/learned";
    ASSERT_TRUE(test::simulateOnce(o, dir));
    fs::remove(dir + "/kinframe.json");
    // A ridge model of the session itself (training is the CLI's; here its core function).
    const std::string modelPath = kTemp + "/gui/learned_model.json";
    {
        auto session = io::loadSession(dir);
        ASSERT_TRUE(session.ok());
        auto data = pipeline::prepareSession(*session, {}, pipeline::makeProcessingOptions({}));
        ASSERT_TRUE(data.ok());
        learn::TrainOptions t;
        t.learner = "ridge";
        auto model = pipeline::trainLearnedModel({&*data}, {}, t);
        ASSERT_TRUE(model.ok()) << model.error().str();
        ASSERT_TRUE(learn::saveModel(*model, modelPath).ok());
    }
    app::MainWindow w;
    ASSERT_TRUE(openInWindow(w, dir));
    auto* c = w.getController();
    ASSERT_TRUE(std::isnan(statOf(*c, "knee_flexion", "R_knee", "LM", 0))) << "no model, no row";
    // Without a model LM is offered greyed out, never chosen.
    auto lmEnabled = [&w] {
        auto* box = qobject_cast<QComboBox*>(w.getMethodsTable()->cellWidget(0, 0));
        auto* items = qobject_cast<QStandardItemModel*>(box->model());
        return items->item(box->findText(QStringLiteral("LM")))->isEnabled();
    };
    EXPECT_FALSE(lmEnabled());

    const std::string bad = kTemp + "/gui/not_a_model.json";
    ASSERT_TRUE(util::writeFileAtomically(bad, "[1, 2, 3]").ok());
    QString why;
    EXPECT_FALSE(w.setLearnedModel(QString::fromStdString(bad), &why));
    EXPECT_TRUE(why.contains(QStringLiteral("not_a_model.json"))) << why.toStdString();
    EXPECT_TRUE(c->getEdits().settings.learnedModel.empty());

    ASSERT_TRUE(w.setLearnedModel(QString::fromStdString(modelPath), &why)) << why.toStdString();
    ASSERT_TRUE(waitFor(c, SIGNAL(analysisUpdated())));
    EXPECT_TRUE(std::isfinite(statOf(*c, "knee_flexion", "R_knee", "LM", 0)));
    EXPECT_TRUE(lmEnabled());
    // Ticked in the Angles tab, LM is drawn on every plot, the geodesic error's included.
    {
        w.showTab(QStringLiteral("Angles"));
        auto* tab = w.findChild<app::AnglesTab*>();
        ASSERT_NE(tab, nullptr);
        auto* list = tab->findChild<QListWidget*>();
        ASSERT_NE(list, nullptr);
        const auto lmItems = list->findItems(QStringLiteral("LM"), Qt::MatchExactly);
        ASSERT_EQ(lmItems.size(), 1);
        lmItems.front()->setCheckState(Qt::Checked);
        QTest::qWait(300);
        for (const widgets::CurvePlot* plot : tab->getPlots()) {
            const QString readout = plot->formatReadout(50);
            EXPECT_TRUE(plot->getLegendEntries().filter(QRegularExpression("^LM\\b")).size() == 1)
                << plot->getTitle().toStdString() << ": "
                << plot->getLegendEntries().join(QStringLiteral(" | ")).toStdString();
            EXPECT_TRUE(readout.contains(QRegularExpression("LM[^,]* -?[0-9]")))
                << plot->getTitle().toStdString() << ": " << readout.toStdString();
        }
        lmItems.front()->setCheckState(Qt::Unchecked);
    }
    // The methods table's combo offers LM by name; choosing it sets the segment's method.
    QTableWidget* methods = w.getMethodsTable();
    int legRow = -1;
    for (int r = 0; r < methods->rowCount(); ++r) {
        legRow = methods->verticalHeaderItem(r)->text() == QStringLiteral("R_leg") ? r : legRow;
    }
    ASSERT_GE(legRow, 0);
    auto* combo = qobject_cast<QComboBox*>(methods->cellWidget(legRow, 0));
    ASSERT_NE(combo, nullptr);
    const int lm = combo->findText(QStringLiteral("LM"));
    ASSERT_GE(lm, 0);
    EXPECT_EQ(combo->findText(QStringLiteral("PW")), lm - 1); // the table's order
    combo->setCurrentIndex(lm);
    emit combo->activated(lm);
    ASSERT_TRUE(waitFor(c, SIGNAL(analysisUpdated())));
    EXPECT_EQ(c->getEdits().getSegmentSettings("R_leg").method, Method::LM);
    const auto saved = nlohmann::json::parse(*util::readWholeFile(dir + "/kinframe.json"));
    EXPECT_EQ(saved.at("settings").at("learned_model"), "../learned_model.json");
    EXPECT_EQ(saved.at("methods").at("R_leg").at("method"), "LM");
    // Undo both: no method LM, no model.
    c->getUndoStack()->undo();
    c->getUndoStack()->undo();
    ASSERT_TRUE(waitFor(c, SIGNAL(analysisUpdated())));
    EXPECT_TRUE(c->getEdits().settings.learnedModel.empty());
    EXPECT_NE(c->getEdits().getSegmentSettings("R_leg").method, Method::LM);
}

// One trial excluded from the tree's context menu (and back with Edit's Ctrl+E), the S and E
// keys setting the events at the playback's time, a typed event time, and Help's texts.
TEST(Gui, ATrialIsExcludedFromTheTreeAndEventsAreSetByKeyAndByTypedTime) {
    const std::string dir = copyMini("trial_edits");
    app::MainWindow w;
    ASSERT_TRUE(openInWindow(w, dir));
    auto* c = w.getController();
    w.selectTrial(1);
    const std::string key = c->getData()->trials.at(1).key;
    QMenu* menu = w.makeTrialMenu(1);
    QStringList texts;
    for (QAction* a : menu->actions()) {
        texts << a->text();
    }
    ASSERT_TRUE(texts.contains(QStringLiteral("Exclude this trial")))
        << texts.join("|").toStdString();
    EXPECT_TRUE(texts.contains(QStringLiteral("Events auto for this trial")));
    EXPECT_TRUE(texts.contains(QStringLiteral("Open the folder of its files")));
    menu->actions().at(0)->trigger();
    ASSERT_TRUE(waitFor(c, SIGNAL(analysisUpdated())));
    EXPECT_TRUE(c->getData()->trials.at(1).excluded);
    EXPECT_FALSE(c->getData()->trials.at(0).excluded) << "only that trial";
    EXPECT_EQ(c->getEdits().excludedTrials, std::vector<std::string>{key});
    QMenu* again = w.makeTrialMenu(1);
    EXPECT_EQ(again->actions().at(0)->text(), QStringLiteral("Include this trial"));
    // Edit ▸ Exclude / include this trial (Ctrl+E) on the shown trial brings it back.
    QAction* editExclude = nullptr;
    for (QAction* menu : w.menuBar()->actions()) {
        for (QAction* a : menu->menu() != nullptr ? menu->menu()->actions() : QList<QAction*>{}) {
            editExclude =
                a->text() == QStringLiteral("Exclude / include this trial") ? a : editExclude;
        }
    }
    ASSERT_NE(editExclude, nullptr);
    EXPECT_EQ(editExclude->shortcut(), QKeySequence(Qt::CTRL | Qt::Key_E));
    editExclude->trigger();
    ASSERT_TRUE(waitFor(c, SIGNAL(analysisUpdated())));
    EXPECT_FALSE(c->getData()->trials.at(1).excluded);
    EXPECT_TRUE(c->getEdits().excludedTrials.empty());

    // S at a playback time: the MB start there, the chosen Kinect's at the same instant.
    const auto before = c->getData()->trials.at(1);
    const double t = before.mbEvents.startS + 0.25;
    w.getPlayback()->setTime(t);
    QTest::keyClick(&w, Qt::Key_S);
    ASSERT_TRUE(waitFor(c, SIGNAL(analysisUpdated())));
    const auto& ev = c->getEdits().events.at(key);
    ASSERT_TRUE(ev.mb.has_value());
    EXPECT_NEAR(ev.mb->startS, w.getPlayback()->getTime(), 1e-9);
    EXPECT_NEAR(ev.mb->endS, before.mbEvents.endS, 1e-9) << "E was not pressed";
    const auto& k = before.chosenKinect == 0 ? ev.kinect1 : ev.kinect2;
    ASSERT_TRUE(k.has_value());
    EXPECT_NEAR(k->startS, w.getPlayback()->getTime() + before.kinectLagS, 1e-9);
    EXPECT_EQ(ev.source, "manual");
    // E before the start is refused: nothing changes.
    w.getPlayback()->setTime(before.mbEvents.startS);
    QTest::keyClick(&w, Qt::Key_E);
    QTest::qWait(300);
    EXPECT_NEAR(c->getEdits().events.at(key).mb->endS, before.mbEvents.endS, 1e-9);

    // A typed MB end time.
    w.showTab(QStringLiteral("Sync"));
    QDoubleSpinBox* end = w.getSyncTab()->getTimeFields().at(1);
    const double typed = before.mbEvents.endS - 0.5;
    end->setValue(typed);
    emit end->editingFinished();
    ASSERT_TRUE(waitFor(c, SIGNAL(analysisUpdated())));
    EXPECT_NEAR(c->getEdits().events.at(key).mb->endS, typed, 1e-9);
    EXPECT_NEAR(c->getData()->trials.at(1).mbEvents.endS, typed, 1e-9);

    // Help: the shortcuts name S and E; the user guide is the README.
    EXPECT_TRUE(app::MainWindow::getShortcutsText().contains(QStringLiteral("S\tstart event")));
    EXPECT_TRUE(QFileInfo::exists(app::getUserGuidePath()));
}

// The Agreement tab below 3 subjects says n/a on its plots instead of drawing empty axes.
TEST(Gui, AgreementTabBelowThreeSubjectsSaysNa) {
    const std::string dir = copyMini("agreement_na");
    app::MainWindow w;
    ASSERT_TRUE(openInWindow(w, dir));
    w.selectTrial(0);
    w.showTab(QStringLiteral("Agreement"));
    QTest::qWait(200);
    const auto& plots = w.getAgreementTab()->getPlots();
    ASSERT_EQ(plots.size(), 2u);
    for (auto* plot : plots) {
        EXPECT_TRUE(plot->chart()->title().contains(QStringLiteral("n/a: fewer than 3 subjects")))
            << plot->chart()->title().toStdString();
        // Across the plot area, with no lone point or empty axes behind it.
        EXPECT_TRUE(plot->getPlaceholder().startsWith(QStringLiteral("n/a: fewer than 3")));
        EXPECT_TRUE(plot->getLegendEntries().isEmpty());
    }
}

namespace {
// A mouse event sent to a plot's viewport at a widget position.
void sendMouse(widgets::CurvePlot* plot, QEvent::Type type, const QPoint& at,
               Qt::MouseButton button, Qt::MouseButtons buttons) {
    QMouseEvent e(type, QPointF(at), plot->viewport()->mapToGlobal(QPointF(at)), button, buttons,
                  Qt::NoModifier);
    QApplication::sendEvent(plot->viewport(), &e);
}
} // namespace

// The plots read off as in Visual3D: hovering shows the curves' values under the mouse, the
// wheel zooms about it, a drag pans, a double click goes back to the whole data, a click seeks.
// An error plot (the geodesic error's) never runs below 0: its mean − SD band and its axis stop
// there, while an angle plot of the same curve goes below.
TEST(Gui, AnErrorPlotStopsAtZero) {
    widgets::PlotCurve c{QStringLiteral("TP"), Qt::blue, {}, {}, {}, false};
    for (int p = 0; p <= 100; ++p) {
        c.x.push_back(p);
        c.mean.push_back(3.0 + 0.05 * p);
        c.sd.push_back(6.0);
    }
    widgets::CurvePlot angle, error;
    angle.setAxisTitles(QStringLiteral("% of movement"), QStringLiteral("angle (°)"));
    error.setAxisTitles(QStringLiteral("% of movement"), QStringLiteral("error (°)"));
    error.setYFloor(0.0);
    angle.setCurves({c});
    error.setCurves({c});
    EXPECT_LT(angle.getYRange().first, 0.0);
    EXPECT_GT(error.getYRange().first, -1e-6);
    EXPECT_GT(error.getYRange().second, 9.0);
}

TEST(Gui, APlotReadsOffZoomsPansAndResets) {
    widgets::CurvePlot plot;
    plot.setAxisTitles(QStringLiteral("% of movement"), QStringLiteral("angle (°)"));
    widgets::PlotCurve a{QStringLiteral("MB (n = 3 trials)"), Qt::darkGray, {}, {}, {}, false};
    widgets::PlotCurve b{QStringLiteral("TP"), Qt::blue, {}, {}, {}, true};
    for (int p = 0; p <= 100; ++p) {
        a.x.push_back(p);
        a.mean.push_back(40.0 * std::sin(p * 0.05));
        a.sd.push_back(2.0 + 0.01 * p);
        b.x.push_back(p);
        b.mean.push_back(-0.3 * p + 7.0);
    }
    plot.setCurves({a, b});
    plot.resize(600, 360);
    plot.show();
    QTest::qWait(50);
    // Hover at 30 %: each curve's value there, to one decimal, with the SD of the banded one.
    const auto [ylo, yhi] = plot.getYRange();
    sendMouse(&plot, QEvent::MouseMove, plot.mapToWidget(30, 0.5 * (ylo + yhi)), Qt::NoButton,
              Qt::NoButton);
    const QString shown = plot.getShownReadout();
    EXPECT_TRUE(shown.startsWith(QStringLiteral("30 %"))) << shown.toStdString();
    EXPECT_TRUE(shown.contains(
        QStringLiteral("MB: %1 ± %2°").arg(40.0 * std::sin(1.5), 0, 'f', 1).arg(2.3, 0, 'f', 1)))
        << shown.toStdString();
    EXPECT_TRUE(shown.contains(QStringLiteral("TP: %1°").arg(-2.0, 0, 'f', 1)))
        << shown.toStdString();
    // The wheel zooms in about the mouse: a narrower range that still holds 30 %.
    const auto [x0, x1] = plot.getXRange();
    const QPoint at = plot.mapToWidget(30, 0.5 * (ylo + yhi));
    QWheelEvent wheel(QPointF(at), plot.viewport()->mapToGlobal(QPointF(at)), QPoint(),
                      QPoint(0, 240), Qt::NoButton, Qt::NoModifier, Qt::NoScrollPhase, false);
    QApplication::sendEvent(plot.viewport(), &wheel);
    const auto [z0, z1] = plot.getXRange();
    EXPECT_TRUE(plot.isZoomed());
    EXPECT_LT(z1 - z0, 0.7 * (x1 - x0));
    EXPECT_LT(z0, 30.0);
    EXPECT_GT(z1, 30.0);
    EXPECT_NEAR((30.0 - z0) / (z1 - z0), (30.0 - x0) / (x1 - x0), 0.02); // about the mouse
    // A drag to the right by a quarter of the plot pans the view left, and seeks nowhere.
    QSignalSpy seeks(&plot, &widgets::CurvePlot::seekRequested);
    const QPoint from = plot.mapToWidget(z0 + 0.4 * (z1 - z0), 0.5 * (ylo + yhi));
    const QPoint to = plot.mapToWidget(z0 + 0.65 * (z1 - z0), 0.5 * (ylo + yhi));
    sendMouse(&plot, QEvent::MouseButtonPress, from, Qt::LeftButton, Qt::LeftButton);
    sendMouse(&plot, QEvent::MouseMove, to, Qt::NoButton, Qt::LeftButton);
    sendMouse(&plot, QEvent::MouseButtonRelease, to, Qt::LeftButton, Qt::NoButton);
    const auto [p0, p1] = plot.getXRange();
    EXPECT_NEAR(p0, z0 - 0.25 * (z1 - z0), 0.03 * (z1 - z0));
    EXPECT_NEAR(p1 - p0, z1 - z0, 1e-6);
    EXPECT_EQ(seeks.count(), 0);
    // A double click: the whole data again.
    QTest::mouseDClick(plot.viewport(), Qt::LeftButton, Qt::NoModifier, to);
    EXPECT_FALSE(plot.isZoomed());
    EXPECT_NEAR(plot.getXRange().first, x0, 1e-9);
    EXPECT_NEAR(plot.getXRange().second, x1, 1e-9);
    // A click (no move) seeks to its x.
    seeks.clear();
    const QPoint click = plot.mapToWidget(62, 0.5 * (ylo + yhi));
    sendMouse(&plot, QEvent::MouseButtonPress, click, Qt::LeftButton, Qt::LeftButton);
    sendMouse(&plot, QEvent::MouseButtonRelease, click, Qt::LeftButton, Qt::NoButton);
    ASSERT_EQ(seeks.count(), 1);
    EXPECT_NEAR(seeks.at(0).at(0).toDouble(), 62.0, 0.5);
}

// A scatter's extreme points stay whole even where they fall on a tick (the lowest
// Bland–Altman point was cut in half at the axis): half a marker of room at either end.
TEST(Gui, AScattersExtremePointsAreWhole) {
    widgets::CurvePlot plot;
    plot.setAxisTitles(QStringLiteral("mean (°)"), QStringLiteral("K − MB (°)"));
    widgets::PlotCurve pts{
        QStringLiteral("TP"), Qt::blue, {100, 110, 120, 130}, {-30, 0, 15, 30}, {}, false, true};
    plot.setCurves({pts});
    plot.resize(500, 360);
    plot.show();
    QTest::qWait(50);
    const QRectF area = plot.chart()->plotArea();
    for (size_t i = 0; i < pts.x.size(); ++i) {
        const QPointF at = plot.chart()->mapToPosition(QPointF(pts.x[i], pts.mean[i]));
        EXPECT_GE(at.y(), area.top() + 4.0) << pts.mean[i];
        EXPECT_LE(at.y(), area.bottom() - 4.0) << pts.mean[i];
        EXPECT_GE(at.x(), area.left() + 4.0) << pts.x[i];
        EXPECT_LE(at.x(), area.right() - 4.0) << pts.x[i];
    }
}

// One time cursor: the playback moves the cursor of the Sync plots (each at its own clock's
// time through the events) and of the Angles plots (at % of the movement); clicking an
// Angles plot seeks the playback, and so the 3D view.
TEST(Gui, OneTimeCursorIsSharedByThePlaybackAndThePlots) {
    const std::string dir = copyMini("time_cursor");
    app::MainWindow w;
    ASSERT_TRUE(openInWindow(w, dir));
    w.selectTrial(0);
    QTest::qWait(200);
    const auto& t = w.getController()->getData()->trials[0];
    const double start = t.mbEvents.startS, end = t.mbEvents.endS;
    const double at = start + 0.25 * (end - start);
    w.getPlayback()->setTime(at);
    const auto& sync = w.getSyncTab()->getPlots();
    EXPECT_NEAR(sync[0]->getTimeCursor(), at, 1e-9);
    const auto& k = t.kinectEvents[static_cast<size_t>(t.chosenKinect)];
    const size_t kplot = 1 + static_cast<size_t>(t.chosenKinect);
    ASSERT_LT(kplot, sync.size());
    EXPECT_NEAR(sync[kplot]->getTimeCursor(), k.startS + 0.25 * (k.endS - k.startS), 1e-6);
    const auto& angles = w.getAnglesTab()->getPlots();
    ASSERT_EQ(angles.size(), 4u);
    for (auto* p : angles) {
        EXPECT_NEAR(p->getTimeCursor(), 25.0, 1e-6);
    }
    // A click at 70 % of the movement on the ζ plot seeks there.
    w.showTab(QStringLiteral("Angles"));
    QTest::qWait(100);
    auto* zeta = angles[1];
    const auto [ylo, yhi] = zeta->getYRange();
    const QPoint click = zeta->mapToWidget(70, 0.5 * (ylo + yhi));
    sendMouse(zeta, QEvent::MouseButtonPress, click, Qt::LeftButton, Qt::LeftButton);
    sendMouse(zeta, QEvent::MouseButtonRelease, click, Qt::LeftButton, Qt::NoButton);
    EXPECT_NEAR(w.getPlayback()->getTime(), start + 0.7 * (end - start), 0.02);
    EXPECT_NEAR(angles[0]->getTimeCursor(), 70.0, 1.5);
    EXPECT_NEAR(sync[0]->getTimeCursor(), w.getPlayback()->getTime(), 1e-9);
    // The 3D view's caption follows: the same frame.
    const scene::SceneContent c =
        scene::makeTrialScene(w.getTrialView(), w.getPlayback()->getTime());
    EXPECT_NE(c.caption.find("70 % of movement"), std::string::npos) << c.caption;
}

// Every legend whole at the window's size, naming what "selected" is and counting in English.
TEST(Gui, LegendsAreWholeAndNameTheSelectedMethod) {
    const std::string dir = copyMini("legends");
    app::MainWindow w;
    ASSERT_TRUE(openInWindow(w, dir));
    auto* c = w.getController();
    io::Edits e = c->getEdits();
    e.methods["R_thigh"].method = Method::EB; // the knee: thigh EB, leg TP
    c->applyEdits(e, QStringLiteral("EB thigh"));
    ASSERT_TRUE(waitFor(c, SIGNAL(analysisUpdated())));
    const auto* d = c->getData();
    int knee = -1;
    for (size_t i = 0; i < d->trials.size(); ++i) {
        if (d->movements[static_cast<size_t>(d->trials[i].movementIndex)].joint == "R_knee") {
            knee = static_cast<int>(i);
            break;
        }
    }
    ASSERT_GE(knee, 0);
    w.selectTrial(knee);
    w.showTab(QStringLiteral("Angles"));
    QTest::qWait(200);
    const auto& plots = w.getAnglesTab()->getPlots();
    for (size_t i = 0; i < plots.size(); ++i) {
        const QStringList entries = plots[i]->getLegendEntries();
        EXPECT_TRUE(plots[i]->isLegendWhole()) << "plot " << i;
        EXPECT_TRUE(std::any_of(entries.begin(), entries.end(),
                                [](const QString& entry) {
                                    return entry.startsWith(
                                        QStringLiteral("selected (R_thigh EB · R_leg TP)"));
                                }))
            << "plot " << i << ": " << entries.join(QStringLiteral(" | ")).toStdString();
        for (const QString& entry : entries) {
            EXPECT_FALSE(entry.contains(QStringLiteral("n = 1 trials"))) << entry.toStdString();
        }
    }
}

// The session tree shows its labels whole: every column as wide as its contents and the dock
// as wide as the columns.
TEST(Gui, TheSessionTreeCutsNoLabel) {
    const std::string dir = copyMini("tree_widths");
    app::MainWindow w;
    ASSERT_TRUE(openInWindow(w, dir));
    QTest::qWait(200);
    QTreeWidget* tree = w.getTree();
    int total = 0;
    const QFontMetrics fm(tree->font());
    for (int c = 0; c < tree->columnCount(); ++c) {
        int widest = 0;
        for (QTreeWidgetItemIterator it(tree); *it != nullptr; ++it) {
            int depth = 0;
            for (QTreeWidgetItem* p = (*it)->parent(); p != nullptr; p = p->parent()) {
                ++depth;
            }
            widest = std::max(widest, fm.horizontalAdvance((*it)->text(c)) +
                                          (c == 0 ? tree->indentation() * (depth + 1) : 0));
        }
        EXPECT_GE(tree->header()->sectionSize(c), widest) << "column " << c;
        total += tree->header()->sectionSize(c);
    }
    EXPECT_GE(tree->viewport()->width(), total) << "the dock widened to the columns";
}

namespace {
// The points of a trial's scene that a camera placement leaves out of view (a pinhole of
// vertical view angle c.viewAngle and aspect width/height), over every 5th MB frame.
std::string findPointsOutOfView(const scene::TrialView& v, scene::CameraPreset preset,
                                double aspect) {
    const auto& t = v.data->trials[v.trial];
    const double tanV = std::tan(15.0 * M_PI / 180.0), tanH = tanV * aspect;
    size_t outside = 0, seen = 0;
    std::string first;
    for (size_t k = 0; k < t.mbFull.samples; k += 5) {
        scene::SceneContent content = scene::makeTrialScene(v, t.mbFull.timeAt(k));
        EXPECT_TRUE(content.hasExtent);
        const scene::CameraPlacement c = scene::placeCamera(preset, content, aspect);
        const Vec3 forward = (c.focal - c.position).normalized();
        const Vec3 right = forward.cross(c.up).normalized();
        const Vec3 up = right.cross(forward);
        for (const auto& sk : content.skeletons) {
            for (const Vec3& p : sk.points) {
                if (!p.allFinite()) {
                    continue;
                }
                ++seen;
                const Vec3 d = p - c.position;
                const double depth = d.dot(forward);
                if (depth <= 0 || std::abs(d.dot(right) / depth) > tanH ||
                    std::abs(d.dot(up) / depth) > tanV) {
                    if (outside++ == 0) {
                        first = "frame " + std::to_string(k) + " point (" + std::to_string(p.x()) +
                                ", " + std::to_string(p.y()) + ", " + std::to_string(p.z()) + ")";
                    }
                }
            }
        }
    }
    return seen == 0 ? "no point drawn"
           : outside == 0
               ? std::string()
               : std::to_string(outside) + " of " + std::to_string(seen) + " out, first " + first;
}
} // namespace

// The camera presets frame the whole playback: the side view (key 2) keeps a raised arm, the
// front view (key 1) of the KERAAL ELK trial keeps the feet, in a view as wide as it is high,
// 4:3 and 16:9.
TEST(Gui, TheCameraPresetsKeepTheWholeTrialInView) {
    const std::string dir = copyMini("camera");
    app::MainWindow w;
    ASSERT_TRUE(openInWindow(w, dir));
    const auto* d = w.getController()->getData();
    int shoulder = -1;
    for (size_t i = 0; i < d->trials.size(); ++i) {
        if (d->movements[static_cast<size_t>(d->trials[i].movementIndex)].id ==
            "shoulder_flexion") {
            shoulder = static_cast<int>(i);
            break;
        }
    }
    ASSERT_GE(shoulder, 0);
    w.selectTrial(shoulder);
    QTest::qWait(200);
    for (const double aspect : {4.0 / 3.0, 1.0, 16.0 / 9.0}) {
        for (auto preset : {scene::CameraPreset::Side, scene::CameraPreset::Front,
                            scene::CameraPreset::Oblique, scene::CameraPreset::Top}) {
            EXPECT_EQ(findPointsOutOfView(w.getTrialView(), preset, aspect), "")
                << "mini shoulder flexion, preset " << static_cast<int>(preset) << ", aspect "
                << aspect;
        }
    }
    // The overlay: the trial, the time and frame, and the colours' legend.
    const scene::SceneContent c = scene::makeTrialScene(
        w.getTrialView(), d->trials[static_cast<size_t>(shoulder)].mbEvents.startS);
    EXPECT_NE(c.caption.find(d->trials[static_cast<size_t>(shoulder)].key), std::string::npos);
    EXPECT_NE(c.caption.find("0 % of movement"), std::string::npos) << c.caption;
    EXPECT_NE(c.caption.find("frame "), std::string::npos) << c.caption;
    ASSERT_GE(c.legend.size(), 2u);
    EXPECT_EQ(c.legend[0].first, "MB markers and joint centres");

    const std::string keraal = std::string(KINFRAME_REAL_SAMPLES_DIR) + "/keraal";
    if (!fs::exists(keraal)) {
        GTEST_SKIP() << "real sample not found: " << keraal;
    }
    const std::string elk = kTemp + "/gui/camera_elk";
    fs::remove_all(elk);
    fs::create_directories(elk);
    auto session = io::makeKeraalSession(keraal, elk);
    ASSERT_TRUE(session.ok()) << session.error().str();
    ASSERT_TRUE(io::saveSession(*session).ok());
    app::MainWindow we;
    ASSERT_TRUE(openInWindow(we, elk));
    we.selectTrial(0);
    QTest::qWait(200);
    EXPECT_EQ(findPointsOutOfView(we.getTrialView(), scene::CameraPreset::Front, 4.0 / 3.0), "");
    EXPECT_EQ(findPointsOutOfView(we.getTrialView(), scene::CameraPreset::Side, 4.0 / 3.0), "");
    // A real cohort's trial (UI-PRMD, Vicon's lab frame) too.
    const std::string uiprmd = std::string(KINFRAME_REAL_SAMPLES_DIR) + "/ui_prmd";
    if (fs::exists(uiprmd)) {
        const std::string dirU = kTemp + "/gui/camera_uiprmd";
        fs::remove_all(dirU);
        fs::create_directories(dirU);
        auto su = io::makeUiPrmdSession(uiprmd, dirU);
        ASSERT_TRUE(su.ok()) << su.error().str();
        ASSERT_TRUE(io::saveSession(*su).ok());
        app::MainWindow wu;
        ASSERT_TRUE(openInWindow(wu, dirU));
        wu.selectTrial(0);
        QTest::qWait(200);
        for (auto preset : {scene::CameraPreset::Front, scene::CameraPreset::Side}) {
            EXPECT_EQ(findPointsOutOfView(wu.getTrialView(), preset, 4.0 / 3.0), "");
        }
    }
    // A 6-DoF reference has no marker points: the legend names its bodies instead.
    const scene::SceneContent ce = scene::makeTrialScene(we.getTrialView(), 0.0);
    ASSERT_FALSE(ce.legend.empty());
    EXPECT_EQ(ce.legend[0].first, "MB rigid bodies (6 DoF)");
}

// Edit > Bodies and marker map: the KERAAL ELK file's left arm and forearm targets are swapped;
// the editor reads the body check's proposal, one button applies it, and after the reload the
// left elbow is computed and the warning gone; undo writes session.json back and the warning
// returns.
TEST(Gui, TheBodiesEditorAppliesTheProposedSwapWithUndo) {
    const std::string keraal = std::string(KINFRAME_REAL_SAMPLES_DIR) + "/keraal";
    if (!fs::exists(keraal)) {
        GTEST_SKIP() << "real sample not found: " << keraal;
    }
    const std::string elk = kTemp + "/gui/bodies_editor";
    fs::remove_all(elk);
    fs::create_directories(elk);
    auto session = io::makeKeraalSession(keraal, elk);
    ASSERT_TRUE(session.ok()) << session.error().str();
    ASSERT_TRUE(io::saveSession(*session).ok());
    const auto original = session->bodies;
    app::MainWindow w;
    ASSERT_TRUE(openInWindow(w, elk));
    auto* c = w.getController();
    w.selectTrial(0);
    auto swapped = [c] {
        for (const auto& warning : c->getData()->trials.at(0).quality.warnings) {
            if (warning.find("look swapped") != std::string::npos) {
                return true;
            }
        }
        return false;
    };
    ASSERT_TRUE(swapped());
    {
        app::SessionMapsDialog dialog(c, 0, &w);
        ASSERT_EQ(dialog.getProposedSwaps().size(), 1u);
        EXPECT_TRUE(dialog.getSwapButton()->isEnabled());
        EXPECT_EQ(dialog.getMaps().bodies, original); // nothing changed by opening it
        dialog.getSwapButton()->click();
        const auto maps = dialog.getMaps();
        EXPECT_EQ(maps.bodies.at("L_arm"), original.at("L_forearm"));
        EXPECT_EQ(maps.bodies.at("L_forearm"), original.at("L_arm"));
        dialog.apply();
    }
    ASSERT_TRUE(waitFor(c, SIGNAL(loaded())));
    auto onDisk = io::loadSession(elk);
    ASSERT_TRUE(onDisk.ok());
    EXPECT_EQ(onDisk->bodies.at("L_arm"), original.at("L_forearm"));
    EXPECT_EQ(onDisk->movements.size(), session->movements.size()); // the rest kept
    EXPECT_FALSE(swapped());
    const auto seg = c->getData()->model.findSegment("L_arm");
    ASSERT_TRUE(seg.has_value());
    EXPECT_EQ(c->getData()->trials.at(0).unavailable.at(static_cast<size_t>(*seg)), "");
    EXPECT_EQ(c->getUndoStack()->undoText(),
              QStringLiteral("Swap the bodies of L_arm and L_forearm"));
    // Undo: the file's old map, and the diagnosis again.
    c->getUndoStack()->undo();
    ASSERT_TRUE(waitFor(c, SIGNAL(loaded())));
    onDisk = io::loadSession(elk);
    ASSERT_TRUE(onDisk.ok());
    EXPECT_EQ(onDisk->bodies, original);
    EXPECT_TRUE(swapped());
    // Redo: swapped again.
    c->getUndoStack()->redo();
    ASSERT_TRUE(waitFor(c, SIGNAL(loaded())));
    EXPECT_FALSE(swapped());
}

// The Angles, Statistics and Agreement tabs offer the joints the trial's movement analyses
// (one in the mini session's movements), not every joint of the model, whose plots would be
// empty without a word.
TEST(Gui, TheJointCombosOfferTheMovementsJoints) {
    const std::string dir = copyMini("joint_combos");
    app::MainWindow w;
    ASSERT_TRUE(openInWindow(w, dir));
    const auto* d = w.getController()->getData();
    ASSERT_NE(d, nullptr);
    w.selectTrial(0);
    const auto& mv = d->movements[static_cast<size_t>(d->trials[0].movementIndex)];
    for (QWidget* tab : std::initializer_list<QWidget*>{w.getAnglesTab()}) {
        QComboBox* joints = nullptr;
        for (auto* box : tab->findChildren<QComboBox*>()) {
            joints = box->itemText(0) == QStringLiteral("analysed joint") ? box : joints;
        }
        ASSERT_NE(joints, nullptr);
        ASSERT_EQ(joints->count(), 1 + static_cast<int>(mv.joints.size()));
        for (int i = 1; i < joints->count(); ++i) {
            EXPECT_NE(
                std::find(mv.joints.begin(), mv.joints.end(), joints->itemText(i).toStdString()),
                mv.joints.end())
                << joints->itemText(i).toStdString();
        }
        EXPECT_LT(joints->count(), static_cast<int>(d->model.joints.size()));
    }
}

// A session whose kinframe.json is broken does not open, and the window says why whole — the
// file and its line, which the status line cut — in a message that does not block it.
TEST(Gui, ABrokenKinframeJsonIsShownWhole) {
    const std::string dir = copyMini("broken_edits");
    ASSERT_TRUE(util::writeFileAtomically(dir + "/kinframe.json",
                                          "{\"format\": \"kinframe-edits\", \"version\": 1,\n"
                                          " \"settings\": {\"kinect_levl\": 6}}\n")
                    .ok());
    app::MainWindow w;
    w.resize(800, 600);
    w.show();
    QSignalSpy failed(w.getController(), SIGNAL(failed(QString)));
    w.openSession(QString::fromStdString(dir));
    ASSERT_TRUE(failed.count() > 0 || failed.wait(120000));
    QMessageBox* box = w.getFailureMessage();
    ASSERT_NE(box, nullptr);
    EXPECT_TRUE(box->isVisible());
    EXPECT_FALSE(box->isModal());
    const std::string text = box->text().toStdString();
    EXPECT_NE(text.find("kinframe.json"), std::string::npos) << text;
    EXPECT_NE(text.find("kinect_level"), std::string::npos) << text;
}

// A failed open leaves the session shown before open under its own name: the title and the
// status line name it, its trials stay in the tree.
TEST(Gui, AFailedOpenKeepsThePreviousSessionUnderItsOwnName) {
    const std::string good = copyMini("kept_open");
    const std::string broken = copyMini("kept_broken");
    ASSERT_TRUE(
        util::writeFileAtomically(broken + "/kinframe.json", "{\"format\": \"kinframe-edits\"")
            .ok());
    app::MainWindow w;
    w.resize(800, 600);
    w.show();
    w.openSession(QString::fromStdString(good));
    ASSERT_TRUE(waitFor(w.getController(), SIGNAL(loaded())));
    const QString goodName = QFileInfo(QString::fromStdString(good)).fileName();
    EXPECT_TRUE(w.windowTitle().endsWith(goodName)) << w.windowTitle().toStdString();
    QTest::qWait(200);
    const int trees = w.getTree()->topLevelItemCount();
    ASSERT_GT(trees, 0);
    QSignalSpy failed(w.getController(), SIGNAL(failed(QString)));
    w.openSession(QString::fromStdString(broken));
    EXPECT_TRUE(w.windowTitle().endsWith(QStringLiteral("kept_broken")));
    ASSERT_TRUE(failed.count() > 0 || failed.wait(120000));
    EXPECT_TRUE(w.windowTitle().endsWith(goodName)) << w.windowTitle().toStdString();
    EXPECT_TRUE(
        w.statusBar()->currentMessage().contains(goodName + QStringLiteral(" is still open")))
        << w.statusBar()->currentMessage().toStdString();
    EXPECT_EQ(QFileInfo(w.getController()->getFolder()).fileName(), goodName);
    EXPECT_EQ(w.getTree()->topLevelItemCount(), trees);
}
