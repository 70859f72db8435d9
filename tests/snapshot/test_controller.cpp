// The session controller under the orders of events a user produces: edits while the session
// reloads, cancelled reloads followed by another session, failed re-preparation, late
// callbacks of a superseded load, a session with no trial. An edit is never lost and never
// lands in another session's kinframe.json.

#include "MainWindow.h"
#include "SessionController.h"
#include "gui_test_support.h"

#include "kinframe/io/session.h"
#include "kinframe/pipeline/analysis.h"
#include "kinframe/util/files.h"

#include <QAction>
#include <QApplication>
#include <QLabel>
#include <QMenu>
#include <QMenuBar>
#include <QSignalSpy>
#include <QTest>

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <thread>

using namespace kinframe;
namespace fs = std::filesystem;

namespace {

const std::string kTemp = KINFRAME_TEST_TEMP;

std::string copyMini(const std::string& name) {
    return test::copyMiniSession("controller", name);
}

// Waits until the controller has been idle for 400 ms (a finished job may start the next).
bool waitIdle(app::SessionController& c, int ms = 180000) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(ms);
    int idleFor = 0;
    while (std::chrono::steady_clock::now() < end) {
        QTest::qWait(50);
        idleFor = c.isBusy() ? 0 : idleFor + 50;
        if (idleFor >= 400) {
            return true;
        }
    }
    return false;
}

bool openAndWait(app::SessionController& c, const std::string& dir) {
    QSignalSpy spy(&c, SIGNAL(loaded()));
    c.open(QString::fromStdString(dir));
    return spy.wait(120000) && waitIdle(c);
}

int segmentIndex(const app::SessionController& c, const std::string& name) {
    const auto& segs = c.getData()->model.segments;
    for (size_t i = 0; i < segs.size(); ++i) {
        if (segs[i].name == name) {
            return static_cast<int>(i);
        }
    }
    return -1;
}

io::Edits withMethod(io::Edits e, const std::string& segment, Method m) {
    SegmentSettings st = e.getSegmentSettings(segment);
    st.method = m;
    e.methods[segment] = st;
    return e;
}

// A trial's events with its MB start and end moved by the given seconds, its Kinects' kept.
io::TrialEvents withMovedMbEvents(const pipeline::PreparedTrial& t, double startBy, double endBy) {
    io::TrialEvents ev;
    ev.mb = EventPair{t.mbEvents.startS + startBy, t.mbEvents.endS + endBy};
    ev.kinect1 = t.kinectEvents.at(0);
    if (t.kinectEvents.size() > 1) {
        ev.kinect2 = t.kinectEvents.at(1);
    }
    return ev;
}

} // namespace

TEST(Controller, AnEditWhileTheSessionReloadsIsSavedAndComputed) {
    const std::string dir = copyMini("reload_edit");
    app::SessionController c;
    ASSERT_TRUE(openAndWait(c, dir));
    io::Edits filter = c.getEdits();
    filter.settings.filter = "butterworth";
    c.applyEdits(filter, QStringLiteral("filter"));
    ASSERT_TRUE(c.isBusy()); // the reload runs
    c.applyEdits(withMethod(c.getEdits(), "R_arm", Method::EB), QStringLiteral("method"));
    ASSERT_TRUE(waitIdle(c));
    // Both edits are in the file and in the analysis shown.
    auto saved = io::loadEdits(dir + "/kinframe.json");
    ASSERT_TRUE(saved.ok()) << saved.error().str();
    EXPECT_EQ(saved->settings.filter, "butterworth");
    EXPECT_EQ(saved->getSegmentSettings("R_arm").method, Method::EB);
    EXPECT_EQ(c.getData()->options.filter, "butterworth");
    const int arm = segmentIndex(c, "R_arm");
    ASSERT_GE(arm, 0);
    EXPECT_EQ(c.getSnapshot().selected[static_cast<size_t>(arm)].method, Method::EB);
}

