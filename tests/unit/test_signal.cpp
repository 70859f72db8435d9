// Signal processing against scipy/pywt/numpy goldens (tests/fixtures/make_signal_goldens.py)
// and against theory (METHODS.md §7).

#include "fixtures.h"
#include "kinframe/signal/butterworth.h"
#include "kinframe/signal/gaps.h"
#include "kinframe/signal/spline.h"
#include "kinframe/signal/sync.h"
#include "kinframe/signal/wavelet.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>

using namespace kinframe;

namespace {
const nlohmann::json& goldens() {
    static const nlohmann::json j = test::loadFixture("signal_goldens.json");
    return j;
}
std::vector<double> vec(const nlohmann::json& j) {
    return j.get<std::vector<double>>();
}
double maxDiff(const std::vector<double>& a, const std::vector<double>& b) {
    EXPECT_EQ(a.size(), b.size());
    double m = 0.0;
    for (size_t i = 0; i < std::min(a.size(), b.size()); ++i) {
        m = std::max(m, std::abs(a[i] - b[i]));
    }
    return m;
}
} // namespace

TEST(SplineGoldens, MatchesScipyCubicSpline) {
    for (const auto& row : goldens().at("spline")) {
        const auto x = vec(row.at("x"));
        const auto y = vec(row.at("y"));
        const auto t = vec(row.at("t"));
        const SplineEnd end = row.at("bc") == "natural" ? SplineEnd::Natural : SplineEnd::NotAKnot;
        auto s = CubicSpline::make(x, y, end);
        ASSERT_TRUE(s.ok());
        std::vector<double> v(t.size());
        s->evalSorted(t, v);
        EXPECT_LT(maxDiff(v, vec(row.at("v"))), 1e-9) << row.at("bc") << " n=" << x.size();
        std::vector<double> d;
        for (double ti : t) {
            d.push_back(s->derivative(ti));
        }
        EXPECT_LT(maxDiff(d, vec(row.at("d"))), 1e-8) << row.at("bc") << " n=" << x.size();
    }
}

TEST(SplineTheory, PassesThroughKnotsAndReproducesCubics) {
    std::vector<double> x = {0.0, 0.3, 1.1, 1.5, 2.7, 3.0, 4.4};
    std::vector<double> y;
    for (double xi : x) {
        y.push_back(2.0 - xi + 0.5 * xi * xi - 0.25 * xi * xi * xi);
    }
    for (SplineEnd end : {SplineEnd::NotAKnot, SplineEnd::Natural}) {
        auto s = CubicSpline::make(x, y, end);
        ASSERT_TRUE(s.ok());
        for (size_t i = 0; i < x.size(); ++i) {
            EXPECT_EQ(s->eval(x[i]), y[i]); // exactly at the knots
        }
    }
    auto nak = CubicSpline::make(x, y, SplineEnd::NotAKnot);
    for (double t = -0.5; t < 5.0; t += 0.037) {
        EXPECT_NEAR(nak->eval(t), 2.0 - t + 0.5 * t * t - 0.25 * t * t * t, 1e-12);
    }
    // Two knots: a line; three: the parabola.
    std::vector<double> x2 = {1.0, 3.0}, y2 = {2.0, 6.0};
    EXPECT_NEAR(CubicSpline::make(x2, y2)->eval(2.5), 5.0, 1e-15);
    std::vector<double> x3 = {0.0, 1.0, 3.0}, y3 = {1.0, 2.0, 10.0}; // y = 1 + x²
    EXPECT_NEAR(CubicSpline::make(x3, y3)->eval(2.0), 5.0, 1e-14);
}

