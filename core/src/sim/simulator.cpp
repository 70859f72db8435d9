// The synthetic session generator (SIMULATOR.md).
//
// Body coordinates: x anterior, y up, z right (metres), floor at y = 0; the lab frame is Z up
// with the subject facing +X (lab = (x, −z, y)). Joint rotations are R_z(flexion) R_y(rotation)
// R_x(abduction) of the child relative to the parent; the left side is the mirror image
// (M R M with M = diag(1, 1, −1)).

#include "kinframe/sim/simulator.h"

#include "kinframe/geometry/euler.h"
#include "kinframe/io/atomic_file.h"
#include "kinframe/io/recording.h"
#include "kinframe/io/session.h"
#include "kinframe/model/body_model.h"
#include "kinframe/model/movements.h"
#include "kinframe/signal/sync.h"
#include "kinframe/sim/rng.h"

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
constexpr double kDeg = M_PI / 180.0;
constexpr double kMbRate = 100.0;
constexpr double kKinectRate = 30.0;

Vec3 bodyToLab(const Vec3& b) {
    return Vec3(b.x(), -b.z(), b.y());
}
Mat3 rotZYX(double f, double r, double a) {
    return makeAxisRotation(2, f) * makeAxisRotation(1, r) * makeAxisRotation(0, a);
}
const Mat3 kMirror = Vec3(1, 1, -1).asDiagonal();
Vec3 mirror(const Vec3& v) {
    return Vec3(v.x(), v.y(), -v.z());
}

// Raised-cosine lobe on [0, 1]: 0 → 1 → 0 with zero velocity at both ends.
double lobe(double u) {
    return (u <= 0.0 || u >= 1.0) ? 0.0 : 0.5 * (1.0 - std::cos(2.0 * M_PI * u));
}
// A lobe on [a, b] of u.
double lobeIn(double u, double a, double b) {
    return lobe((u - a) / (b - a));
}
// Ramp 0 → 1 on [a, b] (half raised cosine), held at 1 after b.
double rampIn(double u, double a, double b) {
    if (u <= a) {
        return 0.0;
    }
    if (u >= b) {
        return 1.0;
    }
    return 0.5 * (1.0 - std::cos(M_PI * (u - a) / (b - a)));
}

struct Anthropometry {
    double height = 1.75;
    double thigh = 0, leg = 0, arm = 0, forearm = 0, hand = 0, pelvisWidth = 0;
};

// Joint rotations of one instant (radians), right and left.
struct Pose {
    Vec3 pelvisPos = Vec3::Zero(); // body coordinates of the pelvis origin (mid-ASIS)
    Mat3 pelvis = Mat3::Identity();
    Mat3 trunk = Mat3::Identity();
    Mat3 head = Mat3::Identity();
    std::array<Mat3, 2> shoulder{Mat3::Identity(), Mat3::Identity()}; // 0 right, 1 left
    std::array<Mat3, 2> elbow{Mat3::Identity(), Mat3::Identity()};
    std::array<Mat3, 2> hip{Mat3::Identity(), Mat3::Identity()};
    std::array<Mat3, 2> knee{Mat3::Identity(), Mat3::Identity()};
};

struct SensorPose {
    Vec3 positionLab;
    Mat3 R_lab_camera; // columns: camera X, Y, Z in lab coordinates
    double yawDeg = 0;
    double noiseScale = 1.0;
};

struct Subject {
    std::string id;
    Anthropometry a;
    double kneeRestDeg = 6, elbowRestDeg = 15;
    std::map<std::string, Vec3> misplacement; // anatomical marker → offset (segment frame)
    std::map<std::string, std::array<Vec3, 4>> clusters; // cluster → markers in the segment frame
    std::map<std::string, Vec3> clusterArtefactDir;      // unit direction of soft-tissue motion
    std::array<SensorPose, 2> sensors;
    std::array<std::array<Vec3, 25>, 2> kinectOffset{}; // per sensor, per joint (body frame)
};

