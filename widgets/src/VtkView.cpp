#include "kinframe/widgets/VtkView.h"

#include <QKeyEvent>
#include <QMouseEvent>
#include <QWheelEvent>

#include <vtkCommand.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkGenericRenderWindowInteractor.h>
#include <vtkInteractorStyleTrackballCamera.h>
#include <vtkNew.h>
#include <vtkOpenGLState.h>
#include <vtkRenderer.h>

namespace kinframe::widgets {

struct VtkView::Impl {
    scene::Scene scene;
    vtkNew<vtkGenericOpenGLRenderWindow> window;
    vtkNew<vtkGenericRenderWindowInteractor> interactor;
    vtkNew<vtkInteractorStyleTrackballCamera> style;
};

VtkView::VtkView(QWidget* parent) : QOpenGLWidget(parent), m_impl(std::make_unique<Impl>()) {
    auto& w = m_impl->window;
    w->SetOwnContext(false);
    w->SetFrameBlitModeToBlitToCurrent();
    w->SetMultiSamples(0);
    w->AddRenderer(m_impl->scene.getRenderer());
    m_impl->interactor->SetRenderWindow(w);
    m_impl->interactor->SetInteractorStyle(m_impl->style);
    m_impl->interactor->EnableRenderOff(); // Qt decides when to paint
    // The interactor asks for a render after camera moves: turn that into a Qt repaint.
    m_impl->interactor->AddObserver(vtkCommand::RenderEvent, this, &VtkView::requestRepaint);
    setFocusPolicy(Qt::StrongFocus);
    setMouseTracking(false);
    m_impl->scene.setCamera(scene::CameraPreset::Oblique);
}

VtkView::~VtkView() {
    makeCurrent();
    m_impl->window->Finalize();
    doneCurrent();
}

scene::Scene& VtkView::getScene() {
    return m_impl->scene;
}

void VtkView::setContent(const scene::SceneContent& content) {
    m_impl->scene.setContent(content);
    update();
}

void VtkView::setCameraPreset(scene::CameraPreset preset) {
    m_impl->scene.setCamera(preset);
    update();
}

void VtkView::initializeGL() {
    auto& w = m_impl->window;
    w->SetReadyForRendering(true);
    w->SetIsCurrent(true);
    w->OpenGLInitContext();
    m_impl->interactor->Initialize();
}

void VtkView::paintGL() {
    auto& w = m_impl->window;
    w->SetIsCurrent(true);
    vtkOpenGLState* state = w->GetState();
    state->Reset();
    state->Push();
    w->Render();
    state->Pop();
}

void VtkView::resizeGL(int w, int h) {
    const qreal ratio = devicePixelRatioF();
    const int pw = static_cast<int>(w * ratio);
    const int ph = static_cast<int>(h * ratio);
    m_impl->window->SetSize(pw, ph);
    m_impl->interactor->UpdateSize(pw, ph);
}

namespace {
void setEventPosition(vtkGenericRenderWindowInteractor* it, QWidget* w, const QPointF& p,
                      Qt::KeyboardModifiers mods) {
    const qreal ratio = w->devicePixelRatioF();
    const int x = static_cast<int>(p.x() * ratio);
    const int y = static_cast<int>((w->height() - p.y() - 1) * ratio);
    it->SetEventInformation(x, y, (mods & Qt::ControlModifier) ? 1 : 0,
                            (mods & Qt::ShiftModifier) ? 1 : 0);
}
} // namespace

void VtkView::mousePressEvent(QMouseEvent* e) {
    auto* it = m_impl->interactor.Get();
    setEventPosition(it, this, e->position(), e->modifiers());
    switch (e->button()) {
    case Qt::LeftButton:
        it->InvokeEvent(vtkCommand::LeftButtonPressEvent);
        break;
    case Qt::MiddleButton:
        it->InvokeEvent(vtkCommand::MiddleButtonPressEvent);
        break;
    case Qt::RightButton:
        it->InvokeEvent(vtkCommand::RightButtonPressEvent);
        break;
    default:
        break;
    }
    e->accept();
}

void VtkView::mouseReleaseEvent(QMouseEvent* e) {
    auto* it = m_impl->interactor.Get();
    setEventPosition(it, this, e->position(), e->modifiers());
    switch (e->button()) {
    case Qt::LeftButton:
        it->InvokeEvent(vtkCommand::LeftButtonReleaseEvent);
        break;
    case Qt::MiddleButton:
        it->InvokeEvent(vtkCommand::MiddleButtonReleaseEvent);
        break;
    case Qt::RightButton:
        it->InvokeEvent(vtkCommand::RightButtonReleaseEvent);
        break;
    default:
        break;
    }
    e->accept();
}

void VtkView::mouseMoveEvent(QMouseEvent* e) {
    auto* it = m_impl->interactor.Get();
    setEventPosition(it, this, e->position(), e->modifiers());
    it->InvokeEvent(vtkCommand::MouseMoveEvent);
    e->accept();
}

void VtkView::wheelEvent(QWheelEvent* e) {
    auto* it = m_impl->interactor.Get();
    setEventPosition(it, this, e->position(), e->modifiers());
    if (e->angleDelta().y() > 0) {
        it->InvokeEvent(vtkCommand::MouseWheelForwardEvent);
    } else if (e->angleDelta().y() < 0) {
        it->InvokeEvent(vtkCommand::MouseWheelBackwardEvent);
    }
    e->accept();
}

void VtkView::keyPressEvent(QKeyEvent* e) {
    // Camera presets; other keys go to the parent (play/pause, stepping).
    switch (e->key()) {
    case Qt::Key_1:
        setCameraPreset(scene::CameraPreset::Front);
        break;
    case Qt::Key_2:
        setCameraPreset(scene::CameraPreset::Side);
        break;
    case Qt::Key_3:
        setCameraPreset(scene::CameraPreset::Top);
        break;
    case Qt::Key_0:
        setCameraPreset(scene::CameraPreset::Oblique);
        break;
    default:
        QOpenGLWidget::keyPressEvent(e);
        return;
    }
    e->accept();
}

} // namespace kinframe::widgets
