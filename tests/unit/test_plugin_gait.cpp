// The Plug-in Gait preset (resources/models/plugin_gait.json, METHODS.md "The Plug-in Gait
// preset"): the chord, offset and normal points by their defining properties, a preset's own
// marker set, and the hip and knee angles against the Vicon Nexus Plug-in Gait angle channels
// that UI-PRMD ships beside its markers (subject s01) — an independent implementation of the
// same model.

#include "kinframe/geometry/euler.h"
#include "kinframe/io/motion.h"
#include "kinframe/io/recording.h"
#include "kinframe/io/text.h"
#include "kinframe/model/body_model.h"
#include "kinframe/model/marker_match.h"
#include "real_samples.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <numeric>
#include <sstream>

using namespace kinframe;
using kinframe::test::sample;
namespace fs = std::filesystem;

namespace {

BodyModel loadPluginGait() {
    auto m = loadBodyModel(getDefaultModelsDir(), "plugin_gait");
    EXPECT_TRUE(m.ok()) << (m.ok() ? "" : m.error().str());
    return m.ok() ? *m : BodyModel{};
}

} // namespace

TEST(PluginGait, ChordPointLiesOnThalesCircleInThePlaneOnTheChosenSide) {
    const Vec3 a(0.02, 0.01, 0.95); // a hip centre
    const Vec3 b(0.09, 0.03, 0.52); // the lateral knee marker
    const Vec3 c(0.13, 0.02, 0.70); // the thigh wand, lateral
    for (const double side : {1.0, -1.0}) {
        const Vec3 j = calcChordPoint(a, b, c, 0.057, side);
        ASSERT_TRUE(j.allFinite());
        EXPECT_NEAR((j - b).norm(), 0.057, 1e-12);
        EXPECT_NEAR((a - j).dot(b - j), 0.0, 1e-12);
        const Vec3 n = (a - b).cross(c - b);
        EXPECT_NEAR((j - b).dot(n.normalized()), 0.0, 1e-12); // in the plane of a, b, c
        // On c's side of the line ab or the other.
        const Vec3 u = (a - b).normalized();
        const Vec3 toC = (c - b) - (c - b).dot(u) * u;
        const Vec3 toJ = (j - b) - (j - b).dot(u) * u;
        EXPECT_GT(side * toC.dot(toJ), 0.0);
    }
    // Degenerate: no chord longer than the diameter, no plane through collinear points.
    EXPECT_FALSE(calcChordPoint(a, b, c, 0.6, 1.0).allFinite());
    EXPECT_FALSE(calcChordPoint(a, b, b + 2.0 * (a - b), 0.05, 1.0).allFinite());
}

TEST(PluginGait, PresetBringsItsOwnMarkersAndDerivedPoints) {
    const BodyModel m = loadPluginGait();
    ASSERT_EQ(m.name, "plugin_gait");
    EXPECT_EQ(m.anatomicalCount, 39);
    EXPECT_EQ(m.measuredCount, 39);       // its clusters group markers of the set
    EXPECT_FALSE(m.findMbIndex("RKNEL")); // none of body.json's labels
    for (const char* l : {"RKNE", "RTHI", "RWRA", "T10", "RHJC", "RKJC", "RAJC", "REJC", "RSJC"}) {
        EXPECT_TRUE(m.findMbIndex(l)) << l;
    }
    EXPECT_EQ(m.segments.size(), 11u);
    for (const SegmentDef& s : m.segments) {
        EXPECT_LT(s.cluster, 0) << s.name << ": computed from markers, no cluster calibration";
        EXPECT_GE(s.ksJoint, 0) << s.name;
    }
    // Every segment needs only the 39 markers: none is unavailable when all are present.
    EXPECT_TRUE(findUnavailableSegments(m, std::vector<bool>(39, true)).empty());
    std::vector<bool> noKnee(39, true);
    noKnee[static_cast<size_t>(*m.findMbIndex("RKNE"))] = false;
    const auto why = findUnavailableSegments(m, noKnee);
    EXPECT_EQ(why.count("R_thigh"), 1u);
    EXPECT_EQ(why.count("R_leg"), 1u); // its ankle centre is found from the knee centre
    EXPECT_EQ(why.count("L_thigh"), 0u);
    EXPECT_EQ(m.registration.size(), 12u);
    // The thesis preset keeps body.json's set.
    auto thesis = loadBodyModel(getDefaultModelsDir(), "thesis");
    ASSERT_TRUE(thesis.ok());
    EXPECT_TRUE(thesis->findMbIndex("RKNEL"));
    EXPECT_EQ(thesis->registration.size(), 12u);
    EXPECT_EQ(thesis->mbSticks.size(), 15u);
}

