#pragma once
// Synchronisation helpers (METHODS.md §7): normalised cross-correlation over a lag window,
// displacement magnitudes, automatic start/end events, feature scaling, time normalisation.

#include "kinframe/geometry/frame.h"
#include "kinframe/signal/spline.h"
#include "kinframe/util/result.h"

#include <limits>
#include <span>
#include <vector>

namespace kinframe {

/// Best normalised cross-correlation of x and y over lags −maxLag … maxLag (samples).
/// At lag L, x[i] is paired with y[i + L] over their overlap (at least 3 samples) and the
/// Pearson correlation of the pairs is taken. correlation is NaN when no lag has a defined one.
struct CrossCorrelation {
    double correlation = 0.0;
    int lag = 0;
};
CrossCorrelation calcMaxCrossCorrelation(std::span<const double> x, std::span<const double> y,
                                         int maxLag);

/// The lag between two recordings of one repetition cut separately (a segmented session), from
/// signals that need no calibration between the systems: channel c of a (one system's
/// inter-joint distances, say) and of b (the other's, the same pairs of joints) on a common
/// grid. At lag L, a[c][i] is paired with b[c][i + L]; the pooled Pearson r is
/// Σ_c Σ_i (a − ā_c)(b − b̄_c) / √(Σ_c Σ_i (a − ā_c)² · Σ_c Σ_i (b − b̄_c)²) over the pairs where
/// both are finite, the means per channel over those pairs, so that the channels that move
/// most weigh most. The best lag within ±maxLag whose overlap has at least minOverlap samples;
/// correlation NaN when none has a defined r.
struct PooledLag {
    double correlation = 0.0;
    int lag = 0;
    size_t overlap = 0; // samples paired at that lag
};
PooledLag findPooledLag(std::span<const std::vector<double>> a,
                        std::span<const std::vector<double>> b, int maxLag, size_t minOverlap);

/// Which Kinect follows the reference best (METHODS.md §7, Kinect choice).
struct KinectChoice {
    int chosen = -1;                  // index into the Kinect streams, −1 when none correlates
    std::vector<double> correlations; // per Kinect: best over the cluster's markers and lags
};

/// On cropped 100 Hz streams: for each Kinect, the normalised cross-correlation between the
/// displacement magnitude of its representative joint and that of each marker of the
/// representative cluster, maximised over lags up to ±25 % of the shorter length and over the
/// markers; the Kinect with the higher maximum is chosen.
KinectChoice chooseKinect(std::span<const std::vector<Vec3>> clusterMarkers,
                          std::span<const std::vector<Vec3>> kinectJoints);

/// |p(k) − p(0)| for a point trajectory (invariant to each device's global frame).
std::vector<double> calcDisplacementMagnitude(std::span<const Vec3> p);

/// Below this sync_r a trial is marked "sync?" (quality.csv, the session tree): its events or lag
/// likely do not put the two systems' movements on the same instants.
constexpr double kSyncThreshold = 0.8;

/// sync_r (METHODS.md §7 as KinFrame amends it): the zero-lag Pearson r of the displacement
/// magnitudes |p(k) − p(0)| of the two systems' representative points, each over its own event
/// window and resampled linearly to 101 samples (so both span the same instants when the events
/// are synchronised). NaN when either is flat or has fewer than 2 samples or a NaN.
double calcSyncCorrelation(std::span<const Vec3> mbPoint, std::span<const Vec3> kinectPoint);

/// A start and end time in one stream's clock (seconds).
struct EventPair {
    double startS = 0.0;
    double endS = 0.0;
    bool operator==(const EventPair&) const = default;
    /// Time t as % of the movement from start (0) to end (100); NaN for an empty span.
    [[nodiscard]] double toPercent(double t) const {
        return endS > startS ? 100.0 * (t - startS) / (endS - startS)
                             : std::numeric_limits<double>::quiet_NaN();
    }
    /// The time at pct % of the movement.
    [[nodiscard]] double atPercent(double pct) const {
        return startS + pct / 100.0 * (endS - startS);
    }
};

/// Proposes events on a representative point sampled at times: the displacement from the mean
/// position over the first 0.5 s; start = first sample above 10 % of the peak, end = the last.
Result<EventPair> proposeEvents(std::span<const double> times, std::span<const Vec3> p);

/// Index of the coordinate (0 x, 1 y, 2 z) with the largest range: the representative
/// trajectory of seed 4.1.
int findLargestRangeAxis(std::span<const Vec3> p);

/// Time normalisation (METHODS §7) of any number of channels sampled at the same times: the
/// not-a-knot spline through (times, values) evaluated at start + (p/100)(end − start),
/// p = 0 … 100. The spline system is factorised once for all channels. The pipeline normalises
/// every stream with it; normaliseTime() is the one-channel call.
class TimeNormalisation {
  public:
    /// Errors when the end event is not after the start or the events lie outside the samples.
    static Result<TimeNormalisation> make(std::span<const double> times, const EventPair& events);
    /// The 101 normalised values of one channel (values at the times given to make()).
    void evaluate(std::span<const double> values, std::span<double> out101) const;
    /// The same for several channels at once (the same bits as one at a time).
    void evaluate(std::span<const double* const> values, std::span<double* const> out101) const;
    /// The same for `lanes` channels stored interleaved (channel c at time i at
    /// values[i·stride + c]), written interleaved (normalised sample p of channel c at
    /// out[p·lanes + c]): each channel the bits evaluate() gives it alone, a channel with a value
    /// that is not finite all NaN (as the pipeline leaves an absent point).
    void evaluateInterleaved(const double* values, size_t stride, size_t lanes, double* out) const;

  private:
    TimeNormalisation(SplineFactor f) : m_factor(std::move(f)) {}
    SplineFactor m_factor;
    std::vector<double> m_times;                  // the 101 normalised times
    std::vector<SplineFactor::Weights> m_weights; // the spline piece and weights of each
    mutable std::vector<double> m_slopes;
};

/// Not-a-knot spline through (times, values) evaluated at start + (p/100)(end − start),
/// p = 0 … 100 (101 samples). Errors when the events lie outside the samples.
Result<std::vector<double>> normaliseTime(std::span<const double> times,
                                          std::span<const double> values, const EventPair& events);

/// The 101 times of time normalisation for an event pair.
std::vector<double> makeNormalisedTimes(const EventPair& events);

/// Time t of the clock whose events are `from` as a time of the clock whose events are `to`:
/// the linear map through the two pairs (start onto start, end onto end). Where `from` spans no
/// time, only the starts are matched (a shift).
double mapThroughEvents(const EventPair& from, const EventPair& to, double t);

} // namespace kinframe