// The snapshot shares the fixed method rows across a change of methods only, and computes them
// again when an alignment changes; either way every row equals a fresh analysis of the edits.
TEST(Controller, SnapshotRowsAreSharedOnlyWhenTheyCannotHaveChanged) {
    const std::string dir = copyMini("snapshot_rows");
    app::SessionController c;
    ASSERT_TRUE(openAndWait(c, dir));
    // Equal element by element, NaN (a joint n/a for a method) equal to NaN.
    auto same = [](const std::vector<double>& a, const std::vector<double>& b) {
        return a.size() == b.size() &&
               std::equal(a.begin(), a.end(), b.begin(), [](double x, double y) {
                   return x == y || (std::isnan(x) && std::isnan(y));
               });
    };
    auto expectFresh = [&c, &same](const char* when) {
        pipeline::Analysis fresh(c.getSharedData());
        fresh.recompute(pipeline::makeAnalysisSettings(c.getData()->model, c.getEdits()));
        // The ranking (kept per segment across recomputations) too.
        const auto& got = c.getSnapshot().tables->ranking;
        const auto& want = fresh.getTables().ranking;
        ASSERT_EQ(got.size(), want.size()) << when;
        auto sameValue = [](double x, double y) {
            return x == y || (std::isnan(x) && std::isnan(y));
        };
        for (size_t i = 0; i < got.size(); ++i) {
            EXPECT_TRUE(got[i].segment == want[i].segment && got[i].movement == want[i].movement &&
                        got[i].method == want[i].method && got[i].rank == want[i].rank &&
                        sameValue(got[i].meanR, want[i].meanR) &&
                        sameValue(got[i].meanRmse, want[i].meanRmse) &&
                        got[i].recommended == want[i].recommended && got[i].note == want[i].note)
                << when << ", ranking row " << i;
        }
        EXPECT_EQ(c.getSnapshot().tables->recommendation, fresh.getTables().recommendation) << when;
        const size_t J = c.getData()->model.joints.size();
        for (size_t t = 0; t < c.getData()->trials.size(); ++t) {
            for (const auto& r : pipeline::kMethodRows) {
                const auto angles = fresh.getKinectAngles(t, r); // joints × 3 × 101
                const auto geo = fresh.getGeodesicErrors(t, r);  // joints × 101
                for (size_t j = 0; j < J; ++j) {
                    const std::vector<double>* got = c.getSnapshot().getJointSeries(t, r, j);
                    ASSERT_NE(got, nullptr);
                    std::vector<double> want(angles.begin() + static_cast<long>(j * 303),
                                             angles.begin() + static_cast<long>((j + 1) * 303));
                    want.insert(want.end(), geo.begin() + static_cast<long>(j * 101),
                                geo.begin() + static_cast<long>((j + 1) * 101));
                    // The angles and the geodesic error (a clamped row, PW or LM, carries its
                    // clamp counts after them).
                    const std::vector<double> head(
                        got->begin(), got->begin() + static_cast<long>(std::min<size_t>(
                                                         got->size(), want.size())));
                    EXPECT_TRUE(same(head, want))
                        << when << ", trial " << t << ", row " << r << ", joint " << j;
                }
            }
        }
    };
    // The joint whose child is R_forearm: its rows follow that segment's settings.
    const auto& model = c.getData()->model;
    const std::optional<int> forearm = model.findSegment("R_forearm");
    ASSERT_TRUE(forearm);
    size_t elbow = model.joints.size();
    for (size_t j = 0; j < model.joints.size(); ++j) {
        if (model.joints[j].child == *forearm) {
            elbow = j;
        }
    }
    ASSERT_LT(elbow, model.joints.size());
    const auto series = [&c](const std::string& row, size_t j) {
        return c.getSnapshot().getJointSeries(0, row, j);
    };
    // Held, so that a series computed again cannot take the same address.
    const auto tpBefore = c.getSnapshot().kinect[0][elbow]; // TP, the first row
    ASSERT_EQ(tpBefore.get(), series("TP", elbow));
    const std::vector<double> selectedBefore = *series("selected", elbow);
    c.applyEdits(withMethod(c.getEdits(), "R_forearm", Method::SF), QStringLiteral("method"));
    ASSERT_TRUE(waitIdle(c));
    EXPECT_EQ(series("TP", elbow), tpBefore.get()); // shared, not recomputed
    EXPECT_FALSE(same(*series("selected", elbow), selectedBefore));
    expectFresh("after a method change");

    io::Edits aligned = c.getEdits();
    aligned.methods["R_forearm"].align = AlignMode::Static;
    c.applyEdits(aligned, QStringLiteral("align"));
    ASSERT_TRUE(waitIdle(c));
    EXPECT_NE(series("TP", elbow), tpBefore.get()); // computed again
    expectFresh("after an alignment change");

    // The thigh is the knee's parent: the leg's ranking follows its method.
    const auto legRanking = [&c] {
        std::vector<double> r;
        for (const auto& row : c.getSnapshot().tables->ranking) {
            if (row.segment == "R_leg") {
                r.push_back(row.meanR);
            }
        }
        return r;
    };
    const std::vector<double> legBefore = legRanking();
    ASSERT_FALSE(legBefore.empty());
    c.applyEdits(withMethod(c.getEdits(), "R_thigh", Method::HH), QStringLiteral("method"));
    ASSERT_TRUE(waitIdle(c));
    EXPECT_NE(legRanking(), legBefore);
    expectFresh("after a parent's method change");
}

