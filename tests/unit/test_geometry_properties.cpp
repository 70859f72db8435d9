// Properties of the geometry that follow from theory (METHODS.md §4, §6).

#include "kinframe/geometry/correction.h"
#include "kinframe/geometry/euler.h"
#include "kinframe/geometry/fit.h"
#include "kinframe/geometry/methods.h"

#include <Eigen/SVD>
#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace kinframe;

namespace {

// A fixed, portable generator: the test's vectors are the same on every machine.
struct SplitMix {
    uint64_t s;
    uint64_t next() {
        uint64_t z = (s += 0x9E3779B97F4A7C15ull);
        z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
        z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
        return z ^ (z >> 31);
    }
    double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
    Vec3 unitVector() {
        // Marsaglia's method on the sphere.
        while (true) {
            const double a = 2 * uniform() - 1;
            const double b = 2 * uniform() - 1;
            const double s2 = a * a + b * b;
            if (s2 < 1.0 && s2 > 0.0) {
                const double r = 2 * std::sqrt(1 - s2);
                return Vec3(a * r, b * r, 1 - 2 * s2);
            }
        }
    }
};

double orthonormalityError(const Mat3& R) {
    return (R.transpose() * R - Mat3::Identity()).cwiseAbs().maxCoeff();
}

std::vector<Vec3> boundaryVectors() {
    const double s2 = 1 / std::sqrt(2.0);
    const double s3 = 1 / std::sqrt(3.0);
    std::vector<Vec3> v = {
        {0, 1, 0},       {0, -1, 0},        {0, 0, 1},         {0, 0, -1},
        {1, 0, 0},       {-1, 0, 0},        {0, s2, s2},       {0, -s2, -s2},
        {s2, s2, 0},     {-s2, s2, 0},      {s2, -s2, 0},      {-s2, -s2, 0},
        {s3, s3, s3},    {-s3, s3, s3},     {s3, -s3, -s3},    {0.6, 0.0, 0.8},
        {0.0, 0.6, 0.8}, {0.48, 0.6, 0.64}, {0.6, 0.48, 0.64}, {0.6, 0.6, std::sqrt(0.28)},
        {1e-300, 1, 0},  {-1e-300, 1, 0},   {0, 1, 1e-300},    {1e-7, 1e-7, 1}};
    for (auto& x : v) {
        x.normalize();
    }
    return v;
}

const Method kFormulaMethods[] = {Method::HH, Method::EB, Method::SP, Method::SF, Method::PM};
int branchCount(Method m) {
    return m == Method::PM ? 6 : (m == Method::SF ? 1 : 2);
}

} // namespace

TEST(MethodProperties, OrthonormalRightHandedFor100kRandomVectors) {
    SplitMix rng{42};
    std::vector<Vec3> ns = boundaryVectors();
    for (int i = 0; i < 100000; ++i) {
        ns.push_back(rng.unitVector());
    }
    for (Method m : kFormulaMethods) {
        double worstOrtho = 0.0;
        double worstDet = 0.0;
        double worstPerp = 0.0;
        int singular = 0;
        for (const Vec3& n : ns) {
            const TwoPoint tp = calcTwoPoint(m, n);
            if (!tp.valid) {
                ASSERT_EQ(m, Method::SF) << "only SF may be singular, n=" << n.transpose();
                ASSERT_LT(std::hypot(n.x(), n.y()), 1e-6);
                ++singular;
                continue;
            }
            const Mat3 R = makeTwoPointFrame(n, tp.t);
            worstOrtho = std::max(worstOrtho, orthonormalityError(R));
            worstDet = std::max(worstDet, std::abs(R.determinant() - 1.0));
            worstPerp = std::max({worstPerp, std::abs(tp.t.dot(n)), std::abs(tp.b.dot(n)),
                                  std::abs(tp.t.dot(tp.b)), std::abs(tp.b.norm() - 1.0)});
        }
        EXPECT_LT(worstOrtho, 1e-12) << toString(m);
        EXPECT_LT(worstDet, 1e-12) << toString(m);
        EXPECT_LT(worstPerp, 1e-12) << toString(m) << " (t, b, n orthonormal)";
        if (m == Method::SF) {
            EXPECT_GT(singular, 0) << "the poles are in the boundary set";
        }
    }
}

