#pragma once
// The session controller: loads a session off the GUI thread, owns the edits (with undo/redo
// and atomic autosave of kinframe.json) and runs the cohort recomputation in the background.
// The GUI reads only the snapshot it publishes.
//
// One background job at a time (a load or a recomputation), each with its own cancel flag and
// a generation number: a callback from a job that was superseded is ignored. Edits always go
// to the session shown, are saved at once, and are computed when the job in progress ends:
// the controller keeps the edits the shown analysis reflects and reconciles them with the
// user's after every job.

#include "kinframe/io/session.h"
#include "kinframe/pipeline/analysis.h"

#include <QObject>
#include <QString>
#include <QUndoStack>

#include <map>

#include <atomic>
#include <cstdint>
#include <memory>
#include <thread>

namespace kinframe::app {

/// What the views show, published after each recomputation.
/// The per-trial series are the analysis's own, shared (immutable once computed), not copies.
struct AnalysisSnapshot {
    using Curves = pipeline::Analysis::Series;
    // The analysis's own tables, shared; empty ones before the first analysis.
    std::shared_ptr<const pipeline::CohortTables> tables =
        std::make_shared<const pipeline::CohortTables>();
    std::vector<Curves> mbAngles; // per trial: joints × 3 axes × 101
    /// Per trial, per method row (kMethodRows order) and joint: the joint's three angles and
    /// its geodesic error (4 × 101), index row · joints + joint.
    std::vector<std::vector<Curves>> kinect;
    size_t joints = 0;
    /// A trial's series of a method row and joint; null when there is none.
    [[nodiscard]] const std::vector<double>* getJointSeries(size_t trial, const std::string& row,
                                                            size_t joint) const;
    std::vector<FrameQuality> kinectQuality; // per trial
    std::vector<int> mbGimbal;
    std::vector<SegmentSettings> selected;
    std::string euler;                           // the sequence the angles are in
    const pipeline::SessionData* data = nullptr; // the prepared data they come from
    double seconds = 0.0;
    /// Only "selected" of the Kinect rows (an open from the analysis cache, before the other
    /// rows are computed in the background): the fixed rows' series are null.
    bool partial = false;
};

/// What session.json says of where the segments' data come from: segment → 6-DoF body
/// (`bodies`) and KinFrame marker label → the lab's label (`marker_map`).
struct SessionMaps {
    std::map<std::string, std::string> bodies;
    std::map<std::string, std::string> markers;
    bool operator==(const SessionMaps&) const = default;
};

class SessionController : public QObject {
    Q_OBJECT
  public:
    explicit SessionController(QObject* parent = nullptr);
    ~SessionController() override;

    /// Starts loading a session folder in the background (loaded() or failed() follow). The
    /// session shown so far stays shown, with its undo history, until the new one has loaded.
    void open(const QString& folder);
    /// Stops a load or a recomputation in progress.
    void cancel();
    [[nodiscard]] bool isBusy() const { return m_busy; }

    [[nodiscard]] const pipeline::SessionData* getData() const { return m_data.get(); }
    /// The shown session's data, shared: views that point into it keep it alive.
    [[nodiscard]] std::shared_ptr<const pipeline::SessionData> getSharedData() const {
        return m_data;
    }
    /// Session data that holds a trial's full-rate streams (3D view, playback, sync plots) and
    /// the trial's index in it. The window's data comes from the prepared-trial cache without
    /// them, so the trial is prepared again from its recordings on first use (kept until
    /// another trial is asked for or the data changes). Null data when there is no such trial.
    std::pair<std::shared_ptr<const pipeline::SessionData>, size_t> getDisplayTrial(int trial);
    [[nodiscard]] const io::Edits& getEdits() const { return m_edits; }
    [[nodiscard]] const AnalysisSnapshot& getSnapshot() const { return *m_snapshot; }
    [[nodiscard]] QUndoStack* getUndoStack() { return &m_undo; }
    /// The folder of the session shown (empty before the first load).
    [[nodiscard]] QString getFolder() const { return m_folder; }
    /// Changes each time another session (or the same one opened again) is shown.
    [[nodiscard]] uint64_t getSessionSerial() const { return m_sessionSerial; }

    /// Replaces the edits through the undo stack (text names the edit in Edit ▸ Undo).
    /// Events of changed trials are re-prepared; everything else recomputes from the cache.
    void applyEdits(const io::Edits& edits, const QString& text);

    /// Applied by the undo commands (not for direct use): the edits of session `serial`,
    /// ignored when another session is shown.
    void setEditsNow(const io::Edits& edits, uint64_t serial);

    /// The shown session's maps, as its session.json has them.
    [[nodiscard]] SessionMaps getSessionMaps() const;
    /// Replaces the maps through the undo stack: session.json is written (atomically, every
    /// other key kept) and the session reloaded with them; undo writes the old maps back.
    void applySessionMaps(const SessionMaps& maps, const QString& text);
    /// Applied by the undo commands (not for direct use); false (and saveFailed) when
    /// session.json could not be read or written.
    bool setSessionMapsNow(const SessionMaps& maps, uint64_t serial);

  signals:
    void progress(int done, int total, const QString& what);
    void loaded();
    void failed(const QString& message);
    void analysisUpdated();
    void busyChanged(bool busy);
    void saved(const QString& path);
    void saveFailed(const QString& message);
    /// Trials whose re-preparation failed (they are left out, listed in getData()->failures).
    void preparationFailed(const QString& message);

  private:
    /// Stops the job in progress and starts the bookkeeping of a new one: its generation and
    /// its own cancel flag.
    std::pair<uint64_t, std::shared_ptr<std::atomic<bool>>> beginJob(bool loading);
    void startLoad(const QString& folder, bool reload);
    void startRecompute(std::vector<std::string> reprepare);
    /// Starts what makes the shown analysis reflect m_edits, when no job runs.
    void reconcile();
    void stopJob();
    void save();
    void setBusy(bool b);

    QString m_folder; // of the session shown
    uint64_t m_sessionSerial = 0;
    std::shared_ptr<const pipeline::SessionData> m_data;
    // getDisplayTrial's last answer: for which data and trial.
    std::shared_ptr<const pipeline::SessionData> m_display;
    std::weak_ptr<const pipeline::SessionData> m_displayOf;
    std::string m_displayKey;
    std::shared_ptr<pipeline::Analysis> m_analysis;
    io::Edits m_edits;         // the user's, saved
    io::Edits m_computedEdits; // what m_data and m_snapshot reflect
    // Shared with the worker that made it: taking a new one is a pointer swap on the GUI thread,
    // never a copy of the cohort's tables and angles.
    std::shared_ptr<const AnalysisSnapshot> m_snapshot = std::make_shared<AnalysisSnapshot>();
    QUndoStack m_undo;
    std::thread m_worker;
    std::shared_ptr<std::atomic<bool>> m_cancel;
    uint64_t m_generation = 0;
    bool m_jobRunning = false;
    bool m_loading = false; // the job running is a load
    bool m_hold = false;    // the user cancelled: reconcile waits for the next edit
    bool m_busy = false;
};

} // namespace kinframe::app
