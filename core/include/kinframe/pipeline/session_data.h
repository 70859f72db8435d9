#pragma once
// Trial processing (METHODS.md §7 order) and the cache of every trial's normalised metric
// positions and marker-based frames, from which methods, angles and statistics are
// recomputed without touching the files again.

#include "kinframe/geometry/fit.h"
#include "kinframe/io/session.h"
#include "kinframe/model/body_model.h"
#include "kinframe/model/cluster.h"
#include "kinframe/model/movements.h"
#include "kinframe/model/segment_frames.h"
#include "kinframe/signal/sync.h"
#include "kinframe/signal/wavelet.h"

#include <atomic>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace kinframe::pipeline {

/// Processing parameters (saved with the results).
struct ProcessingOptions {
    std::string filter = "wavelet"; // or "butterworth" (cut-off by residual analysis)
    WaveletFilter mbWavelet{"db4", 3};
    // (deviation) level 5, not the seed's 6: at the 100 Hz the Kinect is resampled to, level 6
    // keeps only 0-0.78 Hz and visibly lags a 3-5 s movement.
    WaveletFilter kinectWavelet{"db4", 5};
    ClusterFit clusterFit = ClusterFit::Basis3;
    double butterworthCutoffHz = 0.0; // the Butterworth cut-off; 0: residual analysis per series
    bool keepFullRate = false;        // keep the 100 Hz streams (the GUI's playback)
    int jobs = 0;                     // 0: all cores
    /// Read and write the prepared-trial cache (trial_cache.h) in cacheDir, or in the
    /// session's own cache folder when cacheDir is empty.
    bool useCache = false;
    std::string cacheDir;
    /// Further cache folders read (not written) when cacheDir lacks a file; what is found there
    /// is copied into cacheDir (the parts of a sharded run, read by merge).
    std::vector<std::string> extraCacheDirs;
};

/// The default options with what the user's edits choose (the settings' filter, wavelet, levels
/// and cluster fit).
ProcessingOptions makeProcessingOptions(const io::Edits& edits);

/// What processing did to a trial (the quality report).
struct TrialQuality {
    size_t mbSamplesFilled = 0;
    size_t kinectSamplesFilled = 0;
    size_t kinectInferred = 0;
    size_t kinectDuplicates = 0;
    std::vector<std::string> longGaps; // "RTH2: 0.62 s at 3.10 s"
    std::vector<std::string> warnings; // what to check (the session tree's "⚠ check")
    /// What was adapted or is absent by the file's design, nothing to check (quality.csv
    /// `notes`): a wavelet level lowered for a short recording, joints a skeleton never has.
    std::vector<std::string> notes;
};

/// A stream on a uniform 100 Hz grid in its own clock.
struct UniformStream {
    double t0 = 0.0;
    size_t samples = 0;
    size_t points = 0;
    std::vector<Vec3> data; // samples × points
    [[nodiscard]] double timeAt(size_t k) const { return t0 + static_cast<double>(k) / 100.0; }
    [[nodiscard]] double endTime() const { return samples == 0 ? t0 : timeAt(samples - 1); }
};

/// A point's trajectory in a stream.
std::vector<Vec3> getPointTrajectory(const UniformStream& s, size_t point);
/// The centroid of a cluster's markers in an MB stream: the movement's representative point.
std::vector<Vec3> calcCentroidTrajectory(const UniformStream& s, const ClusterDef& c);

struct PreparedTrial {
    std::string key;
    std::string subject;
    std::string movement;
    int repetition = 1;
    int subjectIndex = 0;
    int movementIndex = -1;
    bool excluded = false;

    EventPair mbEvents;
    std::vector<EventPair> kinectEvents; // per stream, own clock
    bool eventsAuto = false;
    int chosenKinect = 0;
    bool choiceOverridden = false;
    std::vector<double> kinectCorrelation;

    std::vector<Mat3> mbFrames;    // 101 × segments
    std::vector<unsigned> mbFlags; // 101 × segments
    std::vector<Vec3> kinectNorm;  // 101 × 25 (or 100 with orientations), the chosen sensor
    /// The trial's "angles" file (a markerless tool's own inverse kinematics) at the normalised
    /// times of its first stream's events: joints × 3 × 101 degrees, NaN where unmapped; empty
    /// without such a file. The method row IK.
    std::vector<double> ikAngles;

