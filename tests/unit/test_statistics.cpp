// Statistics of METHODS.md §8 against numpy and hand-computed cases.

#include "fixtures.h"
#include "kinframe/pipeline/statistics.h"
#include "kinframe/signal/correlation.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <span>
#include <vector>

using namespace kinframe;

TEST(Statistics, PearsonAndRmseMatchNumpy) {
    // Named: ranging over a member of a temporary would dangle (AddressSanitizer saw it).
    const auto fixture = test::loadFixture("signal_goldens.json");
    for (const auto& row : fixture.at("correlation")) {
        const auto a = row.at("a").get<std::vector<double>>();
        const auto b = row.at("b").get<std::vector<double>>();
        EXPECT_NEAR(calcPearson(a, b), row.at("r").get<double>(), 1e-12);
        EXPECT_NEAR(calcRmse(a, b), row.at("rmse").get<double>(), 1e-12);
    }
}

TEST(Statistics, PercentilesMatchNumpy) {
    const auto g = test::loadFixture("signal_goldens.json").at("percentile");
    const auto v = g.at("values").get<std::vector<double>>();
    for (size_t i = 0; i < g.at("q").size(); ++i) {
        EXPECT_NEAR(calcPercentile(v, g.at("q")[i]), g.at("p")[i].get<double>(), 1e-12);
    }
}

TEST(Statistics, FlatCurveHasNoCorrelation) {
    const std::vector<double> flat(101, 12.5);
    std::vector<double> ramp(101);
    for (size_t i = 0; i < ramp.size(); ++i) {
        ramp[i] = static_cast<double>(i);
    }
    EXPECT_TRUE(std::isnan(calcPearson(flat, ramp)));
    EXPECT_EQ(labelCorrelation(calcPearson(flat, ramp)), "n/a");
    // Summaries leave n/a out and say how many.
    const std::vector<double> rs = {0.9, NAN, 0.7};
    const Summary s = summarise(rs);
    EXPECT_EQ(s.n, 2);
    EXPECT_EQ(s.excluded, 1);
    EXPECT_NEAR(s.mean, 0.8, 1e-15);
    EXPECT_NEAR(s.sd, std::sqrt(0.02), 1e-15); // sample SD of {0.9, 0.7}
}

TEST(Statistics, MeanSdAndCohortBandsByHand) {
    // Two subjects, two trials each, curves of 2 samples.
    const std::vector<std::vector<double>> s1 = {{1, 2}, {3, 4}};
    const std::vector<std::vector<double>> s2 = {{5, 6}, {9, 6}};
    const MeanSdCurve m1 = calcMeanSd(s1);
    const MeanSdCurve m2 = calcMeanSd(s2);
    EXPECT_EQ(m1.mean, (std::vector<double>{2, 3}));
    EXPECT_NEAR(m1.sd[0], std::sqrt(2.0), 1e-15);
    EXPECT_NEAR(m2.sd[0], std::sqrt(8.0), 1e-15);
    EXPECT_EQ(m2.sd[1], 0.0);
    const std::vector<std::vector<double>> means = {m1.mean, m2.mean};
    const std::vector<std::vector<double>> sds = {m1.sd, m2.sd};
    const MeanSdCurve thesis = calcCohortCurve(means, sds, BandMode::Thesis);
    const MeanSdCurve between = calcCohortCurve(means, sds, BandMode::Between);
    EXPECT_EQ(thesis.mean, (std::vector<double>{4.5, 4.5}));
    EXPECT_NEAR(thesis.sd[0], (std::sqrt(2.0) + std::sqrt(8.0)) / 2, 1e-15);
    EXPECT_NEAR(between.sd[0], std::sqrt(2 * 2.5 * 2.5), 1e-15); // SD of {2, 7}
    EXPECT_TRUE(std::isnan(calcMeanSd(std::vector<std::vector<double>>{{1.0}}).sd[0]));
}