TEST(Controller, UndoNeverWritesOneSessionsEditsIntoAnother) {
    const std::string a = copyMini("undo_a");
    const std::string b = copyMini("undo_b");
    app::SessionController c;
    ASSERT_TRUE(openAndWait(c, a));
    c.applyEdits(withMethod(c.getEdits(), "R_arm", Method::SP), QStringLiteral("method"));
    ASSERT_TRUE(waitIdle(c));
    const uint64_t serialA = c.getSessionSerial();
    // A reload (filter change) cancelled at once, then another session opened.
    io::Edits filter = c.getEdits();
    filter.settings.filter = "butterworth";
    c.applyEdits(filter, QStringLiteral("filter"));
    c.cancel();
    ASSERT_TRUE(waitIdle(c));
    ASSERT_TRUE(openAndWait(c, b));
    EXPECT_NE(c.getSessionSerial(), serialA);
    EXPECT_FALSE(c.getUndoStack()->canUndo());
    c.getUndoStack()->undo();
    c.getUndoStack()->undo();
    // Edits of A's serial arriving late are ignored too.
    c.setEditsNow(withMethod(io::Edits{}, "R_arm", Method::PM), serialA);
    ASSERT_TRUE(waitIdle(c));
    EXPECT_FALSE(fs::exists(b + "/kinframe.json"));
    EXPECT_EQ(c.getEdits().getSegmentSettings("R_arm").method, Method::TP);
    // A's file has A's edits.
    auto savedA = io::loadEdits(a + "/kinframe.json");
    ASSERT_TRUE(savedA.ok());
    EXPECT_EQ(savedA->getSegmentSettings("R_arm").method, Method::SP);
}

TEST(Controller, AFailedRepreparationIsShownNotKeptStale) {
    const std::string dir = copyMini("reprepare_fail");
    app::SessionController c;
    ASSERT_TRUE(openAndWait(c, dir));
    const auto& t = c.getData()->trials.front();
    const std::string key = t.key;
    std::string mbPath;
    for (const auto& s : c.getData()->session.subjects) {
        for (const auto& tr : s.trials) {
            if (io::Session::makeTrialKey(s.id, tr) == key) {
                mbPath = tr.mb;
            }
        }
    }
    ASSERT_FALSE(mbPath.empty());
    const size_t before = c.getData()->trials.size();
    // The recording is damaged on disk after the load; then the user moves its start event.
    ASSERT_TRUE(util::writeFileAtomically(mbPath, "NO_OF_FRAMES\t2\nnot a QTM file\n").ok());
    io::Edits e = c.getEdits();
    const io::TrialEvents ev = withMovedMbEvents(t, 0.05, 0.0);
    e.events[key] = ev;
    QSignalSpy failedSpy(&c, SIGNAL(preparationFailed(QString)));
    c.applyEdits(e, QStringLiteral("events"));
    ASSERT_TRUE(waitIdle(c));
    ASSERT_EQ(failedSpy.count(), 1);
    EXPECT_NE(failedSpy.at(0).at(0).toString().toStdString().find(mbPath), std::string::npos)
        << failedSpy.at(0).at(0).toString().toStdString();
    const auto* d = c.getData();
    EXPECT_EQ(d->trials.size(), before - 1);
    for (const auto& tr : d->trials) {
        EXPECT_NE(tr.key, key) << "the trial is kept with stale data";
    }
    ASSERT_EQ(d->failures.size(), 1u);
    EXPECT_EQ(d->failures[0].key, key);
    EXPECT_NE(d->failures[0].error.str().find(mbPath), std::string::npos);
}

