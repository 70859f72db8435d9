#pragma once
// What the panels show, computed once here for the GUI and the CLI pictures alike: the trials of
// a scope and their mean ± SD curves, and each stream's representative trace for the Sync tab.

#include "kinframe/pipeline/session_data.h"
#include "kinframe/pipeline/statistics.h"

#include <span>
#include <string>
#include <vector>

namespace kinframe::pipeline {

enum class Scope { Cohort, Subject, Trial };

/// The trials a scope around `trial` covers: Trial, the trial itself (excluded or not);
/// Subject, that subject's trials of the same movement that are not excluded; Cohort, every
/// trial of the movement that is not excluded.
std::vector<size_t> selectScopeTrials(const SessionData& d, size_t trial, Scope scope);

/// Mean ± SD over trials of one joint and axis, from per-trial angle arrays laid out as the
/// analysis gives them (joints × 3 axes × 101). A single trial has no band (empty SD).
MeanSdCurve calcScopeCurve(std::span<const std::vector<double>* const> perTrial, int joint,
                           int axis);
/// The same over the 101 values at `offset` of each trial's series (any layout: a joint's own
/// series gives an axis at axis · 101, its geodesic error at 3 · 101).
MeanSdCurve calcScopeCurveAt(std::span<const std::vector<double>* const> perTrial, size_t offset);

/// A stream's representative trajectory (its component of largest range, METHODS.md §7) at the
/// full rate in its own clock, with the trial's events in that clock.
struct SyncTrace {
    std::string stream; // "mb", "kinect1", "kinect2"
    std::string point;  // the MB cluster (its centroid) or the Kinect joint
    std::string device; // what to call the stream: "MB", "Kinect 1", "Azure Kinect 2" …
    std::vector<double> t;
    std::vector<double> v;
    double startS = 0;
    double endS = 0;
};
/// The MB trace first, then each Kinect's; empty without the full-rate streams.
std::vector<SyncTrace> makeSyncTraces(const SessionData& d, size_t trial);

} // namespace kinframe::pipeline
