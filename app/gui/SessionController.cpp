// oneTBB before any Qt header: Qt defines `emit` as a macro, which TBB uses as a name.
#include <tbb/parallel_for.h>

#include "SessionController.h"

#include "kinframe/util/log.h"

#include <QMetaObject>
#include <QTimer>
#include <QUndoCommand>

#include <algorithm>
#include <chrono>
#include <thread>

namespace kinframe::app {

namespace {

class EditsCommand : public QUndoCommand {
  public:
    EditsCommand(SessionController* c, io::Edits before, io::Edits after, const QString& text)
        : QUndoCommand(text), m_c(c), m_serial(c->getSessionSerial()), m_before(std::move(before)),
          m_after(std::move(after)) {}
    void undo() override { m_c->setEditsNow(m_before, m_serial); }
    void redo() override { m_c->setEditsNow(m_after, m_serial); }

  private:
    SessionController* m_c;
    uint64_t m_serial; // the session these edits belong to
    io::Edits m_before;
    io::Edits m_after;
};

// A change of session.json's maps: written and reloaded each way.
class MapsCommand : public QUndoCommand {
  public:
    MapsCommand(SessionController* c, SessionMaps before, SessionMaps after, const QString& text)
        : QUndoCommand(text), m_c(c), m_serial(c->getSessionSerial()), m_before(std::move(before)),
          m_after(std::move(after)) {}
    void undo() override { m_c->setSessionMapsNow(m_before, m_serial); }
    void redo() override { m_c->setSessionMapsNow(m_after, m_serial); }

