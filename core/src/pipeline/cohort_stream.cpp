#include "kinframe/pipeline/cohort_stream.h"

#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <unordered_map>

namespace kinframe::pipeline {

namespace {
constexpr size_t kCurve = 3 * 101; // a joint's three angles
} // namespace

Result<StreamedCohort> analyseByMovement(const io::Session& session, const io::Edits& edits,
                                         const ProcessingOptions& options, bool keepGoing,
                                         const ProgressFn& progress,
                                         const std::atomic<bool>* cancel) {
    StreamedCohort out;
    std::vector<CohortTables> parts;
    std::unordered_map<std::string, StreamedCohort::Trial> byKey;
    auto consume = [&](size_t movement, SessionData& part) -> Status {
        const auto t0 = std::chrono::steady_clock::now();
        if (parts.empty()) {
            out.settings = makeAnalysisSettings(part.model, edits);
            parts.resize(part.movements.size());
        }
        {
            // The analysis borrows the part: it ends before the part's trials are emptied.
            Analysis analysis(std::shared_ptr<const SessionData>(std::shared_ptr<void>(), &part));
            if (!analysis.recompute(out.settings, cancel)) {
                return makeError("cancelled");
            }
            parts[movement] = analysis.getTables();
            // Every joint the movement analyses (its curves and its quality counts read them).
            std::vector<size_t> joints;
            for (const std::string& name : part.movements[movement].joints) {
                if (const auto j = part.model.findJoint(name)) {
                    joints.push_back(static_cast<size_t>(*j));
                }
            }
            for (size_t ti = 0; ti < part.trials.size(); ++ti) {
                StreamedCohort::Trial r;
                r.joints = joints;
                for (const size_t j : joints) {
                    const double* mb = analysis.getMbAngles(ti).data() + j * kCurve;
                    r.mb.insert(r.mb.end(), mb, mb + kCurve);
                    for (const std::string& row : kMethodRows) {
                        const auto series = analysis.getJointSeries(ti, row, j);
                        r.rows.insert(r.rows.end(), series->begin(), series->begin() + kCurve);
                        r.impossible.push_back(analysis.countImpossible(ti, row, j));
                    }
                }
                r.kinectQuality = analysis.getKinectQuality(ti);
                r.mbGimbalCount = analysis.getMbGimbalCount(ti);
                byKey.emplace(part.trials[ti].key, std::move(r));
            }
        }
        for (PreparedTrial& t : part.trials) {
            std::vector<Mat3>().swap(t.mbFrames);
            std::vector<Vec3>().swap(t.kinectNorm);
        }
        out.analysisS +=
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        return Ok{};
    };
    auto data =
        prepareSessionByMovement(session, edits, options, keepGoing, consume, progress, cancel);
    if (!data) {
        return data.error();
    }
    out.data = std::move(*data);
    if (parts.empty()) { // no movement given (no movement defined)
        out.settings = makeAnalysisSettings(out.data.model, edits);
        parts.resize(out.data.movements.size());
    }
    const auto t0 = std::chrono::steady_clock::now();
    out.tables = joinMovementTables(out.data, out.settings, std::move(parts));
    for (const PreparedTrial& t : out.data.trials) {
        const auto it = byKey.find(t.key);
        if (it == byKey.end()) {
            throw std::logic_error("analyseByMovement: trial " + t.key + " was not analysed");
        }
        out.trials.push_back(std::move(it->second));
    }
    out.analysisS += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return out;
}

ExportSource makeExportSource(const StreamedCohort& c) {
    return ExportSource{
        c.data,
        c.tables,
        c.settings,
        [&c](size_t trial, int row, size_t joint) {
            const StreamedCohort::Trial& t = c.trials.at(trial);
            const auto at = std::find(t.joints.begin(), t.joints.end(), joint);
            if (at == t.joints.end()) {
                throw std::logic_error("makeExportSource: joint " + std::to_string(joint) +
                                       " is not one the trial's movement analyses");
            }
            const auto q = static_cast<size_t>(at - t.joints.begin());
            return row < 0 ? t.mb.data() + q * kCurve
                           : t.rows.data() +
                                 (q * kMethodRows.size() + static_cast<size_t>(row)) * kCurve;
        },
        [&c](size_t trial, int row, size_t joint) {
            const StreamedCohort::Trial& t = c.trials.at(trial);
            const auto at = std::find(t.joints.begin(), t.joints.end(), joint);
            const auto q = static_cast<size_t>(at - t.joints.begin());
            return at == t.joints.end()
                       ? 0
                       : t.impossible.at(q * kMethodRows.size() + static_cast<size_t>(row));
        },
        [&c](size_t trial) { return c.trials.at(trial).kinectQuality; },
        [&c](size_t trial) { return c.trials.at(trial).mbGimbalCount; }};
}

} // namespace kinframe::pipeline