TEST(MethodProperties, EveryBranchFormulaIsValidAtItsBoundaries) {
    // At a boundary both neighbouring branches are valid bases for the same n (§4.3).
    for (Method m : kFormulaMethods) {
        for (const Vec3& n : boundaryVectors()) {
            for (int b = 0; b < branchCount(m); ++b) {
                const TwoPoint tp = calcTwoPointInBranch(m, n, b);
                if (!tp.valid) {
                    continue; // a formula's own singularity lies inside the other branch
                }
                const Mat3 R = makeTwoPointFrame(n, tp.t);
                if (!R.allFinite()) {
                    continue;
                }
                EXPECT_LT(orthonormalityError(R), 1e-12) << toString(m) << " branch " << b;
                EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
            }
        }
    }
}

TEST(MethodProperties, BranchesAreTheDocumentedCases) {
    EXPECT_EQ(calcBranch(Method::HH, Vec3(0, 1, 0)), 0); // nx = 0 → branch 0
    EXPECT_EQ(calcBranch(Method::HH, Vec3(-1e-9, 1, 0).normalized()), 1);
    EXPECT_EQ(calcBranch(Method::EB, Vec3(0.6, 0.6, std::sqrt(0.28))), 0); // |nx| = |ny|
    EXPECT_EQ(calcBranch(Method::EB, Vec3(0.5, 0.6, std::sqrt(0.39))), 1);
    EXPECT_EQ(calcBranch(Method::SP, Vec3(0, -1, 0)), 0); // nx·ny = 0
    EXPECT_EQ(calcBranch(Method::SP, Vec3(0.6, -0.8, 0)), 1);
    // PM: median component, ties to the lowest index; branch 2k + (n_k < 0).
    EXPECT_EQ(calcBranch(Method::PM, Vec3(0.48, 0.6, 0.64)), 2);
    EXPECT_EQ(calcBranch(Method::PM, Vec3(0.6, 0.6, std::sqrt(0.28))), 0);
    EXPECT_EQ(calcBranch(Method::PM, Vec3(-0.6, 0.0, 0.8)), 2);
    EXPECT_EQ(calcBranch(Method::PM, Vec3(0.6, -0.48, -0.64)), 3);
}

TEST(MethodProperties, ThreePointFlagsIllConditionedAndInvalidInput) {
    const auto good = calcThreePoint(Vec3(0, 1, 0), Vec3(1, 0, 0), ThreePointKind::Eta, 1.0);
    ASSERT_TRUE(good.valid);
    EXPECT_NEAR(good.conditioning, 1.0, 1e-15);
    EXPECT_LT(orthonormalityError(good.R), 1e-15);
    EXPECT_NEAR(good.R.determinant(), 1.0, 1e-15);
    const auto nearlyParallel =
        calcThreePoint(Vec3(0, 1, 0), Vec3(0.01, 1, 0), ThreePointKind::Xi, -1.0);
    ASSERT_TRUE(nearlyParallel.valid);
    EXPECT_LT(nearlyParallel.conditioning, kIllConditioned);
    const auto zero = calcThreePoint(Vec3(0, 0, 0), Vec3(1, 0, 0), ThreePointKind::Eta, 1.0);
    EXPECT_FALSE(zero.valid);
    EXPECT_TRUE(zero.R.hasNaN());
    const auto nan = calcThreePoint(Vec3(NAN, 1, 0), Vec3(1, 0, 0), ThreePointKind::Eta, 1.0);
    EXPECT_FALSE(nan.valid);
    const auto parallel = calcThreePoint(Vec3(0, 1, 0), Vec3(0, 2, 0), ThreePointKind::Eta, 1.0);
    EXPECT_FALSE(parallel.valid);
}

namespace {
// n sweeping slowly across a method's branch boundaries: a circle tilted out of the xy-plane.
std::vector<Vec3> slowSweep(int samples, double& stepRad) {
    std::vector<Vec3> n;
    for (int k = 0; k < samples; ++k) {
        const double a = 2 * M_PI * k / samples;
        n.push_back(Vec3(std::cos(a), std::sin(a), 0.3).normalized());
    }
    stepRad = std::acos(std::clamp(n[0].dot(n[1]), -1.0, 1.0));
    return n;
}

double largestStep(const FrameSeries& s) {
    double worst = 0.0;
    for (size_t k = 1; k < s.R.size(); ++k) {
        worst = std::max(worst, calcRotationAngle(s.R[k - 1], s.R[k]));
    }
    return worst;
}
} // namespace

