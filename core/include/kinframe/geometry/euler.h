#pragma once
// Euler/Cardan angles in all 12 sequences, unwrapping (METHODS.md §6).

#include "kinframe/geometry/frame.h"

#include <array>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace kinframe {

/// A rotation sequence "ABC" over the frame axes x = η, y = ζ, z = ξ (rotating axes):
/// R = R_A(α) R_B(β) R_C(γ).
struct EulerSequence {
    std::array<int, 3> axes{2, 1, 0}; // ZYX

    /// True for the six sequences that turn twice about one axis (ZXZ, …).
    [[nodiscard]] bool isProperEuler() const { return axes[0] == axes[2]; }
    /// "ZYX" etc.
    [[nodiscard]] std::string name() const;
};

/// The sequence spelled by three letters of X, Y, Z (any case), or nullopt if it is not one of 12.
std::optional<EulerSequence> findEulerSequence(std::string_view s);

/// All 12 sequences.
std::array<EulerSequence, 12> makeAllEulerSequences();

/// Angles in sequence order (radians) and the gimbal-lock flag.
struct EulerAngles {
    std::array<double, 3> angles{};
    bool gimbal = false;
    /// Within kGimbalZoneDeg of the singularity (the middle angle within that of ±90° for a
    /// Cardan sequence, of 0° or 180° for a proper Euler one): the first and third angles
    /// trade places with little rotation there. The decomposition itself is unchanged.
    bool nearGimbal = false;
};

/// The zone counted as near gimbal lock (gimbal_samples, METHODS §16.2), in degrees.
inline constexpr double kGimbalZoneDeg = 15.0;

/// Threshold on |cos β| (Cardan) or |sin β| (proper Euler) below which the sample is in gimbal
/// lock.
inline constexpr double kGimbalThreshold = 1e-6;

/// Decomposes R into seq. Near gimbal lock the third angle is 0 and the flag is set.
EulerAngles decomposeEuler(const Mat3& R, const EulerSequence& seq);

/// R_A(a0) R_B(a1) R_C(a2).
Mat3 composeEuler(const std::array<double, 3>& angles, const EulerSequence& seq);

/// Angles reported per axis (about ξ, ζ, η) for a Cardan sequence; for a proper Euler sequence
/// the angles in sequence order (first, second, third).
std::array<double, 3> reportPerAxis(const EulerAngles& e, const EulerSequence& seq);

/// numpy.unwrap with period 2π, in place.
void unwrapInPlace(std::span<double> radians);

} // namespace kinframe
