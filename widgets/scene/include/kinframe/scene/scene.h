#pragma once
// The 3D scene of KinFrame: floor grid, global axes, skeletons and frame triads.
// VTK only (no Qt): the GUI's VtkView shows it, and the CLI renders it offscreen.

#include "kinframe/geometry/frame.h"
#include "kinframe/util/result.h"

#include <memory>
#include <string>
#include <utility>
#include <vector>

class vtkRenderer;
class vtkRenderWindow;

namespace kinframe::scene {

struct Color {
    double r = 0.5;
    double g = 0.5;
    double b = 0.5;
};

/// Colours of METHODS.md §1: η red, ζ green, ξ blue; the reference system grey.
inline constexpr Color kEtaColor{0.85, 0.16, 0.16};
inline constexpr Color kZetaColor{0.18, 0.65, 0.24};
inline constexpr Color kXiColor{0.16, 0.36, 0.85};
inline constexpr Color kReferenceGrey{0.62, 0.62, 0.64};

/// Points joined by sticks, drawn as spheres and tubes (metres, lab frame, Z up).
struct Skeleton {
    std::vector<Vec3> points;
    std::vector<std::pair<int, int>> sticks;
    Color color = kReferenceGrey;
    double pointRadius = 0.015;
    double stickRadius = 0.006;
};

/// A frame drawn as three arrows η, ζ, ξ of the given length (metres).
struct Triad {
    Frame frame;
    double length = 0.12;
};

/// Everything the 3D view shows at one instant.
struct SceneContent {
    bool showFloor = true;
    bool showGlobalAxes = true;
    bool showTriads = true;
    double floorHalfSize = 2.0; // metres
    double floorStep = 0.25;    // metres
    std::vector<Skeleton> skeletons;
    std::vector<Triad> triads;
    /// Text over the view's top-left corner (the time, the frame, the % of the movement).
    std::string caption;
    /// The colour legend in the bottom-left corner: a line of text per entry, in its colour.
    std::vector<std::pair<std::string, Color>> legend;
    /// The box that every point of the content stays in over its whole playback (a trial's
    /// markers and joints at every frame): the camera presets frame it. Unset: the presets'
    /// standing adult at the origin.
    bool hasExtent = false;
    Vec3 extentMin = Vec3::Zero();
    Vec3 extentMax = Vec3::Zero();
};

enum class CameraPreset { Front, Side, Top, Oblique };

/// Where a preset puts the camera (lab frame), its vertical view angle in degrees.
struct CameraPlacement {
    Vec3 focal = Vec3::Zero();
    Vec3 position = Vec3::Zero();
    Vec3 up = Vec3::UnitZ();
    double viewAngle = 30.0;
};

/// The camera of a preset for a content in a view of aspect width/height: looking from the
/// preset's direction at the content's extent, far enough that the whole extent (every corner
/// of its box, with a margin) is in view; without an extent, a standing adult at the origin.
CameraPlacement placeCamera(CameraPreset preset, const SceneContent& content, double aspect);

/// A fixed scene for checks of the renderer: grid, global axes, a stick figure and triads.
SceneContent makeDemoScene();

/// Owns a vtkRenderer and the actors that draw a SceneContent.
class Scene {
  public:
    Scene();
    ~Scene();
    Scene(const Scene&) = delete;
    Scene& operator=(const Scene&) = delete;

    /// Replaces what is drawn.
    void setContent(const SceneContent& content);
    /// Places the camera to look at the content from a preset direction.
    void setCamera(CameraPreset preset);
    /// The renderer to add to a render window.
    vtkRenderer* getRenderer() const;

  private:
    struct Impl;
    std::unique_ptr<Impl> m_impl;
};

/// A reusable offscreen render window (multisampling off), for many frames of one size.
class OffscreenRenderer {
  public:
    /// Errors (no X display, absurd size) are reported by render().
    OffscreenRenderer(int width, int height);
    ~OffscreenRenderer();
    OffscreenRenderer(const OffscreenRenderer&) = delete;
    OffscreenRenderer& operator=(const OffscreenRenderer&) = delete;

    /// Renders content and returns the picture as RGB rows, top row first (width·height·3 bytes).
    Result<std::vector<unsigned char>> render(const SceneContent& content, CameraPreset preset);
    [[nodiscard]] int getWidth() const { return m_width; }
    [[nodiscard]] int getHeight() const { return m_height; }

  private:
    struct Impl;
    std::unique_ptr<Impl> m_impl;
    int m_width;
    int m_height;
};

/// Renders content offscreen at width × height (multisampling off) and writes a PNG.
/// Needs an X display (Debian's VTK renders through GLX); fails with a message otherwise.
Status renderToPng(const SceneContent& content, CameraPreset preset, int width, int height,
                   const std::string& pngPath);

} // namespace kinframe::scene