// Several series solved together and evaluated through shared weights: the bits of each
// series solved and evaluated alone (the resampling, gap filling and normalisation use them).
TEST(SplineTheory, SeriesSolvedTogetherGiveTheBitsOfEachAlone) {
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> value(-2.0, 2.0), step(0.002, 0.03);
    for (SplineEnd end : {SplineEnd::NotAKnot, SplineEnd::Natural}) {
        for (size_t n : {2u, 3u, 4u, 5u, 57u}) {
            std::vector<double> x(n);
            for (size_t i = 1; i < n; ++i) {
                x[i] = x[i - 1] + step(rng);
            }
            const auto f = SplineFactor::make(x, end);
            ASSERT_TRUE(f.ok());
            for (size_t count = 1; count <= 9; ++count) {
                std::vector<std::vector<double>> y(count, std::vector<double>(n));
                std::vector<std::vector<double>> s(count, std::vector<double>(n, NAN));
                std::vector<const double*> ys;
                std::vector<double*> ss;
                for (size_t c = 0; c < count; ++c) {
                    for (double& v : y[c]) {
                        v = value(rng);
                    }
                    ys.push_back(y[c].data());
                    ss.push_back(s[c].data());
                }
                f->solveSlopes(ys, ss);
                for (size_t c = 0; c < count; ++c) {
                    std::vector<double> alone(n);
                    f->solveSlopes(y[c], alone);
                    EXPECT_EQ(std::memcmp(alone.data(), s[c].data(), n * sizeof(double)), 0)
                        << "n " << n << " series " << c << " of " << count;
                    // The weights' form of the Hermite cubic against CubicSpline's own.
                    const CubicSpline whole = CubicSpline::make(*f, y[c]);
                    for (size_t i = 0; i + 1 < n; ++i) {
                        const double mid = x[i] + 0.37 * (x[i + 1] - x[i]);
                        const double e = whole.eval(mid);
                        const double w = f->evalPiece(i, mid, y[c], alone);
                        EXPECT_EQ(std::memcmp(&e, &w, sizeof e), 0) << "piece " << i;
                        for (double u : {0.0, 0.37, 1.0, 1.4}) { // 1.4: the piece extended
                            const double t = x[i] + u * (x[i + 1] - x[i]);
                            const double a = f->evalPiece(i, t, y[c], alone);
                            const double b = SplineFactor::evalWeights(f->weightsAt(i, t),
                                                                       y[c].data(), s[c].data());
                            EXPECT_EQ(std::memcmp(&a, &b, sizeof a), 0) << "piece " << i;
                        }
                    }
                }
            }
        }
    }
}

TEST(SplineTheory, InterleavedSeriesGiveTheBitsOfEachAlone) {
    // Series side by side in rows wider than them (a stream's rows: stride > lanes), each the
    // bits of its own solve; with `from`, the slopes from that knot on.
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> value(-2.0, 2.0), step(0.002, 0.03);
    for (SplineEnd end : {SplineEnd::NotAKnot, SplineEnd::Natural}) {
        for (size_t n : {2u, 3u, 4u, 5u, 57u, 301u}) {
            std::vector<double> x(n);
            for (size_t i = 1; i < n; ++i) {
                x[i] = x[i - 1] + step(rng);
            }
            const auto f = SplineFactor::make(x, end);
            ASSERT_TRUE(f.ok());
            for (size_t lanes : {1u, 2u, 3u, 7u, 12u}) {
                const size_t stride = lanes + 5;
                std::vector<double> rows(n * stride);
                for (double& v : rows) {
                    v = value(rng);
                }
                for (size_t from : {size_t(0), n / 2}) {
                    std::vector<double> s(n * lanes, NAN);
                    f->solveSlopesInterleaved(rows.data() + 2, stride, lanes, s.data(), from);
                    for (size_t c = 0; c < lanes; ++c) {
                        std::vector<double> y(n), alone(n);
                        for (size_t i = 0; i < n; ++i) {
                            y[i] = rows[i * stride + 2 + c];
                        }
                        f->solveSlopes(y, alone);
                        // The closed forms (2 knots, 3 not-a-knot) give every slope.
                        const bool closed = n == 2 || (n == 3 && end == SplineEnd::NotAKnot);
                        for (size_t i = closed ? 0 : from; i < n; ++i) {
                            EXPECT_EQ(std::memcmp(&alone[i], &s[i * lanes + c], sizeof(double)), 0)
                                << "n " << n << " lane " << c << " of " << lanes << " knot " << i;
                        }
                    }
                }
            }
        }
    }
}

