// Geometry against the independent numpy/scipy implementation in
// tests/fixtures/make_geometry_goldens.py (METHODS.md §4, §5, §6).

#include "fixtures.h"
#include "kinframe/geometry/correction.h"
#include "kinframe/geometry/euler.h"
#include "kinframe/geometry/fit.h"
#include "kinframe/geometry/methods.h"

#include <gtest/gtest.h>

using namespace kinframe;
using test::maxAbsDiff;
using test::toMat3;
using test::toVec3;

namespace {
const nlohmann::json& goldens() {
    static const nlohmann::json j = test::loadFixture("geometry_goldens.json");
    return j;
}
constexpr double kTol = 1e-12;
} // namespace

TEST(GeometryGoldens, TwoPointMethodsMatchNumpy) {
    for (const auto& [name, rows] : goldens().at("two_point").items()) {
        const Method m = findMethod(name).value();
        ASSERT_GT(rows.size(), 200u);
        for (const auto& row : rows) {
            const Vec3 n = toVec3(row.at("n"));
            const TwoPoint tp = calcTwoPoint(m, n);
            ASSERT_TRUE(tp.valid) << name;
            EXPECT_EQ(tp.branch, row.at("branch").get<int>()) << name << " n=" << n.transpose();
            EXPECT_LT(maxAbsDiff(tp.t, toVec3(row.at("t"))), kTol)
                << name << " n=" << n.transpose();
            EXPECT_LT(maxAbsDiff(tp.b, toVec3(row.at("b"))), kTol)
                << name << " n=" << n.transpose();
            EXPECT_LT(maxAbsDiff(makeTwoPointFrame(n, tp.t), toMat3(row.at("R"))), kTol) << name;
        }
    }
}

TEST(GeometryGoldens, ThreePointMatchesNumpy) {
    for (const auto& row : goldens().at("three_point")) {
        const auto kind = row.at("kind") == "eta" ? ThreePointKind::Eta : ThreePointKind::Xi;
        const auto f = calcThreePoint(toVec3(row.at("zeta")), toVec3(row.at("a")), kind,
                                      row.at("s").get<double>());
        ASSERT_TRUE(f.valid);
        EXPECT_LT(maxAbsDiff(f.R, toMat3(row.at("R"))), kTol);
        EXPECT_NEAR(f.conditioning, row.at("conditioning").get<double>(), kTol);
    }
}

TEST(GeometryGoldens, EulerMatchesScipyInAllTwelveSequences) {
    const auto& seqs = goldens().at("euler_sequences");
    ASSERT_EQ(seqs.size(), 12u);
    for (const auto& row : goldens().at("euler")) {
        const Mat3 R = toMat3(row.at("R"));
        for (const auto& s : seqs) {
            const auto seq = findEulerSequence(s.get<std::string>()).value();
            const auto e = decomposeEuler(R, seq);
            const auto& want = row.at("angles").at(s.get<std::string>());
            EXPECT_FALSE(e.gimbal);
            for (size_t i = 0; i < 3; ++i) {
                EXPECT_NEAR(e.angles[i], want.at(i).get<double>(), 1e-12) << seq.name();
            }
        }
    }
}

TEST(GeometryGoldens, BranchCorrectionSeriesMatchNumpy) {
    const auto& s = goldens().at("series");
    std::vector<Vec3> n;
    for (const auto& v : s.at("n")) {
        n.push_back(toVec3(v));
    }
    for (const auto& [key, frames] : s.at("series").items()) {
        const auto slash = key.find('/');
        const Method m = findMethod(key.substr(0, slash)).value();
        const BranchMode mode = findBranchMode(key.substr(slash + 1)).value();
        const FrameSeries out = calcTwoPointSeries(m, n, mode);
        ASSERT_EQ(out.R.size(), frames.size());
        double worst = 0.0;
        for (size_t k = 0; k < frames.size(); ++k) {
            worst = std::max(worst, maxAbsDiff(out.R[k], toMat3(frames[k])));
        }
        EXPECT_LT(worst, 1e-12) << key;
    }
    const TwoPoint eb0 = calcTwoPoint(Method::EB, n.front());
    const FrameSeries pt = calcParallelTransport(n, makeTwoPointFrame(n.front(), eb0.t));
    double worst = 0.0;
    for (size_t k = 0; k < n.size(); ++k) {
        worst = std::max(worst, maxAbsDiff(pt.R[k], toMat3(s.at("PT")[k])));
    }
    EXPECT_LT(worst, 1e-12);
}

TEST(GeometryGoldens, StaticAndQuadrantAlignmentMatchNumpy) {
    for (const auto& row : goldens().at("alignment")) {
        const Mat3 R = toMat3(row.at("R"));
        const Mat3 Rtp = toMat3(row.at("R_tp"));
        EXPECT_LT(maxAbsDiff(calcAlignment(AlignMode::Static, R, Rtp), toMat3(row.at("static"))),
                  kTol);
        EXPECT_LT(
            maxAbsDiff(calcAlignment(AlignMode::Quadrant, R, Rtp), toMat3(row.at("quadrant"))),
            kTol);
        // Static alignment recovers the TP frame exactly when both share ζ.
        EXPECT_LT(maxAbsDiff(R * calcAlignment(AlignMode::Static, R, Rtp), Rtp), 1e-12);
    }
}

TEST(GeometryGoldens, RotationMeanAndRigidFitMatchNumpyAndScipy) {
    for (const auto& row : goldens().at("fit")) {
        std::vector<Mat3> rs;
        for (const auto& r : row.at("rotations")) {
            rs.push_back(toMat3(r));
        }
        EXPECT_LT(maxAbsDiff(calcMeanRotation(rs), toMat3(row.at("mean"))), kTol);
        std::vector<Vec3> src;
        std::vector<Vec3> tgt;
        for (const auto& p : row.at("source")) {
            src.push_back(toVec3(p));
        }
        for (const auto& p : row.at("target")) {
            tgt.push_back(toVec3(p));
        }
        const RigidFit fit = calcRigidFit(src, tgt);
        ASSERT_TRUE(fit.valid);
        // scipy's align_vectors solves the same problem by another algorithm (Markley's SVD).
        EXPECT_LT(maxAbsDiff(fit.R, toMat3(row.at("fit_R"))), 1e-10);
        EXPECT_LT(maxAbsDiff(fit.t, toVec3(row.at("fit_t"))), 1e-10);
    }
}