TEST(PluginGait, MalformedDerivedPointsNameTheFile) {
    const fs::path dir = fs::temp_directory_path() / "kinframe_pig_models";
    fs::create_directories(dir);
    // body.json's Kinect joints, no joints (the test preset has no segments).
    nlohmann::json body =
        nlohmann::json::parse(std::ifstream(getDefaultModelsDir() + "/body.json"));
    body["joints"] = nlohmann::json::array();
    std::ofstream(dir / "body.json") << body.dump();
    auto write = [&](const std::string& derived) {
        std::ofstream(dir / "bad.json")
            << R"({"format": "kinframe-model", "version": 1, "name": "bad",
                   "markers": ["A", "B", "C"], "derived": [)"
            << derived << R"(], "segments": []})";
        return loadBodyModel(dir.string(), "bad");
    };
    EXPECT_TRUE(write(R"({"name": "J", "chord": ["A", "B", "C"], "side": "away",
                          "distance_m": 0.05})")
                    .ok());
    for (const char* bad :
         {R"({"name": "J", "chord": ["A", "B"], "side": "away", "distance_m": 0.05})",
          R"({"name": "J", "chord": ["A", "B", "C"], "side": "left", "distance_m": 0.05})",
          R"({"name": "J", "chord": ["A", "B", "C"], "side": "away"})",
          R"({"name": "J", "offset": ["A", "B", "Z"], "distance_m": 0.05})",
          R"({"name": "J", "spline": ["A"]})", R"({"name": "J", "mean": ["J"]})"}) {
        auto r = write(bad);
        ASSERT_FALSE(r.ok()) << bad;
        EXPECT_EQ(r.error().file, (dir / "bad.json").string()) << r.error().str();
        EXPECT_NE(r.error().str().find("derived J"), std::string::npos) << r.error().str();
    }
    fs::remove_all(dir);
}