// A repetition whose reference is missing (UI-PRMD s05/m10/1 has no STRN, so no thorax) leaves
// the mean and SD of the others, sample by sample, instead of erasing them.
TEST(Statistics, AMissingCurveLeavesOnlyItsOwnSamples) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const std::vector<std::vector<double>> curves = {{1, 2, 5}, {3, nan, 7}, {nan, nan, nan}};
    const MeanSdCurve m = calcMeanSd(curves);
    EXPECT_EQ(m.n, 2); // the curve without any value is not counted
    EXPECT_DOUBLE_EQ(m.mean[0], 2.0);
    EXPECT_DOUBLE_EQ(m.mean[1], 2.0);
    EXPECT_DOUBLE_EQ(m.mean[2], 6.0);
    EXPECT_NEAR(m.sd[0], std::sqrt(2.0), 1e-15); // numpy.nanstd(ddof=1) of {1, 3}
    EXPECT_TRUE(std::isnan(m.sd[1]));            // one value: no SD
    const MeanSdCurve none = calcMeanSd(std::vector<std::vector<double>>{{nan, nan}});
    EXPECT_EQ(none.n, 0);
    EXPECT_TRUE(std::isnan(none.mean[0]));
}

TEST(Statistics, OutliersAboveQ3PlusThreeIqr) {
    std::vector<std::vector<double>> curves;
    for (int s = 0; s < 8; ++s) {
        curves.push_back(std::vector<double>(101, 10.0 + 0.1 * s));
    }
    curves.push_back(std::vector<double>(101, 40.0)); // far away
    const auto flags = findOutlierCurves(curves);
    for (int s = 0; s < 8; ++s) {
        EXPECT_FALSE(flags[static_cast<size_t>(s)]);
    }
    EXPECT_TRUE(flags[8]);
}

TEST(Statistics, AngleDifferencesAreWrappedAsNumpyWrapsThem) {
    const auto g = test::loadFixture("ranking_goldens.json").at("angles");
    for (const auto& row : g) {
        const auto a = row.at("a").get<std::vector<double>>();
        const auto b = row.at("b").get<std::vector<double>>();
        const auto wrapped = row.at("wrapped").get<std::vector<double>>();
        for (size_t i = 0; i < a.size(); ++i) {
            EXPECT_NEAR(wrapDegrees(a[i] - b[i]), wrapped[i], 1e-9) << i;
            EXPECT_GT(wrapDegrees(a[i] - b[i]), -180.0);
            EXPECT_LE(wrapDegrees(a[i] - b[i]), 180.0);
        }
        const double rmse = calcAngleRmse(a, b);
        EXPECT_NEAR(rmse, row.at("rmse").get<double>(), 1e-9);
        EXPECT_LE(rmse, 180.0);
        // On b's branch: the differences are the wrapped ones.
        const auto on = alignBranch(a, b);
        for (size_t i = 0; i < a.size(); ++i) {
            EXPECT_NEAR(on[i] - b[i], wrapped[i], 1e-9);
        }
        EXPECT_EQ(hasAngleJump(a), row.at("jump_a").get<bool>());
        EXPECT_EQ(hasAngleJump(row.at("jumpy").get<std::vector<double>>()),
                  row.at("jump_jumpy").get<bool>());
    }
    EXPECT_EQ(wrapDegrees(180.0), 180.0);
    EXPECT_EQ(wrapDegrees(-180.0), 180.0);
    EXPECT_EQ(wrapDegrees(540.0), 180.0);
    EXPECT_TRUE(std::isnan(wrapDegrees(NAN)));
    EXPECT_FALSE(hasAngleJump(std::vector<double>{0.0, NAN, 170.0}));
}

