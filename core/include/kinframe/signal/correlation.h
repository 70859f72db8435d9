#pragma once
// Pearson correlation, shared by the Kinect choice (§7) and the statistics (§8).

#include <span>

namespace kinframe {

/// Pearson r of the first min(|a|, |b|) samples; NaN when either is flat (shown as "n/a").
double calcPearson(std::span<const double> a, std::span<const double> b);

/// Pearson r of up to four pairs at once (a[i] with b[i] into r[i]; a, b and r equally long):
/// each the bits of calcPearson(a[i], b[i]), the pairs' sums interleaved so that they overlap.
void calcPearsonBatch(std::span<const std::span<const double>> a,
                      std::span<const std::span<const double>> b, std::span<double> r);

} // namespace kinframe
