#include "kinframe/signal/sync.h"

#include <cstdio>

#include "kinframe/signal/correlation.h"
#include "kinframe/signal/spline.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace kinframe {

CrossCorrelation calcMaxCrossCorrelation(std::span<const double> x, std::span<const double> y,
                                         int maxLag) {
    CrossCorrelation best;
    best.correlation = std::numeric_limits<double>::quiet_NaN();
    const long nx = static_cast<long>(x.size());
    const long ny = static_cast<long>(y.size());
    // The lags four at a time (each r the bits of calcPearson of its overlap), then taken in
    // order: the first of equal maxima wins.
    constexpr size_t kBatch = 4;
    std::span<const double> xs[kBatch], ys[kBatch];
    long lags[kBatch];
    double rs[kBatch];
    size_t m = 0;
    auto flush = [&] {
        calcPearsonBatch(std::span(xs, m), std::span(ys, m), std::span(rs, m));
        for (size_t k = 0; k < m; ++k) {
            if (std::isfinite(rs[k]) &&
                (!std::isfinite(best.correlation) || rs[k] > best.correlation)) {
                best.correlation = rs[k];
                best.lag = static_cast<int>(lags[k]);
            }
        }
        m = 0;
    };
    for (long lag = -maxLag; lag <= maxLag; ++lag) {
        // x[i] with y[i + lag]
        const long i0 = std::max(0L, -lag);
        const long i1 = std::min(nx, ny - lag);
        if (i1 - i0 < 3) {
            continue;
        }
        xs[m] = x.subspan(static_cast<size_t>(i0), static_cast<size_t>(i1 - i0));
        ys[m] = y.subspan(static_cast<size_t>(i0 + lag), static_cast<size_t>(i1 - i0));
        lags[m++] = lag;
        if (m == kBatch) {
            flush();
        }
    }
    if (m > 0) {
        flush();
    }
    return best;
}

std::vector<double> calcDisplacementMagnitude(std::span<const Vec3> p) {
    std::vector<double> d(p.size(), 0.0);
    for (size_t k = 0; k < p.size(); ++k) {
        d[k] = (p[k] - p[0]).norm();
    }
    return d;
}

namespace {
// A series resampled linearly to n samples over its whole span.
std::vector<double> resampleLinear(const std::vector<double>& x, size_t n) {
    std::vector<double> out(n, std::numeric_limits<double>::quiet_NaN());
    if (x.size() < 2) {
        return out;
    }
    for (size_t i = 0; i < n; ++i) {
        const double u =
            static_cast<double>(i) * static_cast<double>(x.size() - 1) / static_cast<double>(n - 1);
        const size_t k = std::min(static_cast<size_t>(u), x.size() - 2);
        const double f = u - static_cast<double>(k);
        out[i] = x[k] + f * (x[k + 1] - x[k]);
    }
    return out;
}
} // namespace

double calcSyncCorrelation(std::span<const Vec3> mbPoint, std::span<const Vec3> kinectPoint) {
    const auto a = resampleLinear(calcDisplacementMagnitude(mbPoint), 101);
    const auto b = resampleLinear(calcDisplacementMagnitude(kinectPoint), 101);
    return calcPearson(a, b);
}

KinectChoice chooseKinect(std::span<const std::vector<Vec3>> clusterMarkers,
                          std::span<const std::vector<Vec3>> kinectJoints) {
    KinectChoice choice;
    std::vector<std::vector<double>> markers;
    for (const auto& m : clusterMarkers) {
        markers.push_back(calcDisplacementMagnitude(m));
    }
    double best = -std::numeric_limits<double>::infinity();
    for (size_t k = 0; k < kinectJoints.size(); ++k) {
        const std::vector<double> joint = calcDisplacementMagnitude(kinectJoints[k]);
        double r = std::numeric_limits<double>::quiet_NaN();
        for (const auto& m : markers) {
            const size_t shorter = std::min(m.size(), joint.size());
            const int maxLag = static_cast<int>(0.25 * static_cast<double>(shorter));
            const double c = calcMaxCrossCorrelation(joint, m, maxLag).correlation;
            if (std::isfinite(c) && (!std::isfinite(r) || c > r)) {
                r = c;
            }
        }
        choice.correlations.push_back(r);
        if (std::isfinite(r) && r > best) {
            best = r;
            choice.chosen = static_cast<int>(k);
        }
    }
    return choice;
}

