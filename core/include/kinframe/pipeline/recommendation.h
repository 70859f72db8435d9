#pragma once
// The recommendation (docs/METHODS.md §8.1): one method per segment, chosen for the body as the
// user applies it. Each analysed joint whose reference moves is scored for every pair (the
// parent's method, the child's method) by its subjects' mean geodesic error plus their RMSE on
// the movement's primary axis; the methods of all
// segments are then chosen together over the kinematic tree (a segment shared by two joints,
// the thigh of the hip and the knee, is chosen once, for the sum of both), with a stated
// tolerance below which a difference does not count, a bound above which no method agrees, and
// a bootstrap over subjects for how often each choice wins. The choice depends on the data
// only, never on the methods selected now: it is a fixed point (Recommend twice, or processing
// with the recommended methods, recommends the same).

#include "kinframe/model/body_model.h"
#include "kinframe/model/movements.h"

#include <map>
#include <string>
#include <vector>

namespace kinframe::pipeline {

struct CohortTables;
struct AnalysisSettings;

/// One subject's score of one joint in one movement with the parent segment by one method and
/// the child by another, each the mean over its trials: of the trial's mean geodesic error
/// (deg; the whole rotation) and of its RMSE on the movement's primary axis (deg; what the
/// statistics table reads). The recommendation's score is their sum.
struct PairScore {
    int movement = 0;
    int joint = 0;
    int parentMethod = 0; // index in kAllMethods
    int childMethod = 0;
    std::string subject;
    double geo = 0.0;
    double rmse = 0.0;
};

/// A difference of the summed scores below this does not count (deg): the earlier method of
/// the method table is kept.
inline constexpr double kRecommendToleranceDeg = 1.0;
/// A joint is ranked on a movement only where its reference moves this much (the range of the
/// subjects' mean MB curve on the movement's primary axis, averaged over subjects; deg).
inline constexpr double kRankMovingRangeDeg = 10.0;
/// Above this mean geodesic error (alone) at the best choice, no method agrees (deg).
inline constexpr double kAgreementBoundDeg = 60.0;
/// Bootstrap resamples of the subjects for each choice's share of wins.
inline constexpr int kBootstrapResamples = 200;

/// Replaces the tables' overall ranking rows (movement "") and recommendation with the choice
/// made from tables.pairScores; every segment of no ranked joint keeps its selected method, with
/// its unavailability (segment → "segment R_leg unavailable (no RANKM)") as the reason where
/// it has one.
void recommendFromPairScores(const BodyModel& model, const std::vector<MovementDef>& movements,
                             const AnalysisSettings& settings,
                             const std::map<std::string, std::string>& unavailable,
                             CohortTables& tables);

} // namespace kinframe::pipeline