// Hip and knee flexion of subject s01's lower-body movements against the Plug-in Gait angle
// channels of the same repetitions (the Vicon angles files: triplets 16/17 the left/right hip,
// 20/21 the left/right knee, flexion first, knee flexion positive, found on the data). The
// joint angles are decomposed flexion – abduction – rotation, as Plug-in Gait does (ZXY in
// KinFrame's axes). Frames where Plug-in Gait wrote 0 0 0 (it computed nothing there; the
// first 100 frames of m03 e01) are left out.
TEST(PluginGait, HipAndKneeFlexionAgreeWithPluginGaitAngleChannels) {
    const std::string dir = sample("ui_prmd/Vicon");
    REQUIRE_SAMPLE(dir + "/Angles/m01_s01_e01_angles.txt.gz");
    const BodyModel m = loadPluginGait();
    const EulerSequence zxy = *findEulerSequence("ZXY");
    struct Channel {
        const char* joint;
        int column; // flexion column of the angles file
        double sign;
    };
    const Channel channels[] = {
        {"L_hip", 45, 1.0}, {"R_hip", 48, 1.0}, {"L_knee", 57, -1.0}, {"R_knee", 60, -1.0}};
    int trials = 0;
    for (int mv = 1; mv <= 6; ++mv) {
        for (int e = 1; e <= 10; ++e) {
            char name[64];
            std::snprintf(name, sizeof name, "m%02d_s01_e%02d", mv, e);
            const std::string pos = dir + "/Positions/" + name + "_positions.txt.gz";
            const std::string ang = dir + "/Angles/" + name + "_angles.txt.gz";
            if (!fs::exists(pos) || !fs::exists(ang)) {
                continue;
            }
            auto rec = io::readUiPrmdVicon(pos);
            ASSERT_TRUE(rec.ok()) << rec.error().str();
            auto angles = io::readUiPrmdViconAngles(ang);
            ASSERT_TRUE(angles.ok()) << angles.error().str();
            ASSERT_EQ(angles->columns.size(), 117u);
            ASSERT_EQ(angles->rowCount(), rec->frameCount()) << name;
            ++trials;
            for (const Channel& ch : channels) {
                const JointDef& j = m.joints[static_cast<size_t>(*m.findJoint(ch.joint))];
                std::vector<double> ours, theirs;
                for (size_t k = 0; k < rec->frameCount(); ++k) {
                    const double* ref = &angles->values[k * 117 + static_cast<size_t>(ch.column)];
                    if (ref[0] == 0.0 && ref[1] == 0.0 && ref[2] == 0.0) {
                        continue;
                    }
                    std::vector<Vec3> p(m.mbLabels.size(), Vec3::Zero());
                    for (size_t i = 0; i < rec->labelCount(); ++i) {
                        p[static_cast<size_t>(*m.findMbIndex(rec->labels[i]))] =
                            rec->samples[k * rec->labelCount() + i];
                    }
                    calcDerivedPoints(m, p);
                    unsigned flags = 0;
                    const Frame fp =
                        calcThreePointFrame(m.segments[static_cast<size_t>(j.parent)].mb, p, flags);
                    const Frame fc =
                        calcThreePointFrame(m.segments[static_cast<size_t>(j.child)].mb, p, flags);
                    const Mat3 rel = fp.R.transpose() * fc.R;
                    if (!rel.allFinite()) {
                        continue;
                    }
                    const auto perAxis = reportPerAxis(decomposeEuler(rel, zxy), zxy);
                    ours.push_back(perAxis[0] * 180.0 / M_PI);
                    theirs.push_back(ch.sign * ref[0]);
                }
                ASSERT_GT(ours.size(), rec->frameCount() / 4) << name << " " << ch.joint;
                double se = 0.0;
                for (size_t i = 0; i < ours.size(); ++i) {
                    se += (ours[i] - theirs[i]) * (ours[i] - theirs[i]);
                }
                const double rmse = std::sqrt(se / static_cast<double>(ours.size()));
                EXPECT_LT(rmse, 4.0) << name << " " << ch.joint << " flexion RMSE (deg)";
            }
        }
    }
    EXPECT_GE(trials, 50); // m01–m06 × 10 repetitions of s01
}

namespace {

double pearson(const std::vector<double>& a, const std::vector<double>& b) {
    const double n = static_cast<double>(a.size());
    const double ma = std::accumulate(a.begin(), a.end(), 0.0) / n;
    const double mb = std::accumulate(b.begin(), b.end(), 0.0) / n;
    double sab = 0.0, saa = 0.0, sbb = 0.0;
    for (size_t i = 0; i < a.size(); ++i) {
        sab += (a[i] - ma) * (b[i] - mb);
        saa += (a[i] - ma) * (a[i] - ma);
        sbb += (b[i] - mb) * (b[i] - mb);
    }
    return saa > 0.0 && sbb > 0.0 ? sab / std::sqrt(saa * sbb) : 0.0;
}

double calcSd(const std::vector<double>& a) {
    const double n = static_cast<double>(a.size());
    const double m = std::accumulate(a.begin(), a.end(), 0.0) / n;
    double s = 0.0;
    for (double v : a) {
        s += (v - m) * (v - m);
    }
    return std::sqrt(s / n);
}

} // namespace

