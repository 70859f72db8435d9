#pragma once
// The cohort analysed movement by movement (kinframe-cli process): each movement's trials are
// prepared, analysed and reduced to what the exports need before the next movement's are
// prepared, so that memory holds one movement's prepared trials and analysis, not the cohort's.
// The tables are joined into those of the whole cohort analysed at once (joinMovementTables).

#include "kinframe/pipeline/analysis.h"
#include "kinframe/pipeline/exports.h"

#include <atomic>
#include <vector>

namespace kinframe::pipeline {

struct StreamedCohort {
    /// Every trial's metadata, as prepareSession gives it, with its frames and normalised
    /// positions emptied.
    SessionData data;
    AnalysisSettings settings;
    CohortTables tables;
    /// What the exports read of each trial's analysis (as data.trials).
    struct Trial {
        std::vector<size_t> joints;  // the joints the trial's movement analyses
        std::vector<double> mb;      // per joint of joints: 3 × 101
        std::vector<double> rows;    // per joint, each method row in kMethodRows order: 3 × 101
        std::vector<int> impossible; // per joint and row: Analysis::countImpossible
        FrameQuality kinectQuality;
        int mbGimbalCount = 0;
    };
    std::vector<Trial> trials;
    double analysisS = 0.0; // seconds spent analysing, within the preparation's
};

/// Prepares and analyses the session movement by movement with the settings of edits; the same
/// tables, exports and failures as prepareSession and Analysis::recompute on the whole cohort.
Result<StreamedCohort> analyseByMovement(const io::Session& session, const io::Edits& edits,
                                         const ProcessingOptions& options, bool keepGoing,
                                         const ProgressFn& progress = {},
                                         const std::atomic<bool>* cancel = nullptr);

/// The exports' source for a streamed cohort (valid while it is).
ExportSource makeExportSource(const StreamedCohort& c);

} // namespace kinframe::pipeline
