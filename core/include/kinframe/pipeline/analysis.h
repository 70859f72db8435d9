#pragma once
// Cohort analysis (METHODS.md §6, §8): frames per method, relative rotations, angles, subject
// and cohort curves, r and RMSE tables, outliers, ranking and recommendation. Frames and angles
// are cached per trial and setting, so a change of one segment's method recomputes only what
// depends on it.

#include "kinframe/geometry/euler.h"
#include "kinframe/learn/learned.h"
#include "kinframe/model/joint_limits.h"
#include "kinframe/pipeline/agreement.h"
#include "kinframe/pipeline/recommendation.h"
#include "kinframe/pipeline/session_data.h"
#include "kinframe/pipeline/spm.h"
#include "kinframe/pipeline/statistics.h"

#include <array>
#include <atomic>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace kinframe::pipeline {

/// The statistics rows: every method of kMethodTable, in its order (the segment methods, then
/// the fixed row IK, a trial's own angles file, n/a without one), then "selected".
inline const std::vector<std::string> kMethodRows = [] {
    std::vector<std::string> rows;
    for (const MethodInfo& m : kMethodTable) {
        rows.emplace_back(m.name);
    }
    rows.emplace_back("selected");
    return rows;
}();

/// What the analysis depends on besides the prepared data.
struct AnalysisSettings {
    std::vector<SegmentSettings> selected; // per segment of the model
    EulerSequence euler;                   // default ZYX
    BandMode band = BandMode::Thesis;
    bool excludeOutliers = true;
    bool ksTwistRepair = true; // KS frames: twist flips undone (repairTwist)
    /// The learned model of the LM row (null: LM is n/a) and the joint limits that clamp the
    /// angles of PW and LM (null: none).
    std::shared_ptr<const learn::LearnedModel> learned;
    std::shared_ptr<const JointLimits> limits;
};

/// Whether the analysis computes a method row under these settings: LM only with a learned
/// model (without one it has no statistics, ranking or curve rows).
bool isRowComputed(const AnalysisSettings& s, std::string_view row);

/// The Kinect anchor of a segment in a trial, as every method uses it (§4.4): the subject's
/// static reference of the trial's sensor, else the trial's rest reference.
StaticReference getKinectReference(const SessionData& d, size_t trial, size_t segment);

/// Settings from the session's edits (per-segment choices, Euler sequence, band).
AnalysisSettings makeAnalysisSettings(const BodyModel& model, const io::Edits& edits);

struct CohortCurveRow {
    int movement = 0;
    int joint = 0;
    std::string system; // "mb" or "kinect"
    std::string method; // "" for mb
    int axis = 0;       // 0 ξ, 1 ζ, 2 η
    MeanSdCurve curve;
};

struct StatRow {
    int movement = 0;
    int joint = 0;
    std::string method;
    int axis = 0;
    Summary r;
    Summary rmse;
    Summary geo; // geodesic error of the joint (degrees), the same on its three axis rows
    std::vector<std::string> outliers; // subjects left out
    int jumpTrials = 0; // the movement's trials whose curve of this row has an angle jump
    // The movement's samples (trials × 101) of this row and axis outside the joint's limits
    // (resources/joint_limits.json, docs/METHODS.md §16); 0 without limits for the joint.
    int impossible = 0;
    // Agreement over the same subjects (METHODS.md §10, agreement.csv): Bland–Altman on the
    // pooled samples of the subject-mean curves and on per-subject range of motion, and the
    // ICCs of range of motion; NaN below 3 subjects.
    BlandAltman pooled;
    BlandAltman rom;
    IccPair romIcc;
    std::vector<double> romKinect, romMb; // per kept subject (the Bland–Altman plot's points)
    // Paired SPM{t} of Kinect − MB subject-mean curves (spm.csv, spm_clusters.csv).
    SpmResult spm;
};

struct RankingRow {
    std::string segment;
    std::string joint;
    std::string movement; // "" for the recommendation over all the joint's movements
    std::string method;
    int rank = 0; // 0: not ranked (a score is missing)
    int rankR = 0, rankRmse = 0, rankGeo = 0;
    // r and RMSE on the movement's primary axis, the geodesic error; for a row with an empty
    // movement, each averaged over the joint's movements. NaN where not computed.
    double meanR = NAN;
    double meanRmse = NAN;
    double meanGeo = NAN;
    /// Overall rows: the recommendation's score of the method for this segment (deg, the sum
    /// of the mean geodesic errors of the joints the choice affects, each segment below at its
    /// best; pipeline/recommendation.h), and the share of bootstrap resamples of the subjects
    /// in which it is chosen. NaN where not scored.
    double score = NAN;
    double bootstrapWins = NAN;
    bool recommended = false;
    std::string note;
};