TEST(Controller, ALateCallbackOfASupersededLoadIsIgnored) {
    const std::string a = copyMini("late_a");
    const std::string b = copyMini("late_b");
    app::SessionController c;
    std::vector<std::string> shownAtLoaded;
    QObject::connect(&c, &app::SessionController::loaded,
                     [&] { shownAtLoaded.push_back(c.getData()->session.folder); });
    c.open(QString::fromStdString(a));
    // Let A's load finish and queue its result without the event loop running...
    std::this_thread::sleep_for(std::chrono::seconds(6));
    // ...then open B: A's queued result must not be shown.
    c.open(QString::fromStdString(b));
    ASSERT_TRUE(waitIdle(c));
    QTest::qWait(300);
    ASSERT_EQ(shownAtLoaded.size(), 1u);
    EXPECT_EQ(fs::path(shownAtLoaded[0]).filename(), "late_b");
    EXPECT_EQ(fs::path(c.getFolder().toStdString()).filename(), "late_b");
}

TEST(Controller, ASessionWithNoTrialLeavesNoDanglingView) {
    const std::string mini = copyMini("no_trial_first");
    const std::string empty = kTemp + "/controller/no_trial";
    fs::remove_all(empty);
    fs::create_directories(empty + "/S01/static");
    fs::copy(mini + "/S01/static", empty + "/S01/static", fs::copy_options::recursive);
    ASSERT_TRUE(
        util::writeFileAtomically(empty + "/session.json",
                                  R"({"format": "kinframe-session", "version": 1, "name": "empty",
            "subjects": [{"id": "S01", "static": {"mb": "S01/static/mb.tsv",
                          "kinect": ["S01/static/kinect1.csv"]}, "trials": []}]})")
            .ok());
    app::MainWindow w;
    w.resize(1000, 700);
    w.show();
    auto* c = w.getController();
    w.openSession(QString::fromStdString(mini));
    ASSERT_TRUE(waitIdle(*c));
    ASSERT_NE(w.getTrialView().data, nullptr);
    w.openSession(QString::fromStdString(empty));
    ASSERT_TRUE(waitIdle(*c));
    ASSERT_EQ(c->getData()->trials.size(), 0u);
    EXPECT_EQ(w.getTrialView().data, nullptr) << "the 3D view still points at the last session";
    // Toggling every view option redraws nothing that is gone.
    for (QAction* menu : w.menuBar()->actions()) {
        if (menu->menu() == nullptr) {
            continue;
        }
        for (QAction* a : menu->menu()->actions()) {
            if (a->isCheckable() && (a->text().contains(QStringLiteral("triads")) ||
                                     a->text().contains(QStringLiteral("Markers")) ||
                                     a->text().contains(QStringLiteral("Side by side")))) {
                a->toggle();
                a->toggle();
            }
        }
    }
    QTest::qWait(100);
    EXPECT_EQ(w.getTrialView().data, nullptr);
}

