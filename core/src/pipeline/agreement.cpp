#include "kinframe/pipeline/agreement.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace kinframe {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The continued fraction of I_x(a, b) (modified Lentz), valid for x < (a + 1)/(a + b + 2).
double betaFraction(double x, double a, double b) {
    constexpr double tiny = 1e-300;
    double c = 1.0;
    double d = 1.0 - (a + b) * x / (a + 1.0);
    d = 1.0 / (std::abs(d) < tiny ? tiny : d);
    double f = d;
    for (int m = 1; m < 10000; ++m) {
        // Even step.
        double num = m * (b - m) * x / ((a + 2.0 * m - 1.0) * (a + 2.0 * m));
        d = 1.0 + num * d;
        d = 1.0 / (std::abs(d) < tiny ? tiny : d);
        c = 1.0 + num / c;
        c = std::abs(c) < tiny ? tiny : c;
        f *= d * c;
        // Odd step.
        num = -(a + m) * (a + b + m) * x / ((a + 2.0 * m) * (a + 2.0 * m + 1.0));
        d = 1.0 + num * d;
        d = 1.0 / (std::abs(d) < tiny ? tiny : d);
        c = 1.0 + num / c;
        c = std::abs(c) < tiny ? tiny : c;
        const double delta = d * c;
        f *= delta;
        if (std::abs(delta - 1.0) < 1e-16) {
            break;
        }
    }
    return f;
}

// The smallest x in [lo, hi] with cdf(x) ≥ p, by bisection (the CDFs here are monotone).
template <class Cdf> double invert(const Cdf& cdf, double p, double lo, double hi) {
    while (cdf(hi) < p && hi < 1e12) {
        hi *= 2.0;
    }
    for (int i = 0; i < 200 && hi - lo > 1e-14 * std::max(1.0, hi); ++i) {
        const double mid = 0.5 * (lo + hi);
        (cdf(mid) < p ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
}

double studentCdf(double t, double df) {
    const double x = df / (df + t * t);
    const double tail = 0.5 * calcIncompleteBeta(x, 0.5 * df, 0.5);
    return t >= 0 ? 1.0 - tail : tail;
}

double fCdf(double f, double d1, double d2) {
    return f <= 0 ? 0.0 : calcIncompleteBeta(d1 * f / (d1 * f + d2), 0.5 * d1, 0.5 * d2);
}

} // namespace

double calcIncompleteBeta(double x, double a, double b) {
    if (!(x > 0.0)) {
        return 0.0;
    }
    if (!(x < 1.0)) {
        return 1.0;
    }
    const double lnFront =
        std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) + a * std::log(x) + b * std::log1p(-x);
    if (x < (a + 1.0) / (a + b + 2.0)) {
        return std::exp(lnFront) * betaFraction(x, a, b) / a;
    }
    return 1.0 - std::exp(lnFront) * betaFraction(1.0 - x, b, a) / b;
}

double calcStudentTSurvival(double t, double df) {
    if (std::isnan(t) || !(df > 0)) {
        return kNaN;
    }
    if (std::isinf(t)) {
        return t > 0 ? 0.0 : 1.0;
    }
    return studentCdf(-t, df); // the t distribution is symmetric
}

double calcStudentTQuantile(double p, double df) {
    if (!(p > 0 && p < 1) || !(df > 0)) {
        return kNaN;
    }
    if (p < 0.5) {
        return -calcStudentTQuantile(1.0 - p, df);
    }
    return invert([df](double t) { return studentCdf(t, df); }, p, 0.0, 10.0);
}

double calcFQuantile(double p, double d1, double d2) {
    if (!(p > 0 && p < 1) || !(d1 > 0) || !(d2 > 0)) {
        return kNaN;
    }
    return invert([d1, d2](double f) { return fCdf(f, d1, d2); }, p, 0.0, 10.0);
}

