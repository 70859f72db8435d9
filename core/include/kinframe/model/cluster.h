#pragma once
// Marker-based cluster calibration and reconstruction (METHODS.md §5, seed eqs 34-50).

#include "kinframe/geometry/frame.h"
#include "kinframe/model/body_model.h"
#include "kinframe/util/result.h"

#include <array>
#include <span>
#include <vector>

namespace kinframe {

enum class ClusterFit { Basis3, Svd };

/// The seed's 3-marker basis U = [u1 u2 u3]; NaN when the markers are degenerate.
Mat3 calcClusterBasis(const Vec3& r1, const Vec3& r2, const Vec3& r3);

/// What a static trial teaches about one limb segment's cluster.
struct ClusterCalibration {
    Mat3 U_i = Mat3::Identity();        // R_iᵀ U averaged over the static samples, on SO(3)
    std::array<Vec3, 4> markersLocal{}; // Uᵀ (r_j − r1), averaged
    std::vector<int> landmarkIndices;   // MB indices of the rebuilt points
    std::vector<Vec3> landmarksLocal;   // Uᵀ (p − r1), averaged
    int samplesUsed = 0;
};

/// Calibrates a segment's cluster from static samples (each a full MB point array) and the
/// segment frames R_i built from anatomical markers at those samples. Samples with a missing
/// cluster marker or invalid frame are skipped; an error names the segment when none is left.
Result<ClusterCalibration> calibrateCluster(const BodyModel& model, const SegmentDef& segment,
                                            std::span<const std::vector<Vec3>> staticPoints,
                                            std::span<const Mat3> R_segment);

/// Segment rotation and rebuilt landmarks at one movement sample.
struct ClusterPose {
    Mat3 R = Mat3::Identity(); // R_i = U U_iᵀ
    Vec3 r1 = Vec3::Zero();    // origin of the cluster basis
    Mat3 U = Mat3::Identity();
    bool valid = false;
};

/// Reconstructs the segment's rotation from the cluster markers in points (§5).
ClusterPose calcClusterPose(const BodyModel& model, const SegmentDef& segment,
                            const ClusterCalibration& cal, std::span<const Vec3> points,
                            ClusterFit fit);

/// Writes the rebuilt landmarks p = r1 + U p_c of a valid pose into points.
void rebuildLandmarks(const ClusterCalibration& cal, const ClusterPose& pose,
                      std::span<Vec3> points);

} // namespace kinframe
