#include "kinframe/signal/wavelet.h"

#include <Eigen/Eigenvalues>

#include <array>
#include <cmath>
#include <complex>
#include <mutex>
#include <stdexcept>

namespace kinframe {

namespace {

double binomial(int n, int k) {
    double r = 1.0;
    for (int i = 1; i <= k; ++i) {
        r = r * (n - k + i) / i;
    }
    return r;
}

// Daubechies' construction: |Q(e^{iω})|² = P(sin²(ω/2)), P(y) = Σ C(N−1+k, k) y^k; each root y_r
// of P gives z + 1/z = 2 − 4 y_r, of which the root inside the unit circle is kept.
WaveletFilters makeDaubechies(int N) {
    using C = std::complex<double>;
    std::vector<C> q{C(1.0)};
    if (N > 1) {
        // Companion matrix of P (degree N−1), monic after dividing by the leading coefficient.
        const int d = N - 1;
        std::vector<double> p(static_cast<size_t>(N));
        for (int k = 0; k < N; ++k) {
            p[static_cast<size_t>(k)] = binomial(N - 1 + k, k);
        }
        Eigen::MatrixXd comp = Eigen::MatrixXd::Zero(d, d);
        for (int i = 0; i < d; ++i) {
            comp(0, i) = -p[static_cast<size_t>(d - 1 - i)] / p[static_cast<size_t>(d)];
            if (i + 1 < d) {
                comp(i + 1, i) = 1.0;
            }
        }
        Eigen::EigenSolver<Eigen::MatrixXd> es(comp, false);
        for (int r = 0; r < d; ++r) {
            C y = es.eigenvalues()(r);
            // Newton polish on P for full double precision.
            for (int it = 0; it < 3; ++it) {
                C f(0.0), df(0.0);
                for (int k = d; k >= 0; --k) {
                    df = df * y + f;
                    f = f * y + p[static_cast<size_t>(k)];
                }
                if (std::abs(df) > 0.0) {
                    y -= f / df;
                }
            }
            const C c = 2.0 - 4.0 * y;
            const C disc = std::sqrt(c * c - 4.0);
            const C z1 = (c + disc) / 2.0;
            const C z2 = (c - disc) / 2.0;
            const C z = std::abs(z1) < 1.0 ? z1 : z2;
            std::vector<C> next(q.size() + 1, C(0.0));
            for (size_t i = 0; i < q.size(); ++i) {
                next[i] += q[i];
                next[i + 1] -= z * q[i];
            }
            q = next;
        }
    }
    std::vector<double> h{1.0};
    for (int i = 0; i < N; ++i) {
        std::vector<double> next(h.size() + 1, 0.0);
        for (size_t k = 0; k < h.size(); ++k) {
            next[k] += h[k];
            next[k + 1] += h[k];
        }
        h = next;
    }
    std::vector<double> rec(h.size() + q.size() - 1, 0.0);
    for (size_t i = 0; i < h.size(); ++i) {
        for (size_t k = 0; k < q.size(); ++k) {
            rec[i + k] += h[i] * q[k].real();
        }
    }
    double sum = 0.0;
    for (double v : rec) {
        sum += v;
    }
    for (double& v : rec) {
        v *= std::sqrt(2.0) / sum;
    }
    WaveletFilters w;
    const size_t F = rec.size();
    w.recLo = rec;
    w.decLo.assign(rec.rbegin(), rec.rend());
    w.decHi.resize(F);
    for (size_t j = 0; j < F; ++j) {
        w.decHi[j] = ((j % 2) == 0 ? -1.0 : 1.0) * rec[j];
    }
    w.recHi.assign(w.decHi.rbegin(), w.decHi.rend());
    return w;
}

// Symmetric (half-sample) reflection of index k into [0, n).
size_t reflect(long k, long n) {
    const long period = 2 * n;
    long m = k % period;
    if (m < 0) {
        m += period;
    }
    return static_cast<size_t>(m < n ? m : period - 1 - m);
}

} // namespace

const WaveletFilters& getDaubechies(int order) {
    if (order < 1 || order > 10) {
        throw std::logic_error("getDaubechies: order must be 1..10");
    }
    static std::array<WaveletFilters, 10> cache;
    static std::once_flag once;
    std::call_once(once, [] {
        for (int n = 1; n <= 10; ++n) {
            cache[static_cast<size_t>(n - 1)] = makeDaubechies(n);
        }
    });
    return cache[static_cast<size_t>(order - 1)];
}

Result<int> parseWaveletName(const std::string& name) {
    if (name.size() >= 3 && name.compare(0, 2, "db") == 0) {
        try {
            size_t used = 0;
            const int n = std::stoi(name.substr(2), &used);
            if (used == name.size() - 2 && n >= 1 && n <= 10) {
                return n;
            }
        } catch (const std::exception&) {
        }
    }
    Error e;
    e.expected = "a Daubechies wavelet db1 … db10";
    e.found = "\"" + name + "\"";
    return e;
}

int calcMaxLevel(size_t length, int order) {
    const double filterLen = 2.0 * order;
    if (static_cast<double>(length) < filterLen - 1) {
        return 0;
    }
    return static_cast<int>(std::floor(std::log2(static_cast<double>(length) / (filterLen - 1))));
}

void dwt(std::span<const double> x, const WaveletFilters& w, std::vector<double>& cA,
         std::vector<double>& cD) {
    const long N = static_cast<long>(x.size());
    const long F = static_cast<long>(w.decLo.size());
    const size_t n = static_cast<size_t>((N + F - 1) / 2);
    cA.assign(n, 0.0);
    cD.assign(n, 0.0);
    for (size_t o = 0; o < n; ++o) {
        const long i = 2 * static_cast<long>(o) + 1;
        double a = 0.0;
        double d = 0.0;
        if (i - F + 1 >= 0 && i < N) {
            for (long j = 0; j < F; ++j) {
                const double v = x[static_cast<size_t>(i - j)];
                a += w.decLo[static_cast<size_t>(j)] * v;
                d += w.decHi[static_cast<size_t>(j)] * v;
            }
        } else {
            for (long j = 0; j < F; ++j) {
                const double v = x[reflect(i - j, N)];
                a += w.decLo[static_cast<size_t>(j)] * v;
                d += w.decHi[static_cast<size_t>(j)] * v;
            }
        }
        cA[o] = a;
        cD[o] = d;
    }
}

std::vector<double> idwt(std::span<const double> cA, std::span<const double> cD,
                         const WaveletFilters& w) {
    const size_t L = cA.size();
    const size_t F = w.recLo.size();
    // Full upsampled convolution, then the valid part [F−2, F−2 + 2L − F + 2).
    std::vector<double> full(2 * L + F - 2, 0.0);
    for (size_t k = 0; k < L; ++k) {
        const double a = cA[k];
        const double d = k < cD.size() ? cD[k] : 0.0;
        for (size_t j = 0; j < F; ++j) {
            full[2 * k + j] += a * w.recLo[j] + d * w.recHi[j];
        }
    }
    const size_t outLen = 2 * L + 2 - F;
    return std::vector<double>(full.begin() + static_cast<long>(F - 2),
                               full.begin() + static_cast<long>(F - 2 + outLen));
}

std::vector<std::vector<double>> wavedec(std::span<const double> x, const WaveletFilters& w,
                                         int level) {
    std::vector<std::vector<double>> details;
    std::vector<double> a(x.begin(), x.end());
    for (int l = 0; l < level; ++l) {
        std::vector<double> cA, cD;
        dwt(a, w, cA, cD);
        details.push_back(std::move(cD));
        a = std::move(cA);
    }
    std::vector<std::vector<double>> out;
    out.push_back(std::move(a));
    for (auto it = details.rbegin(); it != details.rend(); ++it) {
        out.push_back(std::move(*it));
    }
    return out;
}

std::vector<double> waverec(const std::vector<std::vector<double>>& coeffs,
                            const WaveletFilters& w) {
    std::vector<double> a = coeffs.front();
    for (size_t i = 1; i < coeffs.size(); ++i) {
        const auto& d = coeffs[i];
        if (a.size() == d.size() + 1) {
            a.pop_back();
        }
        a = idwt(a, d, w);
    }
    return a;
}

namespace {

// The low-pass of G series stored interleaved (sample i of series g at x[i·G + g]): wavedec,
// every detail set to zero, waverec — without computing the details: the approximations as dwt
// sums them, and each reconstruction as idwt sums it with d = 0. Each output's sum keeps its
// order (filter tap after tap, or coefficient after coefficient) in every lane; outputs are
// computed four at a time where no edge is near, so that their sums overlap, and the lanes side
// by side.
template <size_t G>
std::vector<double> lowPassLanes(std::span<const double> x, const WaveletFilters& w, int level) {
    const size_t samples = x.size() / G;
    const long F = static_cast<long>(w.decLo.size());
    const double* lo = w.decLo.data();
    std::vector<double> a(x.begin(), x.end()), next;
    std::vector<size_t> detailSizes;
    for (int l = 0; l < level; ++l) {
        const long N = static_cast<long>(a.size() / G);
        const size_t n = static_cast<size_t>((N + F - 1) / 2);
        next.assign(n * G, 0.0);
        for (size_t o = 0; o < n;) {
            const long i = 2 * static_cast<long>(o) + 1;
            if (i - F + 1 >= 0 && i + 6 < N && o + 4 <= n) {
                double s[4][G] = {};
                for (long j = 0; j < F; ++j) {
                    const double c = lo[j];
                    const double* p = a.data() + static_cast<size_t>(i - j) * G;
                    for (size_t q = 0; q < 4; ++q) {
                        for (size_t g = 0; g < G; ++g) {
                            s[q][g] += c * p[2 * q * G + g];
                        }
                    }
                }
                for (size_t q = 0; q < 4; ++q) {
                    for (size_t g = 0; g < G; ++g) {
                        next[(o + q) * G + g] = s[q][g];
                    }
                }
                o += 4;
                continue;
            }
            double s[G] = {};
            const bool inside = i - F + 1 >= 0 && i < N;
            for (long j = 0; j < F; ++j) {
                const size_t k = inside ? static_cast<size_t>(i - j) : reflect(i - j, N);
                for (size_t g = 0; g < G; ++g) {
                    s[g] += lo[j] * a[k * G + g];
                }
            }
            for (size_t g = 0; g < G; ++g) {
                next[o * G + g] = s[g];
            }
            ++o;
        }
        detailSizes.push_back(n);
        std::swap(a, next);
    }
    // idwt's full convolution, of which only [F−2, F−2 + outLen) is kept, as a gather: output t
    // sums, coefficient k ascending from 0.0, a[k]·recLo[t−2k] plus d·recHi[t−2k] with d = 0 —
    // a signed zero, added as idwt adds it.
    const size_t Fs = w.recLo.size();
    std::vector<double> zero(Fs);
    for (size_t j = 0; j < Fs; ++j) {
        zero[j] = 0.0 * w.recHi[j];
    }
    const double* rec = w.recLo.data();
    const size_t half = Fs / 2; // the terms of an output away from the edges
    for (size_t l = detailSizes.size(); l-- > 0;) {
        size_t L = a.size() / G;
        if (L == detailSizes[l] + 1) {
            --L;
            a.resize(L * G);
        }
        const size_t outLen = 2 * L + 2 - Fs;
        next.assign(outLen * G, 0.0);
        for (size_t o = 0; o < outLen;) {
            const size_t t = o + Fs - 2;
            if (t + 1 >= Fs && (t + 3) / 2 <= L - 1 && o + 4 <= outLen) {
                // Outputs t … t+3, each with its half of the taps.
                double s[4][G] = {};
                size_t k0[4];
                for (size_t q = 0; q < 4; ++q) {
                    k0[q] = (t + q + 2 - Fs) / 2;
                }
                for (size_t j = 0; j < half; ++j) {
                    for (size_t q = 0; q < 4; ++q) {
                        const size_t k = k0[q] + j;
                        const double c = rec[t + q - 2 * k];
                        const double z = zero[t + q - 2 * k];
                        for (size_t g = 0; g < G; ++g) {
                            s[q][g] += a[k * G + g] * c + z;
                        }
                    }
                }
                for (size_t q = 0; q < 4; ++q) {
                    for (size_t g = 0; g < G; ++g) {
                        next[(o + q) * G + g] = s[q][g];
                    }
                }
                o += 4;
                continue;
            }
            const size_t kFirst = t + 1 >= Fs ? (t + 2 - Fs) / 2 : 0;
            const size_t kLast = std::min(L - 1, t / 2);
            double s[G] = {};
            for (size_t k = kFirst; k <= kLast; ++k) {
                for (size_t g = 0; g < G; ++g) {
                    s[g] += a[k * G + g] * rec[t - 2 * k] + zero[t - 2 * k];
                }
            }
            for (size_t g = 0; g < G; ++g) {
                next[o * G + g] = s[g];
            }
            ++o;
        }
        std::swap(a, next);
    }
    a.resize(samples * G);
    return a;
}

} // namespace

Result<std::vector<double>> applyWaveletFilter(std::span<const double> x, const WaveletFilter& f,
                                               int* clampedTo) {
    return applyWaveletFilterInterleaved(x, 1, f, clampedTo);
}

Result<std::vector<double>> applyWaveletFilterInterleaved(std::span<const double> x, size_t lanes,
                                                          const WaveletFilter& f, int* clampedTo) {
    if (lanes < 1 || lanes > 4 || x.size() % lanes != 0) {
        throw std::invalid_argument("applyWaveletFilterInterleaved: 1 to 4 series of one length");
    }
    auto order = parseWaveletName(f.wavelet);
    if (!order) {
        return order.error();
    }
    if (f.level < 1) {
        Error e;
        e.expected = "a decomposition level of at least 1";
        e.found = std::to_string(f.level);
        return e;
    }
    const size_t samples = x.size() / lanes;
    const int maxLevel = calcMaxLevel(samples, *order);
    if (maxLevel < 1) {
        return makeError("signal of " + std::to_string(samples) + " samples is too short for " +
                         f.wavelet);
    }
    const int level = std::min(f.level, maxLevel);
    if (clampedTo != nullptr) {
        *clampedTo = level < f.level ? level : 0;
    }
    const WaveletFilters& w = getDaubechies(*order);
    switch (lanes) {
    case 1:
        return lowPassLanes<1>(x, w, level);
    case 2:
        return lowPassLanes<2>(x, w, level);
    case 3:
        return lowPassLanes<3>(x, w, level);
    default:
        return lowPassLanes<4>(x, w, level);
    }
}

} // namespace kinframe
