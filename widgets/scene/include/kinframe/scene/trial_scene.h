#pragma once
// What the 3D view shows of a trial: the marker-based skeleton (grey) and the Kinect skeleton
// (coloured), registered into the lab frame, each segment with its frame triad. Built from
// core data only (no VTK, no Qt), shared by the GUI and `kinframe-cli snapshot`.

#include "kinframe/geometry/fit.h"
#include "kinframe/pipeline/session_data.h"
#include "kinframe/scene/scene.h"

#include <vector>

namespace kinframe::scene {

/// Display data of one trial, computed once when the trial is selected.
struct TrialView {
    const pipeline::SessionData* data = nullptr;
    size_t trial = 0;
    RigidFit registration;          // Kinect camera space → lab (static trial fit)
    std::vector<Mat3> kinectFrames; // kinect samples × segments, selected settings
    std::vector<Vec3> kinectLab;    // kinect samples × 25 joints in the lab frame
    size_t kinectSamples = 0;
    std::vector<std::pair<int, int>> mbSticks;    // MB label indices joined by sticks
    std::vector<std::pair<int, int>> kinectBones; // Kinect joint indices joined by bones
    // The box the trial's MB points, bodies and registered Kinect joints stay in over every
    // frame (each Kinect joint between its 1 and 99 % quantiles: a flung joint does not widen
    // it); whether the MB stream has any point (a 6-DoF-only reference has none).
    bool hasExtent = false;
    bool hasMbPoints = false;
    Vec3 extentMin = Vec3::Zero();
    Vec3 extentMax = Vec3::Zero();
};

/// Precomputes a trial's display data; requires SessionData prepared with keepFullRate.
TrialView makeTrialView(const pipeline::SessionData& data, size_t trial,
                        const std::vector<SegmentSettings>& selected);

struct TrialSceneOptions {
    bool showTriads = true;
    bool showMarkers = true;
    bool sideBySide = false; // Kinect skeleton shifted 1 m to the subject's left
};

/// The scene at a time of the MB clock; the Kinect sample is found through the events. Its
/// caption says the trial, the time, the frame and the % of the movement; its legend the
/// colours (MB, the Kinect, the triads' axes); its extent is the view's.
SceneContent makeTrialScene(const TrialView& view, double mbTimeS,
                            const TrialSceneOptions& options = {});

/// Called after each frame written with (frames done, frames in all); false cancels.
using VideoProgress = std::function<bool(size_t done, size_t total)>;

/// Renders the trial's playback (every MB frame, at its 100 Hz) offscreen into an MP4 (OpenCV
/// VideoWriter, mp4v), written beside path and renamed onto it when whole: a failed or
/// cancelled video leaves nothing. framesPerSecond (optional) receives the rendering rate
/// achieved; progress (optional) may cancel ("cancelled").
Status writeTrialVideo(const TrialView& view, int width, int height, CameraPreset preset,
                       const TrialSceneOptions& options, const std::string& path,
                       double* framesPerSecond = nullptr, const VideoProgress& progress = {});

/// The Kinect-clock time that corresponds to an MB-clock time (linear through the events).
double mapToKinectTime(const pipeline::PreparedTrial& t, double mbTimeS);

} // namespace kinframe::scene