    TrialQuality quality;
    std::string truthPath;
    /// The representative points this trial's events, Kinect choice and sync followed: the
    /// movement's, or their mirror where the other side moved (findMovingSide, METHODS §12.4).
    std::string repCluster, repKinectJoint;
    /// What the MB frames come from (quality.csv `reference`): "markers", "bodies" (aligned by
    /// the static trial or by markers at rest), or "anchored to Kinect" (aligned to the Kinect
    /// TP frame at rest: TP then agrees at rest by construction).
    std::string reference = "markers";
    /// t_kinect − t_mb of the same instant for the chosen Kinect (quality.csv `kinect_lag_s`):
    /// the mean of the start and end event differences, or the refined lag.
    double kinectLagS = 0.0;
    bool lagRefined = false;
    /// The zero-lag correlation of the two systems' representative points over their events
    /// (calcSyncCorrelation, quality.csv `sync_r`); below kSyncThreshold the trial is "sync?".
    double syncR = NAN;
    /// Per segment, why its marker-based frame cannot be computed ("no RANKM" in the static
    /// trial or in this one), "" when it can: its frames are NaN and its joints n/a.
    std::vector<std::string> unavailable;
    /// Kinect references from the trial's rest windows (per segment), used where the subject
    /// has no Kinect static trial.
    std::vector<StaticReference> restRef;
    /// Registration of the Kinect camera onto the MB world (display where there is no static
    /// trial): the body check's, else the rigid fit of the model's registration pairs over the
    /// trial's normalised samples; invalid when neither exists.
    RigidFit kinectToMb;
    /// RMS distance (mm) between the Kinect joints and the MB joint centres of the model's
    /// registration pairs after that rigid fit over the trial (quality.csv
    /// `registration_rms_mm`); NaN without three usable pairs.
    double registrationRmsMm = NAN;
    /// Where the Kinect frames' alignment is anchored (summary.json `anchor`): "static" (the
    /// subject's Kinect static trial), "rest" (the rest windows of the body check),
    /// "repetition_start" (the first 0.5 s of the repetition's overlap) or "first sample".
    std::string anchor = "first sample";
    /// Segment samples of the anchor window left out because their TP frame is ill-conditioned
    /// there (quality.csv `align_samples_skipped`).
    int alignSamplesSkipped = 0;

    // Full-rate streams for display (ProcessingOptions::keepFullRate).
    UniformStream mbFull; // all MB labels incl. derived
    std::vector<UniformStream> kinectFull;
    UniformStream bodiesFull;            // 4 points per body: origin, rotation columns
    std::vector<std::string> bodyLabels; // the bodies of bodiesFull
    // The cache signature it was prepared under ("" without the cache; not stored in the file).
    std::string signature;
};

struct PreparedSubject {
    std::string id;
    std::vector<ClusterCalibration> calibration;         // per segment (empty for trunk, head)
    std::vector<bool> calibrated;                        // per segment
    std::vector<std::vector<StaticReference>> staticRef; // per sensor, per segment
    std::vector<Vec3> staticMbFirst;                     // first static MB sample (all labels)
    std::vector<std::vector<Vec3>> staticKinectFirst;    // per sensor, 25 (or 100) points
    /// Per segment tracked by a body: the static trial's alignment (R_body · A = the anatomical
    /// frame from the static markers), NaN where there is none.
    std::vector<Mat3> bodyAlign;
    /// Per segment, the markers its static trial lacks ("no RANKM, RANKL"), "" when it has them.
    std::vector<std::string> unavailable;
    std::string signature; // as PreparedTrial::signature
};

/// Progress: done of total, and what was just finished.
using ProgressFn = std::function<void(size_t done, size_t total, const std::string& what)>;

/// A failure of one trial that did not stop the others (--keep-going).
struct TrialFailure {
    std::string key;
    Error error;
};

/// Everything loaded and prepared for a session.
struct SessionData {
    io::Session session;
    BodyModel model;
    std::vector<MovementDef> movements;
    ProcessingOptions options;
    std::vector<PreparedSubject> subjects;
    std::vector<PreparedTrial> trials;
    std::vector<TrialFailure> failures;
    double inputBytes = 0;
    // The prepared-trial cache: its folder, the trials and statics read from it and those
    // prepared from the recordings, and the cache files ignored (damaged) or not written.
    std::string cacheDir;
    size_t cacheHits = 0;
    size_t cacheMisses = 0;
    std::vector<std::string> cacheWarnings;
    // The signature of everything the prepared data depend on (each static's and trial's
    // cache signature, exclusions, failures): the key of the analysis cache. Empty without
    // the cache. commonSignature: what every cache file of the session depends on.
    std::string signature;
    std::string commonSignature;
};

