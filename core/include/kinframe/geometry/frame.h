#pragma once
// Right-handed local frames R = [η ζ ξ] with an origin (METHODS.md §1).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>

namespace kinframe {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

/// Norm below which a vector is treated as zero and makes its frame invalid (metres).
inline constexpr double kMinNorm = 1e-9;

/// A segment frame: columns of R_global_segment are η (anterior), ζ (proximal), ξ (right).
struct Frame {
    Mat3 R = Mat3::Identity();
    Vec3 origin = Vec3::Zero();

    /// True when every entry of R and origin is finite.
    [[nodiscard]] bool isValid() const { return R.allFinite() && origin.allFinite(); }
};

/// A frame whose rotation and origin are NaN (an invalid sample).
Frame makeInvalidFrame();

/// A 3×3 matrix of NaN.
Mat3 makeNanMatrix();

/// u(v) = v/|v|, or nullopt when |v| < kMinNorm or v is not finite.
std::optional<Vec3> findUnit(const Vec3& v);

/// Rotation about the frame's own ζ (y) axis by angleRad.
Mat3 makeRotationY(double angleRad);

/// Rotation about unit axis (0 = x, 1 = y, 2 = z) by angleRad.
Mat3 makeAxisRotation(int axis, double angleRad);

/// Angle of the rotation R_aᵀ R_b in radians (0 … π); NaN if either is invalid.
double calcRotationAngle(const Mat3& R_a, const Mat3& R_b);

} // namespace kinframe
