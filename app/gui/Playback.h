#pragma once
// The timeline under the 3D view: play/pause, the frame slider with the event markers, the
// speed and the time shown as seconds of the MB clock and % of the movement.

#include "kinframe/pipeline/session_data.h"

#include <QTimer>
#include <QWidget>

class QComboBox;
class QLabel;
class QToolButton;

namespace kinframe::widgets {
class Timeline;
}

namespace kinframe::app {

class PlaybackBar : public QWidget {
    Q_OBJECT
  public:
    explicit PlaybackBar(QWidget* parent = nullptr);

    /// Shows a trial's full-rate MB stream and its events; keeps the time when keepTime.
    void setTrial(const pipeline::PreparedTrial& trial, bool keepTime);
    /// No trial: stops and disables the controls.
    void clear();
    /// Moves to MB-clock time t (the slider and the label follow; timeChanged is emitted).
    void setTime(double t);
    [[nodiscard]] double getTime() const { return m_time; }
    void togglePlay();
    /// One sample forward (+1) or back (−1).
    void step(int samples);

  signals:
    void timeChanged(double t);

  private:
    void tick();
    QToolButton* m_play = nullptr;
    widgets::Timeline* m_slider = nullptr;
    QComboBox* m_speed = nullptr;
    QLabel* m_label = nullptr;
    QTimer m_timer;
    const pipeline::PreparedTrial* m_trial = nullptr;
    double m_time = 0.0;
};

} // namespace kinframe::app