TEST(Sync, TimeNormalisationOfInterleavedChannelsGivesEachChannelsBits) {
    // The pipeline normalises a stream's rows where they lie: every channel the bits of evaluate()
    // alone, and a channel with a NaN or an infinity anywhere all NaN.
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> value(-3.0, 3.0);
    for (size_t n : {2u, 3u, 4u, 250u}) {
        std::vector<double> t(n);
        for (size_t k = 0; k < n; ++k) {
            t[k] = 0.5 + static_cast<double>(k) / 100.0;
        }
        const EventPair ev{t.front() + 0.3 * (t.back() - t.front()),
                           t.front() + 0.9 * (t.back() - t.front())};
        auto plan = TimeNormalisation::make(t, ev);
        ASSERT_TRUE(plan.ok());
        const size_t lanes = 9, stride = 13, offset = 3;
        std::vector<double> rows(n * stride);
        for (double& v : rows) {
            v = value(rng);
        }
        rows[(n / 2) * stride + offset + 4] = NAN;
        rows[(n - 1) * stride + offset + 6] = INFINITY;
        rows[offset + 7] = -INFINITY;
        std::vector<double> out(101 * lanes, 123.0);
        plan->evaluateInterleaved(rows.data() + offset, stride, lanes, out.data());
        for (size_t c = 0; c < lanes; ++c) {
            std::vector<double> y(n), alone(101);
            for (size_t k = 0; k < n; ++k) {
                y[k] = rows[k * stride + offset + c];
            }
            const bool finite =
                std::all_of(y.begin(), y.end(), [](double v) { return std::isfinite(v); });
            EXPECT_EQ(finite, c != 4 && c != 6 && c != 7);
            plan->evaluate(y, alone);
            for (size_t p = 0; p < 101; ++p) {
                const double got = out[p * lanes + c];
                if (finite) {
                    EXPECT_EQ(std::memcmp(&alone[p], &got, sizeof got), 0)
                        << "n " << n << " channel " << c << " sample " << p;
                } else {
                    EXPECT_TRUE(std::isnan(got)) << "n " << n << " channel " << c;
                }
            }
        }
    }
}

TEST(SplineErrors, BadKnotsAreClearErrors) {
    std::vector<double> x = {0.0, 1.0, 1.0}, y = {1.0, 2.0, 3.0};
    auto s = CubicSpline::make(x, y);
    ASSERT_FALSE(s.ok());
    EXPECT_NE(s.error().str().find("strictly increasing"), std::string::npos);
    std::vector<double> one = {1.0};
    EXPECT_FALSE(CubicSpline::make(one, one).ok());
    std::vector<double> xn = {0.0, NAN, 2.0};
    EXPECT_FALSE(CubicSpline::make(xn, y).ok());
}

TEST(WaveletGoldens, FiltersMatchPywt) {
    for (int n = 1; n <= 10; ++n) {
        const auto& want = goldens().at("wavelet_filters").at("db" + std::to_string(n));
        const WaveletFilters& w = getDaubechies(n);
        EXPECT_LT(maxDiff(w.decLo, vec(want.at("dec_lo"))), 1e-12) << "db" << n;
        EXPECT_LT(maxDiff(w.decHi, vec(want.at("dec_hi"))), 1e-12) << "db" << n;
        EXPECT_LT(maxDiff(w.recLo, vec(want.at("rec_lo"))), 1e-12) << "db" << n;
        EXPECT_LT(maxDiff(w.recHi, vec(want.at("rec_hi"))), 1e-12) << "db" << n;
    }
}

