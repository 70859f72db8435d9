#pragma once
// Pearson correlation, shared by the Kinect choice (§7) and the statistics (§8).

#include <span>

namespace kinframe {

/// Pearson r of the first min(|a|, |b|) samples; NaN when either is flat (shown as "n/a").
double calcPearson(std::span<const double> a, std::span<const double> b);

} // namespace kinframe
