#pragma once
// Frame series of the two-point methods with branch continuity correction (METHODS.md §4.3),
// parallel transport (§4.2 PT) and static alignment (§4.4).

#include "kinframe/geometry/methods.h"

#include <optional>
#include <span>
#include <string_view>
#include <vector>

namespace kinframe {

enum class BranchMode { None, Thesis, Exact };
enum class AlignMode { Off, Quadrant, Static };

std::string_view toString(BranchMode m);
std::string_view toString(AlignMode m);
std::optional<BranchMode> findBranchMode(std::string_view s);
std::optional<AlignMode> findAlignMode(std::string_view s);

/// Per-sample flags of a frame series (bit set).
enum FrameFlag : unsigned {
    kFlagInvalid = 1u << 0,        // a vector shorter than kMinNorm or not finite
    kFlagIllConditioned = 1u << 1, // three-point |ζ̂ × u(a)| < kIllConditioned
    kFlagBranchSwitch = 1u << 2,   // the method changed branch at this sample
    kFlagHeld = 1u << 3,           // singular (SF pole): previous frame held
    kFlagGimbal = 1u << 4,         // Euler decomposition near gimbal lock
    kFlagTwistRepaired = 1u << 5,  // KS: the SDK's twist flip undone (closest to the previous)
    kFlagMethodSwitch = 1u << 6,   // PW: the method changed here (a hand-over starts)
};

/// Rotations of a series with a flag per sample.
struct FrameSeries {
    std::vector<Mat3> R;
    std::vector<unsigned> flags;
};

/// Where a series starts: the branch and correction it inherits (e.g. from the static sample),
/// so that an aligned trial shares one branch convention with its static sample (§4.4).
struct SeriesStart {
    int branch = -1;           // -1: none, start in the sample's own branch
    Mat3 A = Mat3::Identity(); // the correction in force at that branch
};

/// Frames of a per-sample two-point method (HH EB SP SF PM) over unit vectors n (non-unit or
/// NaN entries give invalid samples), with the branch mode applied: C(l) = R(l) Aᵀ.
FrameSeries calcTwoPointSeries(Method m, std::span<const Vec3> n, BranchMode mode,
                               const SeriesStart& start = {});

/// Parallel transport (§4.2 PT): frame 0 is R0 (the aligned EB frame), then η is transported.
FrameSeries calcParallelTransport(std::span<const Vec3> n, const Mat3& R0);

/// The rotation about ζ that §4.4 right-multiplies every frame with, from the method's frame
/// R and the TP frame R_tp at the reference sample.
Mat3 calcAlignment(AlignMode mode, const Mat3& R, const Mat3& R_tp);

} // namespace kinframe
