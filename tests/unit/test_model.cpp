// The body model: presets, derived points, segment signs, cluster calibration (METHODS.md §2-§5).

#include "anatomical_pose.h"
#include "fixtures.h"
#include "kinframe/geometry/euler.h"
#include "kinframe/model/body_model.h"
#include "kinframe/model/cluster.h"
#include "kinframe/model/movements.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>

using namespace kinframe;

namespace {
BodyModel load(const std::string& preset) {
    auto m = loadBodyModel(getDefaultModelsDir(), preset);
    if (!m) {
        throw std::runtime_error(m.error().str());
    }
    return std::move(m).value();
}
} // namespace

TEST(BodyModel, PresetsHoldTheSeedsLabelsSegmentsAndJoints) {
    for (const char* preset : {"thesis", "isb"}) {
        const BodyModel m = load(preset);
        EXPECT_EQ(m.name, preset);
        EXPECT_EQ(m.anatomicalCount, 30);
        EXPECT_EQ(m.measuredCount, 62);
        EXPECT_EQ(m.mbLabels.size(), 62u + 14u);
        EXPECT_EQ(m.kinectLabels.size(), 25u);
        EXPECT_EQ(m.kinectSdkNames[0], "SpineBase");
        EXPECT_EQ(m.kinectLabels[20], "SS");
        EXPECT_EQ(m.kinectSdkNames[24], "ThumbRight");
        EXPECT_EQ(m.segments.size(), 11u);
        EXPECT_EQ(m.joints.size(), 10u);
        EXPECT_EQ(m.clusters.size(), 8u);
        const auto knee = m.joints[static_cast<size_t>(*m.findJoint("R_knee"))];
        EXPECT_EQ(m.segments[static_cast<size_t>(knee.parent)].name, "R_thigh");
        EXPECT_EQ(m.segments[static_cast<size_t>(knee.child)].name, "R_leg");
    }
}

TEST(BodyModel, BellHipJointCentresMatchNumpy) {
    // Named: ranging over a member of a temporary would dangle (AddressSanitizer saw it).
    const auto fixture = test::loadFixture("geometry_goldens.json");
    for (const auto& row : fixture.at("bell")) {
        const auto hjc =
            calcBellHipJointCentres(test::toVec3(row.at("RASI")), test::toVec3(row.at("LASI")),
                                    test::toVec3(row.at("RPSI")), test::toVec3(row.at("LPSI")));
        EXPECT_LT(test::maxAbsDiff(hjc[0], test::toVec3(row.at("RHJC"))), 1e-12);
        EXPECT_LT(test::maxAbsDiff(hjc[1], test::toVec3(row.at("LHJC"))), 1e-12);
    }
}

TEST(BodyModel, BellOnAKnownPelvisGivesTheKnownCentres) {
    // Pelvis axes aligned with the lab's ISB axes, width 0.24 m: RHJC = O + (−0.19, −0.30,
    // 0.36)·PW.
    const auto hjc =
        calcBellHipJointCentres({0, 1, 0.12}, {0, 1, -0.12}, {-0.15, 1, 0.04}, {-0.15, 1, -0.04});
    EXPECT_LT((hjc[0] - Vec3(-0.0456, 1 - 0.072, 0.0864)).norm(), 1e-9);
    EXPECT_LT((hjc[1] - Vec3(-0.0456, 1 - 0.072, -0.0864)).norm(), 1e-9);
}

TEST(BodyModel, DerivedMeansAndNaNPropagation) {
    const BodyModel m = load("thesis");
    std::vector<Vec3> p(m.mbLabels.size(), Vec3::Zero());
    p[static_cast<size_t>(*m.findMbIndex("RKNEL"))] = Vec3(1, 2, 3);
    p[static_cast<size_t>(*m.findMbIndex("RKNEM"))] = Vec3(3, 2, 1);
    p[static_cast<size_t>(*m.findMbIndex("CLAV"))] = Vec3(NAN, 0, 0);
    calcDerivedPoints(m, p);
    EXPECT_EQ(p[static_cast<size_t>(*m.findMbIndex("RKNE"))], Vec3(2, 2, 2));
    EXPECT_TRUE(p[static_cast<size_t>(*m.findMbIndex("MIDCLAVC7"))].hasNaN());
}

