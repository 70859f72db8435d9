#pragma once
// The session-wide processing settings a user edits (kinframe.json "settings", FORMATS.md),
// below both io, which reads and writes them, and pipeline, which applies them.

#include <string>

namespace kinframe {

/// How the SD band of a cohort curve is formed (METHODS.md §8): thesis = the mean of the
/// per-subject SD curves; between = the SD of the subject means.
enum class BandMode { Thesis, Between };

namespace io {

/// The valid wavelet levels (settings.mb_level and kinect_level, `process --mb-level` and
/// `--kinect-level`, the window's Settings menu): one range for all of them.
inline constexpr int kMinWaveletLevel = 1;
inline constexpr int kMaxWaveletLevel = 12;

struct Settings {
    std::string filter = "wavelet"; // or "butterworth"
    BandMode band = BandMode::Thesis;
    std::string euler = "ZYX";
    /// KS: keep the twist about the bone continuous where the SDK flips it (settings.
    /// ks_twist_repair, `--no-twist-repair`).
    bool ksTwistRepair = true;
    /// The wavelet filter (METHODS.md §7): Daubechies db1 … db10 and the MB and Kinect levels;
    /// the cluster fit (basis3 or svd). `process --wavelet/--mb-level/--kinect-level/
    /// --cluster-fit` override them for one run; the window's Settings menu sets them.
    std::string wavelet = "db4";
    int mbLevel = 3;
    int kinectLevel = 5;
    std::string clusterFit = "basis3";
    /// The Butterworth low-pass cut-off (settings.butterworth_cutoff_hz): 0 for "auto" (Winter's
    /// residual analysis per series), else Hz (below the 50 Hz Nyquist frequency of 100 Hz).
    double butterworthCutoffHz = 0.0;
    /// The learned model of the LM row (settings.learned_model): a file written by
    /// `kinframe-cli train`, relative to the session's folder or absolute; "" for none.
    std::string learnedModel;
    bool operator==(const Settings&) const = default;
};

} // namespace io
} // namespace kinframe
