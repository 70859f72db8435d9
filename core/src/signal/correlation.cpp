#include "kinframe/signal/correlation.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace kinframe {

double calcPearson(std::span<const double> a, std::span<const double> b) {
    const size_t n = std::min(a.size(), b.size());
    if (n < 2) {
        return std::numeric_limits<double>::quiet_NaN();
    }
    double ma = 0, mb = 0;
    for (size_t i = 0; i < n; ++i) {
        ma += a[i];
        mb += b[i];
    }
    ma /= static_cast<double>(n);
    mb /= static_cast<double>(n);
    double sab = 0, saa = 0, sbb = 0;
    for (size_t i = 0; i < n; ++i) {
        const double da = a[i] - ma;
        const double db = b[i] - mb;
        sab += da * db;
        saa += da * da;
        sbb += db * db;
    }
    // A curve whose spread is at rounding level relative to its size is flat.
    const double scaleA = std::max(1.0, std::abs(ma));
    const double scaleB = std::max(1.0, std::abs(mb));
    if (saa <= 1e-24 * scaleA * scaleA * static_cast<double>(n) ||
        sbb <= 1e-24 * scaleB * scaleB * static_cast<double>(n)) {
        return std::numeric_limits<double>::quiet_NaN();
    }
    return sab / std::sqrt(saa * sbb);
}

} // namespace kinframe
