#pragma once
// Second-order Butterworth low-pass, zero-phase filtfilt as scipy's defaults, and Winter's
// residual analysis for the cut-off (METHODS.md §7).

#include "kinframe/util/result.h"

#include <array>
#include <span>
#include <vector>

namespace kinframe {

/// Transfer function b/a of a biquad (a[0] = 1).
struct Biquad {
    std::array<double, 3> b{};
    std::array<double, 3> a{};
};

/// scipy.signal.butter(2, cutoffHz / (rateHz / 2)); precondition 0 < cutoff < rate/2.
Biquad makeButterworthLowPass(double cutoffHz, double rateHz);

/// scipy.signal.filtfilt(b, a, x) with padtype "odd", padlen 9 and lfilter_zi initial
/// conditions. An error when x has 9 samples or fewer (scipy raises there too).
Result<std::vector<double>> filtfilt(const Biquad& f, std::span<const double> x);

/// Winter's residual analysis: candidates 0.5, 1.0, … up to rate/4; R(fc) = rms(x − x̂_fc);
/// a line fitted to the last 40 % of the candidates (ceil) gives the noise level a at fc = 0;
/// the cut-off is the smallest candidate with R(fc) ≤ a (the largest when none is).
struct ResidualAnalysis {
    std::vector<double> cutoffsHz;
    std::vector<double> residuals;
    double noiseLevel = 0.0;
    double chosenHz = 0.0;
};

Result<ResidualAnalysis> calcResidualAnalysis(std::span<const double> x, double rateHz);

} // namespace kinframe