// Positions of one instant: measured MB labels (body.json order) and the 25 Kinect joint centres.
struct Positions {
    std::vector<Vec3> mb;     // noisy-geometry landmarks (misplaced), clusters with artefact
    std::vector<Vec3> mbTrue; // noise-free landmarks, rigid clusters
    std::array<Vec3, 25> kinect{};
};

// Segment frames of the body (rotation and origin in body coordinates).
struct Segments {
    Mat3 pelvis, trunk, head;
    std::array<Mat3, 2> arm, forearm, thigh, leg;
    Vec3 pelvisO, trunkO, headO;
    std::array<Vec3, 2> gh, elbowC, wristC, hjc, kneeC, ankleC;
};

Segments placeSegments(const Subject& s, const Pose& p) {
    const Anthropometry& a = s.a;
    const double H = a.height;
    const double pw = a.pelvisWidth;
    Segments g;
    g.pelvis = p.pelvis;
    g.pelvisO = p.pelvisPos;
    g.trunk = g.pelvis * p.trunk;
    g.trunkO = g.pelvisO + g.pelvis * Vec3(-0.05, 0.02 * H, 0.0);
    g.head = g.trunk * p.head;
    g.headO = g.trunkO + g.trunk * Vec3(-0.02, 0.29 * H, 0.0);
    for (int side = 0; side < 2; ++side) {
        const auto M = [side](const Vec3& v) { return side == 0 ? v : mirror(v); };
        const auto MR = [side](const Mat3& R) {
            return side == 0 ? R : Mat3(kMirror * R * kMirror);
        };
        g.hjc[side] = g.pelvisO + g.pelvis * M(Vec3(-0.19 * pw, -0.30 * pw, 0.36 * pw));
        g.thigh[side] = g.pelvis * MR(p.hip[side]);
        g.kneeC[side] = g.hjc[side] + g.thigh[side] * Vec3(0, -a.thigh, 0);
        g.leg[side] = g.thigh[side] * MR(p.knee[side]);
        g.ankleC[side] = g.kneeC[side] + g.leg[side] * Vec3(0, -a.leg, 0);
        g.gh[side] = g.trunkO + g.trunk * M(Vec3(-0.005, 0.24 * H, 0.105 * H));
        g.arm[side] = g.trunk * MR(p.shoulder[side]);
        g.elbowC[side] = g.gh[side] + g.arm[side] * Vec3(0, -a.arm, 0);
        g.forearm[side] = g.arm[side] * MR(p.elbow[side]);
        g.wristC[side] = g.elbowC[side] + g.forearm[side] * Vec3(0, -a.forearm, 0);
    }
    return g;
}

// Anatomical landmarks: (segment, local position) of each label, right side; "L…" mirrors "R…".
struct Landmark {
    enum Seg { Pelvis, Trunk, Head, Thigh, Leg, Arm, Forearm } seg;
    Vec3 local; // relative to the segment origin (joint centre), right side
};