/// The signature of prepared data (SessionData::signature) from its parts' signatures: "" when
/// it was prepared without the cache or a part has no signature. Data whose trials were swapped
/// for re-prepared ones are signed again with it.
std::string signPreparedData(const SessionData& d);

/// The session data after some of its trials (keys) were prepared again into part (null when
/// the whole preparation failed; then failed names why for each key): each re-prepared trial
/// replaces the old one and keeps its subject index, a trial that had failed and now prepares
/// joins its subject, a trial that fails now is taken out and listed in failures (never kept
/// stale), old failures of the keys are dropped, and the result is signed again from its
/// trials' own signatures (signPreparedData). d is left as it is.
SessionData mergePreparedTrials(const SessionData& d, const std::vector<std::string>& keys,
                                SessionData* part, const std::vector<TrialFailure>& failed);

/// Loads and prepares every trial. With keepGoing, a trial that fails is reported in
/// failures and the rest are prepared; otherwise the first failure is returned. cancel may be
/// null; when it becomes true the load stops with an error "cancelled".
Result<SessionData> prepareSession(const io::Session& session, const io::Edits& edits,
                                   const ProcessingOptions& options, bool keepGoing = false,
                                   const ProgressFn& progress = {},
                                   const std::atomic<bool>* cancel = nullptr);

/// Given one movement's data by prepareSessionByMovement: its index in d.movements, and every
/// subject with the prepared trials of that movement in the session's order. It may empty a
/// trial's fields (its frames and positions, once analysed) but not remove or reorder trials;
/// an error stops the preparation and is returned.
using MovementConsumer = std::function<Status(size_t movement, SessionData& part)>;

/// prepareSession movement by movement: each movement's trials are prepared and given to
/// consume before the next movement's are, so that only one movement's prepared trials need be
/// in memory. Returns the whole session's data, each trial as consume left it (the same trials,
/// order, failures and signature as prepareSession's). Trials of an unknown movement fail to
/// prepare and are never given to consume.
Result<SessionData> prepareSessionByMovement(const io::Session& session, const io::Edits& edits,
                                             const ProcessingOptions& options, bool keepGoing,
                                             const MovementConsumer& consume,
                                             const ProgressFn& progress = {},
                                             const std::atomic<bool>* cancel = nullptr);

/// Two segments whose 6-DoF bodies each ride on the other's segment (the body check's
/// diagnosis): mapping segmentA to bodyB and segmentB to bodyA is the fix it proposes.
struct BodySwap {
    std::string segmentA, bodyA; // as mapped now
    std::string segmentB, bodyB;
    bool operator==(const BodySwap&) const = default;
};
/// The warning that says so ("bodies left_arm and left_forearm look swapped: map …").
std::string formatBodySwapWarning(const BodySwap& s);
/// The swap a warning of formatBodySwapWarning proposes; nullopt for any other text.
std::optional<BodySwap> parseBodySwapWarning(const std::string& warning);
/// The session with the swap applied to its bodies map (segmentA → bodyB, segmentB → bodyA).
io::Session applyBodySwap(const io::Session& session, const BodySwap& s);

/// A trial's unavailable segments with the markers each lacks: "R_leg: no RANKM; L_leg: no
/// LANKM" ("" when every segment is available).
std::string describeUnavailableSegments(const BodyModel& model, const PreparedTrial& t);

/// One prepared trial again from its recordings, with its full-rate streams (the 3D view, the
/// playback and the sync plots of a window whose session data does not keep them): the same
/// events, Kinect choice and frames as d.trials[trial] under the same edits.
Result<PreparedTrial> prepareDisplayTrial(const SessionData& d, size_t trial,
                                          const io::Edits& edits);

/// Proposes events for one trial's streams (MB and each Kinect) without a cache: used by
/// `events auto`. Returns the pair per stream in each stream's clock.
Result<io::TrialEvents> proposeTrialEvents(const io::Session& session, const BodyModel& model,
                                           const std::vector<MovementDef>& movements,
                                           const std::string& subject, const io::TrialRef& trial,
                                           const ProcessingOptions& options);

} // namespace kinframe::pipeline
