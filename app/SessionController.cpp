#include "SessionController.h"

#include <QMetaObject>
#include <QUndoCommand>

#include <chrono>

namespace kinframe::app {

namespace {

class EditsCommand : public QUndoCommand {
  public:
    EditsCommand(SessionController* c, io::Edits before, io::Edits after, const QString& text)
        : QUndoCommand(text), m_c(c), m_before(std::move(before)), m_after(std::move(after)) {}
    void undo() override { m_c->setEditsNow(m_before); }
    void redo() override { m_c->setEditsNow(m_after); }

  private:
    SessionController* m_c;
    io::Edits m_before;
    io::Edits m_after;
};

AnalysisSnapshot makeSnapshot(const pipeline::Analysis& a) {
    AnalysisSnapshot s;
    s.tables = a.getTables();
    s.selected = a.getSettings().selected;
    const size_t n = a.getData().trials.size();
    for (size_t i = 0; i < n; ++i) {
        s.mbAngles.push_back(a.getMbAngles(i));
        std::map<std::string, std::vector<double>> rows;
        for (const auto& r : pipeline::kMethodRows) {
            rows[r] = a.getKinectAngles(i, r);
        }
        s.kinect.push_back(std::move(rows));
        s.kinectQuality.push_back(a.getKinectQuality(i));
        s.mbGimbal.push_back(a.getMbGimbalCount(i));
    }
    return s;
}

} // namespace

SessionController::SessionController(QObject* parent) : QObject(parent) {}

SessionController::~SessionController() {
    m_cancel = true;
    if (m_worker.joinable()) {
        m_worker.join();
    }
}

void SessionController::setBusy(bool b) {
    if (m_busy != b) {
        m_busy = b;
        emit busyChanged(b);
    }
}

void SessionController::cancel() {
    m_cancel = true;
}

void SessionController::open(const QString& folder) {
    m_cancel = true;
    if (m_worker.joinable()) {
        m_worker.join();
    }
    m_cancel = false;
    m_folder = folder;
    setBusy(true);
    m_worker = std::thread([this, path = folder.toStdString()] {
        // Failures are reported on the GUI thread.
        auto fail = [this](const QString& msg) {
            QMetaObject::invokeMethod(
                this,
                [this, msg] {
                    setBusy(false);
                    emit failed(msg);
                },
                Qt::QueuedConnection);
        };
        auto session = io::loadSession(path);
        if (!session) {
            fail(QString::fromStdString(session.error().str()));
            return;
        }
        auto edits = io::loadEdits(session->getEditsPath());
        if (!edits) {
            fail(QString::fromStdString(edits.error().str()));
            return;
        }
        pipeline::ProcessingOptions o;
        o.keepFullRate = true;
        o.filter = edits->settings.filter;
        auto data = pipeline::prepareSession(
            *session, *edits, o, true,
            [this](size_t done, size_t total, const std::string& what) {
                const QString w = QString::fromStdString(what);
                QMetaObject::invokeMethod(
                    this, [this, done, total, w] { emit progress(int(done), int(total), w); },
                    Qt::QueuedConnection);
            },
            &m_cancel);
        if (!data) {
            fail(QString::fromStdString(data.error().str()));
            return;
        }
        auto shared = std::make_shared<const pipeline::SessionData>(std::move(*data));
        auto analysis = std::make_shared<pipeline::Analysis>(shared);
        if (!analysis->recompute(pipeline::makeAnalysisSettings(shared->model, *edits),
                                 &m_cancel)) {
            fail(tr("cancelled"));
            return;
        }
        auto snap = std::make_shared<AnalysisSnapshot>(makeSnapshot(*analysis));
        io::Edits e = *edits;
        QMetaObject::invokeMethod(
            this,
            [this, shared, analysis, snap, e] {
                m_data = shared;
                m_analysis = analysis;
                m_edits = e;
                m_snapshot = *snap;
                if (!m_keepUndo) {
                    m_undo.clear();
                }
                m_keepUndo = false;
                setBusy(false);
                emit loaded();
                emit analysisUpdated();
            },
            Qt::QueuedConnection);
    });
}

void SessionController::applyEdits(const io::Edits& edits, const QString& text) {
    if (!m_data || edits == m_edits) {
        return;
    }
    m_undo.push(new EditsCommand(this, m_edits, edits, text));
}

void SessionController::setEditsNow(const io::Edits& edits) {
    // Trials whose events or Kinect choice changed need their normalised positions again.
    std::vector<std::string> reprepare;
    if (m_data) {
        for (const auto& t : m_data->trials) {
            const auto a = m_edits.events.find(t.key);
            const auto b = edits.events.find(t.key);
            const bool evChanged = (a == m_edits.events.end()) != (b == edits.events.end()) ||
                                   (a != m_edits.events.end() && !(a->second == b->second));
            const auto ca = m_edits.kinectChoice.find(t.key);
            const auto cb = edits.kinectChoice.find(t.key);
            const bool choiceChanged =
                (ca == m_edits.kinectChoice.end()) != (cb == edits.kinectChoice.end()) ||
                (ca != m_edits.kinectChoice.end() && ca->second != cb->second);
            if (evChanged || choiceChanged) {
                reprepare.push_back(t.key);
            }
        }
    }
    const bool excludedChanged = m_edits.excludedSubjects != edits.excludedSubjects ||
                                 m_edits.excludedTrials != edits.excludedTrials;
    if (excludedChanged && m_data) {
        for (const auto& t : m_data->trials) {
            reprepare.push_back(t.key); // exclusion flags live in the prepared trials
        }
    }
    const bool filterChanged = m_edits.settings.filter != edits.settings.filter;
    m_edits = edits;
    save();
    if (filterChanged) {
        // Every stream, static trials included, is filtered again: reload the session, keeping
        // the undo history (undoing the change reloads again).
        m_keepUndo = true;
        open(m_folder);
        return;
    }
    startRecompute(std::move(reprepare));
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

void SessionController::startRecompute(std::vector<std::string> reprepare) {
    if (m_busy) {
        // Coalesce: run once more with the latest edits when the current run ends.
        m_pending = true;
        m_pendingReprepare.insert(m_pendingReprepare.end(), reprepare.begin(), reprepare.end());
        m_cancel = true;
        return;
    }
    if (m_worker.joinable()) {
        m_worker.join();
    }
    m_cancel = false;
    setBusy(true);
    auto data = m_data;
    auto analysis = m_analysis;
    const io::Edits edits = m_edits;
    m_worker = std::thread([this, data, analysis, edits, reprepare] {
        const auto t0 = std::chrono::steady_clock::now();
        auto useData = data;
        auto useAnalysis = analysis;
        bool ok = true;
        if (!reprepare.empty()) {
            // Re-prepare the changed trials (with their subject's static trial) and swap them in.
            const io::Session part =
                data->session.selectTrials([&reprepare](const std::string& key) {
                    return std::find(reprepare.begin(), reprepare.end(), key) != reprepare.end();
                });
            auto prepared =
                pipeline::prepareSession(part, edits, data->options, true, {}, &m_cancel);
            if (!prepared) {
                ok = false;
            } else {
                auto copy = std::make_shared<pipeline::SessionData>(*data);
                for (auto& pt : prepared->trials) {
                    for (auto& old : copy->trials) {
                        if (old.key == pt.key) {
                            const int subjectIndex = old.subjectIndex;
                            old = std::move(pt);
                            old.subjectIndex = subjectIndex;
                            break;
                        }
                    }
                }
                useData = copy;
                useAnalysis = std::make_shared<pipeline::Analysis>(useData);
            }
        }
        ok = ok && useAnalysis->recompute(pipeline::makeAnalysisSettings(useData->model, edits),
                                          &m_cancel);
        std::shared_ptr<AnalysisSnapshot> snap;
        if (ok) {
            snap = std::make_shared<AnalysisSnapshot>(makeSnapshot(*useAnalysis));
            snap->seconds =
                std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        }
        QMetaObject::invokeMethod(
            this,
            [this, ok, snap, useData, useAnalysis, reprepare] {
                if (!ok) {
                    // A cancelled run hands its re-preparation on to the next one.
                    m_pendingReprepare.insert(m_pendingReprepare.end(), reprepare.begin(),
                                              reprepare.end());
                }
                if (ok) {
                    m_data = useData;
                    m_analysis = useAnalysis;
                    m_snapshot = *snap;
                }
                setBusy(false);
                if (ok) {
                    emit analysisUpdated();
                }
                if (m_pending) {
                    m_pending = false;
                    auto again = std::move(m_pendingReprepare);
                    m_pendingReprepare.clear();
                    startRecompute(std::move(again));
                }
            },
            Qt::QueuedConnection);
    });
}

} // namespace kinframe::app
