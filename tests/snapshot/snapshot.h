#pragma once
// Snapshot-test harness (STYLE.md, Tests): compares a rendered PNG with a committed baseline.
//
// Score: the mean structural similarity (SSIM, Wang et al. 2004: 11×11 Gaussian window,
// σ = 1.5, K1 = 0.01, K2 = 0.03) over the three colour channels. A snapshot passes when both
// images have the same size, SSIM ≥ kSsimThreshold over the whole image and the SSIM map's mean
// over every 32×32 tile ≥ kTileSsimThreshold. PSNR is reported alongside.

#include <string>

namespace kinframe::snapshot {

/// SSIM at or above which two renders count as the same picture.
inline constexpr double kSsimThreshold = 0.97;
/// The SSIM map is also averaged over square tiles of this many pixels; every tile must reach
/// kTileSsimThreshold, so that one missing curve, band or table column fails a snapshot that
/// the whole-image mean would pass (self-checked in test_render).
inline constexpr int kTileSize = 32;
inline constexpr double kTileSsimThreshold = 0.90;

struct Comparison {
    bool sameSize = false;
    double ssim = 0.0;        // 1 = identical
    double psnr = 0.0;        // dB; +inf when identical
    double minTileSsim = 0.0; // the worst tile's mean SSIM
    int worstTileX = 0;
    int worstTileY = 0;
};

/// Whether a comparison passes (same size, whole-image and every tile's SSIM at threshold).
bool passes(const Comparison& c);

/// Compares two PNG files; throws std::runtime_error when either cannot be read.
Comparison compareFiles(const std::string& a, const std::string& b);

struct Outcome {
    bool passed = false;
    std::string message; // what happened, with the paths of candidate, actual and diff images
};

/// Checks actualPng against <baselineDir>/<name>.png. A missing baseline writes
/// <tempDir>/<name>.candidate.png and fails; a mismatch writes <name>.actual.png and
/// <name>.diff.png under tempDir and fails.
Outcome checkSnapshot(const std::string& name, const std::string& actualPng,
                      const std::string& baselineDir, const std::string& tempDir);

} // namespace kinframe::snapshot
