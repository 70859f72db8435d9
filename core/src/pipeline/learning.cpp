#include "kinframe/pipeline/learning.h"

#include <nlohmann/json.hpp>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>

namespace kinframe::pipeline {

namespace {

constexpr size_t kP = 101;

double median(std::vector<double> v) {
    v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); }),
            v.end());
    if (v.empty()) {
        return NAN;
    }
    std::sort(v.begin(), v.end());
    const size_t n = v.size();
    return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

} // namespace

Status attachLearnedModel(AnalysisSettings& settings, const std::string& path,
                          const std::string& baseDir) {
    if (path.empty()) {
        settings.learned.reset();
        return Ok{};
    }
    std::filesystem::path p(path);
    if (p.is_relative() && !baseDir.empty()) {
        p = std::filesystem::path(baseDir) / p;
    }
    auto model = learn::loadModel(p.lexically_normal().string());
    if (!model) {
        return model.error();
    }
    settings.learned = *model;
    return Ok{};
}

std::vector<learn::TrainingSet> collectTrainingSets(const SessionData& d, const TrialFilter& keep,
                                                    const learn::TrainOptions& options) {
    const size_t S = d.model.segments.size();
    const size_t F = learn::getFeatureNames().size();
    std::vector<size_t> trials;
    for (size_t ti = 0; ti < d.trials.size(); ++ti) {
        const PreparedTrial& t = d.trials[ti];
        if (!t.excluded && t.kinectToMb.valid && t.mbFrames.size() >= kP * S &&
            !t.kinectNorm.empty() && (!keep || keep(t))) {
            trials.push_back(ti);
        }
    }
    // Per trial and segment in parallel, then joined in trial order (the same rows whatever
    // the threads).
    std::vector<std::vector<learn::TrainingSet>> parts(trials.size(),
                                                       std::vector<learn::TrainingSet>(S));
    tbb::parallel_for(size_t{0}, trials.size() * S, [&](size_t job) {
        const size_t i = job / S;
        const size_t s = job % S;
        const PreparedTrial& t = d.trials[trials[i]];
        const SegmentDef& seg = d.model.segments[s];
        const StaticReference ref = getKinectReference(d, trials[i], s);
        const FrameSeries base = learn::calcBaseSeries(seg, t.kinectNorm, kP, ref, options.base);
        const std::vector<float> x = learn::calcFeatures(seg, t.kinectNorm, kP, ref, options.base);
        const Mat3 Gt = t.kinectToMb.R.transpose();
        learn::TrainingSet& out = parts[i][s];
        for (size_t k = 0; k < kP; ++k) {
            const Mat3& Rb = base.R[k];
            const Mat3& Rmb = t.mbFrames[k * S + s];
            if (!Rb.allFinite() || !Rmb.allFinite()) {
                continue;
            }
            const Vec3 y = learn::toRotationVector(Rb.transpose() * Gt * Rmb);
            if (!y.allFinite()) {
                continue;
            }
            out.x.insert(out.x.end(), x.begin() + static_cast<long>(k * F),
                         x.begin() + static_cast<long>((k + 1) * F));
            out.y.insert(out.y.end(), {y.x(), y.y(), y.z()});
            ++out.rows;
        }
    });
    std::vector<learn::TrainingSet> sets(S);
    for (auto& p : parts) {
        for (size_t s = 0; s < S; ++s) {
            sets[s].x.insert(sets[s].x.end(), p[s].x.begin(), p[s].x.end());
            sets[s].y.insert(sets[s].y.end(), p[s].y.begin(), p[s].y.end());
            sets[s].rows += p[s].rows;
        }
    }
    return sets;
}