std::map<std::string, Landmark> makeLandmarks(const Anthropometry& a) {
    const double H = a.height;
    const double pw = a.pelvisWidth;
    const double depth = 0.09 * H;
    std::map<std::string, Landmark> m;
    m["RASI"] = {Landmark::Pelvis, {0, 0, pw / 2}};
    m["RPSI"] = {Landmark::Pelvis,
                 {-depth, 0, 0.045}}; // level with the ASIS: Bell's frame is the pelvis frame
    m["CLAV"] = {Landmark::Trunk, {0.07, 0.26 * H, 0}};
    m["C7"] = {Landmark::Trunk, {-0.07, 0.285 * H, 0}};
    m["STRN"] = {Landmark::Trunk, {0.095, 0.16 * H, 0}};
    m["T8"] = {Landmark::Trunk, {-0.105, 0.16 * H, 0}};
    m["RSHO"] = {Landmark::Trunk, {-0.005, 0.265 * H, 0.12 * H}};
    m["RFHD"] = {Landmark::Head, {0.095, 0.075 * H, 0.055}};
    m["RBHD"] = {Landmark::Head, {-0.075, 0.085 * H, 0.055}};
    m["RKNEL"] = {Landmark::Thigh, {0, -a.thigh, 0.05}}; // femoral epicondyles, on the flexion axis
    m["RKNEM"] = {Landmark::Thigh, {0, -a.thigh, -0.05}};
    m["RANKL"] = {Landmark::Leg, {0, -a.leg, 0.036}};
    m["RANKM"] = {Landmark::Leg, {0, -a.leg, -0.036}};
    m["RELBL"] = {Landmark::Arm, {0, -a.arm, 0.035}}; // humeral epicondyles
    m["RELBM"] = {Landmark::Arm, {0, -a.arm, -0.035}};
    m["RWRR"] = {Landmark::Forearm, {0.025, -a.forearm, 0.0}};
    m["RWRU"] = {Landmark::Forearm, {-0.025, -a.forearm, 0.0}};
    return m;
}

Vec3 placeLandmark(const Segments& g, const Landmark& l, int side) {
    const Vec3 v = side == 0 ? l.local : mirror(l.local);
    switch (l.seg) {
    case Landmark::Pelvis:
        return g.pelvisO + g.pelvis * v;
    case Landmark::Trunk:
        return g.trunkO + g.trunk * v;
    case Landmark::Head:
        return g.headO + g.head * v;
    case Landmark::Thigh:
        return g.hjc[side] + g.thigh[side] * v;
    case Landmark::Leg:
        return g.kneeC[side] + g.leg[side] * v;
    case Landmark::Arm:
        return g.gh[side] + g.arm[side] * v;
    case Landmark::Forearm:
        return g.elbowC[side] + g.forearm[side] * v;
    }
    return Vec3::Zero();
}

// Segment frame and origin carrying a cluster.
std::pair<Mat3, Vec3> clusterSegment(const Segments& g, const std::string& cluster) {
    const int side = cluster[0] == 'R' ? 0 : 1;
    const std::string seg = cluster.substr(1);
    if (seg == "TH") {
        return {g.thigh[side], g.hjc[side]};
    }
    if (seg == "SK") {
        return {g.leg[side], g.kneeC[side]};
    }
    if (seg == "UA") {
        return {g.arm[side], g.gh[side]};
    }
    return {g.forearm[side], g.elbowC[side]};
}

std::array<Vec3, 25> placeKinectJoints(const Subject& s, const Segments& g) {
    const double H = s.a.height;
    const double pw = s.a.pelvisWidth;
    std::array<Vec3, 25> k{};
    k[0] = g.pelvisO + g.pelvis * Vec3(-0.19 * pw, -0.30 * pw + 0.04, 0); // SpineBase
    k[1] = g.trunkO + g.trunk * Vec3(-0.06, 0.12 * H, 0);                 // SpineMid
    k[2] = g.headO + g.head * Vec3(0.025, 0.012 * H, 0);                  // Neck
    k[3] = g.headO + g.head * Vec3(0.02, 0.07 * H, 0);                    // Head
    k[20] = g.trunkO + g.trunk * Vec3(-0.03, 0.255 * H, 0);               // SpineShoulder
    // Left arm 4..7, right arm 8..11, left leg 12..15, right leg 16..19, tips 21..24.
    for (int side = 0; side < 2; ++side) {
        const int arm = side == 0 ? 8 : 4;
        const int leg = side == 0 ? 16 : 12;
        const int tip = side == 0 ? 23 : 21;
        const auto M = [side](const Vec3& v) { return side == 0 ? v : mirror(v); };
        k[static_cast<size_t>(arm)] = g.gh[side];
        k[static_cast<size_t>(arm + 1)] = g.elbowC[side];
        k[static_cast<size_t>(arm + 2)] = g.wristC[side];
        k[static_cast<size_t>(arm + 3)] =
            g.wristC[side] + g.forearm[side] * Vec3(0, -0.35 * s.a.hand, 0);
        k[static_cast<size_t>(tip)] =
            g.wristC[side] + g.forearm[side] * Vec3(0, -0.9 * s.a.hand, 0);
        k[static_cast<size_t>(tip + 1)] =
            g.wristC[side] + g.forearm[side] * M(Vec3(0.035, -0.35 * s.a.hand, 0.005));
        k[static_cast<size_t>(leg)] = g.hjc[side];
        k[static_cast<size_t>(leg + 1)] = g.kneeC[side];
        k[static_cast<size_t>(leg + 2)] = g.ankleC[side];
        k[static_cast<size_t>(leg + 3)] = g.ankleC[side] + g.leg[side] * Vec3(0.10, -0.035, 0);
    }
    return k;
}

