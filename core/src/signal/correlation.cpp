#include "kinframe/signal/correlation.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace kinframe {

namespace {

// r from the means and the centred sums of n samples.
double finishPearson(double ma, double mb, double sab, double saa, double sbb, size_t n) {
    // A curve whose spread is at rounding level relative to its size is flat.
    const double scaleA = std::max(1.0, std::abs(ma));
    const double scaleB = std::max(1.0, std::abs(mb));
    if (saa <= 1e-24 * scaleA * scaleA * static_cast<double>(n) ||
        sbb <= 1e-24 * scaleB * scaleB * static_cast<double>(n)) {
        return std::numeric_limits<double>::quiet_NaN();
    }
    return sab / std::sqrt(saa * sbb);
}

// N pairs (each at least 2 samples long): every pair's sums in calcPearson's order, the pairs
// side by side over their common length, then each pair's own tail.
template <size_t N>
void pearsonN(const double* const* a, const double* const* b, const size_t* n, double* r) {
    size_t common = n[0];
    for (size_t k = 1; k < N; ++k) {
        common = std::min(common, n[k]);
    }
    double ma[N] = {}, mb[N] = {};
    for (size_t i = 0; i < common; ++i) {
        for (size_t k = 0; k < N; ++k) {
            ma[k] += a[k][i];
            mb[k] += b[k][i];
        }
    }
    for (size_t k = 0; k < N; ++k) {
        for (size_t i = common; i < n[k]; ++i) {
            ma[k] += a[k][i];
            mb[k] += b[k][i];
        }
        ma[k] /= static_cast<double>(n[k]);
        mb[k] /= static_cast<double>(n[k]);
    }
    double sab[N] = {}, saa[N] = {}, sbb[N] = {};
    auto add = [&](size_t k, size_t i) {
        const double da = a[k][i] - ma[k];
        const double db = b[k][i] - mb[k];
        sab[k] += da * db;
        saa[k] += da * da;
        sbb[k] += db * db;
    };
    for (size_t i = 0; i < common; ++i) {
        for (size_t k = 0; k < N; ++k) {
            add(k, i);
        }
    }
    for (size_t k = 0; k < N; ++k) {
        for (size_t i = common; i < n[k]; ++i) {
            add(k, i);
        }
        r[k] = finishPearson(ma[k], mb[k], sab[k], saa[k], sbb[k], n[k]);
    }
}

} // namespace

double calcPearson(std::span<const double> a, std::span<const double> b) {
    double r = 0.0;
    calcPearsonBatch(std::span(&a, 1), std::span(&b, 1), std::span(&r, 1));
    return r;
}

void calcPearsonBatch(std::span<const std::span<const double>> a,
                      std::span<const std::span<const double>> b, std::span<double> r) {
    if (a.size() != b.size() || a.size() != r.size() || a.size() > 4) {
        throw std::invalid_argument("calcPearsonBatch: up to four pairs, as many results");
    }
    const double* pa[4];
    const double* pb[4];
    size_t n[4];
    size_t m = 0;
    size_t index[4];
    for (size_t k = 0; k < a.size(); ++k) {
        const size_t len = std::min(a[k].size(), b[k].size());
        if (len < 2) {
            r[k] = std::numeric_limits<double>::quiet_NaN();
            continue;
        }
        pa[m] = a[k].data();
        pb[m] = b[k].data();
        n[m] = len;
        index[m++] = k;
    }
    double out[4];
    switch (m) {
    case 4:
        pearsonN<4>(pa, pb, n, out);
        break;
    case 3:
        pearsonN<3>(pa, pb, n, out);
        break;
    case 2:
        pearsonN<2>(pa, pb, n, out);
        break;
    case 1:
        pearsonN<1>(pa, pb, n, out);
        break;
    default:
        break;
    }
    for (size_t i = 0; i < m; ++i) {
        r[index[i]] = out[i];
    }
}

} // namespace kinframe