TEST(Statistics, RankingMatchesRankSumsOfScipyAndIsNeverDominated) {
    const auto g = test::loadFixture("ranking_goldens.json").at("ranking");
    auto value = [](const nlohmann::json& v) { return v.is_null() ? NAN : v.get<double>(); };
    for (const auto& set : g) {
        std::vector<MethodScore> scores;
        const auto names = set.at("methods").get<std::vector<std::string>>();
        for (size_t i = 0; i < names.size(); ++i) {
            MethodScore m;
            m.method = names[i];
            m.meanR = value(set.at("r")[i]);
            m.meanRmse = value(set.at("rmse")[i]);
            m.meanGeo = value(set.at("geo")[i]);
            scores.push_back(m);
        }
        const auto ranked = rankMethods(scores);
        const auto order = set.at("order").get<std::vector<std::string>>();
        ASSERT_EQ(ranked.size(), order.size());
        for (size_t i = 0; i < ranked.size(); ++i) {
            EXPECT_EQ(ranked[i].method, order[i]) << "position " << i;
            const size_t in = static_cast<size_t>(
                std::find(names.begin(), names.end(), ranked[i].method) - names.begin());
            EXPECT_EQ(ranked[i].rankR, set.at("rank_r")[in].get<int>());
            EXPECT_EQ(ranked[i].rankRmse, set.at("rank_rmse")[in].get<int>());
            EXPECT_EQ(ranked[i].rankGeo, set.at("rank_geo")[in].get<int>());
            EXPECT_EQ(ranked[i].rank > 0, set.at("rank_r")[in].get<int>() > 0);
        }
        if (ranked.front().rank == 1) {
            for (const auto& other : ranked) {
                EXPECT_FALSE(isDominated(ranked.front(), other)) << other.method;
            }
        }
    }
    // The seed's rule picked the highest r: here SP (r 0.46, RMSE 100.7°) over TP (r 0.32,
    // RMSE 8.7°); the rank sum does not.
    const auto demo = rankMethods({{"SP", 0.46, 100.7, 60.0},
                                   {"KS", 0.40, 15.0, 12.0},
                                   {"TP", 0.32, 8.7, 9.0},
                                   {"SF", NAN, 5.0, 5.0}});
    EXPECT_EQ(demo[0].method, "TP");
    EXPECT_EQ(demo[0].rank, 1);
    EXPECT_EQ(demo[3].method, "SF");
    EXPECT_EQ(demo[3].rank, 0);
}

TEST(Statistics, Labels) {
    EXPECT_EQ(labelCorrelation(0.2), "none");
    EXPECT_EQ(labelCorrelation(-0.3), "poor");
    EXPECT_EQ(labelCorrelation(0.5), "moderate to good");
    EXPECT_EQ(labelCorrelation(0.75), "very good to excellent");
}

// The cross-correlation's lag search computes four lags' r at once: each must be the bits of
// calcPearson alone (pairs of different and mismatched lengths, too short, flat).
TEST(Statistics, PearsonOfPairsTogetherGivesTheBitsOfEachAlone) {
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> value(-3.0, 5.0);
    std::uniform_int_distribution<size_t> length(0, 90);
    auto series = [&](size_t n) {
        std::vector<double> v(n);
        for (double& x : v) {
            x = value(rng);
        }
        return v;
    };
    size_t compared = 0, finite = 0;
    for (int round = 0; round < 200; ++round) {
        const size_t pairs = 1 + static_cast<size_t>(round % 4);
        std::vector<std::vector<double>> a, b;
        for (size_t k = 0; k < pairs; ++k) {
            const size_t n = round % 7 == 0 && k == 0 ? 1 : length(rng);
            a.push_back(series(n));
            b.push_back(series(round % 5 == 0 ? n + 3 : n));
            if (round % 9 == 0 && k == pairs - 1) {
                std::fill(a.back().begin(), a.back().end(), 2.5); // flat
            }
        }
        std::vector<std::span<const double>> as(a.begin(), a.end()), bs(b.begin(), b.end());
        std::vector<double> r(pairs, -7.0);
        calcPearsonBatch(as, bs, r);
        for (size_t k = 0; k < pairs; ++k) {
            const double alone = calcPearson(a[k], b[k]);
            if (std::isnan(alone)) {
                EXPECT_TRUE(std::isnan(r[k])) << "round " << round << " pair " << k;
            } else {
                EXPECT_EQ(std::memcmp(&alone, &r[k], sizeof alone), 0)
                    << "round " << round << " pair " << k << ": " << alone << " vs " << r[k];
                ++finite;
            }
            ++compared;
        }
    }
    EXPECT_EQ(compared, 500u);
    EXPECT_GT(finite, 400u);
}