// --- movements ----------------------------------------------------------------------------------

struct TrialPlan {
    std::string movement; // "" for the static trial
    double quiet1 = 1.5, duration = 4.0, quiet2 = 1.5;
    double amplitude = 1.0;            // the ±15 % factor
    std::array<double, 3> crossTalk{}; // secondary-axis factors
    double swayPhase1 = 0, swayPhase2 = 0;
    [[nodiscard]] double total() const { return quiet1 + duration + quiet2; }
};

// The pose at MB-clock time t.
Pose makePose(const Subject& s, const TrialPlan& plan, double t) {
    Pose p;
    const double H = s.a.height;
    p.pelvisPos = Vec3(0, 0.039 * H + s.a.thigh + s.a.leg + 0.30 * s.a.pelvisWidth, 0);
    const double sway1 = 1.0 * kDeg * std::sin(2 * M_PI * 0.23 * t + plan.swayPhase1);
    const double sway2 = 0.8 * kDeg * std::sin(2 * M_PI * 0.31 * t + plan.swayPhase2);
    double trunkLean = sway2;
    const double kneeRest = -s.kneeRestDeg * kDeg;
    const double elbowRest = s.elbowRestDeg * kDeg;
    for (int side = 0; side < 2; ++side) {
        p.knee[side] = rotZYX(kneeRest, 0, 0);
        p.elbow[side] = rotZYX(elbowRest, 0, 0);
    }
    const double u = (t - plan.quiet1) / plan.duration;
    const double A = plan.amplitude;
    const auto& ct = plan.crossTalk;
    const std::string& m = plan.movement;
    // Primary angle (radians) and where it goes.
    if (m == "shoulder_flexion") {
        const double f = A * (150 * lobeIn(u, 0, 0.65) - 40 * lobeIn(u, 0.65, 1.0)) * kDeg;
        p.shoulder[0] = rotZYX(f, ct[0] * f, ct[1] * std::abs(f));
    } else if (m == "shoulder_abduction") {
        const double a = -A * 150 * lobeIn(u, 0, 1) * kDeg;
        p.shoulder[0] = rotZYX(ct[0] * std::abs(a), ct[1] * a, a);
    } else if (m == "shoulder_transverse") {
        const double raise = 90 * kDeg * (rampIn(u, 0, 0.2) - rampIn(u, 0.8, 1.0));
        const double tr = A * (-40 * lobeIn(u, 0.2, 0.5) + 40 * lobeIn(u, 0.5, 0.8)) * kDeg;
        p.shoulder[0] = rotZYX(raise, ct[0] * tr, tr);
    } else if (m == "shoulder_rotation") {
        const double r = A * (60 * lobeIn(u, 0, 0.5) - 60 * lobeIn(u, 0.5, 1.0)) * kDeg;
        p.shoulder[0] = rotZYX(ct[0] * std::abs(r), r, ct[1] * r);
        p.elbow[0] = rotZYX(90 * kDeg, 0, 0);
    } else if (m == "elbow_flexion") {
        const double f = A * 130 * lobeIn(u, 0, 1) * kDeg;
        p.elbow[0] = rotZYX(elbowRest + f, ct[0] * f, 0);
        p.shoulder[0] = rotZYX(ct[1] * f, 0, 0);
    } else if (m == "forearm_pronation") {
        const double r = A * (70 * lobeIn(u, 0, 0.5) - 70 * lobeIn(u, 0.5, 1.0)) * kDeg;
        p.elbow[0] = rotZYX(elbowRest + ct[0] * std::abs(r), r, 0);
    } else if (m == "hip_flexion") {
        const double f = A * (70 * lobeIn(u, 0, 0.65) - 20 * lobeIn(u, 0.65, 1.0)) * kDeg;
        p.hip[0] = rotZYX(f, ct[0] * f, ct[1] * std::abs(f));
        p.knee[0] = rotZYX(kneeRest - 0.3 * std::max(0.0, f), 0, 0);
    } else if (m == "hip_abduction") {
        const double a = -A * 35 * lobeIn(u, 0, 1) * kDeg;
        p.hip[0] = rotZYX(ct[0] * std::abs(a), ct[1] * a, a);
        trunkLean += 0.15 * a; // the trunk leans to the other side
    } else if (m == "knee_flexion") {
        const double f = -A * 90 * lobeIn(u, 0, 1) * kDeg;
        p.knee[0] = rotZYX(kneeRest + f, ct[0] * f, ct[1] * f);
        p.hip[0] = rotZYX(-0.05 * f, 0, 0);
    } else if (m == "hip_rotation") {
        // With the knee at 90°, as the shoulder rotation is done with the elbow at 90°.
        const double r = A * (30 * lobeIn(u, 0, 0.5) - 30 * lobeIn(u, 0.5, 1.0)) * kDeg;
        p.hip[0] = rotZYX(ct[0] * std::abs(r), r, ct[1] * r);
        p.knee[0] = rotZYX(-90 * kDeg * (rampIn(u, -0.25, 0.0) - rampIn(u, 1.0, 1.25)), 0, 0);
    }
    p.trunk = rotZYX(sway1, 0, trunkLean);
    p.head = rotZYX(-0.5 * sway1, 0, -0.5 * trunkLean);
    return p;
}

