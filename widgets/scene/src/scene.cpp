#include "kinframe/scene/scene.h"

#include <vtkActor.h>
#include <vtkArrowSource.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkGlyph3D.h>
#include <vtkNew.h>
#include <vtkPNGWriter.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>
#include <vtkSphereSource.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>
#include <vtkTransform.h>
#include <vtkTransformPolyDataFilter.h>
#include <vtkTubeFilter.h>
#include <vtkUnsignedCharArray.h>
#include <vtkWindowToImageFilter.h>

#include <cmath>
#include <cstdlib>

namespace kinframe::scene {

namespace {

unsigned char toByte(double c) {
    return static_cast<unsigned char>(std::lround(std::clamp(c, 0.0, 1.0) * 255.0));
}

vtkSmartPointer<vtkActor> makeFloor(double halfSize, double step) {
    vtkNew<vtkPoints> pts;
    vtkNew<vtkCellArray> lines;
    vtkNew<vtkUnsignedCharArray> colors;
    colors->SetNumberOfComponents(3);
    const int n = static_cast<int>(std::round(halfSize / step));
    auto addLine = [&](double x0, double y0, double x1, double y1, bool major) {
        const vtkIdType a = pts->InsertNextPoint(x0, y0, 0.0);
        const vtkIdType b = pts->InsertNextPoint(x1, y1, 0.0);
        const vtkIdType ids[2] = {a, b};
        lines->InsertNextCell(2, ids);
        const unsigned char c = major ? 150 : 95;
        colors->InsertNextTuple3(c, c, c + 6);
    };
    for (int i = -n; i <= n; ++i) {
        const double v = i * step;
        const bool major = (i % 4) == 0;
        addLine(v, -halfSize, v, halfSize, major);
        addLine(-halfSize, v, halfSize, v, major);
    }
    vtkNew<vtkPolyData> poly;
    poly->SetPoints(pts);
    poly->SetLines(lines);
    poly->GetCellData()->SetScalars(colors);
    vtkNew<vtkPolyDataMapper> mapper;
    mapper->SetInputData(poly);
    auto actor = vtkSmartPointer<vtkActor>::New();
    actor->SetMapper(mapper);
    actor->GetProperty()->SetLineWidth(1.0);
    actor->GetProperty()->LightingOff();
    actor->PickableOff();
    return actor;
}

// An arrow from origin along unit direction with the given length and colour.
vtkSmartPointer<vtkActor> makeArrow(const Vec3& origin, const Vec3& direction, double length,
                                    const Color& color, double shaftRadius = 0.02) {
    vtkNew<vtkArrowSource> arrow;
    arrow->SetShaftResolution(12);
    arrow->SetTipResolution(16);
    arrow->SetShaftRadius(shaftRadius);
    arrow->SetTipRadius(shaftRadius * 3.0);
    arrow->SetTipLength(0.22);
    // Rotate the x-aligned arrow source onto direction.
    vtkNew<vtkTransform> tf;
    tf->PostMultiply();
    tf->Scale(length, length, length);
    const Vec3 x = Vec3::UnitX();
    const Vec3 axis = x.cross(direction);
    const double angleDeg = std::atan2(axis.norm(), x.dot(direction)) * 180.0 / M_PI;
    if (axis.norm() > 1e-12) {
        tf->RotateWXYZ(angleDeg, axis.x(), axis.y(), axis.z());
    } else if (x.dot(direction) < 0.0) {
        tf->RotateWXYZ(180.0, 0.0, 0.0, 1.0);
    }
    tf->Translate(origin.x(), origin.y(), origin.z());
    vtkNew<vtkTransformPolyDataFilter> filter;
    filter->SetTransform(tf);
    filter->SetInputConnection(arrow->GetOutputPort());
    vtkNew<vtkPolyDataMapper> mapper;
    mapper->SetInputConnection(filter->GetOutputPort());
    auto actor = vtkSmartPointer<vtkActor>::New();
    actor->SetMapper(mapper);
    actor->GetProperty()->SetColor(color.r, color.g, color.b);
    actor->GetProperty()->SetSpecular(0.2);
    return actor;
}

std::vector<vtkSmartPointer<vtkActor>> makeSkeleton(const Skeleton& s) {
    std::vector<vtkSmartPointer<vtkActor>> actors;
    vtkNew<vtkPoints> pts;
    for (const Vec3& p : s.points) {
        pts->InsertNextPoint(p.x(), p.y(), p.z());
    }
    // Joint spheres: glyphs at the finite points only.
    vtkNew<vtkPoints> visible;
    for (const Vec3& p : s.points) {
        if (p.allFinite()) {
            visible->InsertNextPoint(p.x(), p.y(), p.z());
        }
    }
    vtkNew<vtkPolyData> cloud;
    cloud->SetPoints(visible);
    vtkNew<vtkSphereSource> sphere;
    sphere->SetRadius(s.pointRadius);
    sphere->SetThetaResolution(14);
    sphere->SetPhiResolution(10);
    vtkNew<vtkGlyph3D> glyphs;
    glyphs->SetInputData(cloud);
    glyphs->SetSourceConnection(sphere->GetOutputPort());
    glyphs->ScalingOff();
    vtkNew<vtkPolyDataMapper> sm;
    sm->SetInputConnection(glyphs->GetOutputPort());
    auto spheres = vtkSmartPointer<vtkActor>::New();
    spheres->SetMapper(sm);
    spheres->GetProperty()->SetColor(s.color.r, s.color.g, s.color.b);
    spheres->GetProperty()->SetSpecular(0.3);
    actors.push_back(spheres);

    vtkNew<vtkCellArray> lines;
    for (const auto& [a, b] : s.sticks) {
        if (a < 0 || b < 0 || a >= static_cast<int>(s.points.size()) ||
            b >= static_cast<int>(s.points.size())) {
            continue;
        }
        if (!s.points[static_cast<size_t>(a)].allFinite() ||
            !s.points[static_cast<size_t>(b)].allFinite()) {
            continue;
        }
        const vtkIdType ids[2] = {a, b};
        lines->InsertNextCell(2, ids);
    }
    if (lines->GetNumberOfCells() > 0) {
        vtkNew<vtkPolyData> poly;
        poly->SetPoints(pts);
        poly->SetLines(lines);
        vtkNew<vtkTubeFilter> tubes;
        tubes->SetInputData(poly);
        tubes->SetRadius(s.stickRadius);
        tubes->SetNumberOfSides(10);
        vtkNew<vtkPolyDataMapper> tm;
        tm->SetInputConnection(tubes->GetOutputPort());
        auto sticks = vtkSmartPointer<vtkActor>::New();
        sticks->SetMapper(tm);
        sticks->GetProperty()->SetColor(s.color.r * 0.85, s.color.g * 0.85, s.color.b * 0.85);
        actors.push_back(sticks);
    }
    return actors;
}

vtkSmartPointer<vtkActor> makeTriads(const std::vector<Triad>& triads) {
    vtkNew<vtkPoints> pts;
    vtkNew<vtkCellArray> lines;
    vtkNew<vtkUnsignedCharArray> colors;
    colors->SetNumberOfComponents(3);
    const Color axisColor[3] = {kEtaColor, kZetaColor, kXiColor};
    for (const Triad& t : triads) {
        if (!t.frame.isValid()) {
            continue;
        }
        for (int c = 0; c < 3; ++c) {
            const Vec3 a = t.frame.origin;
            const Vec3 b = a + t.length * t.frame.R.col(c);
            const vtkIdType ids[2] = {pts->InsertNextPoint(a.data()),
                                      pts->InsertNextPoint(b.data())};
            lines->InsertNextCell(2, ids);
            colors->InsertNextTuple3(toByte(axisColor[c].r), toByte(axisColor[c].g),
                                     toByte(axisColor[c].b));
        }
    }
    vtkNew<vtkPolyData> poly;
    poly->SetPoints(pts);
    poly->SetLines(lines);
    poly->GetCellData()->SetScalars(colors);
    vtkNew<vtkTubeFilter> tubes;
    tubes->SetInputData(poly);
    tubes->SetRadius(0.004);
    tubes->SetNumberOfSides(8);
    vtkNew<vtkPolyDataMapper> mapper;
    mapper->SetInputConnection(tubes->GetOutputPort());
    mapper->SetScalarModeToUseCellData();
    auto actor = vtkSmartPointer<vtkActor>::New();
    actor->SetMapper(mapper);
    actor->GetProperty()->SetAmbient(0.3);
    return actor;
}

} // namespace

struct Scene::Impl {
    vtkNew<vtkRenderer> renderer;
    std::vector<vtkSmartPointer<vtkActor>> actors;
    // The caption (top left) and the colour legend's lines (bottom left), 2D overlays.
    vtkNew<vtkTextActor> caption;
    std::vector<vtkSmartPointer<vtkTextActor>> legend;
    SceneContent framed; // the extent the camera was last placed for (with its preset)
    CameraPreset preset = CameraPreset::Oblique;
    bool placed = false;
};

namespace {
void styleText(vtkTextActor* a, const Color& c, int size) {
    vtkTextProperty* p = a->GetTextProperty();
    p->SetFontSize(size);
    p->SetColor(c.r, c.g, c.b);
    p->SetShadow(1);
    p->SetFontFamilyToArial();
}

bool sameExtent(const SceneContent& a, const SceneContent& b) {
    return a.hasExtent == b.hasExtent && (a.extentMin - b.extentMin).norm() < 1e-9 &&
           (a.extentMax - b.extentMax).norm() < 1e-9;
}
} // namespace

CameraPlacement placeCamera(CameraPreset preset, const SceneContent& content, double aspect) {
    // Lab frame: Z up; the subject faces +X, so its right is −Y.
    CameraPlacement c;
    Vec3 dir = Vec3::UnitX();
    switch (preset) {
    case CameraPreset::Front:
        dir = Vec3(1, 0, 0);
        break;
    case CameraPreset::Side:
        dir = Vec3(0, -1, 0);
        break;
    case CameraPreset::Top:
        dir = Vec3(0, 0, 1);
        c.up = Vec3::UnitX();
        break;
    case CameraPreset::Oblique:
        dir = Vec3(1.0, -0.8, 0.45).normalized();
        break;
    }
    if (!content.hasExtent) {
        // A fixed distance frames a standing adult (about 2.3 m of height in view at 30°).
        constexpr double kDistance = 4.3;
        c.focal = Vec3(0.0, 0.0, 0.9);
        c.position = c.focal + kDistance * dir;
        return c;
    }
    // The box's corners in the camera's axes (right, up, towards the camera) about its centre:
    // the distance is the largest that any corner needs in height or width, plus 12 %.
    const Vec3 centre = 0.5 * (content.extentMin + content.extentMax);
    const Vec3 right = c.up.cross(dir).normalized();
    const Vec3 up = dir.cross(right).normalized();
    const double tanV = std::tan(0.5 * c.viewAngle * 3.14159265358979323846 / 180.0);
    const double tanH = tanV * std::max(aspect, 0.1);
    double distance = 0.5;
    for (int k = 0; k < 8; ++k) {
        const Vec3 corner((k & 1) ? content.extentMax.x() : content.extentMin.x(),
                          (k & 2) ? content.extentMax.y() : content.extentMin.y(),
                          (k & 4) ? content.extentMax.z() : content.extentMin.z());
        const Vec3 d = corner - centre;
        const double towards = d.dot(dir); // a corner nearer the camera needs more distance
        distance = std::max({distance, towards + std::abs(d.dot(up)) * 1.12 / tanV,
                             towards + std::abs(d.dot(right)) * 1.12 / tanH});
    }
    c.focal = centre;
    c.position = centre + distance * dir;
    c.up = up;
    return c;
}

Scene::Scene() : m_impl(std::make_unique<Impl>()) {
    auto* r = m_impl->renderer.Get();
    styleText(m_impl->caption, Color{0.92, 0.92, 0.92}, 15);
    m_impl->caption->GetTextProperty()->SetVerticalJustificationToTop();
    m_impl->caption->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
    m_impl->caption->SetPosition(0.012, 0.985);
    r->AddActor2D(m_impl->caption);
    r->GradientBackgroundOn();
    r->SetBackground(0.11, 0.12, 0.14);
    r->SetBackground2(0.27, 0.29, 0.33);
    r->UseFXAAOff();
}

Scene::~Scene() = default;

vtkRenderer* Scene::getRenderer() const {
    return m_impl->renderer.Get();
}

void Scene::setContent(const SceneContent& content) {
    auto* r = m_impl->renderer.Get();
    for (auto& a : m_impl->actors) {
        r->RemoveActor(a);
    }
    m_impl->actors.clear();
    if (content.showFloor) {
        m_impl->actors.push_back(makeFloor(content.floorHalfSize, content.floorStep));
    }
    if (content.showGlobalAxes) {
        const Color xyz[3] = {kEtaColor, kZetaColor, kXiColor};
        for (int c = 0; c < 3; ++c) {
            m_impl->actors.push_back(makeArrow(Vec3::Zero(), Vec3::Unit(c), 0.35, xyz[c]));
        }
    }
    for (const Skeleton& s : content.skeletons) {
        for (auto& a : makeSkeleton(s)) {
            m_impl->actors.push_back(a);
        }
    }
    if (content.showTriads && !content.triads.empty()) {
        m_impl->actors.push_back(makeTriads(content.triads));
    }
    for (auto& a : m_impl->actors) {
        r->AddActor(a);
    }
    m_impl->caption->SetInput(content.caption.c_str());
    for (auto& a : m_impl->legend) {
        r->RemoveActor2D(a);
    }
    m_impl->legend.clear();
    // The legend's lines down from the top-right corner (above the subject's head, where the
    // presets leave room), right-aligned, a line every 3.2 % of the height.
    for (size_t i = 0; i < content.legend.size(); ++i) {
        const auto& [text, color] = content.legend[i];
        auto a = vtkSmartPointer<vtkTextActor>::New();
        styleText(a, color, 13);
        a->GetTextProperty()->SetJustificationToRight();
        a->GetTextProperty()->SetVerticalJustificationToTop();
        a->SetInput(text.c_str());
        a->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
        a->GetPositionCoordinate()->SetValue(0.988, 0.985 - 0.032 * static_cast<double>(i));
        r->AddActor2D(a);
        m_impl->legend.push_back(a);
    }
    // A new extent (another trial) is framed again by the last preset; the same extent keeps
    // the camera where the user turned it.
    if (!sameExtent(m_impl->framed, content)) {
        m_impl->framed.hasExtent = content.hasExtent;
        m_impl->framed.extentMin = content.extentMin;
        m_impl->framed.extentMax = content.extentMax;
        if (m_impl->placed) {
            setCamera(m_impl->preset);
        }
    }
}

void Scene::setCamera(CameraPreset preset) {
    auto* r = m_impl->renderer.Get();
    double aspect = 4.0 / 3.0;
    if (vtkRenderWindow* w = r->GetRenderWindow(); w != nullptr) {
        const int* size = w->GetSize();
        if (size[0] > 0 && size[1] > 0) {
            aspect = static_cast<double>(size[0]) / size[1];
        }
    }
    const CameraPlacement c = placeCamera(preset, m_impl->framed, aspect);
    vtkCamera* cam = r->GetActiveCamera();
    cam->SetFocalPoint(c.focal.x(), c.focal.y(), c.focal.z());
    cam->SetPosition(c.position.x(), c.position.y(), c.position.z());
    cam->SetViewUp(c.up.x(), c.up.y(), c.up.z());
    cam->SetViewAngle(c.viewAngle);
    r->ResetCameraClippingRange();
    m_impl->preset = preset;
    m_impl->placed = true;
}

SceneContent makeDemoScene() {
    SceneContent c;
    // A stick figure standing at the origin, facing +X (metres).
    Skeleton body;
    body.points = {
        {0.0, 0.0, 1.00},    // 0 pelvis
        {0.0, 0.0, 1.25},    // 1 mid spine
        {0.0, 0.0, 1.45},    // 2 spine shoulder
        {0.02, 0.0, 1.65},   // 3 head
        {0.0, -0.19, 1.43},  // 4 right shoulder
        {0.03, -0.21, 1.15}, // 5 right elbow
        {0.12, -0.21, 0.92}, // 6 right wrist
        {0.0, 0.19, 1.43},   // 7 left shoulder
        {0.03, 0.21, 1.15},  // 8 left elbow
        {0.12, 0.21, 0.92},  // 9 left wrist
        {0.0, -0.09, 0.95},  // 10 right hip
        {0.04, -0.10, 0.52}, // 11 right knee
        {0.0, -0.10, 0.08},  // 12 right ankle
        {0.0, 0.09, 0.95},   // 13 left hip
        {0.04, 0.10, 0.52},  // 14 left knee
        {0.0, 0.10, 0.08},   // 15 left ankle
    };
    body.sticks = {{0, 1}, {1, 2},  {2, 3},   {2, 4},   {4, 5},  {5, 6},   {2, 7},  {7, 8},
                   {8, 9}, {0, 10}, {10, 11}, {11, 12}, {0, 13}, {13, 14}, {14, 15}};
    c.skeletons.push_back(body);
    // Triads: the pelvis in the ISB orientation (η = +X anterior, ζ = +Z up, ξ = −Y right),
    // and the right thigh, pitched by the flexed knee.
    Mat3 pelvis;
    pelvis.col(0) = Vec3::UnitX();
    pelvis.col(1) = Vec3::UnitZ();
    pelvis.col(2) = -Vec3::UnitY();
    c.triads.push_back({Frame{pelvis, body.points[0]}, 0.15});
    const Vec3 zeta = (body.points[10] - body.points[11]).normalized();
    const Vec3 xi = -Vec3::UnitY();
    Mat3 thigh;
    thigh.col(1) = zeta;
    thigh.col(0) = zeta.cross(xi).normalized();
    thigh.col(2) = thigh.col(0).cross(zeta);
    c.triads.push_back({Frame{thigh, 0.5 * (body.points[10] + body.points[11])}, 0.15});
    return c;
}

namespace {
Status checkDisplayAndSize(int width, int height) {
    const char* display = std::getenv("DISPLAY");
    if (display == nullptr || *display == '\0') {
        return makeError("offscreen rendering needs an X display (DISPLAY is not set); "
                         "run the command under xvfb-run -a");
    }
    if (width < 16 || height < 16 || width > 8192 || height > 8192) {
        return makeError("image size must be between 16 and 8192 pixels, found " +
                         std::to_string(width) + "x" + std::to_string(height));
    }
    return Ok{};
}
} // namespace

struct OffscreenRenderer::Impl {
    Scene scene;
    vtkNew<vtkRenderWindow> window;
    bool ready = false;
};

OffscreenRenderer::OffscreenRenderer(int width, int height)
    : m_impl(std::make_unique<Impl>()), m_width(width), m_height(height) {
    if (checkDisplayAndSize(width, height).ok()) {
        m_impl->window->SetOffScreenRendering(1);
        m_impl->window->SetMultiSamples(0);
        m_impl->window->SetSize(width, height);
        m_impl->window->AddRenderer(m_impl->scene.getRenderer());
        m_impl->ready = true;
    }
}

OffscreenRenderer::~OffscreenRenderer() = default;

Result<std::vector<unsigned char>> OffscreenRenderer::render(const SceneContent& content,
                                                             CameraPreset preset) {
    if (!m_impl->ready) {
        return checkDisplayAndSize(m_width, m_height).error();
    }
    m_impl->scene.setContent(content);
    m_impl->scene.setCamera(preset);
    m_impl->window->Render();
    std::vector<unsigned char> rgb(static_cast<size_t>(m_width) * static_cast<size_t>(m_height) *
                                   3);
    unsigned char* px = m_impl->window->GetPixelData(0, 0, m_width - 1, m_height - 1, 0, 0);
    // VTK's rows start at the bottom.
    for (int y = 0; y < m_height; ++y) {
        std::copy(px + static_cast<size_t>(m_height - 1 - y) * static_cast<size_t>(m_width) * 3,
                  px + static_cast<size_t>(m_height - y) * static_cast<size_t>(m_width) * 3,
                  rgb.begin() +
                      static_cast<long>(static_cast<size_t>(y) * static_cast<size_t>(m_width) * 3));
    }
    delete[] px;
    return rgb;
}

Status renderToPng(const SceneContent& content, CameraPreset preset, int width, int height,
                   const std::string& pngPath) {
    if (auto st = checkDisplayAndSize(width, height); !st) {
        return st;
    }
    Scene scene;
    scene.setContent(content);
    scene.setCamera(preset);
    vtkNew<vtkRenderWindow> window;
    window->SetOffScreenRendering(1);
    window->SetMultiSamples(0);
    window->SetSize(width, height);
    window->AddRenderer(scene.getRenderer());
    window->Render();
    vtkNew<vtkWindowToImageFilter> grab;
    grab->SetInput(window);
    grab->SetInputBufferTypeToRGB();
    grab->ReadFrontBufferOff();
    grab->Update();
    vtkNew<vtkPNGWriter> writer;
    writer->SetFileName(pngPath.c_str());
    writer->SetInputConnection(grab->GetOutputPort());
    writer->Write();
    if (writer->GetErrorCode() != 0) {
        return makeError("could not write the PNG", pngPath);
    }
    return Ok{};
}

} // namespace kinframe::scene
