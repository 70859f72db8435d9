#include "kinframe/signal/gaps.h"

#include "kinframe/signal/spline.h"

#include <cmath>
#include <optional>

namespace kinframe {

bool isMissingSample(double x, double y, double z) {
    if (std::isnan(x) || std::isnan(y) || std::isnan(z)) {
        return true;
    }
    return x == 0.0 && y == 0.0 && z == 0.0;
}

std::vector<unsigned char> makeKinectMissingMask(std::span<const double> xyz,
                                                 std::span<const int> states, size_t* inferred) {
    std::vector<unsigned char> mask(states.size(), 0);
    size_t count = 0;
    for (size_t k = 0; k < states.size(); ++k) {
        mask[k] =
            states[k] == kNotTracked || isMissingSample(xyz[3 * k], xyz[3 * k + 1], xyz[3 * k + 2]);
        count += (!mask[k] && states[k] == kInferred) ? 1 : 0;
    }
    if (inferred != nullptr) {
        *inferred = count;
    }
    return mask;
}

std::vector<Gap> GapReport::longerThan(double seconds) const {
    std::vector<Gap> out;
    for (const Gap& g : gaps) {
        if (g.durationS > seconds) {
            out.push_back(g);
        }
    }
    return out;
}

namespace {

// What filling one point needs, and every check it makes, in its order: the valid samples, the
// report of the gaps, the spline's knots (checked; factored when factor is given) and the valid
// samples' finiteness (where there are gaps to fill).
struct GapPlan {
    GapReport report;
    std::vector<size_t> valid;
    std::vector<double> tv;
    bool complete = false; // no gap: nothing to fill or check further
};

Result<GapPlan> planPointGaps(std::span<const double> times, std::span<const double> xyz,
                              std::span<const unsigned char> missing, const std::string& pointName,
                              std::optional<SplineFactor>* factor) {
    const size_t n = times.size();
    GapPlan plan;
    plan.tv.reserve(n);
    plan.valid.reserve(n);
    for (size_t k = 0; k < n; ++k) {
        if (!missing[k]) {
            plan.valid.push_back(k);
            plan.tv.push_back(times[k]);
        }
    }
    if (plan.valid.size() == n) {
        plan.complete = true;
        return plan;
    }
    if (plan.valid.size() < 2) {
        return makeError("point " + pointName + " has " + std::to_string(plan.valid.size()) +
                         " valid samples of " + std::to_string(n) + "; at least 2 are needed");
    }
    // Runs of missing samples, for the quality report.
    for (size_t k = 0; k < n;) {
        if (!missing[k]) {
            ++k;
            continue;
        }
        Gap g;
        g.first = k;
        while (k < n && missing[k]) {
            ++k;
        }
        g.last = k - 1;
        const double before = g.first > 0 ? times[g.first - 1] : times[g.first];
        const double after = k < n ? times[k] : times[g.last];
        g.durationS = after - before;
        plan.report.missing += g.last - g.first + 1;
        plan.report.gaps.push_back(g);
    }
    Status knots = Ok{};
    if (factor != nullptr) {
        auto f = SplineFactor::make(plan.tv, SplineEnd::NotAKnot);
        if (f) {
            *factor = std::move(*f);
        } else {
            knots = f.error();
        }
    } else {
        knots = SplineFactor::checkKnots(plan.tv);
    }
    if (!knots) {
        Error e = knots.error();
        e.message = "point " + pointName + ": " + e.message;
        return e;
    }
    for (size_t c = 0; c < 3; ++c) {
        for (size_t k : plan.valid) {
            if (!std::isfinite(xyz[3 * k + c])) {
                return makeError("point " + pointName + ": sample " + std::to_string(k) +
                                 " is not finite");
            }
        }
    }
    return plan;
}

} // namespace

Result<GapReport> scanPointGaps(std::span<const double> times, std::span<const double> xyz,
                                std::span<const unsigned char> missing,
                                const std::string& pointName) {
    auto plan = planPointGaps(times, xyz, missing, pointName, nullptr);
    if (!plan) {
        return plan.error();
    }
    return std::move(plan->report);
}

Result<GapReport> fillPointGaps(std::span<const double> times, std::span<double> xyz,
                                std::span<const unsigned char> missing,
                                const std::string& pointName) {
    std::optional<SplineFactor> factor;
    auto plan = planPointGaps(times, xyz, missing, pointName, &factor);
    if (!plan) {
        return plan.error();
    }
    if (plan->complete) {
        return std::move(plan->report);
    }
    const std::vector<size_t>& valid = plan->valid;
    const GapReport& report = plan->report;
    // The three coordinates' slope systems solved together.
    const size_t nv = valid.size();
    std::vector<double> yv(3 * nv);
    std::vector<double> slopes(3 * nv);
    for (size_t c = 0; c < 3; ++c) {
        for (size_t i = 0; i < nv; ++i) {
            yv[c * nv + i] = xyz[3 * valid[i] + c];
        }
    }
    const double* ys[3] = {yv.data(), yv.data() + nv, yv.data() + 2 * nv};
    double* ss[3] = {slopes.data(), slopes.data() + nv, slopes.data() + 2 * nv};
    factor->solveSlopes(ys, ss);
    // Each gap lies inside one piece: between the valid samples around it.
    size_t piece = 0;
    for (const Gap& g : report.gaps) {
        while (piece + 1 < nv && valid[piece + 1] < g.first) {
            ++piece;
        }
        for (size_t k = g.first; k <= g.last; ++k) {
            if (k < valid.front() || k > valid.back()) {
                for (size_t c = 0; c < 3; ++c) { // leading or trailing gap: hold
                    xyz[3 * k + c] = k < valid.front() ? ys[c][0] : ys[c][nv - 1];
                }
                continue;
            }
            const SplineFactor::Weights w = factor->weightsAt(piece, times[k]);
            for (size_t c = 0; c < 3; ++c) {
                xyz[3 * k + c] = SplineFactor::evalWeights(w, ys[c], ss[c]);
            }
        }
    }
    return std::move(plan->report);
}

Result<Resampled> resampleUniform(std::span<const double> times, std::span<const double> values,
                                  size_t channels, double rateHz, int firstLine,
                                  const std::string& file, ChannelLayout layout,
                                  std::span<const unsigned char> skip) {
    const size_t n = times.size();
    if (channels == 0 || values.size() != n * channels) {
        return makeError("resample: values do not match times × channels", file);
    }
    std::vector<size_t> keep;
    keep.reserve(n);
    Resampled out;
    out.rateHz = rateHz;
    for (size_t k = 0; k < n; ++k) {
        if (!std::isfinite(times[k])) {
            Error e;
            e.file = file;
            e.line = firstLine > 0 ? firstLine + static_cast<int>(k) : 0;
            e.expected = "a finite timestamp";
            e.found = "a non-finite value at sample " + std::to_string(k);
            return e;
        }
        if (!keep.empty()) {
            const double prev = times[keep.back()];
            if (times[k] == prev) {
                ++out.duplicatesDropped;
                continue;
            }
            if (times[k] < prev) {
                Error e;
                e.file = file;
                e.line = firstLine > 0 ? firstLine + static_cast<int>(k) : 0;
                e.expected = "a timestamp after " + std::to_string(prev);
                e.found = std::to_string(times[k]) + " at sample " + std::to_string(k);
                return e;
            }
        }
        keep.push_back(k);
    }
    if (keep.size() < 2) {
        return makeError("resample: fewer than 2 distinct timestamps", file);
    }
    out.t0 = times[keep.front()];
    const double span = times[keep.back()] - out.t0;
    // A span that the samples cannot cover (one wild timestamp among a few thousand) is refused
    // rather than resampled into billions of values.
    const double gridSamples = std::floor(span * rateHz + 1e-9) + 1;
    const double limit = 50.0 * static_cast<double>(keep.size()) + 10000.0;
    if (!(gridSamples <= limit)) {
        Error e;
        e.file = file;
        e.expected = "timestamps that " + std::to_string(keep.size()) + " samples can cover at " +
                     std::to_string(rateHz) + " Hz";
        e.found = "a span of " + std::to_string(span) + " s";
        return e;
    }
    out.samples = static_cast<size_t>(gridSamples);
    std::vector<double> grid(out.samples);
    for (size_t k = 0; k < out.samples; ++k) {
        grid[k] = out.t0 + static_cast<double>(k) / rateHz;
    }
    std::vector<double> tk(keep.size()), yk(keep.size()), slopes(keep.size());
    for (size_t i = 0; i < keep.size(); ++i) {
        tk[i] = times[keep[i]];
    }
    auto factor = SplineFactor::make(tk, SplineEnd::NotAKnot);
    if (!factor) {
        Error e = factor.error();
        e.file = file;
        return e;
    }
    // The piece of every grid time, shared by all channels.
    std::vector<size_t> piece(out.samples);
    for (size_t k = 0, i = 0; k < out.samples; ++k) {
        while (i + 2 < tk.size() && grid[k] >= tk[i + 1]) {
            ++i;
        }
        piece[k] = i;
    }
    // The Hermite weights of every grid time, shared by all channels too.
    std::vector<SplineFactor::Weights> weights(out.samples);
    for (size_t k = 0; k < out.samples; ++k) {
        weights[k] = factor->weightsAt(piece[k], grid[k]);
    }
    // Every value is written: by its channel's resampling, or 0 for a channel not resampled.
    out.values.resize(out.samples * channels);
    const bool byChannel = layout == ChannelLayout::ChannelMajor;
    for (size_t c = 0; c < channels; ++c) {
        if (c < skip.size() && skip[c] != kResampleChannel) {
            for (size_t k = 0; k < out.samples; ++k) {
                out.values[byChannel ? c * out.samples + k : k * channels + c] = 0.0;
            }
        }
    }
    // Four channels at a time: their slope systems solved together.
    constexpr size_t kBatch = 4;
    yk.resize(keep.size() * kBatch);
    slopes.resize(keep.size() * kBatch);
    std::vector<size_t> batch;
    auto flush = [&]() {
        const double* ys[kBatch];
        double* ss[kBatch];
        for (size_t b = 0; b < batch.size(); ++b) {
            ys[b] = yk.data() + b * keep.size();
            ss[b] = slopes.data() + b * keep.size();
        }
        factor->solveSlopes(std::span<const double* const>(ys, batch.size()),
                            std::span<double* const>(ss, batch.size()));
        for (size_t b = 0; b < batch.size(); ++b) {
            const size_t c = batch[b];
            for (size_t k = 0; k < out.samples; ++k) {
                out.values[byChannel ? c * out.samples + k : k * channels + c] =
                    SplineFactor::evalWeights(weights[k], ys[b], ss[b]);
            }
        }
        batch.clear();
    };
    for (size_t c = 0; c < channels; ++c) {
        const unsigned char mode = c < skip.size() ? skip[c] : kResampleChannel;
        if (mode == kSkipChannel) {
            continue;
        }
        double* y = yk.data() + batch.size() * keep.size();
        for (size_t i = 0; i < keep.size(); ++i) {
            y[i] = byChannel ? values[c * n + keep[i]] : values[keep[i] * channels + c];
            if (!std::isfinite(y[i])) {
                return makeError("resample: channel " + std::to_string(c) + " sample " +
                                     std::to_string(keep[i]) + " is not finite",
                                 file);
            }
        }
        if (mode == kCheckChannel) {
            continue;
        }
        batch.push_back(c);
        if (batch.size() == kBatch) {
            flush();
        }
    }
    if (!batch.empty()) {
        flush();
    }
    return out;
}

} // namespace kinframe
