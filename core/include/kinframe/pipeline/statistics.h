#pragma once
// Statistics of METHODS.md §8: mean ± SD curves, cohort curves, Pearson r and RMSE, outliers,
// ranking and the Dawson & Trapp labels.

#include "kinframe/signal/correlation.h"
#include "kinframe/util/settings.h"

#include <optional>
#include <span>
#include <string>
#include <vector>

namespace kinframe {

/// Per-sample mean and sample SD (n − 1) of equally long curves; SD is NaN when n < 2.
struct MeanSdCurve {
    std::vector<double> mean;
    std::vector<double> sd;
    int n = 0;
};
MeanSdCurve calcMeanSd(std::span<const std::vector<double>> curves);

/// Cohort curve from subject means and SDs with the chosen band.
MeanSdCurve calcCohortCurve(std::span<const std::vector<double>> subjectMeans,
                            std::span<const std::vector<double>> subjectSds, BandMode band);

/// Root mean square difference of two equally long curves.
double calcRmse(std::span<const double> a, std::span<const double> b);

/// Mean and sample SD over the finite values; n counts them (NaN values are left out).
struct Summary {
    double mean = 0.0;
    double sd = 0.0;
    int n = 0;
    int excluded = 0; // non-finite values left out
};
Summary summarise(std::span<const double> values);

/// numpy.nanpercentile(values, q) with linear interpolation: NaN values are left out; NaN when
/// none is left.
double calcPercentile(std::vector<double> values, double q);

/// Subjects whose curve has an RMS distance to the per-sample median curve above
/// Q3 + 3·IQR of those distances.
std::vector<bool> findOutlierCurves(std::span<const std::vector<double>> curves);

/// A method's score for one movement, joint and axis.
struct MethodScore {
    std::string method;
    double meanR = 0.0;
    double meanRmse = 0.0;
};

/// Sorted by mean r (descending), ties by mean RMSE (ascending); undefined r last.
std::vector<MethodScore> rankMethods(std::vector<MethodScore> scores);

/// Dawson & Trapp label of |r|: none, poor, moderate to good, very good to excellent; "n/a" for
/// NaN.
std::string labelCorrelation(double r);

} // namespace kinframe
