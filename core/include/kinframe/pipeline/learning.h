#pragma once
// Training LM (kinframe-cli train, docs/METHODS.md §15): the training rows of prepared sessions,
// the model, and its cross-validation against the fixed methods on the moving rows.

#include "kinframe/learn/learned.h"
#include "kinframe/pipeline/analysis.h"

#include <functional>
#include <string>
#include <vector>

namespace kinframe::pipeline {

/// Loads the learned model at path (relative paths against baseDir) into settings.learned;
/// an empty path removes it.
Status attachLearnedModel(AnalysisSettings& settings, const std::string& path,
                          const std::string& baseDir);

/// Which trials of a session a step may read.
using TrialFilter = std::function<bool(const PreparedTrial&)>;

/// The training rows of every segment of the model (index as model.segments): at each of the
/// 101 samples of each kept trial, not excluded, with a valid registration, the features of
/// the Kinect data and the target rotvec(R_baseᵀ · Gᵀ · R_mb) (G the trial's Kinect-to-MB
/// registration, R_base the options' base frame). Rows whose base or reference frame is invalid are
/// left out.
std::vector<learn::TrainingSet> collectTrainingSets(const SessionData& d, const TrialFilter& keep,
                                                    const learn::TrainOptions& options = {});

/// The sets of several sessions joined per segment name; sessions must share the segment
/// preset.
Result<learn::LearnedModel> trainLearnedModel(const std::vector<const SessionData*>& sessions,
                                              const std::vector<TrialFilter>& keep,
                                              const learn::TrainOptions& options);

/// A moving row of the goal (issue "Beyond the seed"): a movement × analysed joint whose MB
/// cohort-mean curve ranges over at least kMovingRangeDeg on some axis, on its largest-range
/// axis.
struct MovingRow {
    int movement = 0;
    int joint = 0;
    int axis = 0;
    double rangeDeg = 0.0;
};
inline constexpr double kMovingRangeDeg = 30.0;
std::vector<MovingRow> findMovingRows(const CohortTables& tables);

/// One method's scores on a set of moving rows.
struct MethodScore {
    std::string method;
    double meanR = NAN;      // mean over the rows of the row's r (subject mean)
    double medianRmse = NAN; // median over the rows of rmse_mean
    double medianGeo = NAN;  // median over the rows of geo_mean
    int rows = 0;            // rows with a finite r
};

/// One method's values on one moving row of some tables.
struct RowValue {
    std::string method;
    int movement = 0;
    int joint = 0;
    double r = NAN, rmse = NAN, geo = NAN;
};
/// Per row of kMethodRows (IK and selected left out) and moving row, the tables' values.
std::vector<RowValue> collectRowValues(const CohortTables& tables,
                                       const std::vector<MovingRow>& rows);
/// The scores of each method (kMethodRows order) over values, those of joints outside
/// joints (when not empty) left out.
std::vector<MethodScore> scoreMethods(const std::vector<RowValue>& values,
                                      const std::vector<int>& joints = {});

/// The fixed method (not PW, LM or IK) with the highest mean r, or null.
const MethodScore* findBestFixed(const std::vector<MethodScore>& scores);

/// The tables of d's trials that keep accepts alone (the others excluded), analysed with
/// settings.
CohortTables analyseSubset(const SessionData& d, const TrialFilter& keep,
                           const AnalysisSettings& settings);

} // namespace kinframe::pipeline
