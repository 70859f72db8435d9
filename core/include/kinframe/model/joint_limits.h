#pragma once
// Humanly possible joint angles (resources/joint_limits.json, docs/METHODS.md §16): published
// normal ranges of motion per joint and axis, the samples outside them counted, and the angles
// of PW and LM kept inside them.

#include "kinframe/util/result.h"

#include <array>
#include <cmath>
#include <map>
#include <memory>
#include <span>
#include <string>

namespace kinframe {

struct AxisLimit {
    double min = -INFINITY;
    double max = INFINITY;
};

struct JointLimits {
    std::string source;
    double toleranceDeg = 0.0;
    std::map<std::string, std::array<AxisLimit, 3>> joints; // per axis ξ ζ η (0 1 2)
    std::string signature;                                  // of the file's bytes

    /// The bounds of a joint's axis widened by the tolerance (unbounded for a joint or axis the
    /// file leaves out).
    [[nodiscard]] AxisLimit getBounds(const std::string& joint, int axis) const;
    /// Samples of a curve (degrees) outside the bounds, each wrapped into (−180°, 180°] first;
    /// NaN samples are not counted.
    [[nodiscard]] int countOutside(const std::string& joint, int axis,
                                   std::span<const double> degrees) const;
    /// Puts each finite sample inside the bounds (a sample outside them is wrapped, then
    /// clamped; one inside is left as it is).
    void clamp(const std::string& joint, int axis, std::span<double> degrees) const;
};

/// Reads a limits file; errors name the file and the entry.
Result<std::shared_ptr<const JointLimits>> loadJointLimits(const std::string& path);

/// resources/joint_limits.json, read once (null, with the error in *error when given, if it
/// cannot be read).
std::shared_ptr<const JointLimits> getDefaultJointLimits(std::string* error = nullptr);

} // namespace kinframe
