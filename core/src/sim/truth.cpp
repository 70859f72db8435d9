// The simulator's ground truth (truth.h).

#include "truth.h"

#include <algorithm>
#include <cmath>
#include <string_view>

namespace kinframe::sim {

std::optional<Mat3> getJointRotation(const Pose& p, const std::string& joint) {
    if (joint == "trunk") {
        return p.trunk;
    }
    if (joint == "neck") {
        return p.head;
    }
    if (joint.size() < 3 || (joint[0] != 'R' && joint[0] != 'L') || joint[1] != '_') {
        return std::nullopt;
    }
    const size_t side = joint[0] == 'R' ? 0 : 1;
    const std::string_view name = std::string_view(joint).substr(2);
    const std::array<Mat3, 2>* R = name == "hip"        ? &p.hip
                                   : name == "knee"     ? &p.knee
                                   : name == "shoulder" ? &p.shoulder
                                   : name == "elbow"    ? &p.elbow
                                                        : nullptr;
    if (R == nullptr) {
        return std::nullopt;
    }
    // The left chain is the mirror image of the right one (body.h).
    return side == 0 ? (*R)[0] : mirrorRotation((*R)[1]);
}

std::array<double, 3> getAnglesZYX(const Mat3& R) {
    // R = R_z(ψ) R_y(θ) R_x(φ) has third row (−sin θ, cos θ sin φ, cos θ cos φ) and first column
    // cos θ (cos ψ, sin ψ, ·).
    const double theta = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
    const double phi = std::atan2(R(2, 1), R(2, 2));
    const double psi = std::atan2(R(1, 0), R(0, 0));
    return {psi, theta, phi};
}

std::optional<std::pair<double, double>> findTenPercentCrossings(std::span<const double> times,
                                                                 std::span<const Vec3> points) {
    if (times.empty() || times.size() != points.size()) {
        return std::nullopt;
    }
    Vec3 rest = Vec3::Zero();
    double n = 0;
    for (size_t k = 0; k < times.size() && times[k] <= times[0] + 0.5 + 1e-9; ++k) {
        rest += points[k];
        n += 1;
    }
    rest /= n;
    double peak = 0;
    for (const Vec3& p : points) {
        peak = std::max(peak, (p - rest).norm());
    }
    if (!(peak > 0)) {
        return std::nullopt;
    }
    std::optional<std::pair<double, double>> out;
    for (size_t k = 0; k < times.size(); ++k) {
        if ((points[k] - rest).norm() > 0.1 * peak) {
            if (!out) {
                out = std::pair{times[k], times[k]};
            }
            out->second = times[k];
        }
    }
    return out;
}

} // namespace kinframe::sim