TEST(BranchCorrection, ExactRemovesEveryJumpAndNoneShowsThem) {
    double step = 0.0;
    const auto n = slowSweep(2000, step);
    for (Method m : {Method::HH, Method::EB, Method::SP, Method::PM}) {
        const FrameSeries exact = calcTwoPointSeries(m, n, BranchMode::Exact);
        const FrameSeries none = calcTwoPointSeries(m, n, BranchMode::None);
        int switches = 0;
        for (unsigned f : none.flags) {
            switches += (f & kFlagBranchSwitch) ? 1 : 0;
        }
        ASSERT_GT(switches, 0) << toString(m) << ": the sweep must cross a branch boundary";
        EXPECT_LT(largestStep(exact), 2.0 * step) << toString(m);
        EXPECT_GT(largestStep(none), 10.0 * step) << toString(m) << ": none must show the jump";
        // Every corrected frame still has ζ = n.
        for (size_t k = 0; k < n.size(); ++k) {
            ASSERT_LT((exact.R[k].col(1) - n[k]).norm(), 1e-12);
            ASSERT_LT(orthonormalityError(exact.R[k]), 1e-12);
        }
    }
}

TEST(BranchCorrection, ThesisModeHoldsTheFrameAtTheSwitch) {
    double step = 0.0;
    const auto n = slowSweep(500, step);
    const FrameSeries thesis = calcTwoPointSeries(Method::HH, n, BranchMode::Thesis);
    for (size_t k = 1; k < n.size(); ++k) {
        if (thesis.flags[k] & kFlagBranchSwitch) {
            EXPECT_LT(calcRotationAngle(thesis.R[k - 1], thesis.R[k]), 1e-12); // C(k) = C(k−1)
        }
    }
}

TEST(BranchCorrection, InvalidSamplesAndSphericalPoles) {
    std::vector<Vec3> n = {Vec3(0, 1, 0), Vec3(NAN, 0, 0),
                           Vec3(0, 0, 0), Vec3(0.1, 0.2, 0.9).normalized(),
                           Vec3(0, 0, 1), Vec3(0, 1, 0)};
    const FrameSeries hh = calcTwoPointSeries(Method::HH, n, BranchMode::Exact);
    EXPECT_TRUE(hh.flags[1] & kFlagInvalid);
    EXPECT_TRUE(hh.flags[2] & kFlagInvalid);
    EXPECT_TRUE(hh.R[1].hasNaN());
    EXPECT_TRUE(hh.R[0].allFinite());
    const FrameSeries sf = calcTwoPointSeries(Method::SF, n, BranchMode::Exact);
    EXPECT_TRUE(sf.flags[4] & kFlagHeld);
    EXPECT_LT((sf.R[4] - sf.R[3]).norm(), 1e-15); // the previous sample's frame
    const std::vector<Vec3> pole = {Vec3(0, 0, 1)};
    EXPECT_TRUE(calcTwoPointSeries(Method::SF, pole, BranchMode::Exact).flags[0] & kFlagInvalid);
}

TEST(ParallelTransport, HasNoTwistAboutAFixedAxis) {
    // With n constant, transport keeps the frame constant; with n turning in a plane, η stays
    // in that plane (no twist about n).
    std::vector<Vec3> n;
    for (int k = 0; k < 100; ++k) {
        const double a = 0.01 * k;
        n.push_back(Vec3(std::sin(a), std::cos(a), 0.0));
    }
    Mat3 R0;
    R0.col(1) = n[0];
    R0.col(0) = Vec3(0, 0, 1);
    R0.col(2) = R0.col(0).cross(n[0]);
    const FrameSeries pt = calcParallelTransport(n, R0);
    for (size_t k = 0; k < n.size(); ++k) {
        EXPECT_LT((pt.R[k].col(0) - Vec3(0, 0, 1)).norm(), 1e-12);
        EXPECT_NEAR(pt.R[k].determinant(), 1.0, 1e-12);
    }
}

TEST(Euler, EverySequenceRoundTripsAwayFromGimbalLock) {
    SplitMix rng{7};
    for (const auto& seq : makeAllEulerSequences()) {
        for (int i = 0; i < 2000; ++i) {
            std::array<double, 3> a{};
            a[0] = (2 * rng.uniform() - 1) * M_PI * 0.999;
            a[2] = (2 * rng.uniform() - 1) * M_PI * 0.999;
            a[1] = seq.isProperEuler() ? 0.01 + rng.uniform() * (M_PI - 0.02)
                                       : (2 * rng.uniform() - 1) * (M_PI / 2 - 0.01);
            const Mat3 R = composeEuler(a, seq);
            const EulerAngles e = decomposeEuler(R, seq);
            EXPECT_FALSE(e.gimbal);
            for (size_t k = 0; k < 3; ++k) {
                ASSERT_NEAR(e.angles[k], a[k], 1e-9) << seq.name();
            }
            ASSERT_LT((composeEuler(e.angles, seq) - R).cwiseAbs().maxCoeff(), 1e-12);
        }
    }
}