// --- subjects -----------------------------------------------------------------------------------

Subject makeSubject(int index, Rng& rng, bool ideal, const BodyModel& model) {
    Subject s;
    char id[16];
    std::snprintf(id, sizeof id, "S%02d", index + 1);
    s.id = id;
    auto& a = s.a;
    a.height = rng.uniform(1.55, 1.85);
    a.thigh = 0.245 * a.height;
    a.leg = 0.246 * a.height;
    a.arm = 0.186 * a.height;
    a.forearm = 0.146 * a.height;
    a.hand = 0.108 * a.height;
    a.pelvisWidth = 0.16 * a.height * rng.uniform(0.95, 1.05);
    s.kneeRestDeg = rng.uniform(4, 8);
    s.elbowRestDeg = rng.uniform(10, 20);
    for (int i = 0; i < model.anatomicalCount; ++i) {
        const std::string& label = model.mbLabels[static_cast<size_t>(i)];
        Vec3 dir(rng.normal(), rng.normal(), rng.normal());
        dir.normalize();
        s.misplacement[label] = ideal ? Vec3::Zero() : Vec3(dir * rng.uniform(0.005, 0.010));
    }
    for (const ClusterDef& c : model.clusters) {
        // Four markers 6-9 cm apart on the lateral side of the segment, not coplanar.
        const std::string seg = c.name.substr(1);
        const double len = seg == "TH"   ? a.thigh
                           : seg == "SK" ? a.leg
                           : seg == "UA" ? a.arm
                                         : a.forearm;
        const double radius = seg == "TH"   ? 0.085
                              : seg == "SK" ? 0.06
                              : seg == "UA" ? 0.055
                                            : 0.045;
        const Vec3 base(0.01, -0.45 * len, radius);
        std::array<Vec3, 4> m{};
        const double d = rng.uniform(0.06, 0.09);
        m[0] = base;
        m[1] = base + Vec3(0, -d, 0);
        m[2] = base + Vec3(d * 0.8, -0.5 * d, 0.01);
        m[3] = base + Vec3(0.3 * d, -0.4 * d, 0.05);
        for (auto& v : m) {
            v += Vec3(rng.normal(), rng.normal(), rng.normal()) * 0.003;
        }
        s.clusters[c.name] = m;
        Vec3 dir(rng.normal(), rng.normal(), rng.normal());
        s.clusterArtefactDir[c.name] = dir.normalized();
    }
    // Two sensors 2.5 m in front, 0.7 m high, one to each side, facing the subject.
    // One sensor nearly in front (10-20° of yaw), the other well off-axis (30-40°), on either
    // side at random: the farther off-axis one is the noisier, so the choice of Kinect matters.
    const double nearYaw = rng.uniform(10, 20);
    const double farYaw = rng.uniform(30, 40);
    const bool firstNear = rng.uniform() < 0.5;
    const double yaws[2] = {firstNear ? nearYaw : farYaw, -(firstNear ? farYaw : nearYaw)};
    for (int k = 0; k < 2; ++k) {
        SensorPose& sp = s.sensors[static_cast<size_t>(k)];
        sp.yawDeg = yaws[k];
        const double y = yaws[k] * kDeg;
        const Vec3 toSensor(std::cos(y), std::sin(y), 0.0); // lab, from the subject
        sp.positionLab = 2.5 * toSensor + Vec3(0, 0, 0.7);
        const Vec3 zc = -toSensor;    // camera Z: away from the sensor, toward the subject
        const Vec3 yc(0, 0, 1);       // camera Y: up
        const Vec3 xc = yc.cross(zc); // camera X: the sensor's left
        sp.R_lab_camera.col(0) = xc;
        sp.R_lab_camera.col(1) = yc;
        sp.R_lab_camera.col(2) = zc;
        sp.noiseScale = 0.5 + 3.0 * std::pow((std::abs(yaws[k]) - 10.0) / 30.0, 2);
        for (size_t j = 0; j < 25; ++j) {
            Vec3 dir(rng.normal(), rng.normal(), rng.normal());
            Vec3 off = dir.normalized() * rng.uniform(0.01, 0.04);
            if (j == 12 || j == 16) { // hips: wider and higher
                off = Vec3(0.0, rng.uniform(0.02, 0.04),
                           (j == 16 ? 1.0 : -1.0) * rng.uniform(0.02, 0.04));
            }
            s.kinectOffset[static_cast<size_t>(k)][j] = ideal ? Vec3::Zero() : off;
        }
    }
    return s;
}

