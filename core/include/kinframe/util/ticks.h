#pragma once
// Axis ticks a reader can take in at a glance: 0, 45, 90, 135 rather than 6.7, 67.1, 127.5.

namespace kinframe {

/// A tick step and the range widened to whole steps.
struct NiceTicks {
    double step = 1.0;
    double lo = 0.0; // a multiple of step at or below the data
    double hi = 1.0; // a multiple of step at or above the data
};

/// Ticks for data in [lo, hi] with at most maxTicks intervals: steps 1, 2, 2.5, 5 × 10^k, or
/// for angles in degrees (degrees = true, from 5° up) 5, 10, 15, 30, 45, 90, 180.
NiceTicks calcNiceTicks(double lo, double hi, int maxTicks, bool degrees);

} // namespace kinframe