TEST(Euler, GimbalLockIsFlaggedAndStillRecomposes) {
    for (const auto& seq : makeAllEulerSequences()) {
        const double lock = seq.isProperEuler() ? 0.0 : M_PI / 2;
        for (double sign : {1.0, -1.0}) {
            const std::array<double, 3> a{
                0.4, seq.isProperEuler() ? (sign > 0 ? 0.0 : M_PI) : sign * lock, 0.3};
            const Mat3 R = composeEuler(a, seq);
            const EulerAngles e = decomposeEuler(R, seq);
            EXPECT_TRUE(e.gimbal) << seq.name();
            EXPECT_EQ(e.angles[2], 0.0);
            EXPECT_LT((composeEuler(e.angles, seq) - R).cwiseAbs().maxCoeff(), 1e-9) << seq.name();
        }
    }
}

// gimbal_samples counts a zone, not only the exact lock: a middle angle within 15° of the
// singularity is near gimbal lock (UI-PRMD's m09 shoulder at η ≈ −76…−80° in ZXY counted 0
// with the 1e-6 threshold alone); the decomposition is the same on both sides of the zone.
TEST(Euler, TheZoneNearGimbalLockIsFlaggedWithoutChangingTheAngles) {
    for (const auto& seq : makeAllEulerSequences()) {
        const double lock = seq.isProperEuler() ? 0.0 : M_PI / 2;
        for (const double deg : {5.0, 14.0, 16.0, 30.0}) {
            const double mid = seq.isProperEuler() ? deg * M_PI / 180.0 : lock - deg * M_PI / 180.0;
            const std::array<double, 3> a{0.4, mid, 0.3};
            const EulerAngles e = decomposeEuler(composeEuler(a, seq), seq);
            EXPECT_EQ(e.nearGimbal, deg < kGimbalZoneDeg) << seq.name() << " " << deg;
            EXPECT_FALSE(e.gimbal);
            for (size_t k = 0; k < 3; ++k) {
                EXPECT_NEAR(e.angles[k], a[k], 1e-9) << seq.name() << " " << deg;
            }
        }
    }
}

TEST(Euler, ZyxIsTheSeedsEquation18AndReportsPerAxis) {
    const auto seq = findEulerSequence("ZYX").value();
    const Mat3 R = composeEuler({0.3, -0.2, 0.1}, seq);
    EXPECT_NEAR(-std::asin(R(2, 0)), -0.2, 1e-15);
    EXPECT_NEAR(std::atan2(R(2, 1), R(2, 2)), 0.1, 1e-15);
    EXPECT_NEAR(std::atan2(R(1, 0), R(0, 0)), 0.3, 1e-15);
    const auto perAxis = reportPerAxis(decomposeEuler(R, seq), seq);
    EXPECT_NEAR(perAxis[0], 0.3, 1e-15);  // about ξ (z): flexion/extension
    EXPECT_NEAR(perAxis[1], -0.2, 1e-15); // about ζ (y)
    EXPECT_NEAR(perAxis[2], 0.1, 1e-15);  // about η (x)
    EXPECT_FALSE(findEulerSequence("XXY").has_value());
    EXPECT_FALSE(findEulerSequence("ABC").has_value());
    EXPECT_TRUE(findEulerSequence("zxz").has_value());
}

TEST(Euler, UnwrapMatchesNumpyOnHandComputedCases) {
    // numpy.unwrap([0, 3, -3, -0.1, 3.1]) = [0, 3, 3.2832, 6.1832, 3.1]
    std::vector<double> p = {0.0, 3.0, -3.0, -0.1, 3.1};
    unwrapInPlace(p);
    EXPECT_NEAR(p[2], -3.0 + 2 * M_PI, 1e-15);
    EXPECT_NEAR(p[3], -0.1 + 2 * M_PI, 1e-15);
    EXPECT_NEAR(p[4], 3.1, 1e-15);
    std::vector<double> q = {0.0, 7.0}; // jump of more than 2π
    unwrapInPlace(q);
    EXPECT_NEAR(q[1], 7.0 - 2 * M_PI, 1e-15);
}

