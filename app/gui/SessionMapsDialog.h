#pragma once
// Edit ▸ Bodies and marker map…: the session's segment → 6-DoF body map and its marker map
// (session.json's `bodies` and `marker_map`, as the new-session wizard edits them), for the
// session shown. The body check's proposed swap is one button; OK applies the maps through the
// undo stack (session.json written, the session reloaded).

#include "SessionController.h"

#include <QDialog>

class QLabel;
class QPushButton;
class QTableWidget;

namespace kinframe::app {

class SessionMapsDialog : public QDialog {
    Q_OBJECT
  public:
    /// trial: the trial whose body check proposes a swap (its warnings), or −1.
    SessionMapsDialog(SessionController* c, int trial, QWidget* parent = nullptr);

    /// The maps as the tables show them now.
    [[nodiscard]] SessionMaps getMaps() const;
    /// The swaps the trial's body check proposes (what "Apply the proposed swap" does).
    [[nodiscard]] const std::vector<pipeline::BodySwap>& getProposedSwaps() const {
        return m_swaps;
    }
    [[nodiscard]] QPushButton* getSwapButton() const { return m_swap; }
    [[nodiscard]] QTableWidget* getBodiesTable() const { return m_bodies; }
    [[nodiscard]] QTableWidget* getMarkersTable() const { return m_markers; }
    /// Applies the tables' maps through the controller (what OK does).
    void apply();

  private:
    void applySwaps();
    SessionController* m_c;
    std::vector<pipeline::BodySwap> m_swaps;
    QLabel* m_diagnosis = nullptr;
    QTableWidget* m_bodies = nullptr;
    QTableWidget* m_markers = nullptr;
    QPushButton* m_swap = nullptr;
};

} // namespace kinframe::app
