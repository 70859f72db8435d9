// kinframe-cli train SESSION... --out FILE [--cv subject|movement]: LM's learned model
// (docs/METHODS.md §15), and its cross-validation against the fixed methods.
#include "cli_train.h"

#include "cli_common.h"

#include "kinframe/io/session.h"
#include "kinframe/learn/learned.h"
#include "kinframe/pipeline/learning.h"

#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <set>

namespace {

using namespace kinframe;
using kinframe::cli::secondsSince;

struct Loaded {
    std::string folder;
    std::shared_ptr<const pipeline::SessionData> data;
    io::Edits edits;
    std::vector<pipeline::MovingRow> moving;
};

nlohmann::json toJson(const pipeline::MethodScore& s) {
    auto val = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); };
    return {{"method", s.method},
            {"mean_r", val(s.meanR)},
            {"median_rmse", val(s.medianRmse)},
            {"median_geo", val(s.medianGeo)},
            {"rows", s.rows}};
}

// "LM r 0.912 RMSE 12.1 geo 15.3 (40 rows)".
std::string describe(const pipeline::MethodScore* s) {
    if (s == nullptr) {
        return "n/a";
    }
    char buf[160];
    std::snprintf(buf, sizeof buf, "%s r %.3f, RMSE %.1f°, geo %.1f° (%d rows)", s->method.c_str(),
                  s->meanR, s->medianRmse, s->medianGeo, s->rows);
    return buf;
}

const pipeline::MethodScore* findScore(const std::vector<pipeline::MethodScore>& scores,
                                       const std::string& method) {
    for (const auto& s : scores) {
        if (s.method == method) {
            return &s;
        }
    }
    return nullptr;
}

// The fold's line and JSON: LM and PW beside the best fixed method, on the same rows.
nlohmann::json reportScores(const std::string& name,
                            const std::vector<pipeline::MethodScore>& scores) {
    const auto* best = pipeline::findBestFixed(scores);
    const auto* lm = findScore(scores, "LM");
    const auto* pw = findScore(scores, "PW");
    std::cout << "  " << name << ": " << describe(lm) << "; " << describe(pw) << "; best fixed "
              << describe(best) << '\n';
    nlohmann::json j;
    j["name"] = name;
    j["best_fixed"] = best != nullptr ? best->method : "";
    nlohmann::json all = nlohmann::json::array();
    for (const auto& s : scores) {
        all.push_back(toJson(s));
    }
    j["methods"] = all;
    return j;
}

} // namespace

