#pragma once
// The exports of `kinframe-cli process --out DIR` (FORMATS.md): curves.csv, cohort.csv,
// stats.csv, agreement.csv, ranking.csv, quality.csv and summary.json, each written atomically.

#include "kinframe/io/recording.h"
#include "kinframe/pipeline/analysis.h"

#include <functional>
#include <string>

namespace kinframe::pipeline {

/// What the exports are written from: the data (only the trials' metadata is read, not their
/// frames or positions), the tables and settings, and per trial the series and counts an
/// analysis gives.
struct ExportSource {
    const SessionData& data;
    const CohortTables& tables;
    const AnalysisSettings& settings;
    /// The three angles (index axis·101 + p, degrees) of joint in trial: MB when row < 0, else
    /// method row kMethodRows[row]; valid while the source is.
    std::function<const double*(size_t trial, int row, size_t joint)> jointAngles;
    /// Samples of a joint's three angles of method row kMethodRows[row] outside the joint
    /// limits (Analysis::countImpossible: for PW and LM, what their clamp moved).
    std::function<int(size_t trial, int row, size_t joint)> impossibleSamples;
    std::function<FrameQuality(size_t trial)> kinectQuality;
    std::function<int(size_t trial)> mbGimbalCount;
};

/// Writes every export into outDir (created if needed).
Status writeExports(const Analysis& analysis, const std::string& outDir);
Status writeExports(const ExportSource& source, const std::string& outDir);

/// The statistics table as CSV text (also the GUI's "export table").
std::string formatStatsCsv(const Analysis& analysis);

/// One trial's angle curves as an OpenSim storage (.mot/.sto; README "The command line",
/// `export`): `time` over the trial's MB events (101 normalised samples, s), then for each joint
/// the trial's movement analyses, each axis and each system a column `R_knee_xi_mb`,
/// `R_knee_xi_TP`, …, `R_knee_xi_selected`, degrees (`inDegrees=yes`). Columns with any n/a
/// sample are left out and named in the header's comment line.
std::string formatTrialStorage(const Analysis& analysis, size_t trial);

/// One trial as a C3D recording (`export --to c3d`): the MB points (markers and derived
/// points) of its full-rate stream at 100 Hz over the stream, then the chosen Kinect's joints
/// named `K_SpineBase` … placed in the MB world by the trial's registration, at the MB times
/// plus the trial's lag (linear between Kinect samples; missing outside its stream), and the
/// MB events as C3D events. Needs data prepared with keepFullRate.
Result<io::Recording> makeTrialRecording(const SessionData& d, size_t trial);

/// agreement.csv (FORMATS.md Additions): Bland–Altman and ICC per movement × joint × method ×
/// axis, n/a below 3 subjects.
std::string formatAgreementCsv(const Analysis& analysis);

/// spm.csv: the paired SPM{t} curve of each movement × joint × method × axis, one row per
/// percent, with its n, FWHM and two-tailed critical threshold (n/a below 3 subjects).
std::string formatSpmCsv(const Analysis& analysis);
/// spm_clusters.csv: every supra-threshold cluster, its start and end % and p.
std::string formatSpmClustersCsv(const Analysis& analysis);

/// "mean ± sd" with the given decimals, or "n/a".
std::string formatMeanSd(const Summary& s, int decimals);

} // namespace kinframe::pipeline
