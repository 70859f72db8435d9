#pragma once
// The simulator's ground truth (SIMULATOR.md, Ground truth): the test oracle.
//
// A deliberate second implementation. The joint angles are the rotations the simulator applies
// along its chain (body.h), decomposed here with formulas written for the oracle alone; the
// events are the simulator's own 10 %-of-peak crossings. Nothing here may call the frame, Euler,
// axis or event functions of core/geometry, core/model or core/signal, which the end-to-end
// tests judge against this truth (the `simulator_truth_is_independent` test checks the symbols).

#include "body.h"

#include <optional>
#include <span>
#include <string>
#include <utility>

namespace kinframe::sim {

/// The rotation of a joint of body.json ("R_hip", "L_elbow", "neck", "trunk", …): the child bone
/// frame relative to the parent bone frame, as the pose applies it. nullopt for another name.
std::optional<Mat3> getJointRotation(const Pose& p, const std::string& joint);

/// (ψ, θ, φ) with R = R_z(ψ) R_y(θ) R_x(φ), θ in [−π/2, π/2]: the angles about z (ξ,
/// flexion), y (ζ, rotation) and x (η, abduction) of the ZYX convention.
std::array<double, 3> getAnglesZYX(const Mat3& R);

/// First and last time at which the point's distance from its mean position over the first
/// 0.5 s exceeds 10 % of its largest distance; nullopt when it never moves.
std::optional<std::pair<double, double>> findTenPercentCrossings(std::span<const double> times,
                                                                 std::span<const Vec3> points);

} // namespace kinframe::sim