int runTrain(const TrainArgs& a) {
    const auto t0 = std::chrono::steady_clock::now();
    // Progress on stderr (training a fold takes seconds to minutes): what is done, and when.
    auto progress = [&](const std::string& what) {
        if (!a.quiet) {
            std::fprintf(stderr, "kinframe-cli train: %s (%.1f s)\n", what.c_str(),
                         secondsSince(t0));
        }
    };
    if (a.cv != "" && a.cv != "subject" && a.cv != "movement") {
        std::cerr << "kinframe-cli train: --cv expects subject or movement, found " << a.cv << '\n';
        return 2;
    }
    std::vector<Loaded> sessions;
    for (const std::string& folder : a.sessions) {
        auto session = io::loadSession(folder);
        if (!session) {
            std::cerr << "kinframe-cli train: " << session.error().str() << '\n';
            return 1;
        }
        auto edits = io::loadEdits(session->getEditsPath());
        if (!edits) {
            std::cerr << "kinframe-cli train: " << edits.error().str() << '\n';
            return 1;
        }
        edits->settings.learnedModel.clear(); // a model never learns from its own row
        pipeline::ProcessingOptions po = pipeline::makeProcessingOptions(*edits);
        po.useCache = !a.noCache;
        po.jobs = a.jobs;
        progress("preparing " + folder);
        auto data = pipeline::prepareSession(*session, *edits, po, true,
                                             kinframe::cli::makeProgress(a.quiet));
        if (!data) {
            std::cerr << "kinframe-cli train: " << data.error().str() << '\n';
            return 1;
        }
        for (const auto& f : data->failures) {
            std::cerr << "kinframe-cli train: " << f.key << ": " << f.error.str()
                      << " (left out)\n";
        }
        Loaded l;
        l.folder = std::filesystem::absolute(folder).lexically_normal().string();
        l.edits = *edits;
        l.data = std::make_shared<const pipeline::SessionData>(std::move(*data));
        sessions.push_back(std::move(l));
    }
    const double prepareS = secondsSince(t0);
    learn::TrainOptions options;
    options.learner = a.learner;
    options.rounds = a.rounds;
    options.maxDepth = a.depth;
    options.eta = a.eta;
    options.smoothing = a.smoothing;
    options.base = findMethod(a.base).value_or(Method::EB);
    options.threads = a.jobs;
    std::vector<const pipeline::SessionData*> all;
    for (const Loaded& l : sessions) {
        all.push_back(l.data.get());
    }

    nlohmann::json cv;
    std::vector<std::string> baseOnly; // the segments the cross-validation gates LM off
    if (!a.cv.empty()) {
        // The moving rows of each session, from its MB curves (no method needed).
        for (Loaded& l : sessions) {
            const auto settings = pipeline::makeAnalysisSettings(l.data->model, l.edits);
            l.moving = pipeline::findMovingRows(pipeline::analyseSubset(
                *l.data, [](const auto&) { return true; }, settings));
        }
        // The folds: each (session, subject) or each movement id.
        std::vector<
            std::pair<std::string, std::function<bool(size_t, const pipeline::PreparedTrial&)>>>
            folds;
        if (a.cv == "subject") {
            for (size_t i = 0; i < sessions.size(); ++i) {
                std::set<std::string> subjects;
                for (const auto& t : sessions[i].data->trials) {
                    subjects.insert(t.subject);
                }
                for (const std::string& s : subjects) {
                    const std::string name =
                        sessions.size() > 1 ? std::to_string(i + 1) + ":" + s : s;
                    folds.emplace_back(name, [i, s](size_t si, const pipeline::PreparedTrial& t) {
                        return si == i && t.subject == s;
                    });
                }
            }
        } else {
            std::set<std::string> movements;
            for (const Loaded& l : sessions) {
                for (const auto& t : l.data->trials) {
                    movements.insert(t.movement);
                }
            }
            for (const std::string& m : movements) {
                folds.emplace_back(
                    m, [m](size_t, const pipeline::PreparedTrial& t) { return t.movement == m; });
            }
        }
        std::cout << "leave-one-" << a.cv << "-out, " << folds.size() << " folds (rows: each "
                  << "movement × joint whose MB cohort-mean curve ranges over ≥ "
                  << pipeline::kMovingRangeDeg << "°, on that axis):\n";
        std::vector<pipeline::RowValue> pooled;
        std::vector<std::vector<pipeline::RowValue>> foldValues; // per fold, for the gating
        std::vector<std::pair<std::string, int>> jointNames;     // name, index (first session's)
        nlohmann::json perFold = nlohmann::json::array();
        for (const auto& fold : folds) {
            // Named copies: clang 14 cannot capture structured bindings in lambdas.
            const std::string& name = fold.first;
            const auto& held = fold.second;
            std::vector<pipeline::TrialFilter> trainOn;
            for (size_t i = 0; i < sessions.size(); ++i) {
                trainOn.push_back(
                    [i, &held](const pipeline::PreparedTrial& t) { return !held(i, t); });
            }
            progress("fold " + name + ": training on the other " +
                     std::to_string(folds.size() - 1) + " of " + std::to_string(folds.size()));
            auto model = pipeline::trainLearnedModel(all, trainOn, options);
            if (!model) {
                std::cerr << "kinframe-cli train: fold " << name << ": " << model.error().str()
                          << '\n';
                return 1;
            }
            model->signature = "cross-validation fold " + name;
            auto shared = std::make_shared<const learn::LearnedModel>(std::move(*model));
            std::vector<pipeline::RowValue> values;
            for (size_t i = 0; i < sessions.size(); ++i) {
                const Loaded& l = sessions[i];
                bool any = false;
                for (const auto& t : l.data->trials) {
                    any = any || held(i, t);
                }
                if (!any) {
                    continue;
                }
                auto settings = pipeline::makeAnalysisSettings(l.data->model, l.edits);
                settings.learned = shared;
                const auto tables = pipeline::analyseSubset(
                    *l.data, [i, &held](const pipeline::PreparedTrial& t) { return held(i, t); },
                    settings);
                auto v = pipeline::collectRowValues(tables, l.moving);
                values.insert(values.end(), v.begin(), v.end());
            }
            pooled.insert(pooled.end(), values.begin(), values.end());
            perFold.push_back(reportScores(name, pipeline::scoreMethods(values)));
            foldValues.push_back(std::move(values));
        }
        std::cout << "overall:\n";
        nlohmann::json overall = reportScores("all folds", pipeline::scoreMethods(pooled));
        // Per segment: the analysed joints whose child it is.
        const BodyModel& bm = sessions.front().data->model;
        nlohmann::json perSegment = nlohmann::json::array();
        std::cout << "per segment (the joints it is the child of):\n";
        for (size_t s = 0; s < bm.segments.size(); ++s) {
            std::vector<int> joints;
            for (size_t j = 0; j < bm.joints.size(); ++j) {
                if (bm.joints[j].child == static_cast<int>(s)) {
                    joints.push_back(static_cast<int>(j));
                }
            }
            const auto scores = pipeline::scoreMethods(pooled, joints);
            const auto* lm = findScore(scores, "LM");
            if (joints.empty() || lm == nullptr || lm->rows == 0) {
                continue;
            }
            nlohmann::json seg = reportScores(bm.segments[s].name, scores);
            // The gate (METHODS.md §15): LM is used for the segment only where, on the held-out
            // rows, it beats its base: a lower median geodesic error and a mean r no lower than
            // the base's by more than 0.01. Elsewhere the model gives the base's frames.
            const auto* base = findScore(scores, std::string(toString(options.base)));
            const bool beats = base != nullptr && base->rows > 0 &&
                               lm->medianGeo < base->medianGeo && lm->meanR >= base->meanR - 0.01;
            seg["lm_used"] = beats;
            if (!beats) {
                baseOnly.push_back(bm.segments[s].name);
            }
            perSegment.push_back(seg);
        }
        // What the gated model gives on the same held-out rows: LM's values where it is used,
        // its base's elsewhere. The gate was chosen on these rows, so this is optimistic.
        std::vector<pipeline::RowValue> gated;
        for (const auto& values : foldValues) {
            for (pipeline::RowValue v : values) {
                const auto child =
                    static_cast<size_t>(bm.joints[static_cast<size_t>(v.joint)].child);
                if (v.method == "LM" && std::find(baseOnly.begin(), baseOnly.end(),
                                                  bm.segments[child].name) != baseOnly.end()) {
                    for (const auto& b : values) {
                        if (b.method == toString(options.base) && b.movement == v.movement &&
                            b.joint == v.joint) {
                            v.r = b.r;
                            v.rmse = b.rmse;
                            v.geo = b.geo;
                        }
                    }
                }
                gated.push_back(v);
            }
        }
        std::cout << "LM gated to its base (" << toString(options.base) << ") on "
                  << baseOnly.size() << " segment(s)" << (baseOnly.empty() ? std::string() : ": ")
                  <<
            [&] {
                std::string s;
                for (const auto& n : baseOnly) {
                    s += (s.empty() ? "" : ", ") + n;
                }
                return s;
            }() << "; over all folds with the gate (chosen on these rows):\n";
        nlohmann::json gatedJson = reportScores("all folds, gated", pipeline::scoreMethods(gated));
        cv["scheme"] = "leave-one-" + a.cv + "-out";
        cv["moving_range_deg"] = pipeline::kMovingRangeDeg;
        cv["folds"] = perFold;
        cv["overall"] = overall;
        cv["per_segment"] = perSegment;
        cv["overall_gated"] = gatedJson;
        cv["base_only"] = baseOnly;
    }

    const auto t1 = std::chrono::steady_clock::now();
    progress("training the model on every trial");
    auto model = pipeline::trainLearnedModel(all, {}, options);
    if (!model) {
        std::cerr << "kinframe-cli train: " << model.error().str() << '\n';
        return 1;
    }
    const double trainS = secondsSince(t1);
    model->baseOnly = baseOnly;
    nlohmann::json info = nlohmann::json::parse(model->info);
    nlohmann::json trained = nlohmann::json::array();
    for (const Loaded& l : sessions) {
        std::set<std::string> subjects;
        for (const auto& t : l.data->trials) {
            subjects.insert(t.subject);
        }
        trained.push_back({{"folder", l.folder},
                           {"signature", l.data->signature},
                           {"subjects", subjects},
                           {"trials", l.data->trials.size()}});
    }
    info["sessions"] = trained;
    info["training_seconds"] = trainS;
    if (!cv.is_null()) {
        info["cross_validation"] = cv;
    }
    model->info = info.dump();
    if (auto st = learn::saveModel(*model, a.out); !st) {
        std::cerr << "kinframe-cli train: " << st.error().str() << '\n';
        return 1;
    }
    std::error_code ec;
    const auto bytes = std::filesystem::file_size(a.out, ec);
    std::printf("trained %s on %zu segments in %.1f s (sessions prepared in %.1f s, total %.1f s); "
                "model %s, %.1f kB\n",
                a.learner.c_str(), model->segments.size(), trainS, prepareS, secondsSince(t0),
                a.out.c_str(), static_cast<double>(bytes) / 1e3);
    return 0;
}