TEST(WaveletGoldens, WavedecWaverecAndLowPassMatchPywt) {
    int cases = 0;
    for (const auto& row : goldens().at("wavelet")) {
        const std::string name = row.at("wavelet");
        const int order = *parseWaveletName(name);
        const auto x = vec(row.at("x"));
        const int level = row.at("level");
        EXPECT_EQ(calcMaxLevel(x.size(), order), row.at("max_level").get<int>())
            << name << " " << x.size();
        const auto coeffs = wavedec(x, getDaubechies(order), level);
        const auto& want = row.at("coeffs");
        ASSERT_EQ(coeffs.size(), want.size());
        for (size_t i = 0; i < coeffs.size(); ++i) {
            EXPECT_LT(maxDiff(coeffs[i], vec(want.at(i))), 1e-9) << name << " level " << level;
        }
        EXPECT_LT(maxDiff(waverec(coeffs, getDaubechies(order)), vec(row.at("rec"))), 1e-9);
        auto low = applyWaveletFilter(x, {name, level});
        ASSERT_TRUE(low.ok());
        EXPECT_LT(maxDiff(*low, vec(row.at("lowpass"))), 1e-9)
            << name << " n=" << x.size() << " L=" << level;
        ++cases;
    }
    EXPECT_GT(cases, 50);
}

// The low-pass filter computes no details: the bits of wavedec, the details set to zero, and
// waverec (which pywt checks above).
// Preparation filters a point's coordinates together, interleaved: each must be the bits of
// filtering it alone, with the same level clamping.
TEST(WaveletFilter, InterleavedSeriesGiveTheBitsOfEachAlone) {
    std::mt19937_64 rng(5);
    std::normal_distribution<double> noise(0.0, 1.0);
    size_t compared = 0;
    for (int order : {1, 2, 4, 7, 10}) {
        for (size_t n : {15u, 64u, 101u, 731u, 1003u}) {
            for (size_t lanes = 1; lanes <= 4; ++lanes) {
                std::vector<std::vector<double>> series(lanes, std::vector<double>(n));
                std::vector<double> x(lanes * n);
                for (size_t g = 0; g < lanes; ++g) {
                    for (size_t i = 0; i < n; ++i) {
                        series[g][i] =
                            std::sin(0.03 * static_cast<double>(i * (g + 1))) + 0.1 * noise(rng);
                        x[i * lanes + g] = series[g][i];
                    }
                }
                for (int level = 1; level <= 6; ++level) {
                    const WaveletFilter f{"db" + std::to_string(order), level};
                    int clampedAll = -1;
                    const auto all = applyWaveletFilterInterleaved(x, lanes, f, &clampedAll);
                    for (size_t g = 0; g < lanes; ++g) {
                        int clamped = -1;
                        const auto alone = applyWaveletFilter(series[g], f, &clamped);
                        ASSERT_EQ(all.ok(), alone.ok());
                        if (!alone.ok()) {
                            continue;
                        }
                        EXPECT_EQ(clampedAll, clamped);
                        ASSERT_EQ(all->size(), lanes * n);
                        size_t same = 0;
                        for (size_t i = 0; i < n; ++i) {
                            const double a = (*all)[i * lanes + g];
                            same += std::memcmp(&a, &(*alone)[i], sizeof a) == 0 ? 1 : 0;
                        }
                        EXPECT_EQ(same, n) << f.wavelet << " n " << n << " level " << level
                                           << " lane " << g << " of " << lanes;
                        ++compared;
                    }
                }
            }
        }
    }
    EXPECT_GT(compared, 500u);
}

