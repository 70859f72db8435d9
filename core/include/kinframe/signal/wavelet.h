#pragma once
// Discrete wavelet transform with Daubechies db1-db10, symmetric boundary mode, as pywt
// (METHODS.md §7): wavedec/waverec and the detail-zeroing low-pass.

#include "kinframe/util/result.h"

#include <span>
#include <string>
#include <vector>

namespace kinframe {

/// Daubechies filters of order N (db1 = Haar), laid out as pywt's Wavelet: decomposition and
/// reconstruction low- and high-pass.
struct WaveletFilters {
    std::vector<double> decLo, decHi, recLo, recHi;
};

/// dbN filters computed by spectral factorisation (minimum phase); N in 1..10.
const WaveletFilters& getDaubechies(int order);

/// Parses "db1" … "db10" into the order, or an error.
Result<int> parseWaveletName(const std::string& name);

/// pywt.dwt_max_level(length, 2N): the deepest level the length allows.
int calcMaxLevel(size_t length, int order);

/// One level of the DWT (pywt.dwt, mode symmetric).
void dwt(std::span<const double> x, const WaveletFilters& w, std::vector<double>& cA,
         std::vector<double>& cD);

/// One level of the inverse (pywt.idwt, mode symmetric).
std::vector<double> idwt(std::span<const double> cA, std::span<const double> cD,
                         const WaveletFilters& w);

/// pywt.wavedec: {cA_L, cD_L, …, cD_1}; precondition 1 ≤ level ≤ calcMaxLevel.
std::vector<std::vector<double>> wavedec(std::span<const double> x, const WaveletFilters& w,
                                         int level);

/// pywt.waverec (a trailing sample trimmed where a level is one longer than the next detail).
std::vector<double> waverec(const std::vector<std::vector<double>>& coeffs,
                            const WaveletFilters& w);

/// Parameters of the wavelet low-pass (saved with the session).
struct WaveletFilter {
    std::string wavelet = "db4";
    int level = 6;
};

/// All detail coefficients zeroed, reconstructed and cut to the input length. The level is
/// clamped to calcMaxLevel; clampedTo reports the level used when it was lowered.
Result<std::vector<double>> applyWaveletFilter(std::span<const double> x, const WaveletFilter& f,
                                               int* clampedTo = nullptr);

/// The low-pass of 1 to 4 series of one length stored interleaved (sample i of series g at
/// x[i · lanes + g]), in the same layout: each series the bits applyWaveletFilter gives it
/// alone, the series computed side by side.
Result<std::vector<double>> applyWaveletFilterInterleaved(std::span<const double> x, size_t lanes,
                                                          const WaveletFilter& f,
                                                          int* clampedTo = nullptr);

} // namespace kinframe