TEST(RigidFit, RecoversAKnownMotionWithAndWithoutScale) {
    const Mat3 R = composeEuler({0.3, 0.5, -0.7}, findEulerSequence("ZYX").value());
    const Vec3 t(0.1, -0.2, 1.5);
    std::vector<Vec3> src = {{0, 0, 0}, {0.1, 0, 0}, {0, 0.08, 0}, {0.02, 0.03, 0.07}};
    std::vector<Vec3> tgt;
    for (const auto& p : src) {
        tgt.push_back(1.25 * R * p + t);
    }
    const RigidFit s = calcRigidFit(src, tgt, true);
    ASSERT_TRUE(s.valid);
    EXPECT_NEAR(s.scale, 1.25, 1e-12);
    EXPECT_LT((s.R - R).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT(s.rms, 1e-12);
    // One missing marker (NaN) still leaves three.
    src[1] = Vec3::Constant(NAN);
    for (auto& p : tgt) {
        p = (p - t) / 1.25 + t;
    }
    const RigidFit r = calcRigidFit(src, tgt);
    ASSERT_TRUE(r.valid);
    EXPECT_LT((r.R - R).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((r.t - t).norm(), 1e-12);
    // Collinear points do not determine a rotation.
    std::vector<Vec3> line = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
    EXPECT_FALSE(calcRigidFit(line, line).valid);
}

TEST(RotationMean, IsARotationAndFixesReflections) {
    const Mat3 a = makeAxisRotation(2, 0.1);
    const Mat3 b = makeAxisRotation(2, -0.1);
    const std::vector<Mat3> rs = {a, b};
    const Mat3 m = calcMeanRotation(rs);
    EXPECT_LT((m - Mat3::Identity()).cwiseAbs().maxCoeff(), 1e-15);
    Mat3 reflect = Mat3::Identity();
    reflect(2, 2) = -1;
    EXPECT_NEAR(projectToRotation(reflect).determinant(), 1.0, 1e-15);
}

// The nearest rotation equals the SVD's U·diag(1, 1, det(U Vᵀ))·Vᵀ, computed here with Eigen's
// divide-and-conquer SVD (not the Jacobi SVD nor the Newton iteration KinFrame uses), for
// near-rotations (what resampled Kinect frames are), far-from-orthogonal and badly conditioned
// matrices with det > 0, scaled ones, and det < 0 (a reflection to undo).
TEST(RotationMean, NearestRotationEqualsTheSvdProjection) {
    auto svdProjection = [](const Mat3& M) {
        Eigen::BDCSVD<Mat3> svd(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
        Mat3 D = Mat3::Identity();
        D(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1.0 : 1.0;
        return Mat3(svd.matrixU() * D * svd.matrixV().transpose());
    };
    std::mt19937 rng(7);
    std::normal_distribution<double> n01(0.0, 1.0);
    auto randomRotation = [&] {
        return Mat3(
            Eigen::AngleAxisd(3.0 * n01(rng), Vec3(n01(rng), n01(rng), n01(rng)).normalized())
                .toRotationMatrix());
    };
    auto noise = [&](double s) {
        Mat3 E;
        for (int k = 0; k < 9; ++k) {
            E(k / 3, k % 3) = s * n01(rng);
        }
        return E;
    };
    int cases = 0;
    for (int i = 0; i < 2000; ++i) {
        const Mat3 R = randomRotation();
        Mat3 Ms[] = {R + noise(1e-3), R + noise(0.3), 40.0 * (R + noise(0.1)), R * noise(1.0),
                     // nearly singular: one direction squashed to 1e-5
                     R * Vec3(1.0, 1.0, 1e-5).asDiagonal() * randomRotation()};
        for (const Mat3& M : Ms) {
            const Mat3 got = projectToRotation(M);
            const Mat3 want = svdProjection(M);
            ASSERT_LT((got - want).cwiseAbs().maxCoeff(), 1e-10) << M;
            EXPECT_NEAR(got.determinant(), 1.0, 1e-12);
            EXPECT_LT((got.transpose() * got - Mat3::Identity()).cwiseAbs().maxCoeff(), 1e-12);
            ++cases;
        }
    }
    EXPECT_EQ(cases, 10000);
}
