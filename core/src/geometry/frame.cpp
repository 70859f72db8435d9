#include "kinframe/geometry/frame.h"

#include <Eigen/Geometry>
#include <cmath>
#include <limits>

namespace kinframe {

Mat3 makeNanMatrix() {
    return Mat3::Constant(std::numeric_limits<double>::quiet_NaN());
}

Frame makeInvalidFrame() {
    Frame f;
    f.R = makeNanMatrix();
    f.origin = Vec3::Constant(std::numeric_limits<double>::quiet_NaN());
    return f;
}

std::optional<Vec3> findUnit(const Vec3& v) {
    const double n = v.norm();
    if (!(n >= kMinNorm) || !std::isfinite(n)) {
        return std::nullopt;
    }
    return v / n;
}

Mat3 makeAxisRotation(int axis, double angleRad) {
    const double c = std::cos(angleRad);
    const double s = std::sin(angleRad);
    Mat3 R = Mat3::Identity();
    const int i = (axis + 1) % 3;
    const int j = (axis + 2) % 3;
    R(i, i) = c;
    R(i, j) = -s;
    R(j, i) = s;
    R(j, j) = c;
    return R;
}

Mat3 makeRotationY(double angleRad) {
    return makeAxisRotation(1, angleRad);
}

double calcRotationAngle(const Mat3& R_a, const Mat3& R_b) {
    if (!R_a.allFinite() || !R_b.allFinite()) {
        return std::numeric_limits<double>::quiet_NaN();
    }
    // atan2 form keeps precision near 0 and π.
    const Mat3 D = R_a.transpose() * R_b;
    const Vec3 w(D(2, 1) - D(1, 2), D(0, 2) - D(2, 0), D(1, 0) - D(0, 1));
    return std::atan2(0.5 * w.norm(), 0.5 * (D.trace() - 1.0));
}

} // namespace kinframe