TEST(WaveletFilter, TheLowPassIsWaverecOfTheApproximationAlone) {
    std::mt19937_64 rng(3);
    std::normal_distribution<double> noise(0.0, 1.0);
    for (int order : {1, 2, 4, 7}) {
        for (size_t n : {15u, 64u, 101u, 731u}) {
            std::vector<double> x(n);
            for (size_t i = 0; i < n; ++i) {
                x[i] = std::sin(0.05 * static_cast<double>(i)) + 0.1 * noise(rng);
            }
            for (int level = 1; level <= 6; ++level) {
                const std::string name = "db" + std::to_string(order);
                const int used = std::min(level, calcMaxLevel(n, order));
                if (used < 1) {
                    continue;
                }
                auto coeffs = wavedec(x, getDaubechies(order), used);
                for (size_t i = 1; i < coeffs.size(); ++i) {
                    std::fill(coeffs[i].begin(), coeffs[i].end(), 0.0);
                }
                std::vector<double> expected = waverec(coeffs, getDaubechies(order));
                expected.resize(n);
                const auto low = applyWaveletFilter(x, {name, level});
                ASSERT_TRUE(low.ok());
                ASSERT_EQ(low->size(), n);
                EXPECT_EQ(std::memcmp(low->data(), expected.data(), n * sizeof(double)), 0)
                    << name << " n " << n << " level " << level;
            }
        }
    }
}

TEST(WaveletFilter, ClampsTheLevelAndRejectsBadNames) {
    std::vector<double> x(40, 1.0);
    int clamped = 0;
    auto y = applyWaveletFilter(x, {"db4", 6}, &clamped);
    ASSERT_TRUE(y.ok());
    EXPECT_EQ(clamped, calcMaxLevel(40, 4));
    EXPECT_EQ(y->size(), 40u);
    for (double v : *y) {
        EXPECT_NEAR(v, 1.0, 1e-12); // a constant passes the low-pass unchanged
    }
    EXPECT_FALSE(applyWaveletFilter(x, {"db11", 2}).ok());
    EXPECT_FALSE(applyWaveletFilter(x, {"sym4", 2}).ok());
    EXPECT_FALSE(applyWaveletFilter(x, {"db4", 0}).ok());
}

TEST(ButterworthGoldens, DesignAndFiltfiltMatchScipy) {
    for (const auto& row : goldens().at("butterworth")) {
        const Biquad f = makeButterworthLowPass(row.at("fc"), row.at("fs"));
        const auto b = vec(row.at("b"));
        const auto a = vec(row.at("a"));
        for (size_t i = 0; i < 3; ++i) {
            EXPECT_NEAR(f.b[i], b[i], 1e-14);
            EXPECT_NEAR(f.a[i], a[i], 1e-14);
        }
        auto y = filtfilt(f, vec(row.at("x")));
        ASSERT_TRUE(y.ok());
        EXPECT_LT(maxDiff(*y, vec(row.at("y"))), 1e-8);
    }
}

TEST(ButterworthTheory, ZeroPhaseHasNoLagBelowCutoff) {
    const double fs = 100.0;
    std::vector<double> x(1000);
    for (size_t i = 0; i < x.size(); ++i) {
        x[i] = std::sin(2 * M_PI * 0.5 * static_cast<double>(i) / fs);
    }
    auto y = filtfilt(makeButterworthLowPass(6.0, fs), x);
    ASSERT_TRUE(y.ok());
    const auto cc = calcMaxCrossCorrelation(x, *y, 20);
    EXPECT_EQ(cc.lag, 0);
    for (size_t i = 100; i < 900; ++i) {
        EXPECT_NEAR((*y)[i], x[i], 2e-3);
    }
    std::vector<double> tiny(9, 1.0);
    EXPECT_FALSE(filtfilt(makeButterworthLowPass(6.0, fs), tiny).ok());
}

