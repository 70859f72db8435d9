// The synthetic session generator (SIMULATOR.md): trials, their files and the session manifest.
// The body and its movements are in body.h, the ground truth in truth.h.

#include "kinframe/sim/simulator.h"

#include "body.h"
#include "kinframe/io/skeleton.h"
#include "trackers.h"
#include "truth.h"

#include "kinframe/io/recording.h"
#include "kinframe/io/session.h"
#include "kinframe/model/body_model.h"
#include "kinframe/model/movements.h"
#include "kinframe/sim/rng.h"
#include "kinframe/util/files.h"

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <optional>

namespace kinframe::sim {

namespace {

namespace fs = std::filesystem;
constexpr double kMbRate = 100.0;
constexpr double kKinectRate = 30.0;

// --- writing ------------------------------------------------------------------------------------

struct TrialOutput {
    io::Recording mb;
    std::array<io::Recording, 2> kinect;
    std::array<double, 2> clockOffset{}; // each Kinect-side stream's clock minus the MB's
    std::string truthCsv;
};

// A markerless tracker's stream as the simulator writes it (README "Other trackers").
struct TrackerSpec {
    const char* id;
    bool depth;         // a depth tracker (joint centres, orientations) or video keypoints
    double rateHz;      // its frame rate
    double noiseM;      // white noise per coordinate (m), not in an ideal session
    bool hipCentred;    // MediaPipe's world landmarks: origin between the hips, every frame
    const char* format; // "azure-csv", "trc", "mediapipe-csv"
};

const TrackerSpec* findTrackerSpec(const std::string& id) {
    static const TrackerSpec specs[] = {
        {"azure_kinect", true, 30.0, 0.006, false, "azure-csv"},
        {"body25b", false, 60.0, 0.012, false, "trc"},
        {"halpe26", false, 60.0, 0.012, false, "trc"},
        {"coco17", false, 60.0, 0.014, false, "trc"},
        {"opencap", false, 60.0, 0.010, false, "trc"},
        {"blazepose33", false, 30.0, 0.020, true, "mediapipe-csv"},
    };
    for (const TrackerSpec& t : specs) {
        if (id == t.id) {
            return &t;
        }
    }
    return nullptr;
}

// The tracker's stream over the span of Kinect stream k (same body, same sensor, same clock).
io::Recording makeTrackerStream(const Subject& s, const TrialPlan& plan, const TrackerSpec& spec,
                                const std::vector<std::string>& names, const io::Recording& kr,
                                double clockOffset, size_t k, Rng rng, bool ideal) {
    io::Recording r;
    r.format = spec.format;
    r.rateHz = spec.rateHz;
    r.labels = names;
    r.sensor = kr.sensor;
    const SensorPose& sp = s.sensors[k];
    const double first = kr.times.front() - clockOffset;
    const double last = kr.times.back() - clockOffset;
    const size_t J = names.size();
    for (double tau = first; tau <= last + 1e-9; tau += 1.0 / spec.rateHz) {
        const Pose pose = makePose(s, plan, tau);
        const Segments g = placeSegments(s, pose);
        const std::array<Vec3, 25> kin = placeKinectJoints(s, g);
        const TrackerFrame f = placeTrackerJoints(names, spec.depth, s, g, kin);
        Vec3 centre = Vec3::Zero();
        if (spec.hipCentred) {
            centre = 0.5 * (g.hjc[0] + g.hjc[1]);
        }
        r.times.push_back(tau + clockOffset);
        for (size_t j = 0; j < J; ++j) {
            Vec3 p = f.points[j];
            if (!ideal && p.allFinite()) {
                p += Vec3(rng.normal(), rng.normal(), rng.normal()) * spec.noiseM;
            }
            Vec3 cam = Vec3::Constant(NAN);
            if (p.allFinite()) {
                cam = spec.hipCentred
                          ? Vec3(sp.R_lab_camera.transpose() * bodyToLab(p - centre))
                          : Vec3(sp.R_lab_camera.transpose() * (bodyToLab(p) - sp.positionLab));
            }
            r.samples.push_back(cam);
            r.missing.push_back(cam.allFinite() ? 0 : 1);
            r.states.push_back(cam.allFinite() ? 2 : 0);
            if (spec.depth) {
                Mat3 S;
                for (int c = 0; c < 3; ++c) {
                    S.col(c) = sp.R_lab_camera.transpose() * bodyToLab(Vec3(f.rotations[j].col(c)));
                }
                if (!ideal) {
                    const Vec3 axis = Vec3(rng.normal(), rng.normal(), rng.normal()).normalized();
                    S = Eigen::AngleAxisd(rng.normal() * 3.0 * kDeg, axis).toRotationMatrix() * S;
                }
                const Eigen::Quaterniond e(S);
                r.orientations.push_back(Eigen::Vector4d(e.w(), e.x(), e.y(), e.z()));
            }
        }
    }
    return r;
}

bool isLowerBody(size_t joint) {
    return (joint >= 12 && joint <= 19) || joint == 0;
}
bool isDistalArm(size_t j) {
    return j == 6 || j == 7 || j == 10 || j == 11 || (j >= 21 && j <= 24);
}
bool isDistalLeg(size_t j) {
    return j == 14 || j == 15 || j == 18 || j == 19;
}

TrialOutput simulateTrial(const Subject& s, const BodyModel& model,
                          const std::vector<MovementDef>& movements, const TrialPlan& plan, Rng rng,
                          bool ideal) {
    TrialOutput out;
    const auto lm = makeLandmarks(s.a);
    const double T = plan.total();
    const size_t nMb = static_cast<size_t>(std::llround(T * kMbRate)) + 1;
    io::Recording& mb = out.mb;
    mb.format = "qtm-tsv";
    mb.rateHz = kMbRate;
    mb.labels.assign(model.mbLabels.begin(), model.mbLabels.begin() + model.measuredCount);
    const size_t nm = mb.labels.size();
    std::vector<Pose> poses; // the applied pose of every MB sample: the truth's source
    poses.reserve(nMb);
    const auto movement = findMovement(movements, plan.movement);
    const int clusterIndex = movement ? model.findCluster(movement->mbCluster).value_or(-1) : -1;
    std::vector<Vec3> repMb;
    for (size_t k = 0; k < nMb; ++k) {
        const double t = static_cast<double>(k) / kMbRate;
        const Pose pose = makePose(s, plan, t);
        Positions pos = placeAll(s, model, pose, lm, primaryAngle(pose), ideal);
        mb.times.push_back(t);
        for (size_t j = 0; j < nm; ++j) {
            Vec3 p = pos.mb[j];
            if (!ideal) {
                p += Vec3(rng.normal(), rng.normal(), rng.normal()) * 0.0003;
            }
            mb.samples.push_back(bodyToLab(p));
            mb.missing.push_back(0);
        }
        if (clusterIndex >= 0) {
            // The representative point: the noise-free centroid of the movement's cluster.
            Vec3 c = Vec3::Zero();
            for (int m : model.clusters[static_cast<size_t>(clusterIndex)].markers) {
                c += bodyToLab(pos.mbTrue[static_cast<size_t>(m)]);
            }
            repMb.push_back(c / 4.0);
        }
        poses.push_back(pose);
    }
    // Dropouts: a few gaps of 5-50 samples, more on the small arm clusters.
    if (!ideal) {
        const int gaps = static_cast<int>(rng.uniform(0, 4));
        for (int gIdx = 0; gIdx < gaps; ++gIdx) {
            size_t label = 0;
            if (rng.uniform() < 0.6) {
                const char* arm[] = {"RUA", "RFA", "LUA", "LFA"};
                const auto c = model.findCluster(arm[static_cast<size_t>(rng.uniform(0, 4))]);
                label = static_cast<size_t>(model.clusters[static_cast<size_t>(*c)]
                                                .markers[static_cast<size_t>(rng.uniform(0, 4))]);
            } else {
                label = static_cast<size_t>(rng.uniform(0, static_cast<double>(nm)));
            }
            const size_t len = static_cast<size_t>(rng.uniform(5, 51));
            if (nMb < len + 60) {
                continue;
            }
            const size_t start =
                30 + static_cast<size_t>(rng.uniform(0, static_cast<double>(nMb - len - 60)));
            for (size_t k = start; k < start + len; ++k) {
                mb.missing[k * nm + label] = 1;
                mb.samples[k * nm + label] = Vec3::Constant(NAN);
            }
        }
    }

    // Kinect streams.
    std::array<double, 2> clockOffset{}, lead{}, trail{};
    std::array<double, 2> errSq{};
    std::array<size_t, 2> errN{};
    const int repJoint = movement ? model.findKinectIndex(movement->kinectJoint).value_or(-1) : -1;
    std::array<std::vector<Vec3>, 2> repKinect;
    std::array<std::vector<double>, 2> repKinectTimes;
    for (size_t k = 0; k < 2; ++k) {
        io::Recording& kr = out.kinect[k];
        kr.format = "kinframe-kinect";
        kr.rateHz = kKinectRate;
        kr.labels = io::getKinectJointNames();
        kr.sensor = k == 0 ? "kinect1" : "kinect2";
        const SensorPose& sp = s.sensors[k];
        clockOffset[k] = std::round(rng.uniform(50.0, 3000.0) * 1000.0) / 1000.0;
        lead[k] = rng.uniform(0.5, 3.0);
        trail[k] = rng.uniform(0.5, 3.0);
        std::array<int, 25> spikeLeft{};
        std::array<Vec3, 25> spike{};
        const double noiseUpper = 0.005 * sp.noiseScale;
        const double noiseLower = rng.uniform(0.010, 0.015) * sp.noiseScale;
        const double drift = rng.uniform(0.03, 0.10) * std::sqrt(sp.noiseScale);
        // Slow tracking wobble (0.3-1.2 Hz), larger on the off-axis sensor: an error that, unlike
        // white noise, survives the low-pass filter.
        struct Wobble {
            Vec3 amplitude, phase;
            double freqHz;
        };
        std::array<std::array<Wobble, 3>, 25> wobble{};
        for (auto& joint : wobble) {
            for (auto& w : joint) {
                w.freqHz = rng.uniform(0.3, 1.2);
                w.amplitude =
                    Vec3(rng.uniform(0.5, 1.0), rng.uniform(0.5, 1.0), rng.uniform(0.5, 1.0)) *
                    0.004 * sp.noiseScale;
                w.phase = Vec3(rng.uniform(0, 2 * M_PI), rng.uniform(0, 2 * M_PI),
                               rng.uniform(0, 2 * M_PI));
            }
        }
        // The orientations' tracking error draws from a stream of its own (forked from a copy),
        // so that the positions' noise is the same as without orientations.
        Rng copy = rng;
        Rng qrng = copy.fork(0x4B53 + k);
        for (double tm = -lead[k]; tm <= T + trail[k]; tm += 1.0 / kKinectRate) {
            double tau = tm; // body time (MB clock)
            if (!ideal) {
                tau += rng.uniform(-0.002, 0.002);
                if (rng.uniform() < 0.01) {
                    continue; // dropped frame
                }
            }
            const Pose pose = makePose(s, plan, tau);
            const Segments g = placeSegments(s, pose);
            const std::array<Vec3, 25> joints = placeKinectJoints(s, g);
            const auto orientations = placeKinectOrientations(g);
            const Vec3 bodyCentre = g.pelvisO + g.pelvis * Vec3(-0.05, 0.1, 0);
            kr.times.push_back(tau + clockOffset[k]);
            for (size_t j = 0; j < 25; ++j) {
                Vec3 p = joints[j];
                int state = 2;
                if (!ideal) {
                    p += s.kinectOffset[k][j];
                    const double sd = isLowerBody(j) ? noiseLower : noiseUpper;
                    p += Vec3(rng.normal(), rng.normal(), rng.normal()) * sd;
                    for (const Wobble& w : wobble[j]) {
                        for (int c = 0; c < 3; ++c) {
                            p[c] +=
                                w.amplitude[c] * std::sin(2 * M_PI * w.freqHz * tau + w.phase[c]);
                        }
                    }
                    if (spikeLeft[j] == 0 && rng.uniform() < 0.01 / 2.0) {
                        spikeLeft[j] = 1 + static_cast<int>(rng.uniform(0, 3));
                        Vec3 dir(rng.normal(), rng.normal(), rng.normal());
                        spike[j] = dir.normalized() * rng.uniform(0.03, 0.08);
                    }
                    if (spikeLeft[j] > 0) {
                        p += spike[j];
                        --spikeLeft[j];
                    }
                    // Self-occlusion: a distal joint behind the body's frontal plane is inferred
                    // and drifts toward the body.
                    if ((isDistalArm(j) || isDistalLeg(j))) {
                        const double behind =
                            -(g.pelvis.transpose() * (joints[j] - g.pelvisO)).x() - 0.10;
                        if (behind > 0) {
                            state = 1;
                            const double w = std::min(1.0, behind / 0.15);
                            p += (bodyCentre - joints[j]).normalized() * drift * w;
                        }
                    }
                }
                const Vec3 lab = bodyToLab(p);
                const Vec3 cam = sp.R_lab_camera.transpose() * (lab - sp.positionLab);
                kr.samples.push_back(cam);
                // The SDK orientation in camera axes, with a 2° (RMS) tracking error.
                Eigen::Vector4d q = Eigen::Vector4d::Constant(NAN);
                if (orientations[j].first) {
                    Mat3 S;
                    for (int c = 0; c < 3; ++c) {
                        S.col(c) = sp.R_lab_camera.transpose() *
                                   bodyToLab(Vec3(orientations[j].second.col(c)));
                    }
                    if (!ideal) {
                        const Vec3 axis =
                            Vec3(qrng.normal(), qrng.normal(), qrng.normal()).normalized();
                        S = Eigen::AngleAxisd(qrng.normal() * 2.0 * kDeg, axis).toRotationMatrix() *
                            S;
                    }
                    const Eigen::Quaterniond e(S);
                    q = Eigen::Vector4d(e.w(), e.x(), e.y(), e.z());
                }
                kr.orientations.push_back(q);
                kr.missing.push_back(0);
                kr.states.push_back(state);
                if (static_cast<int>(j) == repJoint && tau >= 0 && tau <= T) {
                    // The error a displacement-based choice can see: all but the constant offset.
                    errSq[k] += (p - joints[j] - (ideal ? Vec3::Zero() : s.kinectOffset[k][j]))
                                    .squaredNorm();
                    ++errN[k];
                }
                if (static_cast<int>(j) == repJoint) {
                    repKinect[k].push_back(bodyToLab(joints[j]));
                    repKinectTimes[k].push_back(tau + clockOffset[k]);
                }
            }
        }
    }
    out.clockOffset = clockOffset;

    // Ground truth: the rotations applied along the chain, and the simulator's own events.
    if (movement) {
        std::string csv = "# kinframe-truth 2\n";
        char buf[256];
        // True events (10 %-of-peak crossings of the noise-free representative point: what
        // auto events aim at), in each stream's clock (the body moves with the MB clock).
        const auto crossings = findTenPercentCrossings(mb.times, repMb);
        if (crossings) {
            std::snprintf(buf, sizeof buf, "# events mb %.6f %.6f\n", crossings->first,
                          crossings->second);
            csv += buf;
            for (size_t k = 0; k < 2; ++k) {
                if (!repKinect[k].empty()) {
                    std::snprintf(buf, sizeof buf, "# events kinect%zu %.6f %.6f\n", k + 1,
                                  crossings->first + clockOffset[k],
                                  crossings->second + clockOffset[k]);
                    csv += buf;
                }
            }
        }
        // The profile's own onset and end.
        std::snprintf(buf, sizeof buf, "# repetition mb %.6f %.6f\n", plan.quiet1,
                      plan.quiet1 + plan.duration);
        csv += buf;
        std::snprintf(buf, sizeof buf, "# kinect_error_m kinect1 %.6f kinect2 %.6f\n",
                      errN[0] ? std::sqrt(errSq[0] / errN[0]) : 0.0,
                      errN[1] ? std::sqrt(errSq[1] / errN[1]) : 0.0);
        csv += buf;
        csv += "time_s";
        std::vector<const JointDef*> joints;
        for (const JointDef& j : model.joints) {
            if (getJointRotation(Pose{}, j.name)) {
                joints.push_back(&j);
                csv += "," + j.name + ".xi," + j.name + ".zeta," + j.name + ".eta";
            }
        }
        csv += "\n";
        for (size_t k = 0; k < poses.size(); ++k) {
            std::snprintf(buf, sizeof buf, "%.5f", mb.times[k]);
            csv += buf;
            for (const JointDef* j : joints) {
                const auto ang = getAnglesZYX(*getJointRotation(poses[k], j->name));
                std::snprintf(buf, sizeof buf, ",%.4f,%.4f,%.4f", ang[0] / kDeg, ang[1] / kDeg,
                              ang[2] / kDeg);
                csv += buf;
            }
            csv += "\n";
        }
        out.truthCsv = csv;
    }
    return out;
}

nlohmann::json describeSubject(const Subject& s) {
    nlohmann::json j;
    j["id"] = s.id;
    j["height_m"] = s.a.height;
    j["segment_lengths_m"] = {{"thigh", s.a.thigh}, {"leg", s.a.leg},
                              {"arm", s.a.arm},     {"forearm", s.a.forearm},
                              {"hand", s.a.hand},   {"pelvis_width", s.a.pelvisWidth}};
    j["rest_pose_deg"] = {{"knee_flexion", s.kneeRestDeg}, {"elbow_flexion", s.elbowRestDeg}};
    nlohmann::json mis = nlohmann::json::object();
    for (const auto& [k, v] : s.misplacement) {
        mis[k] = {v.x() * 1e3, v.y() * 1e3, v.z() * 1e3};
    }
    j["marker_misplacement_mm"] = mis;
    j["sensors"] = nlohmann::json::array();
    for (size_t k = 0; k < 2; ++k) {
        const auto& sp = s.sensors[k];
        j["sensors"].push_back(
            {{"name", k == 0 ? "kinect1" : "kinect2"},
             {"position_lab_m", {sp.positionLab.x(), sp.positionLab.y(), sp.positionLab.z()}},
             {"yaw_deg", sp.yawDeg},
             {"noise_scale", sp.noiseScale}});
    }
    return j;
}

} // namespace

Result<SimulationOptions> makePreset(const std::string& preset) {
    SimulationOptions o;
    if (preset == "demo") {
        o.subjects = 2;
        o.seed = 20260119;
        o.repetitions = 5;
        o.name = "demo";
        return o;
    }
    if (preset == "mini") {
        o.subjects = 1;
        o.seed = 7;
        o.repetitions = 2;
        o.movements = {"shoulder_flexion", "elbow_flexion", "knee_flexion"};
        o.name = "mini";
        return o;
    }
    Error e;
    e.expected = "a preset \"demo\" or \"mini\"";
    e.found = "\"" + preset + "\"";
    return e;
}

Status simulateSession(const SimulationOptions& o) {
    if (o.outDir.empty()) {
        return makeError("simulate: no output folder");
    }
    if (o.subjects < 1 || o.subjects > 200 || o.repetitions < 1 || o.repetitions > 20) {
        return makeError("simulate: subjects must be 1-200 and repetitions 1-20");
    }
    auto model = loadBodyModel(getDefaultModelsDir(), o.model);
    if (!model) {
        return model.error();
    }
    auto movements = loadMovements(getDefaultMovementsPath());
    if (!movements) {
        return movements.error();
    }
    std::vector<std::string> ids = o.movements;
    if (ids.empty()) {
        for (const auto& m : *movements) {
            ids.push_back(m.id);
        }
    }
    for (const auto& id : ids) {
        if (!findMovement(*movements, id)) {
            Error e;
            e.expected = "a movement of resources/movements.json";
            e.found = "\"" + id + "\"";
            return e;
        }
    }
    std::error_code ec;
    fs::create_directories(o.outDir, ec);
    if (ec) {
        return makeError("cannot create the folder: " + ec.message(), o.outDir);
    }
    io::Session session;
    session.folder = fs::absolute(o.outDir).lexically_normal().string();
    if (session.folder.size() > 1 && session.folder.back() == '/') {
        session.folder.pop_back();
    }
    session.name = o.name;
    session.model = o.model;
    const TrackerSpec* tracker = nullptr;
    std::vector<std::string> trackerJoints;
    if (o.tracker != "kinect_v2") {
        tracker = findTrackerSpec(o.tracker);
        auto sk = io::findSkeleton(o.tracker);
        if (tracker == nullptr || !sk) {
            Error e;
            e.expected = "a tracker the simulator writes (kinect_v2, azure_kinect, body25b, "
                         "halpe26, coco17, opencap, blazepose33)";
            e.found = "\"" + o.tracker + "\"";
            return e;
        }
        trackerJoints = (*sk)->joints;
        session.tracker = o.tracker;
    }
    // The Kinect-side file of stream k in a trial's folder.
    auto kinectFile = [&](size_t k) {
        const std::string base = "kinect" + std::to_string(k + 1);
        if (tracker == nullptr) {
            return base + ".csv";
        }
        const std::string f = tracker->format;
        return f == "trc"         ? base + ".trc"
               : f == "azure-csv" ? base + "_positions.csv"
                                  : base + ".csv";
    };
    Rng root(o.seed);
    for (int si = 0; si < o.subjects; ++si) {
        Rng srng = root.fork(static_cast<uint64_t>(1000 + si));
        const Subject subject = makeSubject(si, srng, o.ideal, *model);
        io::SubjectRef ref;
        ref.id = subject.id;
        const fs::path sdir = fs::path(session.folder) / subject.id;
        fs::create_directories(sdir / "static");
        if (auto st = util::writeFileAtomically((sdir / "subject.json").string(),
                                                describeSubject(subject).dump(2) + "\n");
            !st) {
            return st;
        }
        auto writeTrial = [&](const TrialPlan& plan, const fs::path& dir,
                              Rng trng) -> Result<TrialOutput> {
            fs::create_directories(dir);
            TrialOutput t = simulateTrial(subject, *model, *movements, plan, trng, o.ideal);
            if (auto st = io::writeQtmTsv(t.mb, (dir / "mb.tsv").string()); !st) {
                return st.error();
            }
            for (size_t k = 0; k < 2; ++k) {
                const std::string path = (dir / kinectFile(k)).string();
                Status st = Ok{};
                if (tracker == nullptr) {
                    st = io::writeKinectCsv(t.kinect[k], path);
                } else {
                    // The tracker's noise draws from a stream of its own: the MB side and the
                    // truth are those of the Kinect v2 session of the same seed.
                    Rng copy = trng;
                    const io::Recording r =
                        makeTrackerStream(subject, plan, *tracker, trackerJoints, t.kinect[k],
                                          t.clockOffset[k], k, copy.fork(0x7EA + k), o.ideal);
                    const std::string f = tracker->format;
                    if (f == "trc") {
                        st = io::writeTrc(r, path);
                    } else if (f == "azure-csv") {
                        std::string orient = path;
                        orient.replace(orient.find("_positions"), 10, "_orientations");
                        st = io::writeAzureKinectCsv(r, path, orient);
                    } else {
                        st = io::writeMediaPipeCsv(r, path);
                    }
                }
                if (!st) {
                    return st.error();
                }
            }
            if (!t.truthCsv.empty()) {
                if (auto st = util::writeFileAtomically((dir / "truth.csv").string(), t.truthCsv);
                    !st) {
                    return st.error();
                }
            }
            if (o.progress) {
                o.progress(dir.string());
            }
            return t;
        };
        TrialPlan st;
        st.quiet1 = 0.0;
        st.duration = 3.0;
        st.quiet2 = 0.0;
        st.swayPhase1 = srng.uniform(0, 2 * M_PI);
        st.swayPhase2 = srng.uniform(0, 2 * M_PI);
        if (auto r = writeTrial(st, sdir / "static", srng.fork(1)); !r) {
            return r.error();
        }
        ref.staticMb = (sdir / "static" / "mb.tsv").string();
        ref.staticKinect = {(sdir / "static" / kinectFile(0)).string(),
                            (sdir / "static" / kinectFile(1)).string()};
        for (const auto& id : ids) {
            for (int rep = 1; rep <= o.repetitions; ++rep) {
                TrialPlan plan;
                plan.movement = id;
                plan.quiet1 = srng.uniform(1.0, 2.0);
                plan.duration = srng.uniform(3.0, 5.0);
                plan.quiet2 = srng.uniform(1.0, 2.0);
                plan.amplitude = o.ideal ? 1.0 : srng.uniform(0.85, 1.15);
                for (double& c : plan.crossTalk) {
                    c = o.ideal ? 0.03 : srng.uniform(0.01, 0.06);
                }
                plan.swayPhase1 = srng.uniform(0, 2 * M_PI);
                plan.swayPhase2 = srng.uniform(0, 2 * M_PI);
                const fs::path dir = sdir / id / std::to_string(rep);
                if (auto r = writeTrial(plan, dir, srng.fork(static_cast<uint64_t>(rep * 7919)));
                    !r) {
                    return r.error();
                }
                io::TrialRef t;
                t.movement = id;
                t.repetition = rep;
                t.mb = (dir / "mb.tsv").string();
                t.kinect = {(dir / kinectFile(0)).string(), (dir / kinectFile(1)).string()};
                t.truth = (dir / "truth.csv").string();
                ref.trials.push_back(t);
            }
        }
        session.subjects.push_back(ref);
    }
    return io::saveSession(session);
}

} // namespace kinframe::sim