// Settings that reproduce a run (issue "A lab's folders as they are"): the wavelet, its levels and
// the cluster fit are kinframe.json settings the window sets; each Settings submenu shows its
// current choice checked; a change reprocesses the session with it and stays named in the status
// bar.
TEST(Controller, SettingsMenusShowTheChoiceAndAKinectLevelChangeIsSavedAndApplied) {
    const std::string dir = copyMini("settings_menus");
    app::MainWindow w;
    w.resize(1000, 700);
    w.show();
    auto* c = w.getController();
    w.openSession(QString::fromStdString(dir));
    ASSERT_TRUE(waitIdle(*c));
    QMenu* settings = nullptr;
    for (QAction* menu : w.menuBar()->actions()) {
        if (menu->menu() != nullptr && menu->text().contains(QStringLiteral("Settings"))) {
            settings = menu->menu();
        }
    }
    ASSERT_NE(settings, nullptr);
    auto submenu = [&](const QString& title) -> QMenu* {
        for (QAction* a : settings->actions()) {
            if (a->menu() != nullptr && a->menu()->title() == title) {
                return a->menu();
            }
        }
        return nullptr;
    };
    auto checked = [](QMenu* m) {
        emit m->aboutToShow();
        QStringList on;
        for (QAction* a : m->actions()) {
            if (a->isChecked()) {
                on << a->text();
            }
        }
        return on;
    };
    QMenu* level = submenu(QStringLiteral("Kinect wavelet level"));
    QMenu* euler = submenu(QStringLiteral("Euler/Cardan sequence"));
    ASSERT_NE(level, nullptr);
    ASSERT_NE(euler, nullptr);
    ASSERT_NE(submenu(QStringLiteral("Wavelet")), nullptr);
    ASSERT_NE(submenu(QStringLiteral("Cluster fit")), nullptr);
    EXPECT_EQ(checked(level), QStringList{QStringLiteral("5")});
    EXPECT_EQ(checked(euler), QStringList{QStringLiteral("ZYX")});
    const double before = c->getData()->trials.front().kinectNorm[3].x();
    for (QAction* a : level->actions()) {
        if (a->text() == QStringLiteral("6")) {
            a->trigger();
        }
    }
    ASSERT_TRUE(waitIdle(*c));
    EXPECT_EQ(checked(level), QStringList{QStringLiteral("6")});
    EXPECT_EQ(c->getData()->options.kinectWavelet.level, 6);
    EXPECT_NE(c->getData()->trials.front().kinectNorm[3].x(), before) << "not filtered again";
    auto edits = io::loadEdits(dir + "/kinframe.json");
    ASSERT_TRUE(edits.ok());
    EXPECT_EQ(edits->settings.kinectLevel, 6);
    const auto* label = w.findChild<QLabel*>(QStringLiteral("settingsLabel"));
    ASSERT_NE(label, nullptr);
    EXPECT_TRUE(label->text().contains(QStringLiteral("Kinect level 6")))
        << label->text().toStdString();
    EXPECT_TRUE(label->text().contains(QStringLiteral("Euler ZYX"))) << label->text().toStdString();
    // The Butterworth cut-off is a setting of its own: auto checked, then 6 Hz saved and shown.
    QMenu* cutoff = submenu(QStringLiteral("Butterworth cut-off"));
    ASSERT_NE(cutoff, nullptr);
    EXPECT_EQ(checked(cutoff), QStringList{QStringLiteral("auto (residual analysis)")});
    for (QAction* a : cutoff->actions()) {
        if (a->text() == QStringLiteral("6 Hz")) {
            a->trigger();
        }
    }
    ASSERT_TRUE(waitIdle(*c));
    EXPECT_EQ(checked(cutoff), QStringList{QStringLiteral("6 Hz")});
    auto saved = io::loadEdits(dir + "/kinframe.json");
    ASSERT_TRUE(saved.ok());
    EXPECT_DOUBLE_EQ(saved->settings.butterworthCutoffHz, 6.0);
    // Every level kinframe.json and the command line accept (1 … 12) is offered: the session
    // set to level 10 from the menu, checked, saved, and back to 6.
    QMenu* mb = submenu(QStringLiteral("Marker wavelet level"));
    ASSERT_NE(mb, nullptr);
    for (QMenu* m : {mb, level}) {
        ASSERT_EQ(m->actions().size(), io::kMaxWaveletLevel - io::kMinWaveletLevel + 1);
        EXPECT_EQ(m->actions().back()->text(), QString::number(io::kMaxWaveletLevel));
    }
    auto choose = [](QMenu* m, const QString& text) {
        for (QAction* a : m->actions()) {
            if (a->text() == text) {
                a->trigger();
            }
        }
    };
    choose(level, QStringLiteral("10"));
    ASSERT_TRUE(waitIdle(*c));
    EXPECT_EQ(checked(level), QStringList{QStringLiteral("10")});
    EXPECT_EQ(c->getData()->options.kinectWavelet.level, 10);
    EXPECT_EQ(io::loadEdits(dir + "/kinframe.json")->settings.kinectLevel, 10);
    choose(level, QStringLiteral("6"));
    ASSERT_TRUE(waitIdle(*c));
    EXPECT_EQ(checked(level), QStringList{QStringLiteral("6")});
    EXPECT_EQ(io::loadEdits(dir + "/kinframe.json")->settings.kinectLevel, 6);
}

int main(int argc, char** argv) {
    return kinframe::test::runGuiTests(argc, argv);
}

