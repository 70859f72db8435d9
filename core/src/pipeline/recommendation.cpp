#include "kinframe/pipeline/recommendation.h"

#include "kinframe/pipeline/analysis.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <random>
#include <set>

namespace kinframe::pipeline {

namespace {

constexpr size_t kK = std::size(kAllMethods);

// The first of the finite values within the tolerance of their minimum (table order breaks what
// the tolerance cannot); -1 when none is finite.
int pickWithin(const std::vector<double>& v) {
    double best = INFINITY;
    for (double x : v) {
        if (std::isfinite(x)) {
            best = std::min(best, x);
        }
    }
    for (size_t k = 0; k < v.size(); ++k) {
        if (std::isfinite(v[k]) && v[k] <= best + kRecommendToleranceDeg) {
            return static_cast<int>(k);
        }
    }
    return -1;
}

// The scores of every (movement, joint) row that has pair scores, per subject.
struct Cells {
    std::vector<std::string> subjects;
    // (joint, movement) → [(parent · K + child) · subjects + subject] = geo, NaN where none.
    std::map<std::pair<int, int>, std::vector<double>> rows;
};

Cells collectCells(const std::vector<PairScore>& scores, double (*value)(const PairScore&)) {
    Cells c;
    std::set<std::string> ids;
    for (const PairScore& s : scores) {
        ids.insert(s.subject);
    }
    c.subjects.assign(ids.begin(), ids.end());
    const size_t NS = c.subjects.size();
    for (const PairScore& s : scores) {
        auto& row = c.rows[{s.joint, s.movement}];
        if (row.empty()) {
            row.assign(kK * kK * NS, NAN);
        }
        const size_t si = static_cast<size_t>(
            std::lower_bound(c.subjects.begin(), c.subjects.end(), s.subject) - c.subjects.begin());
        const size_t pc =
            static_cast<size_t>(s.parentMethod) * kK + static_cast<size_t>(s.childMethod);
        row[pc * NS + si] = value(s);
    }
    return c;
}

// Per ranked joint, K × K: the mean over its movements of the subjects' (weighted) mean score;
// NaN for a pair missing in one of its movements.
std::map<int, std::vector<double>> calcJointScores(const Cells& c, const std::vector<int>& weight) {
    const size_t NS = c.subjects.size();
    std::map<int, std::vector<double>> sums;
    std::map<int, int> movements;
    for (const auto& [key, row] : c.rows) {
        auto& sum = sums[key.first];
        if (sum.empty()) {
            sum.assign(kK * kK, 0.0);
        }
        ++movements[key.first];
        for (size_t pc = 0; pc < kK * kK; ++pc) {
            double s = 0.0;
            int w = 0;
            for (size_t si = 0; si < NS; ++si) {
                const double g = row[pc * NS + si];
                if (std::isfinite(g) && weight[si] > 0) {
                    s += weight[si] * g;
                    w += weight[si];
                }
            }
            sum[pc] += w > 0 ? s / w : NAN;
        }
    }
    for (auto& [j, sum] : sums) {
        for (double& v : sum) {
            v /= movements[j];
        }
    }
    return sums;
}

// The choice over the kinematic tree for one set of joint scores.
struct Choice {
    std::vector<int> method;               // per segment, -1 where no ranked joint has it
    std::vector<std::vector<double>> vals; // per segment: the score of each of its methods
};

Choice solveTree(const BodyModel& model, const std::map<int, std::vector<double>>& S) {
    const size_t NSeg = model.segments.size();
    std::vector<std::vector<int>> childJoints(NSeg);
    std::vector<int> parentJoint(NSeg, -1);
    for (const auto& [j, scores] : S) {
        const JointDef& jd = model.joints[static_cast<size_t>(j)];
        childJoints[static_cast<size_t>(jd.parent)].push_back(j);
        parentJoint[static_cast<size_t>(jd.child)] = j;
    }
    // best(s, m): the lowest summed score of the joints below s with s by method m.
    std::vector<std::vector<double>> best(NSeg);
    std::function<const std::vector<double>&(size_t)> below = [&](size_t s) -> const auto& {
        if (!best[s].empty()) {
            return best[s];
        }
        std::vector<double> out(kK, 0.0);
        for (int j : childJoints[s]) {
            const size_t c = static_cast<size_t>(model.joints[static_cast<size_t>(j)].child);
            const std::vector<double>& bc = below(c);
            const std::vector<double>& sj = S.at(j);
            for (size_t m = 0; m < kK; ++m) {
                double lowest = INFINITY;
                for (size_t k = 0; k < kK; ++k) {
                    const double v = sj[m * kK + k] + bc[k];
                    if (std::isfinite(v)) {
                        lowest = std::min(lowest, v);
                    }
                }
                out[m] += std::isfinite(lowest) ? lowest : NAN;
            }
        }
        best[s] = std::move(out);
        return best[s];
    };
    Choice ch;
    ch.method.assign(NSeg, -1);
    ch.vals.assign(NSeg, {});
    std::function<void(size_t)> descend = [&](size_t s) {
        for (int j : childJoints[s]) {
            const size_t c = static_cast<size_t>(model.joints[static_cast<size_t>(j)].child);
            std::vector<double> v(kK, NAN);
            const std::vector<double>& bc = below(c);
            const std::vector<double>& sj = S.at(j);
            const int m = ch.method[s];
            for (size_t k = 0; k < kK && m >= 0; ++k) {
                v[k] = sj[static_cast<size_t>(m) * kK + k] + bc[k];
            }
            ch.vals[c] = v;
            ch.method[c] = pickWithin(v);
            descend(c);
        }
    };
    for (size_t s = 0; s < NSeg; ++s) {
        if (!childJoints[s].empty() && parentJoint[s] < 0) { // a root of the ranked joints
            ch.vals[s] = below(s);
            ch.method[s] = pickWithin(ch.vals[s]);
            descend(s);
        }
    }
    return ch;
}

std::string formatDeg(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.1f", v);
    return buf;
}

} // namespace

void recommendFromPairScores(const BodyModel& model, const std::vector<MovementDef>& movements,
                             const AnalysisSettings& settings,
                             const std::map<std::string, std::string>& unavailable,
                             CohortTables& tables) {
    const Cells cells =
        collectCells(tables.pairScores, [](const PairScore& s) { return s.geo + s.rmse; });
    const size_t NS = cells.subjects.size();
    const auto S = calcJointScores(cells, std::vector<int>(NS, 1));
    // The geodesic error alone, for the bound of agreement.
    const auto G =
        calcJointScores(collectCells(tables.pairScores, [](const PairScore& s) { return s.geo; }),
                        std::vector<int>(NS, 1));
    const Choice choice = solveTree(model, S);
    // How often each method is chosen for each segment when the subjects are resampled.
    std::vector<std::vector<int>> wins(model.segments.size(), std::vector<int>(kK, 0));
    const bool bootstrap = NS >= 3;
    if (bootstrap) {
        std::mt19937 rng(20081);
        std::uniform_int_distribution<size_t> pick(0, NS - 1);
        for (int b = 0; b < kBootstrapResamples; ++b) {
            std::vector<int> w(NS, 0);
            for (size_t i = 0; i < NS; ++i) {
                ++w[pick(rng)];
            }
            const Choice cb = solveTree(model, calcJointScores(cells, w));
            for (size_t s = 0; s < model.segments.size(); ++s) {
                if (cb.method[s] >= 0) {
                    ++wins[s][static_cast<size_t>(cb.method[s])];
                }
            }
        }
    }
    // The rows: each movement's rows stay; the overall rows are made again.
    std::vector<RankingRow> perMovement;
    for (RankingRow& r : tables.ranking) {
        if (!r.movement.empty()) {
            perMovement.push_back(std::move(r));
        }
    }
    std::vector<RankingRow> rows;
    tables.recommendation.clear();
    for (size_t s = 0; s < model.segments.size(); ++s) {
        const std::string& seg = model.segments[s].name;
        const std::string selected(toString(settings.selected[s].method));
        for (const RankingRow& r : perMovement) {
            if (r.segment == seg) {
                rows.push_back(r);
            }
        }
        // The joints that rank this segment, and the rows of its joints left out.
        std::vector<std::string> ranked, still;
        int ownJoint = -1;
        for (size_t j = 0; j < model.joints.size(); ++j) {
            const JointDef& jd = model.joints[j];
            if (jd.parent != static_cast<int>(s) && jd.child != static_cast<int>(s)) {
                continue;
            }
            for (size_t m = 0; m < movements.size(); ++m) {
                if (!movements[m].analyses(jd.name)) {
                    continue;
                }
                const bool has = cells.rows.count({static_cast<int>(j), static_cast<int>(m)}) > 0;
                (has ? ranked : still).push_back(movements[m].id + " " + jd.name);
            }
            if (jd.child == static_cast<int>(s) && S.count(static_cast<int>(j)) > 0) {
                ownJoint = static_cast<int>(j);
            }
        }
        if (choice.method[s] < 0) {
            RankingRow row;
            row.segment = seg;
            row.method = selected;
            const auto why = unavailable.find(seg);
            row.note = why != unavailable.end() && !why->second.empty()
                           ? why->second + ": not ranked"
                       : still.empty()
                           ? "no movement analyses a joint of this segment; the selected method "
                             "is kept"
                           : "not ranked: the reference moves less than " +
                                 formatDeg(kRankMovingRangeDeg) + "° in every row of its joints (" +
                                 still.front() + (still.size() > 1 ? ", …" : "") +
                                 "); the selected method is kept";
            rows.push_back(row);
            tables.recommendation[seg] = selected;
            continue;
        }
        const std::vector<double>& vals = choice.vals[s];
        const int chosen = choice.method[s];
        // The geodesic error the choice leaves on the joints this segment belongs to.
        double agreeGeo = NAN;
        if (ownJoint >= 0) {
            const JointDef& jd = model.joints[static_cast<size_t>(ownJoint)];
            const int p = choice.method[static_cast<size_t>(jd.parent)];
            agreeGeo = G.at(ownJoint)[static_cast<size_t>(p) * kK + static_cast<size_t>(chosen)];
        } else {
            double sum = 0.0;
            int n = 0;
            for (const auto& [j, sj] : G) {
                const JointDef& jd = model.joints[static_cast<size_t>(j)];
                if (jd.parent == static_cast<int>(s)) {
                    const int c = choice.method[static_cast<size_t>(jd.child)];
                    sum += sj[static_cast<size_t>(chosen) * kK + static_cast<size_t>(c)];
                    ++n;
                }
            }
            agreeGeo = n > 0 ? sum / n : NAN;
        }
        const bool agrees = std::isfinite(agreeGeo) && agreeGeo <= kAgreementBoundDeg;
        const std::string jointName =
            ownJoint >= 0 ? model.joints[static_cast<size_t>(ownJoint)].name : std::string();
        for (size_t k = 0; k < kK; ++k) {
            const std::string method(toString(kAllMethods[k]));
            if (!isRowComputed(settings, method)) {
                continue;
            }
            RankingRow row;
            row.segment = seg;
            row.joint = jointName;
            row.method = method;
            row.score = vals[k];
            // r and RMSE (primary axis) and geodesic error over the segment's movement rows.
            double r = 0, e = 0, g = 0;
            int n = 0;
            for (const RankingRow& pr : perMovement) {
                if (pr.segment == seg && pr.method == method && std::isfinite(pr.meanR) &&
                    std::isfinite(pr.meanRmse) && std::isfinite(pr.meanGeo)) {
                    r += pr.meanR;
                    e += pr.meanRmse;
                    g += pr.meanGeo;
                    ++n;
                }
            }
            if (n > 0) {
                row.meanR = r / n;
                row.meanRmse = e / n;
                row.meanGeo = g / n;
            }
            if (std::isfinite(vals[k])) {
                row.rank = 1;
                for (double v : vals) {
                    row.rank += std::isfinite(v) && v < vals[k] - kRecommendToleranceDeg ? 1 : 0;
                }
            }
            if (bootstrap) {
                row.bootstrapWins = static_cast<double>(wins[s][k]) / kBootstrapResamples;
            }
            if (static_cast<int>(k) == chosen) {
                std::string note = "lowest summed score, mean geodesic error + primary-axis "
                                   "RMSE (within " +
                                   formatDeg(kRecommendToleranceDeg) + "°), of ";
                for (size_t i = 0; i < ranked.size(); ++i) {
                    note += (i > 0 ? ", " : "") + ranked[i];
                }
                note += ", each segment below at its best";
                if (!still.empty()) {
                    note += "; left out (reference moves < " + formatDeg(kRankMovingRangeDeg) +
                            "°): " + std::to_string(still.size()) + " rows";
                }
                if (bootstrap) {
                    note += "; chosen in " +
                            std::to_string(static_cast<int>(
                                std::lround(100.0 * wins[s][k] / kBootstrapResamples))) +
                            " % of " + std::to_string(kBootstrapResamples) +
                            " bootstrap resamples of the subjects";
                }
                if (!agrees) {
                    note = "no method agrees: the best choice leaves a mean geodesic error of " +
                           formatDeg(agreeGeo) + "° (bound " + formatDeg(kAgreementBoundDeg) +
                           "°); the selected method is kept. " + note;
                }
                row.recommended = agrees;
                row.note = note;
            } else if (!std::isfinite(vals[k])) {
                row.note = "no value: not ranked";
            }
            rows.push_back(row);
        }
        tables.recommendation[seg] =
            agrees ? std::string(toString(kAllMethods[static_cast<size_t>(chosen)])) : selected;
    }
    tables.ranking = std::move(rows);
}

} // namespace kinframe::pipeline