TEST(ResidualAnalysis, MatchesTheScipyComputedAnswer) {
    const auto& g = goldens().at("residual");
    auto r = calcResidualAnalysis(vec(g.at("x")), g.at("fs"));
    ASSERT_TRUE(r.ok());
    EXPECT_LT(maxDiff(r->cutoffsHz, vec(g.at("cutoffs"))), 1e-12);
    EXPECT_LT(maxDiff(r->residuals, vec(g.at("residuals"))), 1e-9);
    EXPECT_NEAR(r->noiseLevel, g.at("noise").get<double>(), 1e-9);
    EXPECT_LE(std::abs(r->chosenHz - g.at("chosen").get<double>()), 0.5); // within one step
}

TEST(GapFill, SmoothSignalIsRecoveredAndEndsAreHeld) {
    const size_t n = 500;
    std::vector<double> t(n), xyz(3 * n), truth(3 * n);
    std::vector<unsigned char> missing(n, 0);
    for (size_t k = 0; k < n; ++k) {
        t[k] = static_cast<double>(k) / 100.0;
        for (size_t c = 0; c < 3; ++c) {
            truth[3 * k + c] =
                0.3 * std::sin(1.3 * t[k] + static_cast<double>(c)) + 0.1 * static_cast<double>(c);
        }
    }
    xyz = truth;
    auto drop = [&](size_t a, size_t b) {
        for (size_t k = a; k <= b; ++k) {
            missing[k] = 1;
            xyz[3 * k] = xyz[3 * k + 1] = xyz[3 * k + 2] = 0.0;
        }
    };
    drop(0, 4);
    drop(100, 130);
    drop(300, 360);
    drop(495, 499);
    auto r = fillPointGaps(t, xyz, missing, "RTH1");
    ASSERT_TRUE(r.ok()) << r.error().str();
    EXPECT_EQ(r->missing, 5u + 31u + 61u + 5u);
    ASSERT_EQ(r->gaps.size(), 4u);
    EXPECT_EQ(r->longerThan(0.5).size(), 1u); // 300..360 spans 0.62 s
    for (size_t k = 5; k < 495; ++k) {
        for (size_t c = 0; c < 3; ++c) {
            EXPECT_NEAR(xyz[3 * k + c], truth[3 * k + c], 1e-3) << k;
        }
    }
    EXPECT_EQ(xyz[0], truth[3 * 5]);                 // leading gap holds the first valid sample
    EXPECT_EQ(xyz[3 * 499 + 2], truth[3 * 494 + 2]); // trailing gap holds the last valid one
}

TEST(GapFill, TooFewValidSamplesNamesThePoint) {
    std::vector<double> t = {0, 0.01, 0.02}, xyz(9, 0.0);
    std::vector<unsigned char> missing = {1, 0, 1};
    auto r = fillPointGaps(t, xyz, missing, "LFHD");
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.error().str().find("LFHD"), std::string::npos);
    EXPECT_TRUE(isMissingSample(0, 0, 0));
    EXPECT_TRUE(isMissingSample(1, NAN, 0));
    EXPECT_FALSE(isMissingSample(0, 0, 1e-12));
}

TEST(Resample, IrregularTimestampsOntoA100HzGrid) {
    std::vector<double> t, v;
    for (int k = 0; k < 100; ++k) {
        const double tk = 1.0 + k / 30.0 + 0.002 * std::sin(7.0 * k);
        t.push_back(tk);
        v.push_back(std::sin(tk));
        v.push_back(std::cos(tk));
    }
    t.insert(t.begin() + 50, t[49]); // a duplicate
    v.insert(v.begin() + 100, {v[98], v[99]});
    auto r = resampleUniform(t, v, 2, 100.0);
    ASSERT_TRUE(r.ok()) << r.error().str();
    EXPECT_EQ(r->duplicatesDropped, 1u);
    EXPECT_EQ(r->t0, t.front());
    EXPECT_EQ(r->samples,
              static_cast<size_t>(std::floor((t.back() - t.front()) * 100.0 + 1e-9)) + 1);
    for (size_t k = 0; k < r->samples; ++k) {
        const double tk = r->t0 + static_cast<double>(k) / 100.0;
        EXPECT_NEAR(r->values[2 * k], std::sin(tk), 1e-5);
        EXPECT_NEAR(r->values[2 * k + 1], std::cos(tk), 1e-5);
    }
    std::vector<double> bad = {0.0, 0.1, 0.05, 0.2};
    std::vector<double> bv(4, 0.0);
    auto e = resampleUniform(bad, bv, 1, 100.0, 4, "k.csv");
    ASSERT_FALSE(e.ok());
    EXPECT_EQ(e.error().line, 6);
    EXPECT_NE(e.error().str().find("k.csv:6"), std::string::npos) << e.error().str();
}