// Every joint the preset defines, every axis, against the Plug-in Gait channel that carries it
// (UI-PRMD s01's Vicon angles files, columns counted from 1, found on the data by correlating
// each of KinFrame's joint angles with all 117 columns over m01–m10): hips 46–48 / 49–51,
// knees 58–60 / 61–63, shoulders 82–84 / 85–87 (decomposed abduction–flexion–rotation, XZY in
// KinFrame's axes, as Plug-in Gait's shoulder channels are), elbow flexion 88 / 91 (Plug-in
// Gait's radius shares the humerus's flexion axis, so its elbow has no other channel, and no
// pronation: KinFrame's ζ of the elbow is checked against nothing), the neck 10–12 (head in
// thorax) and the
// trunk 22–24 (thorax in pelvis). The other joints are decomposed flexion–abduction–rotation
// (ZXY). The signs are Plug-in Gait's (its flexion forward, abduction lateral, on both sides)
// against KinFrame's (ξ right on both sides). For each movement where the channel moves (SD of
// at least 5° over the repetitions, over the frames where the sequence's middle angle is within
// 60°, away from gimbal lock, and over at least half the frames), KinFrame's angle about the
// named axis must follow it (Pearson r), follow it better than either other axis does (except
// the shoulder rotation and the elbow flexion, which move with the shoulder's other angles in
// these movements), and, for the offset-only channels
// (`rmse`), stay within that RMSE once the constant offset (the subject measurements Plug-in
// Gait had and KinFrame's defaults replace) is removed. The shoulder's rotation is judged where
// it is the movement (m09); elsewhere it is small and follows how each model's thorax takes
// its long-axis reference (r 0.4–0.9 in the squat and the extension).
TEST(PluginGait, EveryJointAndAxisFollowsItsPluginGaitChannel) {
    const std::string dir = sample("ui_prmd/Vicon");
    REQUIRE_SAMPLE(dir + "/Angles/m09_s01_e01_angles.txt.gz");
    const BodyModel m = loadPluginGait();
    struct Channel {
        const char* joint;
        const char* sequence;
        int axis;   // 0 ξ, 1 ζ, 2 η (reportPerAxis' order)
        int column; // counted from 1
        double sign;
        double minR;
        double maxRmse;        // after the offset is removed; 0: r only
        bool exclusive = true; // no other axis may follow the channel better
        int onlyMovement = 0;  // judged on this movement only (0: every one where it moves)
    };
    const Channel channels[] = {
        {"L_hip", "ZXY", 0, 46, 1, 0.95, 3},
        {"L_hip", "ZXY", 2, 47, -1, 0.95, 3},
        {"L_hip", "ZXY", 1, 48, -1, 0.85, 0},
        {"R_hip", "ZXY", 0, 49, 1, 0.95, 3},
        {"R_hip", "ZXY", 2, 50, 1, 0.95, 3},
        {"R_hip", "ZXY", 1, 51, 1, 0.85, 0},
        {"L_knee", "ZXY", 0, 58, -1, 0.95, 3},
        {"L_knee", "ZXY", 2, 59, -1, 0.85, 0},
        {"L_knee", "ZXY", 1, 60, -1, 0.95, 3},
        {"R_knee", "ZXY", 0, 61, -1, 0.95, 3},
        {"R_knee", "ZXY", 2, 62, 1, 0.85, 0},
        {"R_knee", "ZXY", 1, 63, 1, 0.95, 3},
        {"L_shoulder", "XZY", 0, 82, 1, 0.95, 4},
        {"L_shoulder", "XZY", 2, 83, 1, 0.95, 4},
        {"L_shoulder", "XZY", 1, 84, -1, 0.85, 0, false, 9},
        {"R_shoulder", "XZY", 0, 85, 1, 0.95, 4},
        {"R_shoulder", "XZY", 2, 86, -1, 0.95, 5},
        {"R_shoulder", "XZY", 1, 87, 1, 0.95, 6, false, 9},
        {"L_elbow", "ZXY", 0, 88, 1, 0.85, 7, false},
        {"R_elbow", "ZXY", 0, 91, 1, 0.85, 7, false},
        {"neck", "ZXY", 0, 10, -1, 0.95, 3},
        {"neck", "ZXY", 2, 11, -1, 0.85, 0},
        {"neck", "ZXY", 1, 12, 1, 0.85, 0},
        {"trunk", "ZXY", 0, 22, -1, 0.95, 3},
        {"trunk", "ZXY", 2, 23, -1, 0.85, 0},
        {"trunk", "ZXY", 1, 24, 1, 0.85, 0},
    };
    std::map<std::string, int> checked; // joint -> movements where one of its channels moved
    for (int mv = 1; mv <= 10; ++mv) {
        std::vector<std::vector<Vec3>> frames; // the preset's points, every frame of s01's reps
        std::vector<std::vector<double>> pig;
        for (int e = 1; e <= 10; ++e) {
            char name[64];
            std::snprintf(name, sizeof name, "m%02d_s01_e%02d", mv, e);
            const std::string pos = dir + "/Positions/" + name + "_positions.txt.gz";
            const std::string ang = dir + "/Angles/" + name + "_angles.txt.gz";
            if (!fs::exists(pos) || !fs::exists(ang)) {
                continue;
            }
            auto rec = io::readUiPrmdVicon(pos);
            ASSERT_TRUE(rec.ok()) << rec.error().str();
            auto angles = io::readUiPrmdViconAngles(ang);
            ASSERT_TRUE(angles.ok()) << angles.error().str();
            ASSERT_EQ(angles->rowCount(), rec->frameCount()) << name;
            for (size_t k = 0; k < rec->frameCount(); ++k) {
                std::vector<Vec3> p(m.mbLabels.size(), Vec3::Zero());
                for (size_t i = 0; i < rec->labelCount(); ++i) {
                    p[static_cast<size_t>(*m.findMbIndex(rec->labels[i]))] =
                        rec->samples[k * rec->labelCount() + i];
                }
                calcDerivedPoints(m, p);
                frames.push_back(std::move(p));
                pig.emplace_back(angles->values.begin() + static_cast<long>(k * 117),
                                 angles->values.begin() + static_cast<long>((k + 1) * 117));
            }
        }
        if (frames.empty()) {
            continue;
        }
        for (const Channel& ch : channels) {
            if (ch.onlyMovement != 0 && ch.onlyMovement != mv) {
                continue;
            }
            const JointDef& j = m.joints[static_cast<size_t>(*m.findJoint(ch.joint))];
            const EulerSequence seq = *findEulerSequence(ch.sequence);
            const int triplet = (ch.column - 1) / 3 * 3;
            std::array<std::vector<double>, 3> ours;
            std::vector<double> theirs;
            for (size_t k = 0; k < frames.size(); ++k) {
                const double* ref = &pig[k][static_cast<size_t>(triplet)];
                if (ch.column < 88 && ref[0] == 0.0 && ref[1] == 0.0 && ref[2] == 0.0) {
                    continue; // Plug-in Gait computed nothing at this frame
                }
                unsigned flags = 0;
                const Frame fp = calcThreePointFrame(m.segments[static_cast<size_t>(j.parent)].mb,
                                                     frames[k], flags);
                const Frame fc = calcThreePointFrame(m.segments[static_cast<size_t>(j.child)].mb,
                                                     frames[k], flags);
                const Mat3 rel = fp.R.transpose() * fc.R;
                if (!rel.allFinite()) {
                    continue;
                }
                const EulerAngles e = decomposeEuler(rel, seq);
                if (std::abs(e.angles[1]) > 60.0 * M_PI / 180.0) {
                    continue; // the first and third angles are not told apart near gimbal lock
                }
                const auto perAxis = reportPerAxis(e, seq);
                for (int a = 0; a < 3; ++a) {
                    ours[static_cast<size_t>(a)].push_back(perAxis[static_cast<size_t>(a)] * 180.0 /
                                                           M_PI);
                }
                theirs.push_back(ch.sign * pig[k][static_cast<size_t>(ch.column - 1)]);
            }
            if (theirs.size() < frames.size() / 2 || calcSd(theirs) < 5.0) {
                continue; // the channel does not move in this movement
            }
            ++checked[ch.joint];
            const auto& mine = ours[static_cast<size_t>(ch.axis)];
            const double r = pearson(mine, theirs);
            const std::string what =
                "m" + std::to_string(mv) + " " + ch.joint + " column " + std::to_string(ch.column);
            EXPECT_GE(r, ch.minR) << what;
            for (int a = 0; a < 3 && ch.exclusive; ++a) {
                if (a != ch.axis) {
                    EXPECT_GT(r, std::abs(pearson(ours[static_cast<size_t>(a)], theirs)))
                        << what << ": another axis follows the channel better";
                }
            }
            if (ch.maxRmse > 0.0) {
                std::vector<double> diff(mine.size());
                for (size_t i = 0; i < mine.size(); ++i) {
                    diff[i] = mine[i] - theirs[i];
                }
                EXPECT_LT(calcSd(diff), ch.maxRmse) << what << ": RMSE about the offset (deg)";
            }
        }
    }
    // Each joint was judged on at least one movement where it moved.
    for (const char* joint : {"L_hip", "R_hip", "L_knee", "R_knee", "L_shoulder", "R_shoulder",
                              "L_elbow", "R_elbow", "neck", "trunk"}) {
        EXPECT_GE(checked[joint], 1) << joint;
    }
}

