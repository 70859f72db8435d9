// PW, the switching method (docs/METHODS.md §14), and the joint limits file (§16).

#include "anatomical_pose.h"
#include "kinframe/model/joint_limits.h"
#include "kinframe/model/segment_frames.h"
#include "kinframe/util/files.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <set>

using namespace kinframe;

namespace {

double angleBetween(const Mat3& a, const Mat3& b) {
    const double c = ((a.transpose() * b).trace() - 1.0) / 2.0;
    return std::acos(std::clamp(c, -1.0, 1.0)) * 180.0 / M_PI;
}

// The right knee flexed 60°, straightened through 0 at the middle, flexed again: the leg's TP
// frame (auxiliary vector hip − knee) is ill-conditioned around the middle.
std::vector<Vec3> makeKneeSeries(const BodyModel& m, double sign) {
    const auto pose = test::makeKinectPose(m, true);
    const auto knee = static_cast<size_t>(*m.findKinectIndex("RK"));
    const auto ankle = static_cast<size_t>(*m.findKinectIndex("RA"));
    const auto foot = static_cast<size_t>(*m.findKinectIndex("RF"));
    std::vector<Vec3> out;
    for (int k = 0; k < 101; ++k) {
        const double theta = sign * 60.0 * (1.0 - std::sin(M_PI * k / 100.0)) * M_PI / 180.0;
        const Mat3 Q = makeAxisRotation(0, theta);
        std::vector<Vec3> p = pose;
        p[ankle] = pose[knee] + Q * (pose[ankle] - pose[knee]);
        p[foot] = pose[knee] + Q * (pose[foot] - pose[knee]);
        out.insert(out.end(), p.begin(), p.end());
    }
    return out;
}

} // namespace

TEST(Switching, PwHandsOverBetweenTpAndTheTwoPointFrameWithoutAJump) {
    const BodyModel m = std::move(loadBodyModel(getDefaultModelsDir(), "thesis")).value();
    const SegmentDef* leg = nullptr;
    for (const auto& s : m.segments) {
        leg = s.name == "R_leg" ? &s : leg;
    }
    ASSERT_NE(leg, nullptr);
    // The flexion whose middle is straight: TP well conditioned at the ends, not in the middle.
    std::vector<Vec3> joints;
    for (double sign : {1.0, -1.0}) {
        joints = makeKneeSeries(m, sign);
        auto cond = [&](size_t k) {
            const auto s = std::span<const Vec3>(joints).subspan(k * 25, 25);
            return calcThreePoint(leg->kinect.zeta.calc(s), leg->kinect.a.calc(s), leg->kinect.kind,
                                  leg->kinect.s)
                .conditioning;
        };
        if (cond(0) > kPwTpTake && cond(50) < kPwTpLeave) {
            break;
        }
    }
    const StaticReference ref =
        makeStaticReference(*leg, std::span<const Vec3>(joints).subspan(0, 25));
    ASSERT_TRUE(ref.valid);
    FrameSeries pw;
    const std::vector<Method> chosen = calcSwitchingSeries(*leg, joints, 101, ref, pw);
    ASSERT_EQ(pw.R.size(), 101u);
    const std::set<Method> used(chosen.begin(), chosen.end());
    EXPECT_TRUE(used.count(Method::TP) == 1 && used.size() >= 2) << "PW must switch here";
    const FrameQuality q = summariseFlags(pw.flags);
    EXPECT_GE(q.methodSwitches, 2); // away from TP and back
    EXPECT_EQ(q.invalid, 0);
    EXPECT_EQ(chosen.front(), Method::TP);
    EXPECT_EQ(chosen.back(), Method::TP);

    // The candidates' own frames, as PW computes them.
    const FrameSeries tp = calcKinectSegmentSeries(*leg, joints, 101, {Method::TP}, ref);
    const FrameSeries eb = calcKinectSegmentSeries(
        *leg, joints, 101, {Method::EB, AlignMode::Static, BranchMode::Exact}, ref);
    const FrameSeries hh = calcKinectSegmentSeries(
        *leg, joints, 101, {Method::HH, AlignMode::Static, BranchMode::Exact}, ref);
    // The frames PW switches between differ where it switches: a hard switch would jump.
    double gap = 0;
    for (size_t k = 0; k < 101; ++k) {
        if ((pw.flags[k] & kFlagMethodSwitch) != 0) {
            gap = std::max(gap, angleBetween(tp.R[k], chosen[k] == Method::HH ? hh.R[k] : eb.R[k]));
        }
    }
    ASSERT_GT(gap, 3.0) << "the test needs candidates that disagree at the switch";
    // Each step of PW: at most the candidates' own step plus the gap's share of one hand-over
    // sample (the slerp weight moves by 1/(w+1) per sample).
    double worstExcess = -INFINITY;
    for (size_t k = 1; k < 101; ++k) {
        double own = 0;
        for (const FrameSeries* c : {&tp, &eb, &hh}) {
            if (c->R[k].allFinite() && c->R[k - 1].allFinite()) {
                own = std::max(own, angleBetween(c->R[k - 1], c->R[k]));
            }
        }
        const double step = angleBetween(pw.R[k - 1], pw.R[k]);
        worstExcess = std::max(worstExcess, step - own);
        EXPECT_LE(step, own + gap / static_cast<double>(kPwHandOver + 1) + 1e-6) << "sample " << k;
    }
    std::printf("largest gap at a switch %.2f°, largest step beyond the candidates' own %.2f°\n",
                gap, worstExcess);
    // Where TP is well conditioned and no hand-over runs, PW is TP.
    EXPECT_LT(angleBetween(pw.R[0], tp.R[0]), 1e-9);
    EXPECT_LT(angleBetween(pw.R[100], tp.R[100]), 1e-9);
}

