#pragma once
// Kinect segment frame series by method, with alignment and branch correction (METHODS.md §4),
// and the per-segment quality summary.

#include "kinframe/geometry/correction.h"
#include "kinframe/model/body_model.h"

#include <limits>
#include <span>
#include <string>

namespace kinframe {

/// A segment's method choice (the methods panel, kinframe.json "methods").
struct SegmentSettings {
    Method method = Method::TP;
    AlignMode align = AlignMode::Off;
    BranchMode branch = BranchMode::Exact;
    bool operator==(const SegmentSettings&) const = default;
};

/// The Kinect sample that alignment and PT start from: the segment's two-point n and TP frame
/// at the first sample of the static recording of the same sensor (or of the trial itself).
struct StaticReference {
    Vec3 n = Vec3::UnitY();
    Mat3 R_tp = Mat3::Identity();
    bool valid = false;
    /// The segment's KS frame (SDK orientation · ksAxes) at that sample; NaN without one.
    Mat3 R_ks = Mat3::Constant(std::numeric_limits<double>::quiet_NaN());
};

/// Points per Kinect sample: the 25 joints, then (where the file has orientations) each
/// joint's SDK rotation as its three columns (point 25 + 3j + c is column c of joint j).
inline constexpr size_t kKinectJoints = 25;
inline constexpr size_t kKinectWithOrientations = 100;

/// The KS frame of seg at one Kinect sample (25 or 100 points): the SDK rotation of its
/// ksJoint, projected onto SO(3), times ksAxes; NaN where there is none.
Mat3 calcKsFrame(const SegmentDef& seg, std::span<const Vec3> sample);

/// Reference of segment seg from one Kinect sample (25 joints, or 100 with orientations).
/// tpFlags, when given, gets the TP frame's kFlagInvalid / kFlagIllConditioned.
StaticReference makeStaticReference(const SegmentDef& seg, std::span<const Vec3> joints,
                                    unsigned* tpFlags = nullptr);

/// Rotations of one segment over a Kinect series (sample-major, 25 joints per sample) with the
/// given settings. ref (may be invalid) is used by alignment and PT; without it the trial's
/// first valid sample serves.
FrameSeries calcKinectSegmentSeries(const SegmentDef& seg, std::span<const Vec3> joints,
                                    size_t samples, const SegmentSettings& settings,
                                    const StaticReference& ref, bool ksTwistRepair = true);

/// Above this change of twist about the bone (ζ) between consecutive samples a KS frame is a flip
/// of the SDK's, not a movement (45° between samples of a normalised movement is several hundred
/// degrees per second).
constexpr double kTwistFlipDeg = 45.0;
/// KS twist repair: each frame whose twist about ζ differs from the previous (repaired) frame's by
/// more than kTwistFlipDeg is replaced by the rotation with its own ζ closest to the previous frame
/// (R·R_y(φ*)), and flagged kFlagTwistRepaired. Invalid frames are skipped.
void repairTwist(std::vector<Mat3>& R, std::vector<unsigned>& flags);

/// PW, the switching method (docs/METHODS.md §14): TP while its frame is well conditioned, else the
/// statically aligned EB frame, or HH where EB is near its branch boundary; each change is
/// handed over by slerp over kPwHandOver samples.
/// TP is left when |ζ̂ × u(a)| < kPwTpLeave and taken again when it is ≥ kPwTpTake.
inline constexpr double kPwTpLeave = 0.17364817766693033; // sin 10°
inline constexpr double kPwTpTake = 0.34202014332566871;  // sin 20°
/// EB is left for HH when n is within kPwMarginLeaveDeg of EB's branch boundary |nx| = |ny|
/// (and HH's own margin, the angle to nx = 0, is larger), and taken again beyond
/// kPwMarginTakeDeg.
inline constexpr double kPwMarginLeaveDeg = 5.0;
inline constexpr double kPwMarginTakeDeg = 10.0;
/// Samples over which a switch blends the old frame into the new (of 101).
inline constexpr size_t kPwHandOver = 5;

/// The method PW follows at each sample (TP, EB or HH; the target of a hand-over), as
/// calcKinectSegmentSeries computes it for Method::PW; out gets the frames.
std::vector<Method> calcSwitchingSeries(const SegmentDef& seg, std::span<const Vec3> joints,
                                        size_t samples, const StaticReference& ref,
                                        FrameSeries& out);

/// The angle (degrees) of unit n to EB's branch boundary (the planes |nx| = |ny|) and to HH's
/// (the plane nx = 0).
double calcEbMarginDeg(const Vec3& n);
double calcHhMarginDeg(const Vec3& n);

/// Counts of the flags of a series (the quality report).
struct FrameQuality {
    int samples = 0;
    int invalid = 0;
    int illConditioned = 0;
    int branchSwitches = 0;
    int held = 0;
    int twistRepairs = 0;
    int methodSwitches = 0; // PW hand-overs (quality.csv pw_switches)
    int gimbal = 0;
};

/// Counts the flags of a series.
FrameQuality summariseFlags(std::span<const unsigned> flags);

} // namespace kinframe
