// Kinect segment series: alignment, PT and the inherited start branch (METHODS.md §4.2-§4.4).

#include "anatomical_pose.h"
#include "kinframe/model/segment_frames.h"

#include <gtest/gtest.h>

using namespace kinframe;

namespace {
BodyModel loadThesis() {
    return std::move(loadBodyModel(getDefaultModelsDir(), "thesis")).value();
}

// A Kinect series that starts from the pose and turns the right thigh's n slowly about the lab
// Y axis (hip flexion seen by the joints); other joints fixed.
std::vector<Vec3> makeSeries(const BodyModel& m, const std::vector<Vec3>& pose, int samples,
                             double stepRad) {
    std::vector<Vec3> out;
    const int hip = *m.findKinectIndex("RH");
    const int knee = *m.findKinectIndex("RK");
    for (int k = 0; k < samples; ++k) {
        std::vector<Vec3> p = pose;
        const Mat3 Q = makeAxisRotation(1, -stepRad * k);
        p[static_cast<size_t>(knee)] =
            pose[static_cast<size_t>(hip)] +
            Q * (pose[static_cast<size_t>(knee)] - pose[static_cast<size_t>(hip)]);
        out.insert(out.end(), p.begin(), p.end());
    }
    return out;
}
} // namespace

TEST(KinectSeries, StaticAlignmentMakesEveryMethodEqualTpAtTheReference) {
    const BodyModel m = loadThesis();
    const auto pose = test::makeKinectPose(m, false);
    for (const SegmentDef& seg : m.segments) {
        const StaticReference ref = makeStaticReference(seg, pose);
        ASSERT_TRUE(ref.valid) << seg.name;
        for (Method method :
             {Method::HH, Method::EB, Method::SP, Method::SF, Method::PM, Method::PT}) {
            const SegmentSettings st{method, AlignMode::Static, BranchMode::Exact};
            const FrameSeries s = calcKinectSegmentSeries(seg, pose, 1, st, ref);
            EXPECT_LT(calcRotationAngle(s.R[0], ref.R_tp), 1e-12)
                << seg.name << " " << toString(method);
            const SegmentSettings q{method, AlignMode::Quadrant, BranchMode::Exact};
            const FrameSeries sq = calcKinectSegmentSeries(seg, pose, 1, q, ref);
            EXPECT_LE(calcRotationAngle(sq.R[0], ref.R_tp), M_PI / 4 + 1e-12) << seg.name;
            EXPECT_LT((sq.R[0].col(1) - ref.R_tp.col(1)).norm(), 1e-12);
        }
    }
}

TEST(KinectSeries, AlignedTrialInAnotherBranchStartsContinuousWithTheStatic) {
    const BodyModel m = loadThesis();
    const SegmentDef& thigh = m.segments[static_cast<size_t>(*m.findSegment("R_thigh"))];
    // Static: thigh n with nx slightly positive (HH branch 0); trial: slightly negative (branch 1).
    auto pose = test::makeKinectPose(m, false);
    const int hip = *m.findKinectIndex("RH");
    const int knee = *m.findKinectIndex("RK");
    auto withKneeX = [&](double x) {
        auto p = pose;
        p[static_cast<size_t>(knee)].x() = p[static_cast<size_t>(hip)].x() - x;
        return p;
    };
    const auto staticPose = withKneeX(-0.001);
    const auto trialPose = withKneeX(+0.001);
    const StaticReference ref = makeStaticReference(thigh, staticPose);
    ASSERT_TRUE(ref.valid);
    ASSERT_NE(calcBranch(Method::HH, ref.n),
              calcBranch(Method::HH, calcTwoPointDirection(thigh, trialPose)));
    for (BranchMode mode : {BranchMode::None, BranchMode::Thesis, BranchMode::Exact}) {
        const FrameSeries s = calcKinectSegmentSeries(thigh, trialPose, 1,
                                                      {Method::HH, AlignMode::Static, mode}, ref);
        // 2 mm over 0.42 m of thigh: the frame moves by about 0.005 rad, not by a branch jump.
        EXPECT_LT(calcRotationAngle(s.R[0], ref.R_tp), 0.01) << toString(mode);
    }
}

