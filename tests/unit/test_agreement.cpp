// Agreement statistics (METHODS.md §10) against tests/fixtures/make_agreement_goldens.py
// (scipy.stats / scipy.special quantiles, numpy Bland–Altman, the two-way ANOVA ICCs with
// McGraw & Wong's intervals), and against the example of Shrout & Fleiss (1979).

#include "fixtures.h"

#include "kinframe/pipeline/agreement.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace kinframe;

namespace {
void expectRel(double got, double want, double rel, const std::string& what) {
    EXPECT_NEAR(got, want, rel * std::max(1.0, std::abs(want))) << what;
}
} // namespace

TEST(Agreement, QuantilesAndIncompleteBetaMatchScipy) {
    const auto j = test::loadFixture("agreement_goldens.json");
    size_t n = 0;
    for (const auto& r : j.at("quantiles")) {
        const std::string kind = r.at("kind");
        if (kind == "t") {
            // scipy's t.ppf is itself good to ~2e-9 here: its own t.cdf at KinFrame's quantile
            // returns p to 1e-15 where the two differ most.
            expectRel(calcStudentTQuantile(r.at("p"), r.at("df")), r.at("q"), 1e-8,
                      "t " + r.dump());
        } else if (kind == "f") {
            expectRel(calcFQuantile(r.at("p"), r.at("d1"), r.at("d2")), r.at("q"), 1e-9,
                      "F " + r.dump());
        } else {
            EXPECT_NEAR(calcIncompleteBeta(r.at("x"), r.at("a"), r.at("b")), r.at("v"), 1e-12)
                << r.dump();
        }
        ++n;
    }
    EXPECT_GT(n, 200u);
}

TEST(Agreement, BlandAltmanAndIccMatchTheGoldenScript) {
    const auto j = test::loadFixture("agreement_goldens.json");
    for (const auto& r : j.at("agreement")) {
        const std::vector<double> k = r.at("kinect"), mb = r.at("mb");
        std::vector<double> d;
        std::vector<std::vector<double>> ratings;
        for (size_t i = 0; i < k.size(); ++i) {
            d.push_back(k[i] - mb[i]);
            ratings.push_back({k[i], mb[i]});
        }
        const std::string n = std::to_string(k.size());
        const BlandAltman ba = calcBlandAltman(d);
        const auto& w = r.at("ba");
        EXPECT_EQ(ba.n, w.at("n").get<int>());
        expectRel(ba.bias, w.at("bias"), 1e-12, n + " bias");
        expectRel(ba.sd, w.at("sd"), 1e-12, n + " sd");
        expectRel(ba.loaLow, w.at("loa_low"), 1e-12, n + " loa_low");
        expectRel(ba.loaHigh, w.at("loa_high"), 1e-12, n + " loa_high");
        expectRel(ba.biasCiLow, w.at("bias_ci")[0], 1e-9, n + " bias ci");
        expectRel(ba.biasCiHigh, w.at("bias_ci")[1], 1e-9, n + " bias ci");
        expectRel(ba.loaLowCiLow, w.at("loa_low_ci")[0], 1e-9, n + " loa_low ci");
        expectRel(ba.loaLowCiHigh, w.at("loa_low_ci")[1], 1e-9, n + " loa_low ci");
        expectRel(ba.loaHighCiLow, w.at("loa_high_ci")[0], 1e-9, n + " loa_high ci");
        expectRel(ba.loaHighCiHigh, w.at("loa_high_ci")[1], 1e-9, n + " loa_high ci");
        const IccPair icc = calcIcc(ratings);
        const auto& wi = r.at("icc");
        expectRel(icc.icc21.value, wi.at("icc21")[0], 1e-12, n + " icc21");
        expectRel(icc.icc21.ciLow, wi.at("icc21")[1], 1e-8, n + " icc21 low");
        expectRel(icc.icc21.ciHigh, wi.at("icc21")[2], 1e-8, n + " icc21 high");
        expectRel(icc.icc31.value, wi.at("icc31")[0], 1e-12, n + " icc31");
        expectRel(icc.icc31.ciLow, wi.at("icc31")[1], 1e-8, n + " icc31 low");
        expectRel(icc.icc31.ciHigh, wi.at("icc31")[2], 1e-8, n + " icc31 high");
    }
}

TEST(Agreement, IccOfShroutAndFleissExample) {
    // Shrout & Fleiss (1979), Table 2: 6 targets rated by 4 judges; their Table 4 gives
    // ICC(2,1) = .29 and ICC(3,1) = .71.
    const std::vector<std::vector<double>> x = {{9, 2, 5, 8}, {6, 1, 3, 2},  {8, 4, 6, 8},
                                                {7, 1, 2, 6}, {10, 5, 6, 9}, {6, 2, 4, 7}};
    const IccPair icc = calcIcc(x);
    EXPECT_NEAR(icc.icc21.value, 0.29, 0.005);
    EXPECT_NEAR(icc.icc31.value, 0.71, 0.005);
    EXPECT_LT(icc.icc21.ciLow, icc.icc21.value);
    EXPECT_GT(icc.icc21.ciHigh, icc.icc21.value);
}

TEST(Agreement, FewerThanThreeGiveNaNNeverNumbers) {
    const std::vector<double> two = {1.0, 2.0};
    const BlandAltman ba = calcBlandAltman(two);
    EXPECT_EQ(ba.n, 2);
    EXPECT_TRUE(std::isnan(ba.bias) && std::isnan(ba.loaHighCiHigh));
    const std::vector<std::vector<double>> x = {{1, 2}, {3, 4}};
    EXPECT_TRUE(std::isnan(calcIcc(x).icc21.value));
    const std::vector<std::vector<double>> bad = {{1, 2}, {3, NAN}, {5, 6}};
    EXPECT_TRUE(std::isnan(calcIcc(bad).icc31.value));
}

// An ICC of two raters lies in [−1, 1], and so does its interval: ICC(A,1)'s lower bound left it
// where the raters disagree strongly (the Agreement tab printed intervals below −1).
TEST(Agreement, IccIntervalsStayWithinTheirRange) {
    std::mt19937 rng(40);
    std::normal_distribution<double> noise(0.0, 1.0);
    int strongDisagreement = 0;
    for (int set = 0; set < 200; ++set) {
        const int n = 3 + set % 8;
        std::vector<std::vector<double>> x;
        for (int i = 0; i < n; ++i) {
            const double truth = 10.0 * noise(rng);
            // The second rater reads the opposite, offset, with noise.
            x.push_back({truth, -truth + 30.0 + 2.0 * noise(rng)});
        }
        const IccPair icc = calcIcc(x);
        for (const Icc* c : {&icc.icc21, &icc.icc31}) {
            ASSERT_TRUE(std::isfinite(c->value));
            EXPECT_GE(c->ciLow, -1.0) << "set " << set;
            EXPECT_LE(c->ciHigh, 1.0) << "set " << set;
            EXPECT_LE(c->ciLow, c->ciHigh + 1e-9) << "set " << set;
        }
        strongDisagreement += icc.icc21.value < -0.5 ? 1 : 0;
    }
    EXPECT_GT(strongDisagreement, 10);
}