  private:
    SessionController* m_c;
    uint64_t m_serial;
    SessionMaps m_before;
    SessionMaps m_after;
};

// The snapshot of an analysis: the tables and pointers to the analysis's cached series (no
// copy of the cohort's angles). The fixed method rows (TP … KS) depend on the prepared data,
// the Euler sequence and each segment's alignment and branch mode, not on the methods chosen:
// when only methods changed since `previous`, its pointers are taken as they are and only
// "selected" is looked up again. With onlySelected, only "selected" is looked up at all (the
// snapshot is partial).
AnalysisSnapshot makeSnapshot(const pipeline::Analysis& a, const AnalysisSnapshot* previous,
                              bool onlySelected = false) {
    AnalysisSnapshot s;
    s.partial = onlySelected;
    s.tables = a.getSharedTables();
    s.selected = a.getSettings().selected;
    s.euler = a.getSettings().euler.name();
    s.data = &a.getData();
    const size_t n = a.getData().trials.size();
    const size_t J = a.getData().model.joints.size();
    const size_t R = pipeline::kMethodRows.size();
    bool reuse = previous != nullptr && !previous->partial && previous->data == s.data &&
                 previous->euler == s.euler && previous->selected.size() == s.selected.size() &&
                 previous->kinect.size() == n && previous->joints == J;
    for (size_t k = 0; reuse && k < s.selected.size(); ++k) {
        reuse = previous->selected[k].align == s.selected[k].align &&
                previous->selected[k].branch == s.selected[k].branch;
    }
    s.joints = J;
    s.mbAngles.resize(n);
    s.kinect.resize(n);
    s.kinectQuality.resize(n);
    s.mbGimbal.resize(n);
    // Trials are independent and the analysis is only read: every core takes its share.
    tbb::parallel_for(size_t(0), n, [&](size_t i) {
        s.mbAngles[i] = a.getMbAnglesShared(i);
        if (reuse) {
            s.kinect[i] = previous->kinect[i];
        } else {
            s.kinect[i].resize(R * J);
        }
        for (size_t r = reuse || onlySelected ? R - 1 : 0; r < R; ++r) { // "selected" last
            for (size_t j = 0; j < J; ++j) {
                s.kinect[i][r * J + j] = a.getJointSeries(i, pipeline::kMethodRows[r], j);
            }
        }
        s.kinectQuality[i] = a.getKinectQuality(i);
        s.mbGimbal[i] = a.getMbGimbalCount(i);
    });
    return s;
}

// The trials whose prepared data depend on what changed from `from` to `to`: events and the
// Kinect choice per trial; every trial when the exclusions change (their flags live there).
std::vector<std::string> trialsToReprepare(const pipeline::SessionData& data, const io::Edits& from,
                                           const io::Edits& to) {
    std::vector<std::string> keys;
    const bool excludedChanged =
        from.excludedSubjects != to.excludedSubjects || from.excludedTrials != to.excludedTrials;
    auto changed = [](const auto& a, const auto& b, const std::string& key) {
        const auto ia = a.find(key);
        const auto ib = b.find(key);
        return (ia == a.end()) != (ib == b.end()) || (ia != a.end() && !(ia->second == ib->second));
    };
    std::vector<std::string> all;
    for (const auto& t : data.trials) {
        all.push_back(t.key);
    }
    for (const auto& f : data.failures) {
        all.push_back(f.key); // a failed trial is tried again when its edits change
    }
    for (const auto& key : all) {
        if (excludedChanged || changed(from.events, to.events, key) ||
            changed(from.kinectChoice, to.kinectChoice, key)) {
            keys.push_back(key);
        }
    }
    return keys;
}

// The tables of a complete analysis into the session's analysis cache, for the next open; a
// cache that cannot be written is logged (nothing of the user's is lost).
void saveTables(const pipeline::Analysis& a) {
    if (auto st = pipeline::saveCachedTables(a); !st) {
        log::warning("analysis cache not written: " + st.error().str());
    }
}

} // namespace

const std::vector<double>* AnalysisSnapshot::getJointSeries(size_t trial, const std::string& row,
                                                            size_t joint) const {
    const auto r = std::find(pipeline::kMethodRows.begin(), pipeline::kMethodRows.end(), row);
    if (trial >= kinect.size() || r == pipeline::kMethodRows.end() || joint >= joints) {
        return nullptr;
    }
    const auto& c =
        kinect[trial][static_cast<size_t>(r - pipeline::kMethodRows.begin()) * joints + joint];
    return c.get();
}

SessionController::SessionController(QObject* parent) : QObject(parent) {}

SessionController::~SessionController() {
    stopJob();
}

void SessionController::setBusy(bool b) {
    if (m_busy != b) {
        m_busy = b;
        emit busyChanged(b);
    }
}

void SessionController::cancel() {
    // The user's Cancel: the edits stay saved, and nothing starts again until the next edit.
    m_hold = true;
    if (m_cancel) {
        *m_cancel = true;
    }
}

void SessionController::stopJob() {
    if (m_cancel) {
        *m_cancel = true;
    }
    if (m_worker.joinable()) {
        m_worker.join();
    }
    m_jobRunning = false;
}

void SessionController::open(const QString& folder) {
    startLoad(folder, false);
}

std::pair<uint64_t, std::shared_ptr<std::atomic<bool>>> SessionController::beginJob(bool loading) {
    stopJob();
    auto cancelFlag = std::make_shared<std::atomic<bool>>(false);
    m_cancel = cancelFlag;
    m_jobRunning = true;
    m_loading = loading;
    setBusy(true);
    return {++m_generation, cancelFlag};
}

void SessionController::startLoad(const QString& folder, bool reload) {
    if (!reload) {
        m_hold = false;
    }
    const auto [gen, cancelFlag] = beginJob(true);
    // A reload (the filter changed) prepares the shown session with the edits of now; an open
    // reads them from the session's kinframe.json.
    std::optional<io::Edits> given;
    if (reload) {
        given = m_edits;
    }
    m_worker = std::thread([this, gen, cancelFlag, folder, reload, given] {
        auto post = [this](auto fn) { QMetaObject::invokeMethod(this, fn, Qt::QueuedConnection); };
        auto fail = [this, gen, post, reload](const QString& msg) {
            post([this, gen, msg, reload] {
                if (gen != m_generation) {
                    return; // superseded
                }
                m_jobRunning = false;
                setBusy(false);
                emit failed(reload ? tr("Reloading the session failed: %1").arg(msg)
                                   : tr("Could not open the session: %1").arg(msg));
                reconcile(); // edits made meanwhile, for the session still shown
            });
        };
        try {
            auto session = io::loadSession(folder.toStdString());
            if (!session) {
                fail(QString::fromStdString(session.error().str()));
                return;
            }
            io::Edits edits;
            if (given) {
                edits = *given;
            } else {
                auto fromFile = io::loadEdits(session->getEditsPath());
                if (!fromFile) {
                    fail(QString::fromStdString(fromFile.error().str()));
                    return;
                }
                edits = *fromFile;
            }
            // From the prepared-trial cache (the same files `kinframe-cli process` reads and
            // writes), without full-rate streams: getDisplayTrial prepares those of the trial
            // shown.
            pipeline::ProcessingOptions o = pipeline::makeProcessingOptions(edits);
            o.keepFullRate = false;
            o.useCache = true;
            auto data = pipeline::prepareSession(
                *session, edits, o, true,
                [this, gen, post](size_t done, size_t total, const std::string& what) {
                    const QString w = QString::fromStdString(what);
                    post([this, gen, done, total, w] {
                        if (gen == m_generation) {
                            emit progress(int(done), int(total), w);
                        }
                    });
                },
                cancelFlag.get());
            if (!data) {
                fail(QString::fromStdString(data.error().str()));
                return;
            }
            auto shared = std::make_shared<const pipeline::SessionData>(std::move(*data));
            auto analysis = std::make_shared<pipeline::Analysis>(shared);
            const auto settings = pipeline::makeAnalysisSettings(shared->model, edits);
            // The tables of the last analysis under the same data and settings, when the cache
            // has them: the window shows them with the selected methods' series, and the other
            // method rows follow in the background.
            std::string cacheWarning;
            const bool quick = analysis->adoptTables(
                settings, pipeline::loadCachedTables(*shared, settings, &cacheWarning));
            if (!quick && !analysis->recompute(settings, cancelFlag.get())) {
                fail(tr("cancelled"));
                return;
            }
            auto snap = std::make_shared<AnalysisSnapshot>(makeSnapshot(*analysis, nullptr, quick));
            if (!cacheWarning.empty()) {
                log::warning(cacheWarning);
            }
            // Opened by the window's thread once the open's handlers have run: the other rows
            // then do not compete with them (and the first frame) for the cores.
            auto gate = std::make_shared<std::atomic<bool>>(!quick);
            post([this, gen, shared, analysis, snap, edits, folder, reload, quick, gate] {
                if (gen != m_generation) {
                    return; // a later open or reload superseded this one
                }
                // After a quick open the job goes on with the other rows: an edit cancels it.
                m_jobRunning = quick;
                m_loading = false;
                m_data = shared;
                m_analysis = analysis;
                m_snapshot = snap;
                m_computedEdits = edits;
                if (!reload) {
                    // Another session (or the same one afresh): its own edits and history.
                    m_edits = edits;
                    m_folder = folder;
                    ++m_sessionSerial;
                    m_undo.clear();
                }
                setBusy(quick);
                emit loaded();
                emit analysisUpdated();
                if (quick && !(m_edits == m_computedEdits) && m_cancel) {
                    *m_cancel = true; // edits made while it reloaded: those are computed instead
                }
                reconcile(); // edits made while it reloaded
                QTimer::singleShot(0, this, [gate] { *gate = true; });
            });
            if (!quick) {
                saveTables(*analysis); // for the next open
                return;
            }
            // Every method row, as a recompute would: the snapshot becomes whole. Cancelled
            // by an edit, whose recompute then computes what it needs.
            while (!*gate && !*cancelFlag) {
                std::this_thread::sleep_for(std::chrono::milliseconds(5));
            }
            const bool whole = analysis->recompute(settings, cancelFlag.get());
            std::shared_ptr<AnalysisSnapshot> full;
            if (whole) {
                full = std::make_shared<AnalysisSnapshot>(makeSnapshot(*analysis, nullptr));
                // The same tables as the partial snapshot's (read under the same signature):
                // that object is kept, so a caller still holding a reference to the shown
                // tables across an event loop (a report being written) is not left dangling.
                full->tables = snap->tables;
            }
            post([this, gen, full, edits] {
                if (gen != m_generation) {
                    return;
                }
                m_jobRunning = false;
                if (full && m_computedEdits == edits) {
                    m_snapshot = full;
                }
                setBusy(false);
                if (full && m_edits == m_computedEdits) {
                    emit analysisUpdated(); // else the recompute of the edits made says so
                }
                reconcile(); // edits made meanwhile
            });
        } catch (const std::exception& e) {
            fail(tr("unexpected error: %1").arg(QString::fromUtf8(e.what())));
        }
    });
}

void SessionController::applyEdits(const io::Edits& edits, const QString& text) {
    if (!m_data || edits == m_edits) {
        return;
    }
    m_undo.push(new EditsCommand(this, m_edits, edits, text));
}

void SessionController::setEditsNow(const io::Edits& edits, uint64_t serial) {
    if (!m_data || serial != m_sessionSerial) {
        return; // edits of a session no longer shown
    }
    m_edits = edits;
    m_hold = false;
    if (m_jobRunning && !m_loading && m_cancel) {
        *m_cancel = true; // a recomputation with older edits: stop it, reconcile follows
    }
    // The recomputation starts first (it takes the edits by value; a reload too): the file's
    // atomic save, fsync included, then runs beside it instead of before it.
    reconcile();
    save();
}

SessionMaps SessionController::getSessionMaps() const {
    if (!m_data) {
        return {};
    }
    return {m_data->session.bodies, m_data->session.markerMap};
}

void SessionController::applySessionMaps(const SessionMaps& maps, const QString& text) {
    if (!m_data || maps == getSessionMaps()) {
        return;
    }
    m_undo.push(new MapsCommand(this, getSessionMaps(), maps, text));
}

bool SessionController::setSessionMapsNow(const SessionMaps& maps, uint64_t serial) {
    if (!m_data || serial != m_sessionSerial) {
        return false; // maps of a session no longer shown
    }
    auto session = io::loadSession(m_folder.toStdString());
    if (!session) {
        emit saveFailed(QString::fromStdString(session.error().str()));
        return false;
    }
    session->bodies = maps.bodies;
    session->markerMap = maps.markers;
    if (auto st = io::saveSession(*session); !st) {
        emit saveFailed(QString::fromStdString(st.error().str()));
        return false;
    }
    emit saved(QString::fromStdString(session->folder + "/session.json"));
    startLoad(m_folder, true); // every trial prepared again under the new maps
    return true;
}

void SessionController::reconcile() {
    if (m_jobRunning || m_hold || !m_data || m_edits == m_computedEdits) {
        return;
    }
    const io::Settings& now = m_edits.settings;
    const io::Settings& before = m_computedEdits.settings;
    if (now.filter != before.filter || now.wavelet != before.wavelet ||
        now.mbLevel != before.mbLevel || now.kinectLevel != before.kinectLevel ||
        now.clusterFit != before.clusterFit ||
        (now.filter == "butterworth" && now.butterworthCutoffHz != before.butterworthCutoffHz)) {
        // Every stream, static trials included, is filtered (or fitted) again.
        startLoad(m_folder, true);
        return;
    }
    startRecompute(trialsToReprepare(*m_data, m_computedEdits, m_edits));
}

void SessionController::save() {
    if (!m_data) {
        return;
    }
    const std::string path = m_data->session.getEditsPath();
    if (auto st = io::saveEdits(m_edits, path); !st) {
        emit saveFailed(QString::fromStdString(st.error().str()));
    } else {
        emit saved(QString::fromStdString(path));
    }
}

std::pair<std::shared_ptr<const pipeline::SessionData>, size_t>
SessionController::getDisplayTrial(int trial) {
    if (!m_data || trial < 0 || static_cast<size_t>(trial) >= m_data->trials.size()) {
        return {nullptr, 0};
    }
    const pipeline::PreparedTrial& t = m_data->trials[static_cast<size_t>(trial)];
    if (t.mbFull.samples > 0) {
        return {m_data, static_cast<size_t>(trial)};
    }
    if (m_display && m_displayOf.lock() == m_data && m_displayKey == t.key) {
        return {m_display, 0};
    }
    auto full = pipeline::prepareDisplayTrial(*m_data, static_cast<size_t>(trial), m_computedEdits);
    if (!full) {
        emit preparationFailed(
            tr("%1: its recordings could not be read again for the 3D view: %2")
                .arg(QString::fromStdString(t.key), QString::fromStdString(full.error().str())));
        return {m_data, static_cast<size_t>(trial)};
    }
    auto copy = std::make_shared<pipeline::SessionData>();
    copy->session = m_data->session;
    copy->model = m_data->model;
    copy->movements = m_data->movements;
    copy->options = m_data->options;
    copy->subjects = m_data->subjects;
    copy->trials.push_back(std::move(*full));
    m_display = copy;
    m_displayOf = m_data;
    m_displayKey = t.key;
    return {m_display, 0};
}

void SessionController::startRecompute(std::vector<std::string> reprepare) {
    const auto [gen, cancelFlag] = beginJob(false);
    auto data = m_data;
    auto analysis = m_analysis;
    auto previous = m_snapshot;
    const io::Edits edits = m_edits;
    m_worker = std::thread([this, gen, cancelFlag, data, analysis, previous, edits, reprepare] {
        const auto t0 = std::chrono::steady_clock::now();
        auto useData = data;
        auto useAnalysis = analysis;
        QString failures;
        bool ok = true;
        bool save = false;
        try {
            if (!reprepare.empty()) {
                // Re-prepare the changed trials (with their subject's static trial) and swap
                // them in; a trial that fails is taken out and listed, never kept stale.
                auto inPart = [&reprepare](const std::string& key) {
                    return std::find(reprepare.begin(), reprepare.end(), key) != reprepare.end();
                };
                const io::Session part = data->session.selectTrials(inPart);
                auto prepared = pipeline::prepareSession(part, edits, data->options, true, {},
                                                         cancelFlag.get());
                if (!prepared && *cancelFlag) {
                    ok = false;
                } else {
                    std::vector<pipeline::TrialFailure> failed;
                    if (!prepared) {
                        for (const auto& key : reprepare) {
                            failed.push_back({key, prepared.error()});
                        }
                    }
                    auto copy =
                        std::make_shared<pipeline::SessionData>(pipeline::mergePreparedTrials(
                            *data, reprepare, prepared ? &*prepared : nullptr, failed));
                    for (const auto& f : copy->failures) {
                        if (inPart(f.key)) {
                            failures += QString::fromStdString(f.error.str()) + QLatin1Char('\n');
                        }
                    }
                    useData = copy;
                    useAnalysis = std::make_shared<pipeline::Analysis>(useData);
                }
            }
            ok = ok && useAnalysis->recompute(pipeline::makeAnalysisSettings(useData->model, edits),
                                              cancelFlag.get());
            // For the next open with these settings (after the window has them, below).
            save = ok;
        } catch (const std::exception& e) {
            ok = false;
            failures = tr("unexpected error: %1").arg(QString::fromUtf8(e.what()));
        }
        std::shared_ptr<AnalysisSnapshot> snap;
        if (ok) {
            snap = std::make_shared<AnalysisSnapshot>(makeSnapshot(*useAnalysis, previous.get()));
            snap->seconds =
                std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        }
        QMetaObject::invokeMethod(
            this,
            [this, gen, ok, snap, useData, useAnalysis, edits, failures, cancelFlag] {
                if (gen != m_generation) {
                    return; // superseded by a later job
                }
                m_jobRunning = false;
                if (!ok && !*cancelFlag) {
                    m_computedEdits = edits; // failed, not cancelled: said, not retried
                }
                if (ok) {
                    m_data = useData;
                    m_analysis = useAnalysis;
                    m_snapshot = snap;
                    m_computedEdits = edits;
                }
                setBusy(false);
                if (!ok && !*cancelFlag) {
                    emit failed(failures);
                } else if (!failures.isEmpty()) {
                    emit preparationFailed(failures.trimmed());
                }
                if (ok) {
                    emit analysisUpdated();
                }
                reconcile(); // edits made while it ran (a cancelled run is started again)
            },
            Qt::QueuedConnection);
        if (save) {
            saveTables(*useAnalysis);
        }
    });
}

} // namespace kinframe::app
