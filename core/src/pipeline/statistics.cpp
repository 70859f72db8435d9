#include "kinframe/pipeline/statistics.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace kinframe {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}

MeanSdCurve calcMeanSd(std::span<const std::vector<double>> curves) {
    // Per sample over the curves that have a value there: a curve missing at some samples (a
    // marker lost in one repetition) leaves only those samples, never the whole curve; n counts
    // the curves with at least one value.
    MeanSdCurve out;
    if (curves.empty()) {
        return out;
    }
    const size_t len = curves.front().size();
    out.mean.assign(len, kNaN);
    out.sd.assign(len, kNaN);
    for (const auto& c : curves) {
        out.n += std::any_of(c.begin(), c.end(), [](double v) { return std::isfinite(v); }) ? 1 : 0;
    }
    for (size_t i = 0; i < len; ++i) {
        double sum = 0.0;
        size_t k = 0;
        for (const auto& c : curves) {
            if (std::isfinite(c[i])) {
                sum += c[i];
                ++k;
            }
        }
        if (k == 0) {
            continue;
        }
        const double mean = sum / static_cast<double>(k);
        out.mean[i] = mean;
        if (k >= 2) {
            double ss = 0.0;
            for (const auto& c : curves) {
                if (std::isfinite(c[i])) {
                    ss += (c[i] - mean) * (c[i] - mean);
                }
            }
            out.sd[i] = std::sqrt(ss / static_cast<double>(k - 1));
        }
    }
    return out;
}

MeanSdCurve calcCohortCurve(std::span<const std::vector<double>> subjectMeans,
                            std::span<const std::vector<double>> subjectSds, BandMode band) {
    MeanSdCurve out = calcMeanSd(subjectMeans);
    if (band == BandMode::Thesis && !subjectSds.empty()) {
        const MeanSdCurve sds = calcMeanSd(subjectSds);
        out.sd = sds.mean;
    }
    return out;
}

namespace {
// The root mean square of diff(i) over i < n (NaN for n = 0).
template <class Diff> double calcRms(size_t n, const Diff& diff) {
    if (n == 0) {
        return kNaN;
    }
    double ss = 0.0;
    for (size_t i = 0; i < n; ++i) {
        const double d = diff(i);
        ss += d * d;
    }
    return std::sqrt(ss / static_cast<double>(n));
}
} // namespace

double calcRmse(std::span<const double> a, std::span<const double> b) {
    return calcRms(std::min(a.size(), b.size()), [&](size_t i) { return a[i] - b[i]; });
}

Summary summarise(std::span<const double> values) {
    Summary s;
    double sum = 0.0;
    for (double v : values) {
        if (std::isfinite(v)) {
            sum += v;
            ++s.n;
        } else {
            ++s.excluded;
        }
    }
    if (s.n == 0) {
        s.mean = kNaN;
        s.sd = kNaN;
        return s;
    }
    s.mean = sum / s.n;
    if (s.n < 2) {
        s.sd = kNaN;
        return s;
    }
    double ss = 0.0;
    for (double v : values) {
        if (std::isfinite(v)) {
            ss += (v - s.mean) * (v - s.mean);
        }
    }
    s.sd = std::sqrt(ss / (s.n - 1));
    return s;
}

namespace {
// numpy's linear-interpolation percentile of v, reordering v (two selections, no full sort).
// NaN values are left out (numpy.nanpercentile); none finite gives NaN.
double percentileInPlace(std::span<double> v, double q) {
    const auto finiteEnd =
        std::partition(v.begin(), v.end(), [](double x) { return !std::isnan(x); });
    v = v.first(static_cast<size_t>(finiteEnd - v.begin()));
    if (v.empty()) {
        return std::numeric_limits<double>::quiet_NaN();
    }
    const double pos = (q / 100.0) * static_cast<double>(v.size() - 1);
    const size_t lo = static_cast<size_t>(std::floor(pos));
    const double frac = pos - static_cast<double>(lo);
    std::nth_element(v.begin(), v.begin() + static_cast<long>(lo), v.end());
    const double a = v[lo];
    if (frac == 0.0 || lo + 1 >= v.size()) {
        return a;
    }
    const double b = *std::min_element(v.begin() + static_cast<long>(lo) + 1, v.end());
    return a + (b - a) * frac;
}
} // namespace

double calcPercentile(std::vector<double> v, double q) {
    return percentileInPlace(v, q);
}

