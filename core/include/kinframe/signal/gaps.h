#pragma once
// Missing samples, gap filling and resampling (METHODS.md §7).

#include "kinframe/util/result.h"
#include "kinframe/util/uninit.h"

#include <span>
#include <string>
#include <vector>

namespace kinframe {

/// A run of missing samples [first, last] of one point.
struct Gap {
    size_t first = 0;
    size_t last = 0;
    double durationS = 0.0; // from the last valid sample before to the first valid after
};

/// What gap filling did to one point.
struct GapReport {
    size_t missing = 0;    // samples filled
    std::vector<Gap> gaps; // every run of missing samples
    [[nodiscard]] std::vector<Gap> longerThan(double seconds) const;
};

/// True for a missing sample: all three coordinates exactly 0, or any NaN (METHODS.md §7).
bool isMissingSample(double x, double y, double z);

/// Kinect tracking states (FORMATS.md): 0 not tracked, 1 inferred, 2 tracked.
inline constexpr int kNotTracked = 0;
inline constexpr int kInferred = 1;

/// Missing mask of one Kinect joint: untracked (state 0) or all-zero/NaN samples are gaps;
/// inferred samples are kept and counted in *inferred.
std::vector<unsigned char> makeKinectMissingMask(std::span<const double> xyz,
                                                 std::span<const int> states, size_t* inferred);

/// Fills the missing samples of one point (3 coordinates, interleaved xyz per sample) in place:
/// interior gaps by the not-a-knot spline through all valid samples, leading and trailing gaps
/// by holding the nearest valid value. missing (size = samples) marks the gaps. An error names
/// the point when fewer than 2 samples are valid.
Result<GapReport> fillPointGaps(std::span<const double> times, std::span<double> xyz,
                                std::span<const unsigned char> missing,
                                const std::string& pointName);

/// Every check fillPointGaps makes and the report it gives, without filling (xyz untouched):
/// the same errors in the same order, for a point whose filled values are not needed.
Result<GapReport> scanPointGaps(std::span<const double> times, std::span<const double> xyz,
                                std::span<const unsigned char> missing,
                                const std::string& pointName);

/// A stream resampled onto a uniform grid.
struct Resampled {
    double t0 = 0.0;
    double rateHz = 100.0;
    size_t samples = 0;
    UninitVector<double> values; // samples × channels, in the layout asked for
    size_t duplicatesDropped = 0;
};

/// How channels are laid out: sample-major (every channel of sample 0, then of sample 1 …) or
/// channel-major (every sample of channel 0, then of channel 1 …; far faster for hundreds of
/// channels, each of which is resampled on its own).
enum class ChannelLayout { SampleMajor, ChannelMajor };
inline constexpr unsigned char kResampleChannel = 0;
inline constexpr unsigned char kSkipChannel = 1;
inline constexpr unsigned char kCheckChannel = 2;

/// Resamples channels (sample-major, channels per sample) given at increasing timestamps onto
/// t0 + k/rateHz up to the last timestamp, by not-a-knot splines. Equal timestamps: the later
/// sample is dropped. A decreasing timestamp is an error naming its sample index (0-based)
/// plus firstLine, so a reader can pass the line of its first data row.
/// values and the result share one layout; channels marked kSkipChannel in skip are not
/// resampled (their values are neither read nor checked, and come out 0), those marked
/// kCheckChannel are checked as a resampled channel is (the same error) but not resampled
/// (they come out 0).
Result<Resampled> resampleUniform(std::span<const double> times, std::span<const double> values,
                                  size_t channels, double rateHz, int firstLine = 0,
                                  const std::string& file = {},
                                  ChannelLayout layout = ChannelLayout::SampleMajor,
                                  std::span<const unsigned char> skip = {});

} // namespace kinframe
