#pragma once
// Stream preparation, internal to the pipeline: what session_data.cpp does to each recording
// before trials are synchronised and normalised (METHODS.md §7).

#include "kinframe/io/recording.h"
#include "kinframe/io/session.h"
#include "kinframe/pipeline/session_data.h"

#include <map>
#include <span>
#include <string>
#include <vector>

namespace kinframe::pipeline::detail {

/// The error with the file (when it has none) and a context before its message.
Error withContext(Error e, const std::string& file, const std::string& context);
/// Low-pass of one coordinate series per the options (wavelet, or Butterworth at the cut-off of
/// the residual analysis); a lowered wavelet level is noted in the quality record.
Result<std::vector<double>> lowPass(std::span<const double> x, const WaveletFilter& wavelet,
                                    const ProcessingOptions& o, TrialQuality& q,
                                    const std::string& what);
/// A marker-based recording on the model's labels: gap-filled, filtered, derived points added.
/// present marks the model's measured markers the file has (the others stay NaN: their
/// segments are unavailable); only a file with none of them is an error, unless allOptional
/// (6-DoF bodies track the segments).
Result<UniformStream> prepareMb(const io::Recording& rec, const BodyModel& model,
                                const std::map<std::string, std::string>& markerMap,
                                const ProcessingOptions& o, TrialQuality& q, bool allOptional,
                                std::vector<bool>& present);
/// 6-DoF bodies: per body 4 points (origin, then the rotation's columns), gap-filled, at 100 Hz,
/// filtered.
Result<UniformStream> prepareBodies(const io::Recording& rec, const ProcessingOptions& o,
                                    TrialQuality& q);
/// A Kinect recording: untracked joints as gaps, resampled to 100 Hz, filtered. With onlyJoint
/// (0…24), only that joint is prepared: every other joint is checked as preparing it would
/// check it (the same errors) and counted in q as it would be, but stays NaN; its prepared
/// values, when wanted, are bit for bit those of preparing every joint.
Result<UniformStream> prepareKinect(const io::Recording& rec, const ProcessingOptions& o,
                                    TrialQuality& q, int onlyJoint = -1);
/// A recording without time columns takes the session's nominal rate for its device ("mb",
/// "kinect") when the session gives one (`rates_hz`), noted in the quality record.
void applySessionRate(io::Recording& rec, const io::Session& session, const std::string& device,
                      TrialQuality& q);
/// Reads and prepares one Kinect recording (at the session's nominal rate where it has no time
/// column); bytes counts the input read.
/// rec, when given, keeps the recording read (for a later prepareKinect of every joint).
Result<UniformStream> loadKinect(const std::string& path, const io::Session& session,
                                 const ProcessingOptions& o, TrialQuality& q, double& bytes,
                                 int onlyJoint = -1, io::Recording* rec = nullptr);
/// The sample times of a stream.
std::vector<double> times(const UniformStream& s);
/// Points [firstPoint, firstPoint + count) at the 101 normalised times of the events.
Result<std::vector<Vec3>> normalise(const UniformStream& s, const EventPair& ev, size_t firstPoint,
                                    size_t count, const std::string& file);
/// The part of a trajectory between the events.
std::vector<Vec3> crop(const std::vector<Vec3>& traj, const UniformStream& s, const EventPair& ev);

} // namespace kinframe::pipeline::detail