// m09 s01 e01: the elbow is flexed through the repetition (Plug-in Gait's column 91 averages
// 65.6°); the preset's flexion is on ξ, within the offset the default elbow width leaves.
TEST(PluginGait, TheElbowFlexionIsOnXi) {
    const std::string dir = sample("ui_prmd/Vicon");
    const std::string pos = dir + "/Positions/m09_s01_e01_positions.txt.gz";
    REQUIRE_SAMPLE(pos);
    const BodyModel m = loadPluginGait();
    auto rec = io::readUiPrmdVicon(pos);
    ASSERT_TRUE(rec.ok());
    const JointDef& j = m.joints[static_cast<size_t>(*m.findJoint("R_elbow"))];
    const EulerSequence zxy = *findEulerSequence("ZXY");
    double sumXi = 0.0, maxEta = 0.0;
    for (size_t k = 0; k < rec->frameCount(); ++k) {
        std::vector<Vec3> p(m.mbLabels.size(), Vec3::Zero());
        for (size_t i = 0; i < rec->labelCount(); ++i) {
            p[static_cast<size_t>(*m.findMbIndex(rec->labels[i]))] =
                rec->samples[k * rec->labelCount() + i];
        }
        calcDerivedPoints(m, p);
        unsigned flags = 0;
        const Mat3 rel =
            calcThreePointFrame(m.segments[static_cast<size_t>(j.parent)].mb, p, flags)
                .R.transpose() *
            calcThreePointFrame(m.segments[static_cast<size_t>(j.child)].mb, p, flags).R;
        const auto a = reportPerAxis(decomposeEuler(rel, zxy), zxy);
        sumXi += a[0] * 180.0 / M_PI;
        maxEta = std::max(maxEta, std::abs(a[2]) * 180.0 / M_PI);
    }
    const double meanXi = sumXi / static_cast<double>(rec->frameCount());
    EXPECT_GT(meanXi, 50.0);
    EXPECT_LT(meanXi, 80.0);
    EXPECT_LT(maxEta, 1e-6); // the forearm's axis lies in the humerus's flexion plane
}
