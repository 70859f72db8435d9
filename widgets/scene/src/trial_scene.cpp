#include "kinframe/scene/trial_scene.h"

#include "kinframe/geometry/fit.h"
#include "kinframe/io/skeleton.h"

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>

namespace kinframe::scene {

namespace {

const Color kKinectColor{0.95, 0.55, 0.15};

// The Kinect SDK's bones (thesis labels).
const std::pair<const char*, const char*> kKinectBones[] = {
    {"H", "N"},   {"N", "SS"},   {"SS", "SM"},   {"SM", "SB"}, {"SS", "RS"}, {"RS", "RE"},
    {"RE", "RW"}, {"RW", "RHN"}, {"RHN", "RHT"}, {"RW", "RT"}, {"SS", "LS"}, {"LS", "LE"},
    {"LE", "LW"}, {"LW", "LHN"}, {"LHN", "LHT"}, {"LW", "LT"}, {"SB", "RH"}, {"RH", "RK"},
    {"RK", "RA"}, {"RA", "RF"},  {"SB", "LH"},   {"LH", "LK"}, {"LK", "LA"}, {"LA", "LF"}};

size_t sampleAt(double t0, size_t samples, double t) {
    const double k = std::round((t - t0) * 100.0);
    return static_cast<size_t>(
        std::clamp(k, 0.0, static_cast<double>(samples == 0 ? 0 : samples - 1)));
}

// The trial's extent (TrialView::hasExtent): every finite MB point and body origin, and each
// registered Kinect joint between its 1 and 99 % quantiles over the frames shown (a joint
// flung by the tracker for a few frames does not widen the view; a raised hand does).
void setTrialExtent(TrialView& v) {
    const pipeline::PreparedTrial& t = v.data->trials[v.trial];
    Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
    auto add = [&lo, &hi](const Vec3& p) {
        if (p.allFinite()) {
            lo = lo.cwiseMin(p);
            hi = hi.cwiseMax(p);
        }
    };
    for (const Vec3& p : t.mbFull.data) {
        add(p);
    }
    v.hasMbPoints = lo.x() <= hi.x();
    const pipeline::UniformStream& bs = t.bodiesFull;
    for (size_t k = 0; k < bs.samples; ++k) {
        for (size_t b = 0; 4 * b + 3 < bs.points; ++b) {
            add(bs.data[k * bs.points + 4 * b]);
        }
    }
    // The Kinect samples that the MB frames show (its recording may run longer).
    if (v.kinectSamples > 0 && t.mbFull.samples > 0 &&
        static_cast<size_t>(t.chosenKinect) < t.kinectFull.size()) {
        const pipeline::UniformStream& ks = t.kinectFull[static_cast<size_t>(t.chosenKinect)];
        const size_t first = sampleAt(ks.t0, ks.samples, mapToKinectTime(t, t.mbFull.timeAt(0)));
        const size_t last = sampleAt(ks.t0, ks.samples, mapToKinectTime(t, t.mbFull.endTime()));
        for (size_t j = 0; j < 25 && j < ks.points; ++j) { // the joints (then orientations)
            std::array<std::vector<double>, 3> track;
            for (size_t k = first; k <= last && k < ks.samples; ++k) {
                const Vec3& p = v.kinectLab[k * ks.points + j];
                for (long a = 0; a < 3 && p.allFinite(); ++a) {
                    track[static_cast<size_t>(a)].push_back(p[a]);
                }
            }
            for (long a = 0; a < 3 && !track[0].empty(); ++a) {
                auto& x = track[static_cast<size_t>(a)];
                const auto n = static_cast<double>(x.size() - 1);
                const auto i0 = static_cast<long>(std::floor(0.01 * n));
                const auto i1 = static_cast<long>(std::ceil(0.99 * n));
                std::nth_element(x.begin(), x.begin() + i0, x.end());
                lo[a] = std::min(lo[a], x[static_cast<size_t>(i0)]);
                std::nth_element(x.begin(), x.begin() + i1, x.end());
                hi[a] = std::max(hi[a], x[static_cast<size_t>(i1)]);
            }
        }
    }
    if (!(lo.x() <= hi.x())) {
        return;
    }
    v.extentMin = lo;
    v.extentMax = hi;
    v.hasExtent = true;
}

} // namespace

double mapToKinectTime(const pipeline::PreparedTrial& t, double mbTimeS) {
    return mapThroughEvents(t.mbEvents, t.kinectEvents[static_cast<size_t>(t.chosenKinect)],
                            mbTimeS);
}

TrialView makeTrialView(const pipeline::SessionData& data, size_t trial,
                        const std::vector<SegmentSettings>& selected) {
    TrialView v;
    v.data = &data;
    v.trial = trial;
    const pipeline::PreparedTrial& t = data.trials[trial];
    const pipeline::PreparedSubject& subj = data.subjects[static_cast<size_t>(t.subjectIndex)];
    const BodyModel& model = data.model;
    const size_t k = static_cast<size_t>(t.chosenKinect);
    // Label lookups once per trial, not per drawn frame.
    for (const auto& [a, b] : model.mbSticks) {
        v.mbSticks.emplace_back(a, b);
    }
    for (const auto& [a, b] : kKinectBones) {
        v.kinectBones.push_back({*model.findKinectIndex(a), *model.findKinectIndex(b)});
    }
    // Registration: least-squares rigid fit of the Kinect joints to the MB joint centres over
    // the first static sample.
    if (k < subj.staticKinectFirst.size() && !subj.staticMbFirst.empty()) {
        std::vector<Vec3> src, dst;
        for (const RegistrationPair& pr : model.registration) {
            src.push_back(subj.staticKinectFirst[k][static_cast<size_t>(pr.kinect)]);
            dst.push_back(subj.staticMbFirst[static_cast<size_t>(pr.mb)]);
        }
        v.registration = calcRigidFit(src, dst);
    } else if (t.kinectToMb.valid) {
        v.registration = t.kinectToMb; // no static: the registration of the body check
    }
    if (k >= t.kinectFull.size()) {
        setTrialExtent(v);
        return v;
    }
    const pipeline::UniformStream& ks = t.kinectFull[k];
    v.kinectSamples = ks.samples;
    v.kinectLab.resize(ks.data.size());
    for (size_t i = 0; i < ks.data.size(); ++i) {
        v.kinectLab[i] = v.registration.valid
                             ? Vec3(v.registration.R * ks.data[i] + v.registration.t)
                             : ks.data[i];
    }
    const size_t S = model.segments.size();
    v.kinectFrames.assign(ks.samples * S, makeNanMatrix());
    for (size_t s = 0; s < S; ++s) {
        StaticReference ref;
        if (k < subj.staticRef.size()) {
            ref = subj.staticRef[k][s];
        } else if (s < t.restRef.size()) {
            ref = t.restRef[s];
        }
        const FrameSeries fs =
            calcKinectSegmentSeries(model.segments[s], ks.data, ks.samples, selected[s], ref);
        for (size_t i = 0; i < ks.samples; ++i) {
            v.kinectFrames[i * S + s] =
                v.registration.valid ? Mat3(v.registration.R * fs.R[i]) : fs.R[i];
        }
    }
    setTrialExtent(v);
    return v;
}

SceneContent makeTrialScene(const TrialView& v, double mbTimeS, const TrialSceneOptions& o) {
    SceneContent c;
    c.showTriads = o.showTriads;
    if (v.data == nullptr) {
        return c;
    }
    const pipeline::SessionData& d = *v.data;
    const pipeline::PreparedTrial& t = d.trials[v.trial];
    const pipeline::PreparedSubject& subj = d.subjects[static_cast<size_t>(t.subjectIndex)];
    const BodyModel& model = d.model;
    const size_t L = model.mbLabels.size();
    const size_t S = model.segments.size();
    const Vec3 shift = o.sideBySide ? Vec3(0.0, 1.0, 0.0) : Vec3::Zero();
    c.hasExtent = v.hasExtent;
    c.extentMin = v.extentMin;
    c.extentMax = v.extentMax + (v.kinectSamples > 0 ? shift : Vec3::Zero());
    // The overlay: where in the trial this frame is, and what the colours are.
    {
        char line[160];
        const size_t frame =
            t.mbFull.samples > 0 ? sampleAt(t.mbFull.t0, t.mbFull.samples, mbTimeS) : 0;
        const double pct = t.mbEvents.toPercent(mbTimeS);
        std::snprintf(line, sizeof line, "t = %.2f s   frame %zu / %zu   %.0f %% of movement",
                      mbTimeS, frame + 1, t.mbFull.samples, std::isfinite(pct) ? pct : 0.0);
        c.caption = t.key + "\n" + line;
        const std::string device = io::getTrackerDeviceName(d.session.tracker);
        c.legend.clear();
        if (v.hasMbPoints) {
            c.legend.push_back({"MB markers and joint centres", kReferenceGrey});
        }
        if (t.bodiesFull.samples > 0) {
            c.legend.push_back({"MB rigid bodies (6 DoF)", kReferenceGrey});
        }
        c.legend.push_back({device + " " + std::to_string(t.chosenKinect + 1) +
                                (o.sideBySide ? " (shifted 1 m left)" : ""),
                            kKinectColor});
        if (o.showTriads) {
            c.legend.push_back({"triads: eta (anterior)", kEtaColor});
            c.legend.push_back({"zeta (long axis)", kZetaColor});
            c.legend.push_back({"xi (flexion axis)", kXiColor});
        }
    }

    // Marker-based skeleton at the nearest 100 Hz sample.
    if (t.mbFull.samples > 0) {
        const size_t k = sampleAt(t.mbFull.t0, t.mbFull.samples, mbTimeS);
        std::vector<Vec3> pts(t.mbFull.data.begin() + static_cast<long>(k * L),
                              t.mbFull.data.begin() + static_cast<long>((k + 1) * L));
        std::vector<ClusterPose> poses(S);
        for (size_t s = 0; s < S; ++s) {
            if (subj.calibrated[s]) {
                poses[s] = calcClusterPose(model, model.segments[s], subj.calibration[s], pts,
                                           d.options.clusterFit);
            }
        }
        Skeleton markers;
        markers.color = kReferenceGrey;
        markers.pointRadius = 0.007;
        if (o.showMarkers) {
            markers.points.assign(pts.begin(), pts.begin() + model.measuredCount);
            c.skeletons.push_back(markers);
        }
        Skeleton joints;
        joints.color = kReferenceGrey;
        joints.pointRadius = 0.014;
        joints.stickRadius = 0.007;
        for (const auto& [ia, ib] : v.mbSticks) {
            joints.points.push_back(pts[static_cast<size_t>(ia)]);
            joints.points.push_back(pts[static_cast<size_t>(ib)]);
            const int n = static_cast<int>(joints.points.size());
            joints.sticks.push_back({n - 2, n - 1});
        }
        c.skeletons.push_back(joints);
        for (size_t s = 0; s < S; ++s) {
            unsigned flags = 0;
            const SegmentDef& seg = model.segments[s];
            Frame f = calcThreePointFrame(seg.mb, pts, flags);
            if (subj.calibrated[s] && poses[s].valid) {
                f.R = poses[s].R;
            }
            if (f.isValid()) {
                c.triads.push_back({f, 0.10});
            }
        }
    }
    // 6-DoF bodies (rigid targets) at the nearest 100 Hz sample: each drawn as its own frame.
    if (t.bodiesFull.samples > 0) {
        const pipeline::UniformStream& bs = t.bodiesFull;
        const size_t k = sampleAt(bs.t0, bs.samples, mbTimeS);
        Skeleton origins;
        origins.color = kReferenceGrey;
        origins.pointRadius = 0.012;
        for (size_t b = 0; 4 * b + 3 < bs.points; ++b) {
            Mat3 R;
            for (size_t col = 0; col < 3; ++col) {
                R.col(static_cast<long>(col)) = bs.data[k * bs.points + 4 * b + 1 + col];
            }
            const Vec3 origin = bs.data[k * bs.points + 4 * b];
            if (!R.allFinite() || !origin.allFinite() || R.determinant() < 1e-6) {
                continue;
            }
            origins.points.push_back(origin);
            c.triads.push_back({Frame{projectToRotation(R), origin}, 0.08});
        }
        c.skeletons.push_back(origins);
    }
    // Kinect skeleton at the corresponding Kinect time.
    if (v.kinectSamples > 0) {
        const pipeline::UniformStream& ks = t.kinectFull[static_cast<size_t>(t.chosenKinect)];
        const size_t k = sampleAt(ks.t0, ks.samples, mapToKinectTime(t, mbTimeS));
        Skeleton sk;
        sk.color = kKinectColor;
        sk.pointRadius = 0.016;
        sk.stickRadius = 0.008;
        for (size_t j = 0; j < 25; ++j) {
            sk.points.push_back(v.kinectLab[k * ks.points + j] + shift);
        }
        sk.sticks = v.kinectBones;
        c.skeletons.push_back(sk);
        for (size_t s = 0; s < S; ++s) {
            const SegmentDef& seg = model.segments[s];
            const Vec3 origin = 0.5 * (sk.points[static_cast<size_t>(seg.kinect.ends[0])] +
                                       sk.points[static_cast<size_t>(seg.kinect.ends[1])]);
            const Frame f{v.kinectFrames[k * S + s], origin};
            if (f.isValid()) {
                c.triads.push_back({f, 0.10});
            }
        }
    }
    return c;
}

Status writeTrialVideo(const TrialView& view, int width, int height, CameraPreset preset,
                       const TrialSceneOptions& options, const std::string& path,
                       double* framesPerSecond, const VideoProgress& progress) {
    if (view.data == nullptr) {
        return makeError("no trial to render");
    }
    const pipeline::PreparedTrial& t = view.data->trials[view.trial];
    OffscreenRenderer renderer(width, height);
    // Beside the target (same folder, an .mp4 name for OpenCV's container choice), renamed
    // onto it when whole.
    const std::string partial = path + ".partial.mp4";
    cv::VideoWriter writer(partial, cv::VideoWriter::fourcc('m', 'p', '4', 'v'), 100.0,
                           cv::Size(width, height));
    if (!writer.isOpened()) {
        return makeError("cannot open an MP4 writer (OpenCV videoio, mp4v)", path);
    }
    auto discard = [&](Error e) {
        writer.release();
        std::error_code ec;
        std::filesystem::remove(partial, ec);
        return e;
    };
    const auto t0 = std::chrono::steady_clock::now();
    cv::Mat bgr(height, width, CV_8UC3);
    for (size_t k = 0; k < t.mbFull.samples; ++k) {
        auto rgb = renderer.render(makeTrialScene(view, t.mbFull.timeAt(k), options), preset);
        if (!rgb) {
            return discard(rgb.error());
        }
        const cv::Mat frame(height, width, CV_8UC3, rgb->data());
        cv::cvtColor(frame, bgr, cv::COLOR_RGB2BGR);
        writer.write(bgr);
        if (progress && !progress(k + 1, t.mbFull.samples)) {
            return discard(makeError("cancelled", path));
        }
    }
    writer.release();
    std::error_code ec;
    std::filesystem::rename(partial, path, ec);
    if (ec) {
        return discard(
            makeError("cannot rename the finished video onto it: " + ec.message(), path));
    }
    if (framesPerSecond != nullptr) {
        const double s =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        *framesPerSecond = static_cast<double>(t.mbFull.samples) / s;
    }
    return Ok{};
}

} // namespace kinframe::scene