TEST(Sync, CrossCorrelationRecoversAKnownLagExactly) {
    std::vector<double> x(300), y(300);
    const int shift = 17;
    for (int i = 0; i < 300; ++i) {
        x[static_cast<size_t>(i)] = std::exp(-0.5 * std::pow((i - 120) / 15.0, 2));
        y[static_cast<size_t>(i)] = std::exp(-0.5 * std::pow((i - 120 - shift) / 15.0, 2));
    }
    const auto cc = calcMaxCrossCorrelation(x, y, 75);
    EXPECT_EQ(cc.lag, shift);
    EXPECT_NEAR(cc.correlation, 1.0, 1e-9);
}

TEST(Sync, EventProposalFindsARaisedCosineRepetition) {
    // Quiet 1.5 s, a raised-cosine excursion from 1.5 s to 5.0 s, quiet 1.5 s, at 100 Hz.
    const double onset = 1.5, offset = 5.0;
    std::vector<double> t;
    std::vector<Vec3> p;
    for (int k = 0; k <= 650; ++k) {
        const double tk = k / 100.0;
        double d = 0.0;
        if (tk > onset && tk < offset) {
            d = 0.5 * (1 - std::cos(2 * M_PI * (tk - onset) / (offset - onset)));
        }
        t.push_back(tk);
        p.push_back(Vec3(0.1, 0.4 * d, 1.0));
    }
    auto e = proposeEvents(t, p);
    ASSERT_TRUE(e.ok());
    // 10 % of the peak of a raised cosine is reached at acos(0.8)/(2π) of its duration.
    const double lead = std::acos(0.8) / (2 * M_PI) * (offset - onset);
    EXPECT_NEAR(e->startS, onset + lead, 0.01 + 1e-9);
    EXPECT_NEAR(e->endS, offset - lead, 0.01 + 1e-9);
    EXPECT_EQ(findLargestRangeAxis(p), 1);
    std::vector<Vec3> still(100, Vec3(1, 2, 3));
    std::vector<double> ts(100);
    for (size_t k = 0; k < ts.size(); ++k) {
        ts[k] = static_cast<double>(k) / 100;
    }
    EXPECT_FALSE(proposeEvents(ts, still).ok());
}

TEST(Sync, TimeNormalisationGives101SamplesBetweenTheEvents) {
    std::vector<double> t, v;
    for (int k = 0; k < 400; ++k) {
        t.push_back(k / 100.0);
        v.push_back(std::pow(k / 100.0, 3) - 2 * (k / 100.0)); // a cubic: reproduced exactly
    }
    auto y = normaliseTime(t, v, {0.555, 3.123});
    ASSERT_TRUE(y.ok());
    ASSERT_EQ(y->size(), 101u);
    for (int p = 0; p <= 100; ++p) {
        const double tp = 0.555 + p / 100.0 * (3.123 - 0.555);
        EXPECT_NEAR((*y)[static_cast<size_t>(p)], tp * tp * tp - 2 * tp, 1e-10);
    }
    auto outside = normaliseTime(t, v, {-1.0, 2.0});
    ASSERT_FALSE(outside.ok());
    EXPECT_NE(outside.error().str().find("within the recording"), std::string::npos);
    EXPECT_FALSE(normaliseTime(t, v, {2.0, 1.0}).ok());
    // Many channels over one factorisation (what the pipeline calls) give each channel's own.
    auto plan = TimeNormalisation::make(t, {0.555, 3.123});
    ASSERT_TRUE(plan.ok());
    std::vector<double> w(t.size()), out(101);
    for (size_t k = 0; k < t.size(); ++k) {
        w[k] = std::sin(t[k]);
    }
    plan->evaluate(v, out);
    EXPECT_EQ(out, *y);
    plan->evaluate(w, out);
    EXPECT_EQ(out, *normaliseTime(t, w, {0.555, 3.123}));
    EXPECT_NEAR(out[50], std::sin(0.555 + 0.5 * (3.123 - 0.555)), 1e-8);
}