Positions placeAll(const Subject& s, const BodyModel& model, const Pose& pose,
                   const std::map<std::string, Landmark>& lm, double artefactAngle, bool ideal) {
    const Segments g = placeSegments(s, pose);
    Positions out;
    out.mb.assign(static_cast<size_t>(model.measuredCount), Vec3::Zero());
    out.mbTrue = out.mb;
    for (int i = 0; i < model.anatomicalCount; ++i) {
        const std::string& label = model.mbLabels[static_cast<size_t>(i)];
        const bool left = label[0] == 'L' && lm.count("R" + label.substr(1)) == 1;
        const std::string key = left ? "R" + label.substr(1) : label;
        const auto it = lm.find(key);
        if (it == lm.end()) {
            continue;
        }
        const int side = left ? 1 : 0;
        const Vec3 p = placeLandmark(g, it->second, side);
        out.mbTrue[static_cast<size_t>(i)] = p;
        // Misplacement is fixed on the segment: rotate it with the segment.
        Landmark moved = it->second;
        const Vec3 mis = s.misplacement.at(label);
        moved.local += side == 0 ? mis : mirror(mis);
        out.mb[static_cast<size_t>(i)] = placeLandmark(g, moved, side);
    }
    for (const ClusterDef& c : model.clusters) {
        const auto [R, o] = clusterSegment(g, c.name);
        const int side = c.name[0] == 'R' ? 0 : 1;
        const Vec3 artefact =
            ideal ? Vec3::Zero() : Vec3(s.clusterArtefactDir.at(c.name) * 0.004 * artefactAngle);
        for (size_t j = 0; j < 4; ++j) {
            const Vec3 local =
                side == 0 ? s.clusters.at(c.name)[j] : mirror(s.clusters.at(c.name)[j]);
            out.mbTrue[static_cast<size_t>(c.markers[j])] = o + R * local;
            out.mb[static_cast<size_t>(c.markers[j])] = o + R * (local + artefact);
        }
    }
    out.kinect = placeKinectJoints(s, g);
    return out;
}