TEST(JointLimits, TheFileNamesItsSourceAndBoundsEveryJointOfTheBody) {
    std::string error;
    const auto limits = getDefaultJointLimits(&error);
    ASSERT_NE(limits, nullptr) << error;
    EXPECT_NE(limits->source.find("American Academy of Orthopaedic Surgeons"), std::string::npos);
    EXPECT_DOUBLE_EQ(limits->toleranceDeg, 10.0);
    const BodyModel m = std::move(loadBodyModel(getDefaultModelsDir(), "thesis")).value();
    for (const auto& j : m.joints) {
        ASSERT_EQ(limits->joints.count(j.name), 1u) << j.name;
        const auto& axes = limits->joints.at(j.name);
        EXPECT_TRUE(std::isfinite(axes[0].min) && std::isfinite(axes[0].max))
            << j.name << ": flexion/extension is bounded for every joint";
        for (const auto& a : axes) {
            EXPECT_LT(a.min, a.max) << j.name;
        }
    }
    // Published values in KinFrame's signs: knee flexion negative to 135°, hip flexion positive
    // to 120°, right hip abduction negative to 45°, left positive.
    EXPECT_DOUBLE_EQ(limits->joints.at("R_knee")[0].min, -135.0);
    EXPECT_DOUBLE_EQ(limits->joints.at("R_hip")[0].max, 120.0);
    EXPECT_DOUBLE_EQ(limits->joints.at("R_hip")[2].min, -45.0);
    EXPECT_DOUBLE_EQ(limits->joints.at("L_hip")[2].max, 45.0);
    // Counting, with the tolerance and wrapping: knee flexion of 140° is possible (−140), a
    // hyperextension of 15° is not; −237° is 123° of shoulder flexion.
    const std::vector<double> knee = {-140.0, -146.0, 9.0, 15.0, NAN};
    EXPECT_EQ(limits->countOutside("R_knee", 0, knee), 2);
    const std::vector<double> shoulder = {-237.0, 200.0, -71.0};
    // −237 wraps to 123 (inside); 200 wraps to −160 and −71 < −60 − 10 (both outside).
    EXPECT_EQ(limits->countOutside("R_shoulder", 0, shoulder), 2);
    EXPECT_EQ(limits->countOutside("R_elbow", 1, shoulder), 0); // forearm twist: unbounded
    std::vector<double> clamped = {-146.0, 15.0, -60.0};
    limits->clamp("R_knee", 0, clamped);
    EXPECT_EQ(clamped, (std::vector<double>{-145.0, 10.0, -60.0}));
}

TEST(JointLimits, ABadFileIsAClearError) {
    const std::string path = std::string(KINFRAME_TEST_TEMP) + "/bad_limits.json";
    ASSERT_TRUE(
        util::writeFileAtomically(
            path, R"({"source": "x", "tolerance_deg": 5, "joints": {"R_knee": {"xi": [0, -10]}}})")
            .ok());
    auto l = loadJointLimits(path);
    ASSERT_FALSE(l.ok());
    EXPECT_NE(l.error().str().find("joints.R_knee.xi"), std::string::npos) << l.error().str();
    EXPECT_NE(l.error().str().find("bad_limits.json"), std::string::npos);
}
