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
    /// The checks of make alone (the same errors, in the same order), without the factoring.
    static Status checkKnots(std::span<const double> x);
    /// Knot slopes of the spline through y (y.size() == knot count; finite).
    void solveSlopes(std::span<const double> y, std::span<double> slopes) const;
    /// The knot slopes of several series at once (ys[c] and slopes[c] each as long as the knots):
    /// for each series the same arithmetic as solveSlopes, so the same bits; the series are
    /// interleaved so that their recurrences overlap.
    void solveSlopes(std::span<const double* const> ys, std::span<double* const> slopes) const;
    /// The knot slopes of `lanes` series stored interleaved: series c's value at knot i at
    /// y[i·stride + c], its slope written to s[i·lanes + c]. For each series the arithmetic of
    /// solveSlopes, so the same bits, with the series side by side in memory (no gathering, and
    /// the compiler's vector registers hold several). Slopes below knot `from` are not final
    /// (evaluations that read none of them skip that part of the back substitution). A series
    /// that is not finite gives slopes that are not to be used.
    void solveSlopesInterleaved(const double* y, size_t stride, size_t lanes, double* s,
                                size_t from = 0) const;
    /// Value at t in piece i (x[i] ≤ t ≤ x[i+1]; outside, the piece is extended).
    [[nodiscard]] double evalPiece(size_t i, double t, std::span<const double> y,
                                   std::span<const double> slopes) const;
    /// The Hermite weights of t in piece i, shared by every series over these knots:
    /// evalPiece(i, t, y, s) == evalWeights(weightsAt(i, t), y, s), bit for bit.
    struct Weights {
        size_t piece = 0;
        double y0 = 0, s0 = 0, y1 = 0, s1 = 0;
    };
    [[nodiscard]] Weights weightsAt(size_t i, double t) const;
    [[nodiscard]] static double evalWeights(const Weights& w, const double* y, const double* s) {
        return w.y0 * y[w.piece] + w.s0 * s[w.piece] + w.y1 * y[w.piece + 1] +
               w.s1 * s[w.piece + 1];
    }
    [[nodiscard]] std::span<const double> knots() const { return m_x; }

  private:
    template <size_t N> void solveSlopesN(const double* const* ys, double* const* ss) const;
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