// The angle driving soft-tissue artefact: the largest joint rotation of the primary side.
double primaryAngle(const Pose& p) {
    double m = 0;
    for (const Mat3* R : {&p.shoulder[0], &p.elbow[0], &p.hip[0], &p.knee[0]}) {
        m = std::max(m, calcRotationAngle(Mat3::Identity(), *R));
    }
    return m;
}

// --- writing ------------------------------------------------------------------------------------

struct TrialOutput {
    io::Recording mb;
    std::array<io::Recording, 2> kinect;
    std::string truthCsv;
};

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
    std::vector<std::vector<Vec3>> truePoints; // noise-free landmarks (+ derived) per MB sample
    truePoints.reserve(nMb);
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
        std::vector<Vec3> tp(model.mbLabels.size(), Vec3::Zero());
        for (size_t j = 0; j < nm; ++j) {
            tp[j] = bodyToLab(pos.mbTrue[j]);
        }
        calcDerivedPoints(model, tp);
        if (clusterIndex >= 0) {
            Vec3 c = Vec3::Zero();
            for (int m : model.clusters[static_cast<size_t>(clusterIndex)].markers) {
                c += tp[static_cast<size_t>(m)];
            }
            repMb.push_back(c / 4.0);
        }
        truePoints.push_back(std::move(tp));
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

    // Ground truth: joint angles on the preset's frames from the noise-free landmarks.
    if (movement) {
        std::string csv = "# kinframe-truth 1\n";
        char buf[256];
        // True events: where the noise-free representative point's displacement first and
        // last exceeds 10 % of its peak (the movement's start and end as the seed marks them).
        const auto mbEv = proposeEvents(mb.times, repMb);
        if (mbEv) {
            std::snprintf(buf, sizeof buf, "# events mb %.6f %.6f\n", mbEv->startS, mbEv->endS);
            csv += buf;
        }
        for (size_t k = 0; k < 2; ++k) {
            if (repKinect[k].empty()) {
                continue;
            }
            // The same instants in the sensor's clock (the body moves with the MB clock).
            if (mbEv) {
                std::snprintf(buf, sizeof buf, "# events kinect%zu %.6f %.6f\n", k + 1,
                              mbEv->startS + clockOffset[k], mbEv->endS + clockOffset[k]);
                csv += buf;
            }
        }
        std::snprintf(buf, sizeof buf, "# repetition mb %.6f %.6f\n", plan.quiet1,
                      plan.quiet1 + plan.duration);
        csv += buf;
        std::snprintf(buf, sizeof buf, "# kinect_error_m kinect1 %.6f kinect2 %.6f\n",
                      errN[0] ? std::sqrt(errSq[0] / errN[0]) : 0.0,
                      errN[1] ? std::sqrt(errSq[1] / errN[1]) : 0.0);
        csv += buf;
        csv += "time_s";
        for (const JointDef& j : model.joints) {
            csv += "," + j.name + ".xi," + j.name + ".zeta," + j.name + ".eta";
        }
        csv += "\n";
        const EulerSequence zyx = *findEulerSequence("ZYX");
        // Limb segments carry the preset's frame rigidly: the frame the preset builds from the
        // landmarks in the rest pose, fixed to the bone (what the clusters track). Trunk and head
        // frames are built from their landmarks at every sample, as the pipeline does.
        const Mat3 B2L = (Mat3() << 1, 0, 0, 0, 0, -1, 0, 1, 0).finished();
        TrialPlan restPlan;
        restPlan.movement = "";
        const Pose restPose = makePose(s, restPlan, 0.0);
        const Segments restSeg = placeSegments(s, restPose);
        const Positions restPos = placeAll(s, model, restPose, lm, 0.0, true);
        std::vector<Vec3> restPts(model.mbLabels.size(), Vec3::Zero());
        for (size_t j = 0; j < nm; ++j) {
            restPts[j] = bodyToLab(restPos.mbTrue[j]);
        }
        calcDerivedPoints(model, restPts);
        auto boneOf = [&](const Segments& g, const SegmentDef& seg) -> std::optional<Mat3> {
            if (seg.cluster < 0) {
                return std::nullopt;
            }
            const auto [R, o] =
                clusterSegment(g, model.clusters[static_cast<size_t>(seg.cluster)].name);
            (void)o;
            return Mat3(B2L * R);
        };
        std::vector<Mat3> offset(model.segments.size(), Mat3::Identity());
        for (size_t sIdx = 0; sIdx < model.segments.size(); ++sIdx) {
            if (const auto bone = boneOf(restSeg, model.segments[sIdx])) {
                unsigned flags = 0;
                offset[sIdx] = bone->transpose() *
                               calcThreePointFrame(model.segments[sIdx].mb, restPts, flags).R;
            }
        }
        std::vector<Mat3> R(model.segments.size());
        for (size_t k = 0; k < truePoints.size(); ++k) {
            const Segments g = placeSegments(s, makePose(s, plan, mb.times[k]));
            for (size_t sIdx = 0; sIdx < model.segments.size(); ++sIdx) {
                if (const auto bone = boneOf(g, model.segments[sIdx])) {
                    R[sIdx] = *bone * offset[sIdx];
                } else {
                    unsigned flags = 0;
                    R[sIdx] = calcThreePointFrame(model.segments[sIdx].mb, truePoints[k], flags).R;
                }
            }
            std::snprintf(buf, sizeof buf, "%.5f", mb.times[k]);
            csv += buf;
            for (const JointDef& j : model.joints) {
                const Mat3 rel =
                    R[static_cast<size_t>(j.parent)].transpose() * R[static_cast<size_t>(j.child)];
                const auto ang = reportPerAxis(decomposeEuler(rel, zyx), zyx);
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
    Rng root(o.seed);
    for (int si = 0; si < o.subjects; ++si) {
        Rng srng = root.fork(static_cast<uint64_t>(1000 + si));
        const Subject subject = makeSubject(si, srng, o.ideal, *model);
        io::SubjectRef ref;
        ref.id = subject.id;
        const fs::path sdir = fs::path(session.folder) / subject.id;
        fs::create_directories(sdir / "static");
        if (auto st = io::writeFileAtomically((sdir / "subject.json").string(),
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
                if (auto st = io::writeKinectCsv(
                        t.kinect[k], (dir / ("kinect" + std::to_string(k + 1) + ".csv")).string());
                    !st) {
                    return st.error();
                }
            }
            if (!t.truthCsv.empty()) {
                if (auto st = io::writeFileAtomically((dir / "truth.csv").string(), t.truthCsv);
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
        ref.staticKinect = {(sdir / "static" / "kinect1.csv").string(),
                            (sdir / "static" / "kinect2.csv").string()};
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
                t.kinect = {(dir / "kinect1.csv").string(), (dir / "kinect2.csv").string()};
                t.truth = (dir / "truth.csv").string();
                ref.trials.push_back(t);
            }
        }
        session.subjects.push_back(ref);
    }
    return io::saveSession(session);
}

} // namespace kinframe::sim