// The window reads the prepared-trial cache: a second open prepares nothing, and the trial it
// shows gets its full-rate streams from the recordings, with the very events, Kinect choice and
// frames of the cached trial.
TEST(Controller, ASecondOpenReadsTheCacheAndTheShownTrialGetsItsStreams) {
    const std::string dir = copyMini("cache_open");
    app::SessionController first;
    ASSERT_TRUE(openAndWait(first, dir));
    const size_t n = first.getData()->trials.size() + first.getData()->subjects.size();
    EXPECT_EQ(first.getData()->cacheMisses, n); // a fresh copy: nothing cached yet
    app::SessionController second;
    ASSERT_TRUE(openAndWait(second, dir));
    const auto* d = second.getData();
    EXPECT_EQ(d->cacheHits, n);
    EXPECT_EQ(d->cacheMisses, 0U);
    const auto& cached = d->trials[2];
    EXPECT_EQ(cached.mbFull.samples, 0U); // the window's data keeps no full-rate streams
    const auto [display, shown] = second.getDisplayTrial(2);
    ASSERT_NE(display, nullptr);
    const auto& full = display->trials[shown];
    EXPECT_EQ(full.key, cached.key);
    EXPECT_GT(full.mbFull.samples, 100U);
    ASSERT_EQ(full.kinectFull.size(), 2U);
    EXPECT_GT(full.kinectFull[0].samples, 100U);
    EXPECT_EQ(full.mbEvents.startS, cached.mbEvents.startS);
    EXPECT_EQ(full.mbEvents.endS, cached.mbEvents.endS);
    EXPECT_EQ(full.chosenKinect, cached.chosenKinect);
    ASSERT_EQ(full.mbFrames.size(), cached.mbFrames.size());
    for (size_t i = 0; i < full.mbFrames.size(); ++i) {
        ASSERT_TRUE(full.mbFrames[i].cwiseEqual(cached.mbFrames[i]).all() ||
                    (full.mbFrames[i].hasNaN() && cached.mbFrames[i].hasNaN()))
            << i;
    }
    EXPECT_EQ(full.kinectNorm.size(), cached.kinectNorm.size());
    // Asked again for the same trial and data: the same answer, not prepared again.
    EXPECT_EQ(second.getDisplayTrial(2).first, display);
    EXPECT_NE(second.getDisplayTrial(1).first, display);
    // Events moved by the user: the shown trial's streams follow the edited trial (the data
    // read above is replaced: what is compared is copied first).
    const std::string key = cached.key;
    io::Edits e = second.getEdits();
    ASSERT_EQ(cached.kinectEvents.size(), 2U);
    const io::TrialEvents ev = withMovedMbEvents(cached, 0.25, -0.25);
    e.events[key] = ev;
    second.applyEdits(e, QStringLiteral("move the MB events"));
    ASSERT_TRUE(waitIdle(second));
    const auto [moved, at] = second.getDisplayTrial(2);
    ASSERT_NE(moved, nullptr);
    EXPECT_EQ(moved->trials[at].key, key);
    EXPECT_EQ(moved->trials[at].mbEvents.startS, ev.mb->startS);
    EXPECT_EQ(moved->trials[at].mbEvents.endS, ev.mb->endS);
    EXPECT_GT(moved->trials[at].mbFull.samples, 100U);
}