TEST(KinectSeries, ExactModeSeriesIsSmoothThroughAHipFlexionSweep) {
    const BodyModel m = loadThesis();
    const auto pose = test::makeKinectPose(m, false);
    const double step = 0.004;
    const int samples = 600; // about 137° of flexion
    const auto series = makeSeries(m, pose, samples, step);
    const SegmentDef& thigh = m.segments[static_cast<size_t>(*m.findSegment("R_thigh"))];
    const StaticReference ref = makeStaticReference(thigh, pose);
    for (Method method : {Method::TP, Method::HH, Method::EB, Method::SP, Method::PM, Method::PT}) {
        const FrameSeries s =
            calcKinectSegmentSeries(thigh, series, static_cast<size_t>(samples),
                                    {method, AlignMode::Static, BranchMode::Exact}, ref);
        double worst = 0.0;
        for (size_t k = 1; k < s.R.size(); ++k) {
            worst = std::max(worst, calcRotationAngle(s.R[k - 1], s.R[k]));
        }
        EXPECT_LT(worst, 2.5 * step) << toString(method);
        const FrameQuality q = summariseFlags(s.flags);
        EXPECT_EQ(q.invalid, 0);
        EXPECT_EQ(q.samples, samples);
    }
}

TEST(KinectSeries, MissingJointsGiveInvalidSamplesNotCrashes) {
    const BodyModel m = loadThesis();
    auto pose = test::makeKinectPose(m, false);
    pose[static_cast<size_t>(*m.findKinectIndex("RK"))] = Vec3::Constant(NAN);
    const SegmentDef& thigh = m.segments[static_cast<size_t>(*m.findSegment("R_thigh"))];
    for (Method method : kAllMethods) {
        const FrameSeries s = calcKinectSegmentSeries(
            thigh, pose, 1, {method, AlignMode::Static, BranchMode::Exact}, {});
        EXPECT_TRUE(s.flags[0] & kFlagInvalid) << toString(method);
        EXPECT_EQ(summariseFlags(s.flags).invalid, 1);
    }
}

// KS twist repair: a limb frame whose bone axis (ζ) swings smoothly while its twist about ζ
// turns by 2° a sample; the SDK's flips are added as twists of 60°-175° (either sign) about ζ on
// some samples. The repair must give back the smooth frames there (the twist nearest to the
// previous frame) and leave every other sample, and a smooth series, untouched.
TEST(KsTwistRepair, UndoesInjectedFlipsAndLeavesSmoothFramesAlone) {
    const int n = 101;
    std::vector<Mat3> truth;
    for (int k = 0; k < n; ++k) {
        const double swing = 0.8 * std::sin(k * 0.05);
        const Mat3 S = Eigen::AngleAxisd(swing, Vec3(1, 0, 0.3).normalized()).toRotationMatrix();
        const Mat3 T = Eigen::AngleAxisd(k * 2.0 * M_PI / 180.0, Vec3::UnitY()).toRotationMatrix();
        truth.push_back(S * T);
    }
    std::vector<Mat3> smooth = truth;
    std::vector<unsigned> flags(n, 0u);
    repairTwist(smooth, flags);
    for (int k = 0; k < n; ++k) {
        EXPECT_EQ(flags[static_cast<size_t>(k)], 0u) << k;
        EXPECT_LT((smooth[static_cast<size_t>(k)] - truth[static_cast<size_t>(k)]).norm(), 1e-12);
    }
    std::vector<Mat3> flipped = truth;
    const std::vector<std::pair<int, double>> flips = {{10, 175}, {11, 175},  {40, -90},
                                                       {41, 60},  {70, -150}, {100, 120}};
    for (const auto& [k, deg] : flips) {
        flipped[static_cast<size_t>(k)] =
            flipped[static_cast<size_t>(k)] *
            Eigen::AngleAxisd(deg * M_PI / 180.0, Vec3::UnitY()).toRotationMatrix();
    }
    flipped[55] = makeNanMatrix(); // an invalid sample is skipped
    flags.assign(n, 0u);
    repairTwist(flipped, flags);
    int repaired = 0;
    for (int k = 0; k < n; ++k) {
        const auto u = static_cast<size_t>(k);
        repaired += (flags[u] & kFlagTwistRepaired) ? 1 : 0;
        if (k == 55) {
            EXPECT_FALSE(flipped[u].allFinite());
            continue;
        }
        // A repaired frame keeps the previous frame's twist: 2° behind the truth a repaired
        // sample in a row (4° for the second of two flips in a row), never a flip.
        const double err = Eigen::AngleAxisd(truth[u].transpose() * flipped[u]).angle();
        EXPECT_LT(err * 180.0 / M_PI, 4.5) << k;
        if (flags[u] == 0u) {
            EXPECT_LT(err, 1e-9) << k; // untouched where nothing flipped
        }
    }
    EXPECT_EQ(repaired, static_cast<int>(flips.size()));
}
