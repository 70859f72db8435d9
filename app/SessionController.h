#pragma once
// The session controller: loads a session off the GUI thread, owns the edits (with undo/redo
// and atomic autosave of kinframe.json) and runs the cohort recomputation in the background.
// The GUI reads only the snapshot it publishes.

#include "kinframe/io/session.h"
#include "kinframe/pipeline/analysis.h"

#include <QObject>
#include <QString>
#include <QUndoStack>

#include <atomic>
#include <memory>
#include <thread>

namespace kinframe::app {

/// What the views show, published after each recomputation.
struct AnalysisSnapshot {
    pipeline::CohortTables tables;
    std::vector<std::vector<double>> mbAngles;                      // per trial
    std::vector<std::map<std::string, std::vector<double>>> kinect; // per trial, per method row
    std::vector<FrameQuality> kinectQuality;                        // per trial
    std::vector<int> mbGimbal;
    std::vector<SegmentSettings> selected;
    double seconds = 0.0;
};

class SessionController : public QObject {
    Q_OBJECT
  public:
    explicit SessionController(QObject* parent = nullptr);
    ~SessionController() override;

    /// Starts loading a session folder in the background (loaded() or failed() follow).
    void open(const QString& folder);
    /// Stops a load or a recomputation in progress.
    void cancel();
    [[nodiscard]] bool isBusy() const { return m_busy; }

    [[nodiscard]] const pipeline::SessionData* getData() const { return m_data.get(); }
    [[nodiscard]] const io::Edits& getEdits() const { return m_edits; }
    [[nodiscard]] const AnalysisSnapshot& getSnapshot() const { return m_snapshot; }
    [[nodiscard]] QUndoStack* getUndoStack() { return &m_undo; }
    [[nodiscard]] QString getFolder() const { return m_folder; }

    /// Replaces the edits through the undo stack (text names the edit in Edit ▸ Undo).
    /// Events of changed trials are re-prepared; everything else recomputes from the cache.
    void applyEdits(const io::Edits& edits, const QString& text);

    /// Applied by the undo commands (not for direct use).
    void setEditsNow(const io::Edits& edits);

  signals:
    void progress(int done, int total, const QString& what);
    void loaded();
    void failed(const QString& message);
    void analysisUpdated();
    void busyChanged(bool busy);
    void saved(const QString& path);
    void saveFailed(const QString& message);

  private:
    void startRecompute(std::vector<std::string> reprepare);
    void save();
    void setBusy(bool b);

    QString m_folder;
    std::shared_ptr<const pipeline::SessionData> m_data;
    std::shared_ptr<pipeline::Analysis> m_analysis;
    io::Edits m_edits;
    AnalysisSnapshot m_snapshot;
    QUndoStack m_undo;
    std::thread m_worker;
    std::atomic<bool> m_cancel{false};
    bool m_busy = false;
    bool m_pending = false;
    bool m_keepUndo = false;
    std::vector<std::string> m_pendingReprepare;
};

} // namespace kinframe::app