// An open that finds the analysis cache current shows its tables with the selected methods'
// series first (a partial snapshot, the job still busy), then every method row; the tables are
// the first open's, and an edit made while the other rows are computed is computed in turn.
TEST(Controller, AnOpenFromTheAnalysisCacheShowsTheTablesFirstAndEveryRowAfter) {
    const std::string dir = copyMini("analysis_cache");
    std::shared_ptr<const pipeline::CohortTables> computed;
    Method armBefore = Method::EB;
    {
        app::SessionController first; // destroyed, its job joined: the tables are saved
        ASSERT_TRUE(openAndWait(first, dir));
        EXPECT_FALSE(first.getSnapshot().partial); // nothing cached yet: computed whole
        computed = first.getSnapshot().tables;
        armBefore = first.getEdits().getSegmentSettings("R_arm").method;
    }
    ASSERT_NE(armBefore, Method::EB); // the edit below changes it
    const size_t J = 10;
    for (bool editAtOnce : {false, true}) {
        app::SessionController c;
        bool partialAtLoad = false, busyAtLoad = false, selectedAtLoad = true, fixedAtLoad = false;
        std::shared_ptr<const pipeline::CohortTables> atLoad;
        QObject::connect(&c, &app::SessionController::loaded, [&] {
            const auto& s = c.getSnapshot();
            partialAtLoad = s.partial;
            busyAtLoad = c.isBusy();
            atLoad = s.tables;
            for (size_t t = 0; t < c.getData()->trials.size(); ++t) {
                for (size_t j = 0; j < std::min(J, s.joints); ++j) {
                    selectedAtLoad = selectedAtLoad && s.getJointSeries(t, "selected", j);
                    fixedAtLoad = fixedAtLoad || s.getJointSeries(t, "TP", j);
                }
            }
            if (editAtOnce) {
                c.applyEdits(withMethod(c.getEdits(), "R_arm", Method::EB),
                             QStringLiteral("method"));
            }
        });
        QSignalSpy spy(&c, SIGNAL(loaded()));
        c.open(QString::fromStdString(dir));
        ASSERT_TRUE(spy.wait(120000));
        ASSERT_TRUE(waitIdle(c));
        EXPECT_TRUE(partialAtLoad) << editAtOnce;
        EXPECT_TRUE(busyAtLoad) << editAtOnce;
        EXPECT_TRUE(selectedAtLoad) << editAtOnce;
        EXPECT_FALSE(fixedAtLoad) << editAtOnce;
        ASSERT_NE(atLoad, nullptr);
        ASSERT_EQ(atLoad->stats.size(), computed->stats.size());
        for (size_t i = 0; i < atLoad->stats.size(); ++i) {
            const double a = atLoad->stats[i].rmse.mean, b = computed->stats[i].rmse.mean;
            EXPECT_TRUE(a == b || (std::isnan(a) && std::isnan(b))) << i;
        }
        // Then whole: every row of every trial, the edit (if any) in it.
        const auto& s = c.getSnapshot();
        EXPECT_FALSE(s.partial) << editAtOnce;
        for (size_t t = 0; t < c.getData()->trials.size(); ++t) {
            for (const auto& r : pipeline::kMethodRows) {
                EXPECT_NE(s.getJointSeries(t, r, 0), nullptr) << t << " " << r;
            }
        }
        const int arm = segmentIndex(c, "R_arm");
        ASSERT_GE(arm, 0);
        EXPECT_EQ(s.selected[static_cast<size_t>(arm)].method, editAtOnce ? Method::EB : armBefore)
            << editAtOnce;
    }
}

// Data re-prepared after an event edit are signed again from their trials' signatures: a fresh
// preparation with the same edits signs them the same, and the next open reads the tables the
// edit's analysis saved.
TEST(Controller, AfterAnEventEditTheNextOpenReadsTheTablesOfTheEditedData) {
    const std::string dir = copyMini("analysis_cache_events");
    std::string signature;
    std::shared_ptr<const pipeline::CohortTables> edited;
    {
        app::SessionController first;
        ASSERT_TRUE(openAndWait(first, dir));
        const std::string before = first.getData()->signature;
        const auto& t = first.getData()->trials[2];
        io::Edits e = first.getEdits();
        e.events[t.key] = withMovedMbEvents(t, 0.25, -0.25);
        first.applyEdits(e, QStringLiteral("move the MB events"));
        ASSERT_TRUE(waitIdle(first));
        signature = first.getData()->signature;
        EXPECT_FALSE(signature.empty());
        EXPECT_NE(signature, before);
        edited = first.getSnapshot().tables;
    }
    auto session = io::loadSession(dir);
    ASSERT_TRUE(session.ok());
    auto edits = io::loadEdits(dir + "/kinframe.json");
    ASSERT_TRUE(edits.ok());
    pipeline::ProcessingOptions o = pipeline::makeProcessingOptions(*edits);
    o.keepFullRate = false;
    o.useCache = true;
    auto fresh = pipeline::prepareSession(*session, *edits, o, true);
    ASSERT_TRUE(fresh.ok()) << fresh.error().str();
    EXPECT_EQ(fresh->signature, signature);

    app::SessionController second;
    bool partialAtLoad = false;
    QObject::connect(&second, &app::SessionController::loaded,
                     [&] { partialAtLoad = second.getSnapshot().partial; });
    ASSERT_TRUE(openAndWait(second, dir));
    EXPECT_TRUE(partialAtLoad);
    const auto& got = second.getSnapshot().tables->stats;
    ASSERT_EQ(got.size(), edited->stats.size());
    for (size_t i = 0; i < got.size(); ++i) {
        const double a = got[i].rmse.mean, b = edited->stats[i].rmse.mean;
        EXPECT_TRUE(a == b || (std::isnan(a) && std::isnan(b))) << i;
    }
}
