#include "kinframe/geometry/fit.h"

#include <Eigen/LU>
#include <Eigen/SVD>
#include <cmath>
#include <stdexcept>

namespace kinframe {

namespace {

// The orthogonal polar factor of M by Newton's iteration X ← (γX + X⁻ᵀ/γ) / 2 with determinant
// scaling γ = |det X|^(−1/3) while far from converged (Higham, 1986). For det M > 0 it is the
// rotation U Vᵀ of the SVD, at a fraction of the cost; false when the iteration does not settle
// (the SVD decides then).
bool calcPolarRotation(const Mat3& M, Mat3& out) {
    Mat3 X = M;
    double change = INFINITY;
    for (int k = 0; k < 40; ++k) {
        const double d = X.determinant();
        if (!(d > 0.0) || !std::isfinite(d)) {
            return false;
        }
        const double g = change > 1e-2 ? std::cbrt(1.0 / d) : 1.0;
        const Mat3 Y = 0.5 * (g * X + X.inverse().transpose() / g);
        change = (Y - X).cwiseAbs().maxCoeff();
        X = Y;
        if (change < 1e-14) {
            out = X;
            return true;
        }
    }
    return false;
}

} // namespace

Mat3 projectToRotation(const Mat3& M) {
    if (Mat3 R; M.allFinite() && M.determinant() > 1e-9 * std::pow(M.norm(), 3) &&
                calcPolarRotation(M, R)) {
        return R;
    }
    Eigen::JacobiSVD<Mat3> svd(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
    const Mat3& U = svd.matrixU();
    const Mat3& V = svd.matrixV();
    Mat3 D = Mat3::Identity();
    D(2, 2) = (U * V.transpose()).determinant() < 0.0 ? -1.0 : 1.0;
    return U * D * V.transpose();
}

Mat3 calcMeanRotation(std::span<const Mat3> R) {
    if (R.empty()) {
        throw std::logic_error("calcMeanRotation: no rotations");
    }
    Mat3 sum = Mat3::Zero();
    for (const Mat3& r : R) {
        sum += r;
    }
    return projectToRotation(sum / static_cast<double>(R.size()));
}

RigidFit calcRigidFit(std::span<const Vec3> source, std::span<const Vec3> target, bool withScale) {
    RigidFit fit;
    if (source.size() != target.size()) {
        throw std::logic_error("calcRigidFit: source and target differ in size");
    }
    Vec3 ms = Vec3::Zero();
    Vec3 mt = Vec3::Zero();
    size_t count = 0;
    for (size_t i = 0; i < source.size(); ++i) {
        if (source[i].allFinite() && target[i].allFinite()) {
            ms += source[i];
            mt += target[i];
            ++count;
        }
    }
    if (count < 3) {
        return fit;
    }
    ms /= static_cast<double>(count);
    mt /= static_cast<double>(count);
    Mat3 H = Mat3::Zero();
    double varSource = 0.0;
    for (size_t i = 0; i < source.size(); ++i) {
        if (source[i].allFinite() && target[i].allFinite()) {
            const Vec3 a = source[i] - ms;
            const Vec3 b = target[i] - mt;
            H += b * a.transpose();
            varSource += a.squaredNorm();
        }
    }
    Eigen::JacobiSVD<Mat3> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
    const Vec3 sv = svd.singularValues();
    // Rank < 2 (collinear or coincident points) leaves the rotation undetermined.
    if (!(sv(1) > 1e-12 * std::max(1.0, sv(0)))) {
        return fit;
    }
    Mat3 D = Mat3::Identity();
    const double det = (svd.matrixU() * svd.matrixV().transpose()).determinant();
    D(2, 2) = det < 0.0 ? -1.0 : 1.0;
    fit.R = svd.matrixU() * D * svd.matrixV().transpose();
    fit.scale = withScale ? (sv.asDiagonal() * D).trace() / varSource : 1.0;
    fit.t = mt - fit.scale * fit.R * ms;
    double ss = 0.0;
    for (size_t i = 0; i < source.size(); ++i) {
        if (source[i].allFinite() && target[i].allFinite()) {
            ss += (fit.scale * fit.R * source[i] + fit.t - target[i]).squaredNorm();
        }
    }
    fit.rms = std::sqrt(ss / static_cast<double>(count));
    fit.valid = true;
    return fit;
}

} // namespace kinframe
