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
