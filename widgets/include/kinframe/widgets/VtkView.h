#pragma once
// The Qt6 ↔ VTK bridge (DESIGN.md): a QOpenGLWidget that draws a kinframe::scene::Scene.

#include "kinframe/scene/scene.h"

#include <QOpenGLWidget>
#include <memory>

namespace kinframe::widgets {

/// Shows a Scene in a QOpenGLWidget with a trackball camera; mouse, wheel and keys are
/// forwarded to VTK's interactor.
class VtkView : public QOpenGLWidget {
    Q_OBJECT
  public:
    explicit VtkView(QWidget* parent = nullptr);
    ~VtkView() override;

    /// The scene drawn by this view (owned by it).
    scene::Scene& getScene();
    /// Replaces the content and schedules a repaint.
    void setContent(const scene::SceneContent& content);
    /// Moves the camera to a preset and schedules a repaint.
    void setCameraPreset(scene::CameraPreset preset);

  protected:
    void initializeGL() override;
    void paintGL() override;
    void resizeGL(int w, int h) override;
    void mousePressEvent(QMouseEvent* e) override;
    void mouseReleaseEvent(QMouseEvent* e) override;
    void mouseMoveEvent(QMouseEvent* e) override;
    void wheelEvent(QWheelEvent* e) override;
    void keyPressEvent(QKeyEvent* e) override;

  private:
    void requestRepaint() { update(); }
    struct Impl;
    std::unique_ptr<Impl> m_impl;
};

} // namespace kinframe::widgets
