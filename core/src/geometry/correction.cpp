#include "kinframe/geometry/correction.h"

#include <cmath>
#include <stdexcept>

namespace kinframe {

std::string_view toString(BranchMode m) {
    switch (m) {
    case BranchMode::None:
        return "none";
    case BranchMode::Thesis:
        return "thesis";
    case BranchMode::Exact:
        return "exact";
    }
    return "?";
}

std::string_view toString(AlignMode m) {
    switch (m) {
    case AlignMode::Off:
        return "off";
    case AlignMode::Quadrant:
        return "quadrant";
    case AlignMode::Static:
        return "static";
    }
    return "?";
}

std::optional<BranchMode> findBranchMode(std::string_view s) {
    for (auto m : {BranchMode::None, BranchMode::Thesis, BranchMode::Exact}) {
        if (toString(m) == s) {
            return m;
        }
    }
    return std::nullopt;
}

std::optional<AlignMode> findAlignMode(std::string_view s) {
    for (auto m : {AlignMode::Off, AlignMode::Quadrant, AlignMode::Static}) {
        if (toString(m) == s) {
            return m;
        }
    }
    return std::nullopt;
}

namespace {
bool isUnitVector(const Vec3& n) {
    return n.allFinite() && std::abs(n.squaredNorm() - 1.0) < 1e-6;
}
} // namespace

FrameSeries calcTwoPointSeries(Method m, std::span<const Vec3> n, BranchMode mode,
                               const SeriesStart& start) {
    if (!isTwoPointFormula(m)) {
        throw std::logic_error("calcTwoPointSeries: method has no per-sample formula");
    }
    FrameSeries out;
    out.R.resize(n.size());
    out.flags.assign(n.size(), 0u);

    Mat3 A = start.A; // C(l) = R(l) Aᵀ, METHODS.md §4.3
    int prevBranch = start.branch;
    bool havePrev = false; // a previous valid corrected frame exists
    Mat3 prevC = Mat3::Identity();

    for (size_t k = 0; k < n.size(); ++k) {
        if (!isUnitVector(n[k])) {
            out.R[k] = makeNanMatrix();
            out.flags[k] |= kFlagInvalid;
            continue;
        }
        const TwoPoint tp = calcTwoPoint(m, n[k]);
        if (!tp.valid) {
            // SF pole: hold the previous frame (or invalid at the first sample).
            out.R[k] = havePrev ? prevC : makeNanMatrix();
            out.flags[k] |= havePrev ? kFlagHeld : kFlagInvalid;
            continue;
        }
        const Mat3 R = makeTwoPointFrame(n[k], tp.t);
        if (prevBranch >= 0 && tp.branch != prevBranch) {
            out.flags[k] |= kFlagBranchSwitch;
            // Against an inherited start branch (§4.4) the exact correction applies whatever
            // the mode, so the series shares the static sample's branch convention.
            if (mode == BranchMode::Thesis && havePrev) {
                A = prevC.transpose() * R; // seed eqs 52-53: C(k) = C(k−1)
            } else if (mode == BranchMode::Exact || !havePrev) {
                // Both branches are bases for the same n: J is a pure rotation about ζ.
                const TwoPoint old = calcTwoPointInBranch(m, n[k], prevBranch);
                if (old.valid) {
                    const Mat3 Rold = makeTwoPointFrame(n[k], old.t);
                    A = A * (Rold.transpose() * R);
                }
            }
        }
        prevBranch = tp.branch;
        const Mat3 C = R * A.transpose();
        out.R[k] = C;
        prevC = C;
        havePrev = true;
    }
    return out;
}

FrameSeries calcParallelTransport(std::span<const Vec3> n, const Mat3& R0) {
    FrameSeries out;
    out.R.resize(n.size());
    out.flags.assign(n.size(), 0u);
    std::optional<Vec3> eta;
    if (R0.allFinite()) {
        eta = R0.col(0);
    }
    for (size_t k = 0; k < n.size(); ++k) {
        if (!isUnitVector(n[k]) || !eta) {
            out.R[k] = makeNanMatrix();
            out.flags[k] |= kFlagInvalid;
            continue;
        }
        const auto next = findUnit(*eta - eta->dot(n[k]) * n[k]);
        if (!next) {
            // η parallel to n: the transport is undefined; hold the previous η.
            out.R[k] = makeNanMatrix();
            out.flags[k] |= kFlagInvalid;
            continue;
        }
        eta = *next;
        out.R[k].col(0) = *eta;
        out.R[k].col(1) = n[k];
        out.R[k].col(2) = eta->cross(n[k]);
    }
    return out;
}

Mat3 calcAlignment(AlignMode mode, const Mat3& R, const Mat3& R_tp) {
    if (mode == AlignMode::Off || !R.allFinite() || !R_tp.allFinite()) {
        return Mat3::Identity();
    }
    if (mode == AlignMode::Static) {
        const Vec3 c = R.transpose() * R_tp.col(0);
        return makeRotationY(std::atan2(-c.z(), c.x())); // METHODS.md §4.4
    }
    // Quadrant: the multiple of 90° closest in Frobenius norm, i.e. max trace(R_tpᵀ R R_y).
    Mat3 best = Mat3::Identity();
    double bestTrace = -1e300;
    for (int q = 0; q < 4; ++q) {
        const Mat3 Ry = makeRotationY(q * M_PI / 2.0);
        const double tr = (R_tp.transpose() * R * Ry).trace();
        if (tr > bestTrace + 1e-12) {
            bestTrace = tr;
            best = Ry;
        }
    }
    return best;
}

} // namespace kinframe