PooledLag findPooledLag(std::span<const std::vector<double>> a,
                        std::span<const std::vector<double>> b, int maxLag, size_t minOverlap) {
    PooledLag best;
    best.correlation = std::numeric_limits<double>::quiet_NaN();
    const size_t C = std::min(a.size(), b.size());
    for (int lag = -maxLag; lag <= maxLag; ++lag) {
        double cov = 0.0, va = 0.0, vb = 0.0;
        size_t pairs = 0; // samples with at least one channel paired
        size_t span = 0;
        for (size_t c = 0; c < C; ++c) {
            const auto& x = a[c];
            const auto& y = b[c];
            const long i0 = std::max(0L, -static_cast<long>(lag));
            const long i1 = std::min(static_cast<long>(x.size()),
                                     static_cast<long>(y.size()) - static_cast<long>(lag));
            // Two passes: the channel's means over its finite pairs, then the sums.
            double sx = 0.0, sy = 0.0;
            size_t n = 0;
            for (long i = i0; i < i1; ++i) {
                const double u = x[static_cast<size_t>(i)];
                const double v = y[static_cast<size_t>(i + lag)];
                if (std::isfinite(u) && std::isfinite(v)) {
                    sx += u;
                    sy += v;
                    ++n;
                }
            }
            span = std::max(span, i1 > i0 ? static_cast<size_t>(i1 - i0) : size_t{0});
            if (n < 3) {
                continue;
            }
            pairs = std::max(pairs, n);
            const double mx = sx / static_cast<double>(n);
            const double my = sy / static_cast<double>(n);
            for (long i = i0; i < i1; ++i) {
                const double u = x[static_cast<size_t>(i)];
                const double v = y[static_cast<size_t>(i + lag)];
                if (std::isfinite(u) && std::isfinite(v)) {
                    cov += (u - mx) * (v - my);
                    va += (u - mx) * (u - mx);
                    vb += (v - my) * (v - my);
                }
            }
        }
        if (span < minOverlap || pairs < minOverlap || !(va > 0.0) || !(vb > 0.0)) {
            continue;
        }
        const double r = cov / std::sqrt(va * vb);
        if (std::isfinite(r) && (!std::isfinite(best.correlation) || r > best.correlation)) {
            best.correlation = r;
            best.lag = lag;
            best.overlap = span;
        }
    }
    return best;
}

Result<EventPair> proposeEvents(std::span<const double> times, std::span<const Vec3> p) {
    if (times.size() != p.size() || times.size() < 3) {
        return makeError("event proposal needs at least 3 samples");
    }
    Vec3 mean = Vec3::Zero();
    size_t count = 0;
    for (size_t k = 0; k < p.size() && times[k] - times[0] <= 0.5 + 1e-12; ++k) {
        mean += p[k];
        ++count;
    }
    mean /= static_cast<double>(count);
    std::vector<double> d(p.size());
    double peak = 0.0;
    for (size_t k = 0; k < p.size(); ++k) {
        d[k] = (p[k] - mean).norm();
        peak = std::max(peak, d[k]);
    }
    if (!(peak > 0.0) || !std::isfinite(peak)) {
        return makeError("event proposal: the representative point does not move");
    }
    const double threshold = 0.1 * peak;
    size_t first = p.size();
    size_t last = 0;
    for (size_t k = 0; k < p.size(); ++k) {
        if (d[k] > threshold) {
            first = std::min(first, k);
            last = k;
        }
    }
    return EventPair{times[first], times[last]};
}

int findLargestRangeAxis(std::span<const Vec3> p) {
    Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity());
    Vec3 hi = -lo;
    for (const Vec3& v : p) {
        if (v.allFinite()) {
            lo = lo.cwiseMin(v);
            hi = hi.cwiseMax(v);
        }
    }
    int axis = 0;
    (hi - lo).maxCoeff(&axis);
    return axis;
}

double mapThroughEvents(const EventPair& from, const EventPair& to, double t) {
    if (!(from.endS > from.startS)) {
        return to.startS + (t - from.startS);
    }
    return to.startS + (t - from.startS) * (to.endS - to.startS) / (from.endS - from.startS);
}

std::vector<double> makeNormalisedTimes(const EventPair& e) {
    std::vector<double> t(101);
    for (int p = 0; p <= 100; ++p) {
        t[static_cast<size_t>(p)] = e.startS + (p / 100.0) * (e.endS - e.startS);
    }
    return t;
}

