#pragma once
// Statistics of METHODS.md §8: mean ± SD curves, cohort curves, Pearson r and RMSE, outliers,
// ranking and the Dawson & Trapp labels.

#include "kinframe/signal/correlation.h"
#include "kinframe/util/settings.h"

#include <cmath>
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

/// An angle difference in degrees on one branch: wrapped to (−180°, 180°].
double wrapDegrees(double d);
/// RMSE of two angle curves (degrees) with every per-sample difference wrapped to (−180°, 180°]
/// first (METHODS.md §8 as KinFrame amends it): never above 180°.
double calcAngleRmse(std::span<const double> a, std::span<const double> b);
/// a moved onto b's branch sample by sample: b + wrap(a − b) (NaN where either is NaN). Its
/// differences to b are the wrapped ones, for Bland–Altman and SPM{t}.
std::vector<double> alignBranch(std::span<const double> a, std::span<const double> b);
/// Whether a curve jumps by more than 90° between two consecutive samples (an angle jump: a
/// change of Euler branch or a flip, not a movement at 101 samples).
bool hasAngleJump(std::span<const double> curve);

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

/// A method's score for one movement and joint: mean r and RMSE on the movement's primary axis,
/// mean geodesic error (NaN where not computed).
struct MethodScore {
    std::string method;
    double meanR = NAN;
    double meanRmse = NAN;
    double meanGeo = NAN;
    // Set by rankMethods: the competition rank (1 = best, ties share the lowest) on each of the
    // three, and the final rank; 0 when the method is not ranked.
    int rankR = 0;
    int rankRmse = 0;
    int rankGeo = 0;
    int rank = 0;
};

/// The ranking rule (KinFrame's replacement of METHODS.md §8's "highest mean r"): a method with
/// all three scores is ranked by the sum of its ranks on r (descending), RMSE and geodesic error
/// (ascending), ties broken by r, then RMSE, then geodesic error. Methods missing a score come
/// last, unranked. Each rank counts only differences beyond a tolerance (r 0.005, RMSE and
/// geodesic error 0.5°); equal rank sums keep the input order. The first is never dominated:
/// no other method is better beyond the tolerances on r, RMSE and geodesic error at once (each
/// would give it a strictly better rank on all three).
std::vector<MethodScore> rankMethods(std::vector<MethodScore> scores);
/// Whether a is dominated by b: b better beyond the tolerances on r, RMSE and geodesic error.
bool isDominated(const MethodScore& a, const MethodScore& b);

/// Dawson & Trapp label of |r|: none, poor, moderate to good, very good to excellent; "n/a" for
/// NaN.
std::string labelCorrelation(double r);

} // namespace kinframe