std::vector<bool> findOutlierCurves(std::span<const std::vector<double>> curves) {
    std::vector<bool> out(curves.size(), false);
    if (curves.size() < 4) {
        return out; // quartiles of fewer than four distances say nothing
    }
    const size_t len = curves.front().size();
    std::vector<double> median(len);
    std::vector<double> column(curves.size());
    for (size_t i = 0; i < len; ++i) {
        for (size_t s = 0; s < curves.size(); ++s) {
            column[s] = curves[s][i];
        }
        median[i] = percentileInPlace(column, 50.0);
    }
    std::vector<double> dist(curves.size());
    size_t judged = 0;
    for (size_t s = 0; s < curves.size(); ++s) {
        dist[s] = calcRmse(curves[s], median); // NaN when a sample is missing: not judged
        judged += std::isnan(dist[s]) ? 0 : 1;
    }
    if (judged < 4) {
        return out;
    }
    const double q1 = calcPercentile(dist, 25.0);
    const double q3 = calcPercentile(dist, 75.0);
    const double limit = q3 + 3.0 * (q3 - q1);
    for (size_t s = 0; s < curves.size(); ++s) {
        out[s] = dist[s] > limit; // false for NaN
    }
    return out;
}

std::vector<MethodScore> rankMethods(std::vector<MethodScore> scores) {
    auto ranked = [](const MethodScore& m) {
        return std::isfinite(m.meanR) && std::isfinite(m.meanRmse) && std::isfinite(m.meanGeo);
    };
    // Competition rank of each ranked method on one score: 1 + how many are better by more than
    // the score's tolerance (r 0.005, RMSE and geodesic error 0.5°), so that differences no
    // subject resolves — with ZXY a child's method barely changes the primary axis — tie, and
    // ties keep the method table's order instead of floating-point noise.
    auto rankOn = [&](auto better, auto set) {
        for (MethodScore& a : scores) {
            if (!ranked(a)) {
                continue;
            }
            int r = 1;
            for (const MethodScore& b : scores) {
                r += ranked(b) && better(b, a) ? 1 : 0;
            }
            set(a, r);
        }
    };
    rankOn([](const MethodScore& b, const MethodScore& a) { return b.meanR > a.meanR + 0.005; },
           [](MethodScore& a, int r) { a.rankR = r; });
    rankOn([](const MethodScore& b, const MethodScore& a) { return b.meanRmse < a.meanRmse - 0.5; },
           [](MethodScore& a, int r) { a.rankRmse = r; });
    rankOn([](const MethodScore& b, const MethodScore& a) { return b.meanGeo < a.meanGeo - 0.5; },
           [](MethodScore& a, int r) { a.rankGeo = r; });
    std::stable_sort(scores.begin(), scores.end(), [&](const MethodScore& a, const MethodScore& b) {
        const bool fa = ranked(a);
        const bool fb = ranked(b);
        if (fa != fb) {
            return fa;
        }
        if (!fa) {
            return false;
        }
        const int sa = a.rankR + a.rankRmse + a.rankGeo;
        const int sb = b.rankR + b.rankRmse + b.rankGeo;
        return sa < sb; // equal sums keep their order (stable)
    });
    for (size_t i = 0; i < scores.size(); ++i) {
        scores[i].rank = ranked(scores[i]) ? static_cast<int>(i + 1) : 0;
    }
    return scores;
}

bool isDominated(const MethodScore& a, const MethodScore& b) {
    return b.meanR > a.meanR + 0.005 && b.meanRmse < a.meanRmse - 0.5 &&
           b.meanGeo < a.meanGeo - 0.5;
}

double wrapDegrees(double d) {
    if (!std::isfinite(d)) {
        return d;
    }
    double w = std::fmod(d, 360.0); // (−360, 360), the sign of d
    if (w > 180.0) {
        w -= 360.0;
    } else if (w <= -180.0) {
        w += 360.0;
    }
    return w;
}

double calcAngleRmse(std::span<const double> a, std::span<const double> b) {
    return calcRms(std::min(a.size(), b.size()),
                   [&](size_t i) { return wrapDegrees(a[i] - b[i]); });
}

std::vector<double> alignBranch(std::span<const double> a, std::span<const double> b) {
    const size_t n = std::min(a.size(), b.size());
    std::vector<double> out(n);
    for (size_t i = 0; i < n; ++i) {
        out[i] = b[i] + wrapDegrees(a[i] - b[i]);
    }
    return out;
}

bool hasAngleJump(std::span<const double> curve) {
    for (size_t i = 1; i < curve.size(); ++i) {
        if (std::abs(curve[i] - curve[i - 1]) > 90.0) { // false when either is NaN
            return true;
        }
    }
    return false;
}

std::string labelCorrelation(double r) {
    if (!std::isfinite(r)) {
        return "n/a";
    }
    const double a = std::abs(r);
    if (a < 0.25) {
        return "none";
    }
    if (a < 0.5) {
        return "poor";
    }
    if (a < 0.75) {
        return "moderate to good";
    }
    return "very good to excellent";
}

} // namespace kinframe