Result<TimeNormalisation> TimeNormalisation::make(std::span<const double> times,
                                                  const EventPair& events) {
    const double tol = 1e-9;
    if (times.empty() || !(events.endS > events.startS) || events.startS < times.front() - tol ||
        events.endS > times.back() + tol) {
        Error e;
        char buf[160];
        if (times.empty()) {
            e.expected = "samples to normalise";
            e.found = "none";
            return e;
        }
        std::snprintf(buf, sizeof buf, "events within the recording (%.3f … %.3f s)", times.front(),
                      times.back());
        e.expected = events.endS > events.startS ? buf : "an end event after the start event";
        std::snprintf(buf, sizeof buf, "%.3f … %.3f s", events.startS, events.endS);
        e.found = buf;
        return e;
    }
    auto factor = SplineFactor::make(times, SplineEnd::NotAKnot);
    if (!factor) {
        return factor.error();
    }
    TimeNormalisation n(std::move(*factor));
    n.m_times = makeNormalisedTimes(events);
    n.m_weights.resize(n.m_times.size());
    for (size_t p = 0, i = 0; p < n.m_times.size(); ++p) {
        while (i + 2 < times.size() && n.m_times[p] >= times[i + 1]) {
            ++i;
        }
        n.m_weights[p] = n.m_factor.weightsAt(i, n.m_times[p]);
    }
    return n;
}

void TimeNormalisation::evaluate(std::span<const double> values, std::span<double> out101) const {
    const double* v = values.data();
    double* o = out101.data();
    evaluate(std::span<const double* const>(&v, 1), std::span<double* const>(&o, 1));
}

void TimeNormalisation::evaluate(std::span<const double* const> values,
                                 std::span<double* const> out101) const {
    const size_t n = m_factor.knots().size();
    m_slopes.resize(n * values.size());
    std::vector<double*> slopes(values.size());
    for (size_t c = 0; c < values.size(); ++c) {
        slopes[c] = m_slopes.data() + c * n;
    }
    m_factor.solveSlopes(values, slopes);
    for (size_t c = 0; c < values.size(); ++c) {
        for (size_t p = 0; p < m_weights.size(); ++p) {
            out101[c][p] = SplineFactor::evalWeights(m_weights[p], values[c], slopes[c]);
        }
    }
}

void TimeNormalisation::evaluateInterleaved(const double* values, size_t stride, size_t lanes,
                                            double* out) const {
    const size_t n = m_factor.knots().size();
    if (lanes == 0 || n == 0) {
        return;
    }
    // Which channels are finite throughout: v − v is +0 for a finite v, NaN otherwise.
    thread_local std::vector<double> badBuffer;
    badBuffer.assign(lanes, 0.0);
    double* __restrict bad = badBuffer.data();
    for (size_t i = 0; i < n; ++i) {
        const double* __restrict v = values + i * stride;
        for (size_t c = 0; c < lanes; ++c) {
            bad[c] += v[c] - v[c];
        }
    }
    // Each run of finite channels solved and evaluated side by side (a stream's absent points,
    // such as the orientations a leaf joint does not have, cost nothing); the others NaN.
    const size_t from = m_weights.empty() ? n : m_weights.front().piece;
    for (size_t c0 = 0; c0 < lanes;) {
        size_t c1 = c0;
        while (c1 < lanes && (bad[c1] == 0.0) == (bad[c0] == 0.0)) {
            ++c1;
        }
        const size_t run = c1 - c0;
        if (bad[c0] != 0.0) {
            for (size_t p = 0; p < m_weights.size(); ++p) {
                std::fill_n(out + p * lanes + c0, run, std::numeric_limits<double>::quiet_NaN());
            }
            c0 = c1;
            continue;
        }
        m_slopes.resize(n * run);
        m_factor.solveSlopesInterleaved(values + c0, stride, run, m_slopes.data(), from);
        for (size_t p = 0; p < m_weights.size(); ++p) {
            const SplineFactor::Weights& w = m_weights[p];
            const double* __restrict y0 = values + w.piece * stride + c0;
            const double* __restrict y1 = y0 + stride;
            const double* __restrict s0 = m_slopes.data() + w.piece * run;
            const double* __restrict s1 = s0 + run;
            double* __restrict o = out + p * lanes + c0;
            for (size_t c = 0; c < run; ++c) {
                o[c] = w.y0 * y0[c] + w.s0 * s0[c] + w.y1 * y1[c] + w.s1 * s1[c];
            }
        }
        c0 = c1;
    }
}

Result<std::vector<double>> normaliseTime(std::span<const double> times,
                                          std::span<const double> values, const EventPair& events) {
    auto n = TimeNormalisation::make(times, events);
    if (!n) {
        return n.error();
    }
    std::vector<double> out(101);
    n->evaluate(values, out);
    return out;
}

} // namespace kinframe
