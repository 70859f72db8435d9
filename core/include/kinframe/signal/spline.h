#pragma once
// Cubic interpolating splines (METHODS.md §7): not-a-knot (MATLAB spline, scipy CubicSpline's
// default) and natural; 2 knots give a line, 3 knots with not-a-knot a parabola.

#include "kinframe/util/result.h"

#include <span>
#include <vector>

namespace kinframe {

enum class SplineEnd { NotAKnot, Natural };

/// The factorised slope system of a spline over fixed knots: fit many value sets over the same
/// knots (the coordinates of a point, the channels of a stream) for the price of one.
class SplineFactor {
  public:
    /// x strictly increasing, at least 2 knots, all finite. Errors say which.
    static Result<SplineFactor> make(std::span<const double> x,
                                     SplineEnd end = SplineEnd::NotAKnot);
    /// Knot slopes of the spline through y (y.size() == knot count; finite).
    void solveSlopes(std::span<const double> y, std::span<double> slopes) const;
    /// Value at t in piece i (x[i] ≤ t ≤ x[i+1]; outside, the piece is extended).
    [[nodiscard]] double evalPiece(size_t i, double t, std::span<const double> y,
                                   std::span<const double> slopes) const;
    [[nodiscard]] std::span<const double> knots() const { return m_x; }

  private:
    std::vector<double> m_x, m_dx, m_invDx;
    std::vector<double> m_w, m_invDiag, m_sup; // forward-eliminated tridiagonal system
    SplineEnd m_end = SplineEnd::NotAKnot;
};

/// A piecewise cubic in Hermite form over strictly increasing knots.
class CubicSpline {
  public:
    /// Fits y(x); x strictly increasing, at least 2 knots, all finite. Errors say which.
    static Result<CubicSpline> make(std::span<const double> x, std::span<const double> y,
                                    SplineEnd end = SplineEnd::NotAKnot);
    /// Fits y over the factor's knots; y must be finite and as long as the knots.
    static CubicSpline make(const SplineFactor& factor, std::span<const double> y);

    /// Value at t (the end pieces are extended outside the knots).
    [[nodiscard]] double eval(double t) const;
    /// Values at increasing ts (one pass, no search per point).
    void evalSorted(std::span<const double> ts, std::span<double> out) const;
    /// First derivative at t.
    [[nodiscard]] double derivative(double t) const;

    [[nodiscard]] std::span<const double> knots() const { return m_x; }

  private:
    [[nodiscard]] double evalIn(size_t i, double t) const;
    std::vector<double> m_x, m_y, m_s; // knots, values, slopes
};

} // namespace kinframe
