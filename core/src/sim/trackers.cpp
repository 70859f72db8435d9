// Where each markerless tracker's joints and keypoints sit on the simulated body (SIMULATOR.md,
// README "Other trackers"): the simulator's own anatomy, written from the trackers' published
// descriptions, not from KinFrame's skeleton maps (resources/skeletons), which the tests judge.
// Video keypoints sit off the joint centres (hips higher and more lateral, shoulders on the
// acromion, the head keypoint on the crown); the Azure Kinect's joints are depth-tracker
// centres with orientations in its own axes (x along the bone to the child, z the hinge axis of
// the elbow and the knee, the sides as the shared PyMoCapViewer recording shows).

#include "trackers.h"

#include <cctype>

namespace kinframe::sim {

namespace {

std::string lowerNoSeparators(const std::string& s) {
    std::string o;
    for (char c : s) {
        if (c != '_' && c != ' ') {
            o += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
        }
    }
    return o;
}

// Splits "LShoulder", "LEFT_SHOULDER", "SHOULDER_LEFT", "left_shoulder" into side (0 right,
// 1 left, −1 none) and the part ("shoulder").
std::pair<int, std::string> splitSide(const std::string& name) {
    const std::string n = lowerNoSeparators(name);
    auto strip = [&](const std::string& p, bool prefix) -> std::optional<std::string> {
        if (n.size() > p.size() &&
            (prefix ? n.rfind(p, 0) == 0 : n.compare(n.size() - p.size(), p.size(), p) == 0)) {
            return prefix ? n.substr(p.size()) : n.substr(0, n.size() - p.size());
        }
        return std::nullopt;
    };
    if (auto s = strip("left", true)) {
        return {1, *s};
    }
    if (auto s = strip("right", true)) {
        return {0, *s};
    }
    if (auto s = strip("left", false)) {
        return {1, *s};
    }
    if (auto s = strip("right", false)) {
        return {0, *s};
    }
    // "LShoulder" / "RHip": a capital L or R followed by a capital letter.
    if (name.size() > 2 && (name[0] == 'L' || name[0] == 'R') &&
        std::isupper(static_cast<unsigned char>(name[1]))) {
        return {name[0] == 'R' ? 0 : 1, lowerNoSeparators(name.substr(1))};
    }
    return {-1, n};
}

// Azure Kinect axes from a segment frame B (x anterior, y proximal, z to the body's right).
Mat3 azureSpine(const Mat3& B) {
    Mat3 R;
    R << B.col(1), B.col(0), -B.col(2);
    return R;
}
Mat3 azureArm(const Mat3& B, int side) { // z the elbow's hinge (right); x along the bone
    Mat3 R;
    if (side == 1) {
        R << -B.col(1), B.col(0), B.col(2);
    } else {
        R << B.col(1), -B.col(0), B.col(2);
    }
    return R;
}
Mat3 azureLeg(const Mat3& B, int side) { // z the knee's hinge (left); x along the bone
    Mat3 R;
    if (side == 1) {
        R << B.col(1), B.col(0), -B.col(2);
    } else {
        R << -B.col(1), -B.col(0), -B.col(2);
    }
    return R;
}

} // namespace

TrackerFrame placeTrackerJoints(const std::vector<std::string>& names, bool depth, const Subject& s,
                                const Segments& g, const std::array<Vec3, 25>& kinect) {
    const double H = s.a.height;
    const double hand = s.a.hand;
    // Side-dependent local offsets: right as written, left mirrored.
    auto M = [](int side, const Vec3& v) { return side == 0 ? v : mirror(v); };
    auto head = [&](const Vec3& local) { return Vec3(g.headO + g.head * local); };
    auto shoulderKp = [&](int side) {
        return Vec3(g.gh[static_cast<size_t>(side)] + g.chest * Vec3(0.0, 0.02, 0.0));
    };
    auto hipKp = [&](int side) {
        return Vec3(g.hjc[static_cast<size_t>(side)] + g.pelvis * M(side, Vec3(0.0, 0.04, 0.03)));
    };
    TrackerFrame out;
    out.points.resize(names.size(), Vec3::Constant(NAN));
    out.rotations.resize(names.size(), Mat3::Identity());
    for (size_t i = 0; i < names.size(); ++i) {
        const auto [side, part] = splitSide(names[i]);
        const size_t sd = side < 0 ? 0 : static_cast<size_t>(side);
        const int v2arm = side == 0 ? 8 : 4;
        const int v2leg = side == 0 ? 16 : 12;
        Vec3 p = Vec3::Constant(NAN);
        Mat3 R = azureSpine(g.chest);
        const Mat3& arm = g.arm[sd];
        const Mat3& forearm = g.forearm[sd];
        const Mat3& thigh = g.thigh[sd];
        const Mat3& leg = g.leg[sd];
        if (side >= 0) {
            if (part == "shoulder") {
                p = depth ? g.gh[sd] : shoulderKp(side);
                R = azureArm(arm, side);
            } else if (part == "clavicle") {
                p = 0.5 * (kinect[20] + g.gh[sd]) + g.chest * Vec3(0.02, -0.01, 0.0);
                R = azureSpine(g.chest);
            } else if (part == "elbow") {
                p = g.elbowC[sd];
                R = azureArm(forearm, side);
            } else if (part == "wrist") {
                p = g.wristC[sd];
                R = azureArm(forearm, side);
            } else if (part == "hand") {
                p = kinect[static_cast<size_t>(v2arm + 3)];
                R = azureArm(forearm, side);
            } else if (part == "handtip") {
                p = g.wristC[sd] + forearm * Vec3(0, -0.9 * hand, 0);
                R = azureArm(forearm, side);
            } else if (part == "thumb") {
                p = g.wristC[sd] + forearm * M(side, Vec3(0.035, -0.35 * hand, 0.005));
                R = azureArm(forearm, side);
            } else if (part == "index") {
                p = g.wristC[sd] + forearm * M(side, Vec3(0.02, -0.75 * hand, 0.01));
            } else if (part == "pinky") {
                p = g.wristC[sd] + forearm * M(side, Vec3(-0.02, -0.65 * hand, -0.01));
            } else if (part == "hip") {
                p = depth ? g.hjc[sd] : hipKp(side);
                R = azureLeg(thigh, side);
            } else if (part == "knee") {
                p = g.kneeC[sd] + (depth ? Vec3::Zero() : Vec3(thigh * Vec3(0.015, 0, 0)));
                R = azureLeg(leg, side);
            } else if (part == "ankle") {
                p = g.ankleC[sd];
                R = azureLeg(leg, side);
            } else if (part == "foot") {
                p = kinect[static_cast<size_t>(v2leg + 3)];
                R = azureLeg(leg, side);
            } else if (part == "bigtoe" || part == "footindex") {
                p = g.ankleC[sd] + leg * M(side, Vec3(0.16, -0.06, -0.015));
            } else if (part == "smalltoe") {
                p = g.ankleC[sd] + leg * M(side, Vec3(0.13, -0.06, 0.035));
            } else if (part == "heel") {
                p = g.ankleC[sd] + leg * Vec3(-0.05, -0.06, 0.0);
            } else if (part == "eye") {
                p = head(M(side, Vec3(0.08, 0.09 * H, 0.032)));
                R = azureSpine(g.head);
            } else if (part == "eyeinner") {
                p = head(M(side, Vec3(0.085, 0.09 * H, 0.016)));
            } else if (part == "eyeouter") {
                p = head(M(side, Vec3(0.075, 0.09 * H, 0.048)));
            } else if (part == "ear") {
                p = head(M(side, Vec3(0.0, 0.085 * H, 0.075)));
                R = azureSpine(g.head);
            } else if (part == "mouth") {
                p = head(M(side, Vec3(0.085, 0.055 * H, 0.025)));
            }
        } else if (part == "pelvis") {
            p = kinect[0];
            R = azureSpine(g.pelvis);
        } else if (part == "spinenavel") {
            p = kinect[1];
            R = azureSpine(g.pelvis);
        } else if (part == "spinechest") {
            p = g.chestO + g.chest * Vec3(-0.05, 0.04 * H, 0);
            R = azureSpine(g.chest);
        } else if (part == "neck") {
            p = depth ? kinect[20] : Vec3(0.5 * (shoulderKp(0) + shoulderKp(1)));
            R = azureSpine(g.head);
        } else if (part == "head") {
            p = depth ? kinect[3] : head(Vec3(0.0, 0.125 * H, 0));
            R = azureSpine(g.head);
        } else if (part == "nose") {
            p = head(Vec3(0.095, 0.075 * H, 0));
            R = azureSpine(g.head);
        } else if (part == "hip" || part == "midhip") {
            p = 0.5 * (hipKp(0) + hipKp(1));
        }
        out.points[i] = p;
        out.rotations[i] = R;
    }
    return out;
}

} // namespace kinframe::sim
