#pragma once
// Kinect segment frame series by method, with alignment and branch correction (METHODS.md §4),
// and the per-segment quality summary.

#include "kinframe/geometry/correction.h"
#include "kinframe/model/body_model.h"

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
};

/// Reference of segment seg from one Kinect sample (25 joints).
StaticReference makeStaticReference(const SegmentDef& seg, std::span<const Vec3> joints);

/// Rotations of one segment over a Kinect series (sample-major, 25 joints per sample) with the
/// given settings. ref (may be invalid) is used by alignment and PT; without it the trial's
/// first valid sample serves.
FrameSeries calcKinectSegmentSeries(const SegmentDef& seg, std::span<const Vec3> joints,
                                    size_t samples, const SegmentSettings& settings,
                                    const StaticReference& ref);

/// Counts of the flags of a series (the quality report).
struct FrameQuality {
    int samples = 0;
    int invalid = 0;
    int illConditioned = 0;
    int branchSwitches = 0;
    int held = 0;
    int gimbal = 0;
};

/// Counts the flags of a series.
FrameQuality summariseFlags(std::span<const unsigned> flags);

} // namespace kinframe