TEST(SegmentSigns, AnatomicalPoseGivesAnteriorEtaAndRightXiInBothPresets) {
    for (const char* preset : {"thesis", "isb"}) {
        const BodyModel m = load(preset);
        const auto mb = test::makeMbPose(m, false);
        const auto kin = test::makeKinectPose(m, false);
        for (const SegmentDef& s : m.segments) {
            unsigned flags = 0;
            const Frame f = calcThreePointFrame(s.mb, mb, flags);
            ASSERT_TRUE(f.isValid()) << preset << " " << s.name;
            EXPECT_EQ(flags, 0u) << preset << " MB " << s.name;
            EXPECT_GT(f.R.col(0).dot(test::kAnterior), 0.9) << preset << " MB " << s.name << " η";
            EXPECT_GT(f.R.col(2).dot(test::kRight), 0.9) << preset << " MB " << s.name << " ξ";
            EXPECT_GT(f.R.col(1).dot(test::kUp), 0.9) << preset << " MB " << s.name << " ζ";
            EXPECT_NEAR(f.R.determinant(), 1.0, 1e-12);
            unsigned kflags = 0;
            const Frame k = calcThreePointFrame(s.kinect, kin, kflags);
            ASSERT_TRUE(k.isValid()) << preset << " " << s.name;
            EXPECT_EQ(kflags, 0u) << preset << " Kinect " << s.name;
            EXPECT_GT(k.R.col(0).dot(test::kAnterior), 0.9)
                << preset << " Kinect " << s.name << " η";
            EXPECT_GT(k.R.col(2).dot(test::kRight), 0.9) << preset << " Kinect " << s.name << " ξ";
            // The two-point n is the Kinect ζ direction.
            EXPECT_GT(calcTwoPointDirection(s, kin).dot(k.R.col(1)), 0.999);
        }
    }
}

TEST(SegmentSigns, StraightJointsAreFlaggedIllConditionedButStayOrthonormal) {
    const BodyModel m = load("thesis");
    const auto mb = test::makeMbPose(m, true);
    const auto kin = test::makeKinectPose(m, true);
    const std::set<std::string> mbIll = {"R_leg", "L_leg", "R_forearm", "L_forearm"};
    for (const SegmentDef& s : m.segments) {
        unsigned flags = 0;
        const Frame f = calcThreePointFrame(s.mb, mb, flags);
        EXPECT_EQ((flags & kFlagIllConditioned) != 0, mbIll.count(s.name) == 1) << "MB " << s.name;
        if (f.isValid()) {
            EXPECT_LT((f.R.transpose() * f.R - Mat3::Identity()).cwiseAbs().maxCoeff(), 1e-12);
            EXPECT_NEAR(f.R.determinant(), 1.0, 1e-12);
        }
        unsigned kflags = 0;
        (void)calcThreePointFrame(s.kinect, kin, kflags);
        const bool kIll = mbIll.count(s.name) == 1 || s.name == "head";
        EXPECT_EQ((kflags & kFlagIllConditioned) != 0, kIll) << "Kinect " << s.name;
    }
}

