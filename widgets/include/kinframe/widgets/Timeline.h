#pragma once
// The timeline slider: frames of the trial with the synchronisation events drawn as markers.

#include <QSlider>
#include <vector>

namespace kinframe::widgets {

class Timeline : public QSlider {
    Q_OBJECT
  public:
    explicit Timeline(QWidget* parent = nullptr);
    /// Frame indices to mark (start in green, end in red).
    void setMarkers(int startFrame, int endFrame);

  protected:
    void paintEvent(QPaintEvent* e) override;

  private:
    int m_start = -1;
    int m_end = -1;
};

} // namespace kinframe::widgets
