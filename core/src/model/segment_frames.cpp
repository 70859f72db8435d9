#include "kinframe/model/segment_frames.h"

#include "kinframe/geometry/fit.h"

#include <Eigen/Geometry>
#include <optional>

namespace kinframe {

Mat3 calcKsFrame(const SegmentDef& seg, std::span<const Vec3> sample) {
    if (seg.ksJoint < 0 || sample.size() < kKinectWithOrientations) {
        return makeNanMatrix();
    }
    Mat3 R;
    for (size_t c = 0; c < 3; ++c) {
        R.col(static_cast<long>(c)) =
            sample[kKinectJoints + 3 * static_cast<size_t>(seg.ksJoint) + c];
    }
    // Resampling between two samples whose twist flips (the SDK's arm and wrist frames do)
    // blends them: the nearest rotation keeps the bone axis and takes one of the twists. Only a
    // matrix with no rotation near it (missing, or degenerate) is invalid.
    if (!R.allFinite() || R.determinant() < 1e-6) {
        return makeNanMatrix();
    }
    return projectToRotation(R) * seg.ksAxes;
}

StaticReference makeStaticReference(const SegmentDef& seg, std::span<const Vec3> joints,
                                    unsigned* tpFlags) {
    StaticReference ref;
    unsigned flags = 0;
    const Frame tp = calcThreePointFrame(seg.kinect, joints, flags);
    if (tpFlags != nullptr) {
        *tpFlags = flags;
    }
    const Vec3 n = calcTwoPointDirection(seg, joints);
    ref.valid = tp.isValid() && n.allFinite();
    if (ref.valid) {
        ref.n = n;
        ref.R_tp = tp.R;
        ref.R_ks = calcKsFrame(seg, joints);
    }
    return ref;
}

namespace {

std::span<const Vec3> sampleAt(std::span<const Vec3> joints, size_t k, size_t perSample) {
    return joints.subspan(k * perSample, perSample);
}

} // namespace

void repairTwist(std::vector<Mat3>& R, std::vector<unsigned>& flags) {
    const Mat3* prev = nullptr;
    for (size_t k = 0; k < R.size(); ++k) {
        if (!R[k].allFinite()) {
            continue;
        }
        if (prev != nullptr) {
            // tr(Dᵀ… ): the twist φ about ζ (y) that brings R_k closest to the previous frame
            // maximises tr(R_prevᵀ R_k R_y(φ)) = c (D00 + D22) + s (D20 − D02) + D11.
            const Mat3 D = prev->transpose() * R[k];
            const double phi = std::atan2(D(2, 0) - D(0, 2), D(0, 0) + D(2, 2));
            if (std::abs(phi) * 180.0 / M_PI > kTwistFlipDeg) {
                const Mat3 twist = Eigen::AngleAxisd(phi, Vec3::UnitY()).toRotationMatrix();
                R[k] = R[k] * twist;
                flags[k] |= kFlagTwistRepaired;
            }
        }
        prev = &R[k];
    }
}

FrameSeries calcKinectSegmentSeries(const SegmentDef& seg, std::span<const Vec3> joints,
                                    size_t samples, const SegmentSettings& settings,
                                    const StaticReference& staticRef, bool ksTwistRepair) {
    const size_t perSample = samples == 0 ? 0 : joints.size() / samples;
    FrameSeries out;
    if (settings.method == Method::PW) {
        (void)calcSwitchingSeries(seg, joints, samples, staticRef, out);
        return out;
    }
    if (settings.method == Method::LM || settings.method == Method::IK) {
        // LM needs a learned model (learn::calcLearnedSeries); IK has no frames.
        out.R.assign(samples, makeNanMatrix());
        out.flags.assign(samples, kFlagInvalid);
        return out;
    }
    if (settings.method == Method::KS) {
        // KS (§10): the SDK orientation of the distal joint, statically aligned about ζ to the
        // TP frame at the reference sample (the static trial's, else the trial's first).
        out.R.assign(samples, makeNanMatrix());
        out.flags.assign(samples, kFlagInvalid);
        StaticReference ref = staticRef;
        for (size_t k = 0; k < samples && !(ref.valid && ref.R_ks.allFinite()); ++k) {
            ref = makeStaticReference(seg, sampleAt(joints, k, perSample));
        }
        const Mat3 alignment = ref.valid && ref.R_ks.allFinite()
                                   ? calcAlignment(AlignMode::Static, ref.R_ks, ref.R_tp)
                                   : Mat3::Identity();
        for (size_t k = 0; k < samples; ++k) {
            const Mat3 R = calcKsFrame(seg, sampleAt(joints, k, perSample));
            if (R.allFinite()) {
                out.R[k] = R * alignment;
                out.flags[k] = 0u;
            }
        }
        if (ksTwistRepair) {
            repairTwist(out.R, out.flags); // alignment is about ζ: it commutes with the twist
        }
        return out;
    }
    if (settings.method == Method::TP) {
        out.R.resize(samples);
        out.flags.assign(samples, 0u);
        for (size_t k = 0; k < samples; ++k) {
            out.R[k] =
                calcThreePointFrame(seg.kinect, sampleAt(joints, k, perSample), out.flags[k]).R;
        }
        return out;
    }
    std::vector<Vec3> n(samples);
    for (size_t k = 0; k < samples; ++k) {
        n[k] = calcTwoPointDirection(seg, sampleAt(joints, k, perSample));
    }
    StaticReference ref = staticRef;
    if (!ref.valid) {
        for (size_t k = 0; k < samples && !ref.valid; ++k) {
            ref = makeStaticReference(seg, sampleAt(joints, k, perSample));
        }
    }
    const bool aligned = settings.align != AlignMode::Off || settings.method == Method::PT;
    const Method base = settings.method == Method::PT ? Method::EB : settings.method;
    SeriesStart start;
    Mat3 alignment = Mat3::Identity();
    if (aligned && ref.valid) {
        // §4.4: the alignment angle is taken at the reference sample, in its branch; the series
        // starts in that branch.
        const TwoPoint atRef = calcTwoPoint(base, ref.n);
        if (atRef.valid) {
            start.branch = atRef.branch;
            alignment =
                calcAlignment(settings.method == Method::PT && settings.align == AlignMode::Off
                                  ? AlignMode::Static
                                  : settings.align,
                              makeTwoPointFrame(ref.n, atRef.t), ref.R_tp);
        }
    }
    if (settings.method == Method::PT) {
        // PT: frame 0 is the EB frame after static alignment (§4.2), then η is transported.
        FrameSeries eb = calcTwoPointSeries(Method::EB, n, BranchMode::Exact, start);
        size_t first = 0;
        while (first < samples && !eb.R[first].allFinite()) {
            ++first;
        }
        out.R.assign(samples, makeNanMatrix());
        out.flags.assign(samples, kFlagInvalid);
        if (first < samples) {
            const FrameSeries pt = calcParallelTransport(std::span<const Vec3>(n).subspan(first),
                                                         eb.R[first] * alignment);
            for (size_t k = first; k < samples; ++k) {
                out.R[k] = pt.R[k - first];
                out.flags[k] = pt.flags[k - first];
            }
        }
        return out;
    }
    out = calcTwoPointSeries(settings.method, n, settings.branch, start);
    if (aligned) {
        for (Mat3& R : out.R) {
            R = R * alignment;
        }
    }
    return out;
}

double calcEbMarginDeg(const Vec3& n) {
    return std::asin(std::min(1.0, std::abs(std::abs(n.x()) - std::abs(n.y())) / std::sqrt(2.0))) *
           180.0 / M_PI;
}

double calcHhMarginDeg(const Vec3& n) {
    return std::asin(std::min(1.0, std::abs(n.x()))) * 180.0 / M_PI;
}

std::vector<Method> calcSwitchingSeries(const SegmentDef& seg, std::span<const Vec3> joints,
                                        size_t samples, const StaticReference& ref,
                                        FrameSeries& out) {
    const size_t perSample = samples == 0 ? 0 : joints.size() / samples;
    const FrameSeries tp = calcKinectSegmentSeries(seg, joints, samples, {Method::TP}, ref);
    const SegmentSettings two{Method::EB, AlignMode::Static, BranchMode::Exact};
    const FrameSeries eb = calcKinectSegmentSeries(seg, joints, samples, two, ref);
    const FrameSeries hh = calcKinectSegmentSeries(
        seg, joints, samples, {Method::HH, AlignMode::Static, BranchMode::Exact}, ref);
    auto series = [&](Method m) -> const FrameSeries& {
        return m == Method::TP ? tp : m == Method::EB ? eb : hh;
    };
    out.R.assign(samples, makeNanMatrix());
    out.flags.assign(samples, kFlagInvalid);
    std::vector<Method> chosen(samples, Method::TP);
    // The rule at sample k given the method followed so far (METHODS.md §11).
    auto decide = [&](size_t k, std::optional<Method> current) {
        const auto sample = sampleAt(joints, k, perSample);
        const double cond = calcThreePoint(seg.kinect.zeta.calc(sample), seg.kinect.a.calc(sample),
                                           seg.kinect.kind, seg.kinect.s)
                                .conditioning;
        const bool tpOk = tp.R[k].allFinite();
        const double take = current == Method::TP ? kPwTpLeave : kPwTpTake;
        if (tpOk && cond >= take) {
            return Method::TP;
        }
        const Vec3 n = calcTwoPointDirection(seg, sample);
        if (!n.allFinite()) {
            return current.value_or(Method::EB);
        }
        const double ebMargin = calcEbMarginDeg(n);
        const double ebTake = current == Method::HH ? kPwMarginTakeDeg : kPwMarginLeaveDeg;
        if (ebMargin < ebTake && calcHhMarginDeg(n) > ebMargin && hh.R[k].allFinite()) {
            return Method::HH;
        }
        return Method::EB;
    };
    std::optional<Method> current;
    size_t handOverEnd = 0; // no switch is decided before a hand-over ends
    Method from = Method::TP;
    size_t switchAt = 0;
    for (size_t k = 0; k < samples; ++k) {
        if (!current || k >= handOverEnd) {
            const Method next = decide(k, current);
            if (current && next != *current) {
                from = *current;
                switchAt = k;
                handOverEnd = k + kPwHandOver;
                out.flags[k] |= kFlagMethodSwitch;
            }
            current = next;
        }
        chosen[k] = *current;
        const Mat3& target = series(*current).R[k];
        if (!target.allFinite()) {
            continue;
        }
        unsigned flags = series(*current).flags[k] & ~kFlagIllConditioned;
        Mat3 R = target;
        if (k < handOverEnd && series(from).R[k].allFinite()) {
            // Slerp from the old method's frame to the new one's: weight 1/(w+1) … w/(w+1).
            const double alpha =
                static_cast<double>(k - switchAt + 1) / static_cast<double>(kPwHandOver + 1);
            const Eigen::Quaterniond qa(series(from).R[k]);
            const Eigen::Quaterniond qb(target);
            R = qa.slerp(alpha, qb).normalized().toRotationMatrix();
        }
        out.R[k] = R;
        out.flags[k] = (out.flags[k] & kFlagMethodSwitch) | flags;
    }
    return chosen;
}

FrameQuality summariseFlags(std::span<const unsigned> flags) {
    FrameQuality q;
    q.samples = static_cast<int>(flags.size());
    for (unsigned f : flags) {
        q.invalid += (f & kFlagInvalid) ? 1 : 0;
        q.illConditioned += (f & kFlagIllConditioned) ? 1 : 0;
        q.branchSwitches += (f & kFlagBranchSwitch) ? 1 : 0;
        q.held += (f & kFlagHeld) ? 1 : 0;
        q.gimbal += (f & kFlagGimbal) ? 1 : 0;
        q.twistRepairs += (f & kFlagTwistRepaired) ? 1 : 0;
        q.methodSwitches += (f & kFlagMethodSwitch) ? 1 : 0;
    }
    return q;
}

} // namespace kinframe
