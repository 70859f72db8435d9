#include "kinframe/signal/spline.h"

#include <algorithm>
#include <cmath>

namespace kinframe {

namespace {
double hermite(double x0, double h, double y0, double y1, double s0, double s1, double t) {
    const double u = (t - x0) / h;
    const double u2 = u * u;
    const double u3 = u2 * u;
    return (2 * u3 - 3 * u2 + 1) * y0 + (u3 - 2 * u2 + u) * h * s0 + (-2 * u3 + 3 * u2) * y1 +
           (u3 - u2) * h * s1;
}
} // namespace

Status SplineFactor::checkKnots(std::span<const double> x) {
    const size_t n = x.size();
    if (n < 2) {
        return makeError("spline: needs at least 2 points, found " + std::to_string(n));
    }
    for (size_t i = 0; i < n; ++i) {
        if (!std::isfinite(x[i])) {
            return makeError("spline: point " + std::to_string(i) + " is not finite");
        }
        if (i > 0 && !(x[i] > x[i - 1])) {
            return makeError("spline: x must be strictly increasing at point " + std::to_string(i));
        }
    }
    return Ok{};
}

Result<SplineFactor> SplineFactor::make(std::span<const double> x, SplineEnd end) {
    const size_t n = x.size();
    if (auto st = checkKnots(x); !st) {
        return st.error();
    }
    SplineFactor f;
    f.m_end = end;
    f.m_x.assign(x.begin(), x.end());
    f.m_dx.resize(n - 1);
    f.m_invDx.resize(n - 1);
    for (size_t i = 0; i + 1 < n; ++i) {
        f.m_dx[i] = x[i + 1] - x[i];
        f.m_invDx[i] = 1.0 / f.m_dx[i];
    }
    if (n == 2 || (n == 3 && end == SplineEnd::NotAKnot)) {
        return f; // closed forms in solveSlopes
    }
    // Tridiagonal system for the slopes: sub[i] s[i-1] + diag[i] s[i] + sup[i] s[i+1] = rhs[i].
    const auto& dx = f.m_dx;
    std::vector<double> sub(n, 0.0);
    std::vector<double> diag(n, 0.0);
    f.m_sup.assign(n, 0.0);
    for (size_t i = 1; i + 1 < n; ++i) {
        sub[i] = dx[i];
        diag[i] = 2.0 * (dx[i - 1] + dx[i]);
        f.m_sup[i] = dx[i - 1];
    }
    if (end == SplineEnd::NotAKnot) {
        // Third derivative continuous at the second and the second-last knot (scipy's rows).
        diag[0] = dx[1];
        f.m_sup[0] = x[2] - x[0];
        sub[n - 1] = x[n - 1] - x[n - 3];
        diag[n - 1] = dx[n - 3];
    } else {
        diag[0] = 2.0;
        f.m_sup[0] = 1.0;
        sub[n - 1] = 1.0;
        diag[n - 1] = 2.0;
    }
    // Thomas forward elimination, kept for every right-hand side.
    f.m_w.assign(n, 0.0);
    for (size_t i = 1; i < n; ++i) {
        f.m_w[i] = sub[i] / diag[i - 1];
        diag[i] -= f.m_w[i] * f.m_sup[i - 1];
    }
    f.m_invDiag.resize(n);
    for (size_t i = 0; i < n; ++i) {
        f.m_invDiag[i] = 1.0 / diag[i];
    }
    return f;
}

void SplineFactor::solveSlopes(std::span<const double> y, std::span<double> s) const {
    const size_t n = m_x.size();
    const auto& dx = m_dx;
    auto slope = [&](size_t i) { return (y[i + 1] - y[i]) * m_invDx[i]; };
    if (n == 2) {
        s[0] = s[1] = slope(0);
        return;
    }
    if (n == 3 && m_end == SplineEnd::NotAKnot) {
        // The parabola through the three points (scipy does the same).
        const double m0 = slope(0);
        const double c = (slope(1) - m0) / (m_x[2] - m_x[0]);
        for (size_t i = 0; i < 3; ++i) {
            s[i] = m0 + c * ((m_x[i] - m_x[0]) + (m_x[i] - m_x[1]));
        }
        return;
    }
    // Right-hand side, eliminated on the fly, written into s.
    double mPrev = slope(0);
    if (m_end == SplineEnd::NotAKnot) {
        const double d0 = m_x[2] - m_x[0];
        s[0] = ((dx[0] + 2.0 * d0) * dx[1] * mPrev + dx[0] * dx[0] * slope(1)) / d0;
    } else {
        s[0] = 3.0 * mPrev;
    }
    for (size_t i = 1; i + 1 < n; ++i) {
        const double m = slope(i);
        const double rhs = 3.0 * (dx[i] * mPrev + dx[i - 1] * m);
        s[i] = rhs - m_w[i] * s[i - 1];
        mPrev = m;
    }
    double last = 0.0;
    if (m_end == SplineEnd::NotAKnot) {
        const double d1 = m_x[n - 1] - m_x[n - 3];
        last = (dx[n - 2] * dx[n - 2] * slope(n - 3) +
                (2.0 * d1 + dx[n - 2]) * dx[n - 3] * slope(n - 2)) /
               d1;
    } else {
        last = 3.0 * slope(n - 2);
    }
    s[n - 1] = (last - m_w[n - 1] * s[n - 2]) * m_invDiag[n - 1];
    for (size_t i = n - 1; i-- > 0;) {
        s[i] = (s[i] - m_sup[i] * s[i + 1]) * m_invDiag[i];
    }
}

// solveSlopes's general case (n ≥ 4, or n = 3 with natural ends) for N series, each with
// exactly its operations.
template <size_t N>
void SplineFactor::solveSlopesN(const double* const* ys, double* const* ss) const {
    const size_t n = m_x.size();
    const auto& dx = m_dx;
    double mPrev[N];
    for (size_t c = 0; c < N; ++c) {
        mPrev[c] = (ys[c][1] - ys[c][0]) * m_invDx[0];
    }
    if (m_end == SplineEnd::NotAKnot) {
        const double d0 = m_x[2] - m_x[0];
        for (size_t c = 0; c < N; ++c) {
            const double m1 = (ys[c][2] - ys[c][1]) * m_invDx[1];
            ss[c][0] = ((dx[0] + 2.0 * d0) * dx[1] * mPrev[c] + dx[0] * dx[0] * m1) / d0;
        }
    } else {
        for (size_t c = 0; c < N; ++c) {
            ss[c][0] = 3.0 * mPrev[c];
        }
    }
    for (size_t i = 1; i + 1 < n; ++i) {
        for (size_t c = 0; c < N; ++c) {
            const double m = (ys[c][i + 1] - ys[c][i]) * m_invDx[i];
            const double rhs = 3.0 * (dx[i] * mPrev[c] + dx[i - 1] * m);
            ss[c][i] = rhs - m_w[i] * ss[c][i - 1];
            mPrev[c] = m;
        }
    }
    for (size_t c = 0; c < N; ++c) {
        const double* y = ys[c];
        double last = 0.0;
        if (m_end == SplineEnd::NotAKnot) {
            const double d1 = m_x[n - 1] - m_x[n - 3];
            const double ma = (y[n - 2] - y[n - 3]) * m_invDx[n - 3];
            const double mb = (y[n - 1] - y[n - 2]) * m_invDx[n - 2];
            last = (dx[n - 2] * dx[n - 2] * ma + (2.0 * d1 + dx[n - 2]) * dx[n - 3] * mb) / d1;
        } else {
            last = 3.0 * ((y[n - 1] - y[n - 2]) * m_invDx[n - 2]);
        }
        ss[c][n - 1] = (last - m_w[n - 1] * ss[c][n - 2]) * m_invDiag[n - 1];
    }
    for (size_t i = n - 1; i-- > 0;) {
        for (size_t c = 0; c < N; ++c) {
            ss[c][i] = (ss[c][i] - m_sup[i] * ss[c][i + 1]) * m_invDiag[i];
        }
    }
}

void SplineFactor::solveSlopesInterleaved(const double* y, size_t stride, size_t lanes, double* s,
                                          size_t from) const {
    const size_t n = m_x.size();
    if (lanes == 0) {
        return;
    }
    if (n == 2 || (n == 3 && m_end == SplineEnd::NotAKnot)) {
        // The closed forms, one series at a time.
        std::vector<double> yc(n), sc(n);
        for (size_t c = 0; c < lanes; ++c) {
            for (size_t i = 0; i < n; ++i) {
                yc[i] = y[i * stride + c];
            }
            solveSlopes(yc, sc);
            for (size_t i = 0; i < n; ++i) {
                s[i * lanes + c] = sc[i];
            }
        }
        return;
    }
    const auto& dx = m_dx;
    thread_local std::vector<double> mPrevBuffer;
    mPrevBuffer.resize(lanes);
    double* __restrict mPrev = mPrevBuffer.data();
    {
        const double* __restrict y0 = y;
        const double* __restrict y1 = y + stride;
        const double* __restrict y2 = y + 2 * stride;
        double* __restrict s0 = s;
        const double inv0 = m_invDx[0];
        for (size_t c = 0; c < lanes; ++c) {
            mPrev[c] = (y1[c] - y0[c]) * inv0;
        }
        if (m_end == SplineEnd::NotAKnot) {
            const double d0 = m_x[2] - m_x[0];
            const double inv1 = m_invDx[1];
            for (size_t c = 0; c < lanes; ++c) {
                const double m1 = (y2[c] - y1[c]) * inv1;
                s0[c] = ((dx[0] + 2.0 * d0) * dx[1] * mPrev[c] + dx[0] * dx[0] * m1) / d0;
            }
        } else {
            for (size_t c = 0; c < lanes; ++c) {
                s0[c] = 3.0 * mPrev[c];
            }
        }
    }
    for (size_t i = 1; i + 1 < n; ++i) {
        const double* __restrict yi = y + i * stride;
        const double* __restrict yn = yi + stride;
        const double* __restrict sp = s + (i - 1) * lanes;
        double* __restrict si = s + i * lanes;
        const double inv = m_invDx[i], dxi = dx[i], dxp = dx[i - 1], w = m_w[i];
        for (size_t c = 0; c < lanes; ++c) {
            const double m = (yn[c] - yi[c]) * inv;
            const double rhs = 3.0 * (dxi * mPrev[c] + dxp * m);
            si[c] = rhs - w * sp[c];
            mPrev[c] = m;
        }
    }
    {
        const double* __restrict ya = y + (n - 3) * stride;
        const double* __restrict yb = y + (n - 2) * stride;
        const double* __restrict yc = y + (n - 1) * stride;
        const double* __restrict sp = s + (n - 2) * lanes;
        double* __restrict sl = s + (n - 1) * lanes;
        const double w = m_w[n - 1], inv = m_invDiag[n - 1];
        if (m_end == SplineEnd::NotAKnot) {
            const double d1 = m_x[n - 1] - m_x[n - 3];
            const double invA = m_invDx[n - 3], invB = m_invDx[n - 2];
            for (size_t c = 0; c < lanes; ++c) {
                const double ma = (yb[c] - ya[c]) * invA;
                const double mb = (yc[c] - yb[c]) * invB;
                const double last =
                    (dx[n - 2] * dx[n - 2] * ma + (2.0 * d1 + dx[n - 2]) * dx[n - 3] * mb) / d1;
                sl[c] = (last - w * sp[c]) * inv;
            }
        } else {
            const double invB = m_invDx[n - 2];
            for (size_t c = 0; c < lanes; ++c) {
                const double last = 3.0 * ((yc[c] - yb[c]) * invB);
                sl[c] = (last - w * sp[c]) * inv;
            }
        }
    }
    for (size_t i = n - 1; i-- > from;) {
        double* __restrict si = s + i * lanes;
        const double* __restrict sn = si + lanes;
        const double sup = m_sup[i], inv = m_invDiag[i];
        for (size_t c = 0; c < lanes; ++c) {
            si[c] = (si[c] - sup * sn[c]) * inv;
        }
    }
}

void SplineFactor::solveSlopes(std::span<const double* const> ys,
                               std::span<double* const> slopes) const {
    const size_t n = m_x.size();
    if (n == 2 || (n == 3 && m_end == SplineEnd::NotAKnot)) {
        for (size_t c = 0; c < ys.size(); ++c) {
            solveSlopes(std::span<const double>(ys[c], n), std::span<double>(slopes[c], n));
        }
        return;
    }
    size_t c = 0;
    for (; c + 4 <= ys.size(); c += 4) {
        solveSlopesN<4>(ys.data() + c, slopes.data() + c);
    }
    switch (ys.size() - c) {
    case 3:
        solveSlopesN<3>(ys.data() + c, slopes.data() + c);
        break;
    case 2:
        solveSlopesN<2>(ys.data() + c, slopes.data() + c);
        break;
    case 1:
        solveSlopesN<1>(ys.data() + c, slopes.data() + c);
        break;
    default:
        break;
    }
}

double SplineFactor::evalPiece(size_t i, double t, std::span<const double> y,
                               std::span<const double> s) const {
    return evalWeights(weightsAt(i, t), y.data(), s.data());
}

SplineFactor::Weights SplineFactor::weightsAt(size_t i, double t) const {
    // hermite()'s terms, each factor formed as it forms them.
    const double h = m_dx[i];
    const double u = (t - m_x[i]) / h;
    const double u2 = u * u;
    const double u3 = u2 * u;
    return Weights{i, 2 * u3 - 3 * u2 + 1, (u3 - 2 * u2 + u) * h, -2 * u3 + 3 * u2, (u3 - u2) * h};
}

Result<CubicSpline> CubicSpline::make(std::span<const double> x, std::span<const double> y,
                                      SplineEnd end) {
    if (x.size() != y.size()) {
        return makeError("spline: x and y differ in length");
    }
    for (size_t i = 0; i < y.size(); ++i) {
        if (!std::isfinite(y[i])) {
            return makeError("spline: point " + std::to_string(i) + " is not finite");
        }
    }
    auto f = SplineFactor::make(x, end);
    if (!f) {
        return f.error();
    }
    return make(*f, y);
}

CubicSpline CubicSpline::make(const SplineFactor& factor, std::span<const double> y) {
    CubicSpline s;
    s.m_x.assign(factor.knots().begin(), factor.knots().end());
    s.m_y.assign(y.begin(), y.end());
    s.m_s.assign(y.size(), 0.0);
    factor.solveSlopes(y, s.m_s);
    return s;
}

double CubicSpline::evalIn(size_t i, double t) const {
    return hermite(m_x[i], m_x[i + 1] - m_x[i], m_y[i], m_y[i + 1], m_s[i], m_s[i + 1], t);
}

double CubicSpline::eval(double t) const {
    const auto it = std::upper_bound(m_x.begin(), m_x.end(), t);
    size_t i = it == m_x.begin() ? 0 : static_cast<size_t>(it - m_x.begin()) - 1;
    i = std::min(i, m_x.size() - 2);
    return evalIn(i, t);
}

void CubicSpline::evalSorted(std::span<const double> ts, std::span<double> out) const {
    size_t i = 0;
    const size_t last = m_x.size() - 2;
    for (size_t k = 0; k < ts.size(); ++k) {
        while (i < last && ts[k] >= m_x[i + 1]) {
            ++i;
        }
        out[k] = evalIn(i, ts[k]);
    }
}

double CubicSpline::derivative(double t) const {
    const auto it = std::upper_bound(m_x.begin(), m_x.end(), t);
    size_t i = it == m_x.begin() ? 0 : static_cast<size_t>(it - m_x.begin()) - 1;
    i = std::min(i, m_x.size() - 2);
    const double h = m_x[i + 1] - m_x[i];
    const double u = (t - m_x[i]) / h;
    const double d00 = (6 * u * u - 6 * u) / h;
    const double d10 = 3 * u * u - 4 * u + 1;
    const double d01 = (-6 * u * u + 6 * u) / h;
    const double d11 = 3 * u * u - 2 * u;
    return d00 * m_y[i] + d10 * m_s[i] + d01 * m_y[i + 1] + d11 * m_s[i + 1];
}

} // namespace kinframe