struct CohortTables {
    std::vector<CohortCurveRow> curves; // analysed joint of each movement
    std::vector<StatRow> stats;         // every movement × joint × method × axis
    std::vector<RankingRow> ranking;
    std::map<std::string, std::string> recommendation; // segment → method
    std::vector<PairScore> pairScores; // the recommendation's input (recommendation.h)
};

/// The edits with each segment's method set to the tables' recommendation (alignment and
/// branch kept): what the Recommend button applies.
io::Edits applyRecommendation(const io::Edits& edits, const CohortTables& tables);

class Analysis {
  public:
    explicit Analysis(std::shared_ptr<const SessionData> data);
    ~Analysis();

    /// Recomputes the tables for settings, reusing every cached frame and angle series that
    /// the change leaves valid. Returns false when cancelled (the tables are then unchanged).
    bool recompute(const AnalysisSettings& settings, const std::atomic<bool>* cancel = nullptr);

    /// Takes tables computed before under the same data and settings (the analysis cache)
    /// instead of computing them: the per-trial series are then computed on first use, and
    /// the analysis is not complete until a recompute. False for settings of another model.
    bool adoptTables(const AnalysisSettings& settings, std::shared_ptr<const CohortTables> tables);
    /// True when every cache the tables came from is filled (after a recompute; not after
    /// adoptTables).
    [[nodiscard]] bool isComplete() const { return m_complete; }

    [[nodiscard]] const CohortTables& getTables() const { return *m_tables; }
    /// The same tables, shared (a later recompute makes new ones, these stay as they are).
    [[nodiscard]] std::shared_ptr<const CohortTables> getSharedTables() const { return m_tables; }
    [[nodiscard]] const SessionData& getData() const { return *m_data; }
    [[nodiscard]] const AnalysisSettings& getSettings() const { return m_settings; }

    /// The analysis's per-trial series, shared with whoever keeps them (the window's snapshot):
    /// immutable once computed, so nothing is copied.
    using Series = std::shared_ptr<const std::vector<double>>;
    /// MB angles of a trial in degrees: joints × 3 axes × 101 (index (j·3 + axis)·101 + p),
    /// computed on first use.
    [[nodiscard]] const std::vector<double>& getMbAngles(size_t trial) const;
    [[nodiscard]] Series getMbAnglesShared(size_t trial) const;
    /// One joint of a trial for a method row ("TP" … "selected"): its three angles (degrees,
    /// index axis·101 + p) and then its geodesic error (index 3·101 + p), computed on first use.
    /// A row clamped into the joint limits (PW or LM on either segment) carries three more
    /// values: per axis, the samples that were outside the limits before the clamp.
    [[nodiscard]] Series getJointSeries(size_t trial, const std::string& methodRow,
                                        size_t joint) const;
    /// Kinect angles of a trial for a method row ("TP" … "selected"), same layout.
    [[nodiscard]] std::vector<double> getKinectAngles(size_t trial,
                                                      const std::string& methodRow) const;
    /// Geodesic error of a trial's joints for a method row (degrees, METHODS.md §10): joints ×
    /// 101 (index j·101 + p).
    [[nodiscard]] std::vector<double> getGeodesicErrors(size_t trial,
                                                        const std::string& methodRow) const;
    /// Kinect frames of a trial, one segment, its selected settings (101 rotations).
    [[nodiscard]] std::vector<Mat3> getKinectFrames(size_t trial, size_t segment,
                                                    const SegmentSettings& s) const;
    /// Per-trial flag counts of the Kinect frames of the selected settings (quality report).
    [[nodiscard]] FrameQuality getKinectQuality(size_t trial) const;
    /// KS frames of a trial whose twist flip was repaired, over every segment KS can compute.
    [[nodiscard]] int getTwistRepairCount(size_t trial) const;
    /// Gimbal-locked samples of the MB angles of a trial.
    [[nodiscard]] int getMbGimbalCount(size_t trial) const;
    /// Samples (3 axes × 101) of a joint's angles of a method row outside the joint limits
    /// (METHODS.md §16); for a clamped row (PW, LM), the samples its clamp moved. 0 without
    /// limits or with a proper Euler sequence.
    [[nodiscard]] int countImpossible(size_t trial, const std::string& methodRow,
                                      size_t joint) const;
    /// The same for one axis of a joint series as getJointSeries gives it.
    [[nodiscard]] static int countImpossible(const std::vector<double>& series,
                                             const AnalysisSettings& settings,
                                             const std::string& joint, int axis);

