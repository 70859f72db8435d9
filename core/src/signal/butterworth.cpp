#include "kinframe/signal/butterworth.h"

#include <algorithm>
#include <cmath>

namespace kinframe {

Biquad makeButterworthLowPass(double cutoffHz, double rateHz) {
    // Bilinear transform with pre-warping, as scipy.signal.butter (fs = 2 normalisation).
    const double K = std::tan(M_PI * cutoffHz / rateHz);
    const double K2 = K * K;
    const double norm = 1.0 / (1.0 + std::sqrt(2.0) * K + K2);
    Biquad f;
    f.b = {K2 * norm, 2.0 * K2 * norm, K2 * norm};
    f.a = {1.0, 2.0 * (K2 - 1.0) * norm, (1.0 - std::sqrt(2.0) * K + K2) * norm};
    return f;
}

namespace {

// lfilter, direct form II transposed, with initial state z.
void lfilterInPlace(const Biquad& f, std::vector<double>& x, std::array<double, 2> z) {
    for (double& v : x) {
        const double in = v;
        const double y = f.b[0] * in + z[0];
        z[0] = f.b[1] * in - f.a[1] * y + z[1];
        z[1] = f.b[2] * in - f.a[2] * y;
        v = y;
    }
}

// scipy.signal.lfilter_zi: the state of a step response's steady state.
std::array<double, 2> lfilterZi(const Biquad& f) {
    // (I − companion(a)ᵀ) zi = b[1:] − a[1:] b[0]
    const double m00 = 1.0 + f.a[1];
    const double m01 = -1.0;
    const double m10 = f.a[2];
    const double m11 = 1.0;
    const double r0 = f.b[1] - f.a[1] * f.b[0];
    const double r1 = f.b[2] - f.a[2] * f.b[0];
    const double det = m00 * m11 - m01 * m10;
    return {(r0 * m11 - m01 * r1) / det, (m00 * r1 - m10 * r0) / det};
}

} // namespace

Result<std::vector<double>> filtfilt(const Biquad& f, std::span<const double> x) {
    constexpr size_t kPad = 9; // 3 · max(len(a), len(b))
    const size_t n = x.size();
    if (n <= kPad) {
        Error e;
        e.expected = "more than 9 samples for the zero-phase Butterworth filter";
        e.found = std::to_string(n);
        return e;
    }
    std::vector<double> ext;
    ext.reserve(n + 2 * kPad);
    for (size_t i = kPad; i >= 1; --i) {
        ext.push_back(2.0 * x[0] - x[i]);
    }
    ext.insert(ext.end(), x.begin(), x.end());
    for (size_t i = 1; i <= kPad; ++i) {
        ext.push_back(2.0 * x[n - 1] - x[n - 1 - i]);
    }
    const auto zi = lfilterZi(f);
    lfilterInPlace(f, ext, {zi[0] * ext.front(), zi[1] * ext.front()});
    std::reverse(ext.begin(), ext.end());
    lfilterInPlace(f, ext, {zi[0] * ext.front(), zi[1] * ext.front()});
    std::reverse(ext.begin(), ext.end());
    return std::vector<double>(ext.begin() + kPad, ext.begin() + static_cast<long>(kPad + n));
}

Result<ResidualAnalysis> calcResidualAnalysis(std::span<const double> x, double rateHz) {
    ResidualAnalysis r;
    for (double fc = 0.5; fc <= rateHz / 4.0 + 1e-9; fc += 0.5) {
        r.cutoffsHz.push_back(fc);
    }
    if (r.cutoffsHz.size() < 3) {
        return makeError("residual analysis needs a sampling rate of at least 6 Hz");
    }
    for (double fc : r.cutoffsHz) {
        auto y = filtfilt(makeButterworthLowPass(fc, rateHz), x);
        if (!y) {
            return y.error();
        }
        double ss = 0.0;
        for (size_t i = 0; i < x.size(); ++i) {
            const double d = x[i] - (*y)[i];
            ss += d * d;
        }
        r.residuals.push_back(std::sqrt(ss / static_cast<double>(x.size())));
    }
    const size_t m = r.cutoffsHz.size();
    const size_t tail =
        std::max<size_t>(2, static_cast<size_t>(std::ceil(0.4 * static_cast<double>(m))));
    // Least-squares line through the last `tail` points; its intercept is the noise level.
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (size_t i = m - tail; i < m; ++i) {
        sx += r.cutoffsHz[i];
        sy += r.residuals[i];
        sxx += r.cutoffsHz[i] * r.cutoffsHz[i];
        sxy += r.cutoffsHz[i] * r.residuals[i];
    }
    const double k = static_cast<double>(tail);
    const double slope = (k * sxy - sx * sy) / (k * sxx - sx * sx);
    r.noiseLevel = (sy - slope * sx) / k;
    r.chosenHz = r.cutoffsHz.back();
    for (size_t i = 0; i < m; ++i) {
        if (r.residuals[i] <= r.noiseLevel) {
            r.chosenHz = r.cutoffsHz[i];
            break;
        }
    }
    return r;
}

} // namespace kinframe