Result<learn::LearnedModel> trainLearnedModel(const std::vector<const SessionData*>& sessions,
                                              const std::vector<TrialFilter>& keep,
                                              const learn::TrainOptions& options) {
    if (sessions.empty()) {
        return makeError("train: no session");
    }
    const BodyModel& model = sessions.front()->model;
    std::vector<learn::TrainingSet> sets(model.segments.size());
    for (size_t i = 0; i < sessions.size(); ++i) {
        const SessionData& d = *sessions[i];
        if (d.model.name != model.name) {
            return makeError("train: the sessions use the segment presets " + model.name + " and " +
                             d.model.name + "; a model learns one preset's frames");
        }
        auto part = collectTrainingSets(d, i < keep.size() ? keep[i] : TrialFilter{}, options);
        for (size_t s = 0; s < sets.size(); ++s) {
            sets[s].x.insert(sets[s].x.end(), part[s].x.begin(), part[s].x.end());
            sets[s].y.insert(sets[s].y.end(), part[s].y.begin(), part[s].y.end());
            sets[s].rows += part[s].rows;
        }
    }
    learn::LearnedModel out;
    out.learner = options.learner;
    out.bodyModel = model.name;
    out.smoothing = options.smoothing;
    out.base = options.base;
    nlohmann::json rows = nlohmann::json::object();
    for (size_t s = 0; s < sets.size(); ++s) {
        // A segment needs enough rows to learn anything: a few trials' worth.
        if (sets[s].rows < 3 * kP) {
            continue;
        }
        auto reg = learn::train(sets[s], options);
        if (!reg) {
            return makeError("train " + model.segments[s].name + ": " + reg.error().str());
        }
        out.segments.push_back(model.segments[s].name);
        out.regressors.push_back(std::move(*reg));
        rows[model.segments[s].name] = sets[s].rows;
    }
    if (out.segments.empty()) {
        return makeError("train: no segment has training rows (trials need marker-based frames "
                         "and a Kinect-to-MB registration)");
    }
    nlohmann::json info;
    info["training_rows"] = rows;
    info["options"] = {
        {"learner", options.learner},          {"rounds", options.rounds},
        {"max_depth", options.maxDepth},       {"eta", options.eta},
        {"ridge_lambda", options.ridgeLambda}, {"smoothing_samples", options.smoothing},
        {"base", toString(options.base)}};
    out.info = info.dump();
    return out;
}

std::vector<MovingRow> findMovingRows(const CohortTables& tables) {
    std::map<std::pair<int, int>, MovingRow> best;
    for (const CohortCurveRow& c : tables.curves) {
        if (c.system != "mb" || !c.method.empty()) {
            continue;
        }
        double lo = INFINITY, hi = -INFINITY;
        for (double v : c.curve.mean) {
            if (std::isfinite(v)) {
                lo = std::min(lo, v);
                hi = std::max(hi, v);
            }
        }
        if (!(hi >= lo)) {
            continue;
        }
        MovingRow& r = best[{c.movement, c.joint}];
        if (hi - lo > r.rangeDeg) {
            r = {c.movement, c.joint, c.axis, hi - lo};
        }
    }
    std::vector<MovingRow> out;
    for (const auto& [key, r] : best) {
        if (r.rangeDeg >= kMovingRangeDeg) {
            out.push_back(r);
        }
    }
    return out;
}

std::vector<RowValue> collectRowValues(const CohortTables& tables,
                                       const std::vector<MovingRow>& rows) {
    std::vector<RowValue> out;
    for (const std::string& method : kMethodRows) {
        if (method == "IK" || method == "selected") {
            continue;
        }
        for (const MovingRow& m : rows) {
            for (const StatRow& s : tables.stats) {
                if (s.movement == m.movement && s.joint == m.joint && s.axis == m.axis &&
                    s.method == method && s.r.n > 0) {
                    out.push_back({method, m.movement, m.joint, s.r.mean, s.rmse.mean, s.geo.mean});
                }
            }
        }
    }
    return out;
}

std::vector<MethodScore> scoreMethods(const std::vector<RowValue>& values,
                                      const std::vector<int>& joints) {
    std::vector<MethodScore> out;
    for (const std::string& method : kMethodRows) {
        if (method == "IK" || method == "selected") {
            continue;
        }
        MethodScore score;
        score.method = method;
        std::vector<double> rmse, geo;
        double sum = 0;
        for (const RowValue& v : values) {
            if (v.method != method || (!joints.empty() && std::find(joints.begin(), joints.end(),
                                                                    v.joint) == joints.end())) {
                continue;
            }
            if (std::isfinite(v.r)) {
                sum += v.r;
                ++score.rows;
            }
            rmse.push_back(v.rmse);
            geo.push_back(v.geo);
        }
        score.meanR = score.rows > 0 ? sum / score.rows : NAN;
        score.medianRmse = median(rmse);
        score.medianGeo = median(geo);
        out.push_back(score);
    }
    return out;
}

const MethodScore* findBestFixed(const std::vector<MethodScore>& scores) {
    const MethodScore* best = nullptr;
    for (const MethodScore& s : scores) {
        if (s.method == "PW" || s.method == "LM" || !std::isfinite(s.meanR)) {
            continue;
        }
        if (best == nullptr || s.meanR > best->meanR) {
            best = &s;
        }
    }
    return best;
}

CohortTables analyseSubset(const SessionData& d, const TrialFilter& keep,
                           const AnalysisSettings& settings) {
    auto part = std::make_shared<SessionData>(d);
    part->signature.clear(); // not the whole session's: never the analysis cache's entry
    part->cacheDir.clear();
    for (PreparedTrial& t : part->trials) {
        t.excluded = t.excluded || !keep(t);
    }
    Analysis a(part);
    (void)a.recompute(settings);
    return a.getTables();
}

} // namespace kinframe::pipeline