TEST(Sync, TheKinectThatFollowsTheClusterIsChosen) {
    // The cluster and Kinect 2 follow the same smooth excursion (Kinect 2 with a small lag);
    // Kinect 1 is noisy.
    const int n = 400;
    std::vector<std::vector<Vec3>> cluster(2), kinects(2);
    uint64_t s = 99;
    auto noise = [&s] {
        s = s * 6364136223846793005ull + 1442695040888963407ull;
        return (static_cast<double>(s >> 11) * 0x1.0p-53 - 0.5) * 0.2;
    };
    for (int k = 0; k < n; ++k) {
        const double d = 0.5 * (1 - std::cos(2 * M_PI * k / n));
        const double dl = 0.5 * (1 - std::cos(2 * M_PI * std::max(0, k - 6) / n));
        cluster[0].push_back(Vec3(0, 0.5 * d, 1));
        cluster[1].push_back(Vec3(0.05, 0.5 * d, 1.02));
        kinects[0].push_back(Vec3(noise(), 0.5 * d + noise(), 2));
        kinects[1].push_back(Vec3(1, 2 + 0.5 * dl, 0));
    }
    const KinectChoice c = chooseKinect(cluster, kinects);
    EXPECT_EQ(c.chosen, 1);
    ASSERT_EQ(c.correlations.size(), 2u);
    EXPECT_GT(c.correlations[1], 0.999);
    EXPECT_LT(c.correlations[0], c.correlations[1]);
}

TEST(GapFill, KinectUntrackedJointsAreGapsAndInferredAreCounted) {
    const std::vector<double> xyz = {0.1, 0.2, 2.0, 0.1, 0.2, 2.0, 0, 0, 0, 0.1, 0.2, 2.1};
    const std::vector<int> states = {2, 0, 2, 1};
    size_t inferred = 0;
    const auto mask = makeKinectMissingMask(xyz, states, &inferred);
    EXPECT_EQ(mask, (std::vector<unsigned char>{0, 1, 1, 0}));
    EXPECT_EQ(inferred, 1u);
}

// The one time map through two event pairs (the sync plots' cursors, the 3D view's Kinect
// sample, the rest windows of preparation): start onto start, end onto end, linear between.
TEST(Sync, MapThroughEventsTakesStartToStartAndEndToEnd) {
    const EventPair from{1.0, 3.0}, to{10.0, 20.0};
    EXPECT_DOUBLE_EQ(mapThroughEvents(from, to, 1.0), 10.0);
    EXPECT_DOUBLE_EQ(mapThroughEvents(from, to, 3.0), 20.0);
    EXPECT_DOUBLE_EQ(mapThroughEvents(from, to, 2.0), 15.0);
    EXPECT_DOUBLE_EQ(mapThroughEvents(from, to, 0.0), 5.0); // beyond the events, the same line
    EXPECT_DOUBLE_EQ(mapThroughEvents(to, from, mapThroughEvents(from, to, 2.7)), 2.7);
    // A pair that spans no time: only the starts are matched.
    EXPECT_DOUBLE_EQ(mapThroughEvents({2.0, 2.0}, to, 5.0), 13.0);
}