namespace kinframe::cli {

void addTrainCommand(CLI::App& app, Commands& commands) {
    auto args = std::make_shared<TrainArgs>();
    TrainArgs& a = *args;
    CLI::App* cmd =
        app.add_subcommand("train", "Learn LM's model from sessions with a marker-based "
                                    "reference (docs/METHODS.md §15)");
    cmd->add_option("SESSION", a.sessions, "Session folders (or their session.json)")->required();
    cmd->add_option("--out", a.out, "The model file to write (JSON)")->required();
    cmd->add_option("--cv", a.cv,
                    "subject or movement: leave-one-out cross-validation first, LM and PW "
                    "against the best fixed method on each held-out group");
    cmd->add_option("--learner", a.learner, "xgboost (default) or ridge (the baseline)")
        ->check(CLI::IsMember({"xgboost", "ridge"}));
    cmd->add_option("--rounds", a.rounds, "xgboost boosting rounds (default 100)")
        ->check(CLI::Range(1, 5000));
    cmd->add_option("--depth", a.depth, "xgboost tree depth (default 3)")->check(CLI::Range(1, 12));
    cmd->add_option("--eta", a.eta, "xgboost learning rate (default 0.1)")
        ->check(CLI::Range(0.001, 1.0));
    cmd->add_option("--smoothing", a.smoothing,
                    "Samples (of 101) of the moving average of the predicted corrections "
                    "(default 21)")
        ->check(CLI::Range(1, 51));
    std::string bases;
    for (const std::string& n : learn::getLearnedBaseNames()) {
        bases += (bases.empty() ? "" : ", ") + n;
    }
    cmd->add_option("--base", a.base,
                    "The frame LM corrects: one of " + bases +
                        " (default PT; EB statically "
                        "aligned)")
        ->check(CLI::IsMember(learn::getLearnedBaseNames()));
    cmd->add_option("--jobs", a.jobs, "Worker threads (default: all cores)")
        ->check(CLI::Range(1, 256));
    cmd->add_flag("--no-cache", a.noCache, "Neither read nor write the prepared-trial cache");
    cmd->add_flag("--quiet", a.quiet, "No progress output");
    commands.push_back({cmd, [args] { return runTrain(*args); }});
}

} // namespace kinframe::cli
