// The simulator's body (body.h).

#include "body.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace kinframe::sim {

Vec3 bodyToLab(const Vec3& b) {
    return Vec3(b.x(), -b.z(), b.y());
}

Mat3 rotAbout(int axis, double a) {
    // Rodrigues: R = I + sin a K + (1 − cos a) K², K the cross-product matrix of the unit axis
    // (a different construction from core's, on purpose: this is the oracle's).
    Vec3 n = Vec3::Zero();
    n[axis] = 1.0;
    Mat3 K;
    K << 0, -n.z(), n.y(), n.z(), 0, -n.x(), -n.y(), n.x(), 0;
    return Mat3::Identity() + std::sin(a) * K + (1.0 - std::cos(a)) * K * K;
}

Mat3 rotZYX(double f, double r, double a) {
    return rotAbout(2, f) * rotAbout(1, r) * rotAbout(0, a);
}

Vec3 mirror(const Vec3& v) {
    return Vec3(v.x(), v.y(), -v.z());
}

Mat3 mirrorRotation(const Mat3& R) {
    const Mat3 M = Vec3(1, 1, -1).asDiagonal();
    return M * R * M;
}

namespace {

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

} // namespace

Segments placeSegments(const Subject& s, const Pose& p) {
    const Anthropometry& a = s.a;
    const double H = a.height;
    const double pw = a.pelvisWidth;
    Segments g;
    g.pelvis = p.pelvis;
    g.pelvisO = p.pelvisPos;
    // The trunk bends at mid(STRN, T8), straight above the pelvis centroid: the abdomen frame
    // (PELVIS → MIDSTRNT8, ASIS line) is then the pelvis bone's.
    g.chest = g.pelvis * p.trunk;
    g.chestO = g.pelvisO + g.pelvis * Vec3(-0.045 * H, 0.18 * H, 0.0);
    // The neck turns at mid(CLAV, C7), on the chest's long axis.
    g.head = g.chest * p.head;
    g.headO = g.chestO + g.chest * Vec3(0.0, 0.1125 * H, 0.0);
    for (int side = 0; side < 2; ++side) {
        const auto M = [side](const Vec3& v) { return side == 0 ? v : mirror(v); };
        const auto MR = [side](const Mat3& R) { return side == 0 ? R : mirrorRotation(R); };
        g.hjc[side] = g.pelvisO + g.pelvis * M(Vec3(-0.19 * pw, -0.30 * pw, 0.36 * pw));
        g.thigh[side] = g.pelvis * MR(p.hip[side]);
        g.kneeC[side] = g.hjc[side] + g.thigh[side] * Vec3(0, -a.thigh, 0);
        g.leg[side] = g.thigh[side] * MR(p.knee[side]);
        g.ankleC[side] = g.kneeC[side] + g.leg[side] * Vec3(0, -a.leg, 0);
        g.gh[side] = g.chestO + g.chest * M(Vec3(0.0, 0.08 * H, 0.105 * H));
        g.arm[side] = g.chest * MR(p.shoulder[side]);
        g.elbowC[side] = g.gh[side] + g.arm[side] * Vec3(0, -a.arm, 0);
        g.forearm[side] = g.arm[side] * MR(p.elbow[side]);
        g.wristC[side] = g.elbowC[side] + g.forearm[side] * Vec3(0, -a.forearm, 0);
    }
    return g;
}

std::map<std::string, Landmark> makeLandmarks(const Anthropometry& a) {
    const double H = a.height;
    const double pw = a.pelvisWidth;
    const double depth = 0.09 * H;
    std::map<std::string, Landmark> m;
    m["RASI"] = {Landmark::Pelvis, {0, 0, pw / 2}};
    m["RPSI"] = {Landmark::Pelvis,
                 {-depth, 0, 0.045}}; // level with the ASIS: Bell's frame is the pelvis frame
    // Chest landmarks relative to the trunk's bending point mid(STRN, T8).
    m["CLAV"] = {Landmark::Chest, {0.07, 0.10 * H, 0}};
    m["C7"] = {Landmark::Chest, {-0.07, 0.125 * H, 0}};
    m["STRN"] = {Landmark::Chest, {0.10, 0, 0}};
    m["T8"] = {Landmark::Chest, {-0.10, 0, 0}};
    m["RSHO"] = {Landmark::Chest, {0.0, 0.105 * H, 0.105 * H}}; // above the glenohumeral centre
    // Head landmarks relative to the neck's turning point mid(CLAV, C7).
    m["RFHD"] = {Landmark::Head, {0.085, 0.0925 * H, 0.055}};
    m["RBHD"] = {Landmark::Head, {-0.085, 0.1025 * H, 0.055}};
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
    case Landmark::Chest:
        return g.chestO + g.chest * v;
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

std::array<std::pair<bool, Mat3>, 25> placeKinectOrientations(const Segments& g) {
    std::array<std::pair<bool, Mat3>, 25> out{};
    for (auto& o : out) {
        o = {false, Mat3::Identity()};
    }
    auto limb = [](const Mat3& B) {
        Mat3 S;
        S.col(0) = B.col(2);
        S.col(1) = -B.col(1);
        S.col(2) = B.col(0);
        return S;
    };
    out[1] = {true, g.pelvis}; // SpineMid: the bone from SpineBase
    out[20] = {true, g.chest}; // SpineShoulder: the bone from SpineMid
    for (size_t side = 0; side < 2; ++side) {
        const bool right = side == 0;
        out[right ? 9 : 5] = {true, limb(g.arm[side])};      // elbow
        out[right ? 10 : 6] = {true, limb(g.forearm[side])}; // wrist
        out[right ? 17 : 13] = {true, limb(g.thigh[side])};  // knee
        out[right ? 18 : 14] = {true, limb(g.leg[side])};    // ankle
    }
    return out;
}

std::array<Vec3, 25> placeKinectJoints(const Subject& s, const Segments& g) {
    const double H = s.a.height;
    const double pw = s.a.pelvisWidth;
    std::array<Vec3, 25> k{};
    k[0] = g.pelvisO + g.pelvis * Vec3(-0.19 * pw, -0.30 * pw + 0.04, 0); // SpineBase
    k[1] = g.chestO + g.chest * Vec3(-0.055, -0.04 * H, 0);               // SpineMid
    k[2] = g.headO + g.head * Vec3(0.01, 0.0295 * H, 0);                  // Neck
    k[3] = g.headO + g.head * Vec3(0.005, 0.0875 * H, 0);                 // Head
    k[20] = g.chestO + g.chest * Vec3(-0.025, 0.095 * H, 0);              // SpineShoulder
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
        std::string right = label; // "LASI" → "RASI"
        if (!right.empty()) {
            right[0] = 'R';
        }
        const bool left = !label.empty() && label[0] == 'L' && lm.count(right) == 1;
        const std::string& key = left ? right : label;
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

double primaryAngle(const Pose& p) {
    double m = 0;
    for (const Mat3* R : {&p.shoulder[0], &p.elbow[0], &p.hip[0], &p.knee[0]}) {
        // The rotation angle from the trace: cos θ = (tr R − 1) / 2.
        m = std::max(m, std::acos(std::clamp((R->trace() - 1.0) / 2.0, -1.0, 1.0)));
    }
    return m;
}

} // namespace kinframe::sim