TEST(ClusterCalibration, RebuildsAKnownMovedPoseExactly) {
    const BodyModel m = load("thesis");
    const auto pose = test::makeMbPose(m, false);
    // Static: the same pose for 20 samples.
    std::vector<std::vector<Vec3>> staticPts(20, pose);
    for (const char* name : {"R_thigh", "R_leg", "R_arm", "R_forearm", "L_thigh", "L_forearm"}) {
        const SegmentDef& s = m.segments[static_cast<size_t>(*m.findSegment(name))];
        std::vector<Mat3> R;
        for (const auto& p : staticPts) {
            unsigned f = 0;
            R.push_back(calcThreePointFrame(s.mb, p, f).R);
        }
        auto cal = calibrateCluster(m, s, staticPts, R);
        ASSERT_TRUE(cal.ok()) << cal.error().str();
        EXPECT_EQ(cal->samplesUsed, 20);
        // Move every point rigidly: a known rotation and translation.
        const Mat3 Q = composeEuler({0.7, -0.4, 1.1}, findEulerSequence("ZYX").value());
        const Vec3 t(0.3, -1.2, 0.05);
        std::vector<Vec3> moved = pose;
        for (auto& p : moved) {
            p = Q * p + t;
        }
        for (ClusterFit fit : {ClusterFit::Basis3, ClusterFit::Svd}) {
            const ClusterPose cp = calcClusterPose(m, s, *cal, moved, fit);
            ASSERT_TRUE(cp.valid);
            EXPECT_LT((cp.R - Q * R.front()).cwiseAbs().maxCoeff(), 1e-9) << name;
            std::vector<Vec3> rebuilt(moved.size(), Vec3::Constant(NAN));
            rebuildLandmarks(*cal, cp, rebuilt);
            for (int l : s.landmarks) {
                EXPECT_LT((rebuilt[static_cast<size_t>(l)] - moved[static_cast<size_t>(l)]).norm(),
                          1e-9)
                    << name << " " << m.mbLabels[static_cast<size_t>(l)];
            }
        }
        // The SVD fit survives one missing cluster marker; the 3-marker basis does not.
        std::vector<Vec3> missing = moved;
        missing[static_cast<size_t>(m.clusters[static_cast<size_t>(s.cluster)].markers[0])] =
            Vec3::Constant(NAN);
        EXPECT_TRUE(calcClusterPose(m, s, *cal, missing, ClusterFit::Svd).valid);
        EXPECT_FALSE(calcClusterPose(m, s, *cal, missing, ClusterFit::Basis3).valid);
    }
}

TEST(ClusterCalibration, NoUsableStaticSampleIsAClearError) {
    const BodyModel m = load("thesis");
    auto pose = test::makeMbPose(m, false);
    const SegmentDef& s = m.segments[static_cast<size_t>(*m.findSegment("R_thigh"))];
    pose[static_cast<size_t>(*m.findMbIndex("RTH2"))] = Vec3::Constant(NAN);
    std::vector<std::vector<Vec3>> pts(3, pose);
    std::vector<Mat3> R(3, Mat3::Identity());
    auto cal = calibrateCluster(m, s, pts, R);
    ASSERT_FALSE(cal.ok());
    EXPECT_NE(cal.error().str().find("RTH"), std::string::npos) << cal.error().str();
}

TEST(BodyModel, BadPresetsAreClearErrors) {
    const std::string dir = std::string(KINFRAME_TEST_TEMP) + "/bad_models";
    std::filesystem::create_directories(dir);
    std::filesystem::copy_file(getDefaultModelsDir() + "/body.json", dir + "/body.json",
                               std::filesystem::copy_options::overwrite_existing);
    {
        std::ofstream f(dir + "/typo.json");
        f << R"({"format": "kinframe-model", "name": "typo", "segments": [{"name": "head",
            "mb": {"ends": ["HEAD", "MIDCLAVC7"], "zeta": ["HEAD", "MIDCLAV7"], "a": ["RFHD", "LFHD"], "kind": "eta", "s": -1},
            "kinect": {"ends": ["H", "SS"], "zeta": ["H", "SS"], "a": ["H", "N"], "kind": "xi", "s": -1, "n": ["H", "SS"]}}]})";
    }
    auto r = loadBodyModel(dir, "typo");
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.error().str().find("MIDCLAV7"), std::string::npos) << r.error().str();
    EXPECT_NE(r.error().str().find("typo.json"), std::string::npos) << r.error().str();
    {
        std::ofstream f(dir + "/broken.json");
        f << "{ not json";
    }
    auto b = loadBodyModel(dir, "broken");
    ASSERT_FALSE(b.ok());
    EXPECT_NE(b.error().str().find("broken.json"), std::string::npos);
    EXPECT_FALSE(loadBodyModel(dir, "absent").ok());
}

TEST(Movements, TheTenMovementsOfTheSeed) {
    auto all = loadMovements(getDefaultMovementsPath());
    ASSERT_TRUE(all.ok()) << all.error().str();
    ASSERT_EQ(all->size(), 10u);
    const auto knee = findMovement(*all, "knee_flexion");
    ASSERT_TRUE(knee);
    EXPECT_EQ(knee->joint, "R_knee");
    EXPECT_EQ(knee->kinectJoint, "RA");
    EXPECT_EQ(knee->mbCluster, "RSK");
    EXPECT_EQ(knee->primaryAxis, 0);
    EXPECT_EQ(findMovement(*all, "forearm_pronation")->kinectJoint, "RT");
}
