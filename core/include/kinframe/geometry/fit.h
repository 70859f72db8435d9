#pragma once
// Rotation averaging and rigid least-squares fits (METHODS.md §5).

#include "kinframe/geometry/frame.h"

#include <span>
#include <vector>

namespace kinframe {

/// Nearest rotation (Frobenius) to M: the SVD projection with the det = +1 fix (for a
/// well-conditioned M with det M > 0, the same rotation from the polar decomposition's Newton
/// iteration, which is several times faster).
Mat3 projectToRotation(const Mat3& M);

/// Mean of rotations projected back onto SO(3); precondition: R not empty.
Mat3 calcMeanRotation(std::span<const Mat3> R);

/// Similarity or rigid transform: target ≈ scale · R · source + t.
struct RigidFit {
    Mat3 R = Mat3::Identity();
    Vec3 t = Vec3::Zero();
    double scale = 1.0;
    double rms = 0.0; // residual RMS (metres)
    bool valid = false;
};

/// Least-squares fit (Kabsch/Umeyama with det fix) mapping source onto target; pairs with a
/// non-finite point are skipped; valid needs at least 3 pairs not all collinear.
RigidFit calcRigidFit(std::span<const Vec3> source, std::span<const Vec3> target,
                      bool withScale = false);

} // namespace kinframe