BlandAltman calcBlandAltman(std::span<const double> d) {
    BlandAltman out;
    int n = 0;
    double sum = 0;
    for (double v : d) {
        if (std::isfinite(v)) {
            sum += v;
            ++n;
        }
    }
    out.n = n;
    if (n < 3) {
        out.bias = out.sd = out.loaLow = out.loaHigh = kNaN;
        out.biasCiLow = out.biasCiHigh = out.loaLowCiLow = out.loaLowCiHigh = kNaN;
        out.loaHighCiLow = out.loaHighCiHigh = kNaN;
        return out;
    }
    out.bias = sum / n;
    double ss = 0;
    for (double v : d) {
        if (std::isfinite(v)) {
            ss += (v - out.bias) * (v - out.bias);
        }
    }
    out.sd = std::sqrt(ss / (n - 1));
    out.loaLow = out.bias - 1.96 * out.sd;
    out.loaHigh = out.bias + 1.96 * out.sd;
    const double t = calcStudentTQuantile(0.975, n - 1.0);
    const double seBias = out.sd / std::sqrt(static_cast<double>(n));
    const double seLimit = std::sqrt(3.0 * out.sd * out.sd / n);
    out.biasCiLow = out.bias - t * seBias;
    out.biasCiHigh = out.bias + t * seBias;
    out.loaLowCiLow = out.loaLow - t * seLimit;
    out.loaLowCiHigh = out.loaLow + t * seLimit;
    out.loaHighCiLow = out.loaHigh - t * seLimit;
    out.loaHighCiHigh = out.loaHigh + t * seLimit;
    return out;
}

IccPair calcIcc(std::span<const std::vector<double>> x) {
    IccPair out;
    out.icc21 = out.icc31 = {kNaN, kNaN, kNaN};
    const size_t n = x.size();
    if (n < 3 || x[0].size() < 2) {
        return out;
    }
    const size_t k = x[0].size();
    double grand = 0;
    for (const auto& row : x) {
        if (row.size() != k) {
            return out;
        }
        for (double v : row) {
            if (!std::isfinite(v)) {
                return out;
            }
            grand += v;
        }
    }
    const double N = static_cast<double>(n), K = static_cast<double>(k);
    grand /= N * K;
    double ssr = 0, ssc = 0, sst = 0;
    for (size_t i = 0; i < n; ++i) {
        double m = 0;
        for (double v : x[i]) {
            m += v;
            sst += (v - grand) * (v - grand);
        }
        m /= K;
        ssr += K * (m - grand) * (m - grand);
    }
    for (size_t j = 0; j < k; ++j) {
        double m = 0;
        for (size_t i = 0; i < n; ++i) {
            m += x[i][j];
        }
        m /= N;
        ssc += N * (m - grand) * (m - grand);
    }
    const double dfr = N - 1, dfc = K - 1, dfe = (N - 1) * (K - 1);
    const double msr = ssr / dfr, msc = ssc / dfc, mse = (sst - ssr - ssc) / dfe;
    const double alpha = 0.05;
    // ICC(3,1): consistency.
    {
        Icc& c = out.icc31;
        c.value = (msr - mse) / (msr + (K - 1) * mse);
        const double f = msr / mse;
        const double fl = f / calcFQuantile(1 - alpha / 2, dfr, dfe);
        const double fu = f * calcFQuantile(1 - alpha / 2, dfe, dfr);
        c.ciLow = (fl - 1) / (fl + K - 1);
        c.ciHigh = (fu - 1) / (fu + K - 1);
    }
    // ICC(2,1): absolute agreement, with Satterthwaite's degrees of freedom (McGraw & Wong).
    {
        Icc& c = out.icc21;
        c.value = (msr - mse) / (msr + (K - 1) * mse + K * (msc - mse) / N);
        const double r = c.value;
        const double a = K * r / (N * (1 - r));
        const double b = 1 + K * r * (N - 1) / (N * (1 - r));
        const double v = (a * msc + b * mse) * (a * msc + b * mse) /
                         ((a * msc) * (a * msc) / dfc + (b * mse) * (b * mse) / dfe);
        const double fl = calcFQuantile(1 - alpha / 2, dfr, v);
        const double fu = calcFQuantile(1 - alpha / 2, v, dfr);
        c.ciLow = N * (msr - fl * mse) / (fl * (K * msc + (K * N - K - N) * mse) + N * msr);
        c.ciHigh = N * (fu * msr - mse) / (K * msc + (K * N - K - N) * mse + N * fu * msr);
    }
    // An ICC of K raters lies in [−1/(K − 1), 1]: the interval's formulas can leave it (ICC(A,1)
    // at strong disagreement, where its F bound goes negative), so they are clamped to it.
    for (Icc* c : {&out.icc21, &out.icc31}) {
        c->ciLow = std::clamp(c->ciLow, -1.0 / (K - 1), 1.0);
        c->ciHigh = std::clamp(c->ciHigh, -1.0 / (K - 1), 1.0);
    }
    return out;
}

} // namespace kinframe