  private:
    /// Per joint, blocks [first, first + count) of 101 values of the row's cached joint series
    /// (blocks 0-2 the three angles, 3 the geodesic error), joint after joint.
    [[nodiscard]] std::vector<double> getJointBlocks(size_t trial, const std::string& methodRow,
                                                     size_t first, size_t count) const;
    /// Cached angles (3 × 101, degrees, then the geodesic error) of joint with the given parent
    /// and child settings.
    const Series& findOrCalcAngles(size_t trial, size_t joint, const SegmentSettings& ps,
                                   const SegmentSettings& cs) const;
    /// Cached MB angles of a trial (computed on first use, with their gimbal count).
    const Series& findOrCalcMb(size_t trial) const;
    /// Cached frames of a segment (computed on first use; a reference into the cache).
    const std::vector<Mat3>& findOrCalcFrames(size_t trial, size_t segment,
                                              const SegmentSettings& s) const;
    /// The flag counts of a segment's frames (kept after the frames are dropped; the frames
    /// computed only when they were never counted).
    const FrameQuality& findOrCalcFlags(size_t trial, size_t segment,
                                        const SegmentSettings& s) const;
    struct Cache;
    struct Pass; // what one recomputation shares between its steps
    /// Step 1: every trial's MB angles and the angle series of every method row and ranking
    /// variant (per trial, in parallel). False when cancelled.
    bool fillCaches(Pass& p, const std::function<bool()>& cancelled);
    /// Step 2: the statistics rows and cohort curves of every movement × joint × row × axis.
    void buildStatistics(const Pass& p, CohortTables& tables);
    /// Step 3: the ranking of each segment's methods and the recommendation (cached per
    /// segment and the settings it depends on).
    void buildRanking(const Pass& p, CohortTables& tables) const;
    /// Step 3b: the recommendation's pair scores (pipeline/recommendation.h).
    void buildPairScores(const Pass& p, CohortTables& tables) const;
    /// Takes settings, clearing the caches that a change of Euler sequence, band or outlier
    /// rule makes stale.
    void applySettings(const AnalysisSettings& settings);
    std::shared_ptr<const SessionData> m_data;
    std::unique_ptr<Cache> m_cache;
    bool m_complete = false;
    AnalysisSettings m_settings;
    std::shared_ptr<const CohortTables> m_tables = std::make_shared<const CohortTables>();
};

/// The tables of a whole cohort from one part per movement (index as in whole.movements): the
/// tables of an analysis of that movement's trials alone, every subject and these settings.
/// Equal, field for field, to the tables of the whole cohort analysed at once; whole gives the
/// model, the movements and every trial's unavailable segments (its frames are not read).
CohortTables joinMovementTables(const SessionData& whole, const AnalysisSettings& settings,
                                std::vector<CohortTables>&& parts);

/// The analysis cache's key: the prepared data's signature and the settings ("" when the
/// data were prepared without the cache).
std::string getAnalysisSignature(const SessionData& d, const AnalysisSettings& s);
/// Writes a complete analysis's tables to its session's cache (atomically); nothing without a
/// cache or before the analysis is complete.
Status saveCachedTables(const Analysis& a);
/// The same for tables computed otherwise (joinMovementTables) from these data and settings.
Status saveCachedTables(const SessionData& d, const AnalysisSettings& settings,
                        const CohortTables& tables);
/// The tables saved for these data and settings, or null (none, stale, or damaged: then
/// warning, when given, says which file was ignored and why).
std::shared_ptr<const CohortTables> loadCachedTables(const SessionData& d,
                                                     const AnalysisSettings& settings,
                                                     std::string* warning = nullptr);

} // namespace kinframe::pipeline
