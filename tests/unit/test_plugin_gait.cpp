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

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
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
