#pragma once
// A standing pose built from known positions, for sign and calibration tests: knees flexed
// about 7°, elbows about 15°, forearms mid-pronation, the Kinect neck in front of the
// spine-shoulder–head line. Body frame: x anterior, y up, z right (metres).

#include "kinframe/model/body_model.h"

#include <map>
#include <string>
#include <vector>

namespace kinframe::test {

// "straight" puts the knee, wrist and Kinect neck about 1 mm off the line of their neighbours.
inline std::map<std::string, Vec3> makeRightSideAndMidline(bool straight) {
    const double knee = straight ? -0.029 : 0.02;   // knee x vs the hip–ankle line
    const double wrist = straight ? -0.0357 : 0.05; // wrist x vs the shoulder–elbow line
    return {
        {"RASI", {0.0, 0.95, 0.12}},          {"RPSI", {-0.16, 0.98, 0.045}},
        {"RKNEL", {knee, 0.50, 0.135}},       {"RKNEM", {knee, 0.50, 0.035}},
        {"RANKL", {-0.01, 0.08, 0.125}},      {"RANKM", {-0.01, 0.08, 0.045}},
        {"RSHO", {0.0, 1.45, 0.19}},          {"RELBL", {-0.02, 1.15, 0.23}},
        {"RELBM", {-0.02, 1.15, 0.15}},       {"RWRR", {wrist + 0.03, 0.90, 0.19}},
        {"RWRU", {wrist - 0.03, 0.90, 0.19}}, {"RFHD", {0.09, 1.68, 0.06}},
        {"RBHD", {-0.09, 1.70, 0.06}},        {"CLAV", {0.06, 1.45, 0.0}},
        {"C7", {-0.08, 1.52, 0.0}},           {"STRN", {0.09, 1.30, 0.0}},
        {"T8", {-0.12, 1.30, 0.0}},
    };
}

/// Lab frame of the tests: Z up, the subject faces +X, so its right is −Y.
inline Vec3 bodyToLab(const Vec3& b) {
    return Vec3(b.x(), -b.z(), b.y());
}
inline const Vec3 kAnterior(1, 0, 0);
inline const Vec3 kRight(0, -1, 0);
inline const Vec3 kUp(0, 0, 1);

/// MB points (measured + derived) of the pose, in the lab frame.
inline std::vector<Vec3> makeMbPose(const BodyModel& model, bool straight) {
    std::vector<Vec3> p(model.mbLabels.size(), Vec3::Constant(NAN));
    for (const auto& [label, pos] : makeRightSideAndMidline(straight)) {
        p[static_cast<size_t>(*model.findMbIndex(label))] = bodyToLab(pos);
        if (label[0] == 'R') {
            const Vec3 mirrored(pos.x(), pos.y(), -pos.z());
            p[static_cast<size_t>(*model.findMbIndex("L" + label.substr(1)))] = bodyToLab(mirrored);
        }
    }
    // Clusters: four non-coplanar markers on each limb segment, 6-9 cm apart.
    for (const auto& c : model.clusters) {
        const bool right = c.name[0] == 'R';
        const std::string seg = c.name.substr(1);
        const double y = seg == "TH" ? 0.72 : seg == "SK" ? 0.30 : seg == "UA" ? 1.30 : 1.02;
        const double z = (seg == "TH" || seg == "SK") ? 0.13 : 0.24;
        const Vec3 base(0.03, y, z);
        const Vec3 offs[4] = {{0, 0, 0}, {0.0, 0.08, 0.0}, {0.06, 0.0, 0.01}, {0.03, 0.04, 0.05}};
        for (size_t j = 0; j < 4; ++j) {
            Vec3 b = base + offs[j];
            if (!right) {
                b.z() = -b.z();
            }
            p[static_cast<size_t>(c.markers[j])] = bodyToLab(b);
        }
    }
    calcDerivedPoints(model, p);
    return p;
}

/// Kinect joints of the pose (thesis labels), in the lab frame.
inline std::vector<Vec3> makeKinectPose(const BodyModel& model, bool straight) {
    const double knee = straight ? -0.0268 : 0.02;
    const double wrist = straight ? -0.0272 : 0.05;
    const double neck = straight ? -0.015 : 0.0;
    const std::map<std::string, Vec3> right = {
        {"RS", {-0.01, 1.43, 0.18}},         {"RE", {-0.02, 1.15, 0.19}},
        {"RW", {wrist, 0.92, 0.19}},         {"RHN", {wrist + 0.02, 0.85, 0.19}},
        {"RHT", {wrist + 0.03, 0.78, 0.19}}, {"RT", {wrist + 0.05, 0.86, 0.17}},
        {"RH", {-0.046, 0.92, 0.10}},        {"RK", {knee, 0.50, 0.09}},
        {"RA", {-0.01, 0.09, 0.085}},        {"RF", {0.08, 0.03, 0.09}}};
    const std::map<std::string, Vec3> mid = {{"SB", {-0.05, 0.93, 0.0}},
                                             {"SM", {-0.04, 1.20, 0.0}},
                                             {"SS", {-0.02, 1.45, 0.0}},
                                             {"N", {neck, 1.53, 0.0}},
                                             {"H", {-0.01, 1.65, 0.0}}};
    std::vector<Vec3> p(model.kinectLabels.size(), Vec3::Constant(NAN));
    for (const auto& [label, pos] : right) {
        p[static_cast<size_t>(*model.findKinectIndex(label))] = bodyToLab(pos);
        p[static_cast<size_t>(*model.findKinectIndex("L" + label.substr(1)))] =
            bodyToLab(Vec3(pos.x(), pos.y(), -pos.z()));
    }
    for (const auto& [label, pos] : mid) {
        p[static_cast<size_t>(*model.findKinectIndex(label))] = bodyToLab(pos);
    }
    return p;
}

} // namespace kinframe::test
