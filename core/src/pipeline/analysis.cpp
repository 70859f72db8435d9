#include "kinframe/pipeline/analysis.h"

#include "kinframe/pipeline/trial_cache.h"
#include "kinframe/util/files.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <optional>
#include <set>
#include <stdexcept>
#include <tuple>

namespace kinframe::pipeline {

namespace {

constexpr size_t kP = 101;
constexpr double kRadToDeg = 180.0 / M_PI;

// A segment's settings as one integer, ordered as the tuple (method, alignment, branch mode)
// (each below 16): the caches' keys, compared as integers.
using Key = uint32_t;
Key makeKey(const SegmentSettings& s) {
    return (static_cast<Key>(s.method) << 8) | (static_cast<Key>(s.align) << 4) |
           static_cast<Key>(s.branch);
}
Key getAlignAndBranch(Key k) {
    return k & 0xffu;
}
// An angle series' key: its parent's and child's settings (ordered as the pair).
uint64_t makePairKey(Key parent, Key child) {
    return (static_cast<uint64_t>(parent) << 32) | child;
}

// Each method row's method ("selected": none, the segment's own).
const std::vector<std::optional<Method>>& getRowMethods() {
    static const std::vector<std::optional<Method>> rows = [] {
        std::vector<std::optional<Method>> out;
        for (const std::string& row : kMethodRows) {
            std::optional<Method> m;
            for (const MethodInfo& info : kMethodTable) {
                if (info.name == row) {
                    m = info.method;
                }
            }
            out.push_back(m);
        }
        return out;
    }();
    return rows;
}

SegmentSettings rowSettings(const AnalysisSettings& a, size_t segment, size_t row) {
    SegmentSettings s = a.selected[segment];
    if (const auto& m = getRowMethods()[row]) {
        s.method = *m;
    }
    return s;
}

SegmentSettings rowSettings(const AnalysisSettings& a, size_t segment, const std::string& row) {
    const auto& rows = kMethodRows;
    const auto it = std::find(rows.begin(), rows.end(), row);
    if (it == rows.end()) {
        throw std::invalid_argument("unknown method row " + row);
    }
    return rowSettings(a, segment, static_cast<size_t>(it - rows.begin()));
}

// The joint whose child the ranking varies for segment s: the last analysed joint with s as
// its child, -1 when none.
int findRankedJoint(const BodyModel& model, const std::set<int>& analysedJoints, size_t s) {
    int joint = -1;
    for (int j : analysedJoints) {
        if (model.joints[static_cast<size_t>(j)].child == static_cast<int>(s)) {
            joint = j;
        }
    }
    return joint;
}

// The joints some movement analyses.
std::set<int> findAnalysedJoints(const SessionData& d) {
    std::set<int> out;
    for (const MovementDef& m : d.movements) {
        for (const std::string& name : m.joints) {
            if (auto j = d.model.findJoint(name)) {
                out.insert(*j);
            }
        }
    }
    return out;
}

// The mean of a curve's finite samples, NaN when none is.
double meanOfFinite(const std::vector<double>& c) {
    double sum = 0;
    int n = 0;
    for (double v : c) {
        if (std::isfinite(v)) {
            sum += v;
            ++n;
        }
    }
    return n > 0 ? sum / n : NAN;
}

// Why a joint may have no values: the first trial where its parent or child is unavailable.
std::string findUnavailableNote(const SessionData& d, int parent, size_t child) {
    for (const PreparedTrial& t : d.trials) {
        for (int js : {parent, static_cast<int>(child)}) {
            const auto u = static_cast<size_t>(js);
            if (u < t.unavailable.size() && !t.unavailable[u].empty()) {
                return "segment " + d.model.segments[u].name + " unavailable (" + t.unavailable[u] +
                       ")";
            }
        }
    }
    return {};
}

// Per segment unavailable in every trial kept, why (findUnavailableNote of the segment alone):
// the reason it has no values. A segment some trials can compute is not named (a few trials
// without CLAV do not say why a whole segment is not ranked).
std::map<std::string, std::string> findUnavailableNotes(const SessionData& d) {
    std::map<std::string, std::string> out;
    for (size_t s = 0; s < d.model.segments.size(); ++s) {
        const bool everywhere =
            std::all_of(d.trials.begin(), d.trials.end(), [&](const PreparedTrial& t) {
                return t.excluded || (s < t.unavailable.size() && !t.unavailable[s].empty());
            });
        out[d.model.segments[s].name] =
            everywhere ? findUnavailableNote(d, static_cast<int>(s), s) : std::string();
    }
    return out;
}

// A ranking row of one method's ranked score.
RankingRow makeRankingRow(const std::string& segment, const std::string& joint,
                          const std::string& movement, const MethodScore& m) {
    RankingRow row;
    row.segment = segment;
    row.joint = joint;
    row.movement = movement;
    row.method = m.method;
    row.rank = m.rank;
    row.rankR = m.rankR;
    row.rankRmse = m.rankRmse;
    row.rankGeo = m.rankGeo;
    row.meanR = m.meanR;
    row.meanRmse = m.meanRmse;
    row.meanGeo = m.meanGeo;
    return row;
}

} // namespace

io::Edits applyRecommendation(const io::Edits& edits, const CohortTables& tables) {
    io::Edits e = edits;
    for (const auto& [segment, method] : tables.recommendation) {
        SegmentSettings st = e.getSegmentSettings(segment);
        st.method = findMethod(method).value_or(st.method);
        e.methods[segment] = st;
    }
    return e;
}

AnalysisSettings makeAnalysisSettings(const BodyModel& model, const io::Edits& edits) {
    AnalysisSettings a;
    for (const SegmentDef& s : model.segments) {
        a.selected.push_back(edits.getSegmentSettings(s.name));
    }
    a.euler = findEulerSequence(edits.settings.euler).value_or(EulerSequence{});
    a.band = edits.settings.band;
    a.ksTwistRepair = edits.settings.ksTwistRepair;
    a.limits = getDefaultJointLimits();
    if (!edits.settings.learnedModel.empty()) {
        a.learned = learn::findLoadedModel(edits.settings.learnedModel);
    }
    return a;
}

struct Analysis::Cache {
    struct Trial {
        std::vector<std::map<Key, FrameSeries>> frames; // per segment
        // Per segment, the flag counts of every frame series computed (a few integers; kept
        // when the frames themselves are dropped, so that the quality counts of the window's
        // every change do not rebuild KS and PW frames of every segment).
        std::vector<std::map<Key, FrameQuality>> flags;
        std::vector<std::map<uint64_t, Series>> angles; // per joint (makePairKey)
        Series mb;
        int mbGimbal = 0;
        // The recommendation's pair scores of the trial (K × K mean geodesic errors, parent
        // method × child method) per (joint, parent's and child's alignment and branch mode).
        std::map<std::tuple<size_t, Key, Key>, std::vector<double>> pairGeo;
    };
    std::vector<Trial> trials;
    std::string euler;
    // Statistics per (movement, joint): a row depends only on the settings of the joint's
    // parent and child segments (plus Euler sequence and band, which clear the cache).
    struct StatEntry {
        StatRow row;
        std::optional<CohortCurveRow> curve;   // the Kinect band of the cell
        std::optional<CohortCurveRow> mbCurve; // the MB band over the same subjects
    };
    std::vector<std::map<uint64_t, StatEntry>> stats; // M × J, key (axis, parent, child)
    std::vector<std::map<int, std::pair<std::vector<bool>, std::optional<CohortCurveRow>>>>
        mbStats; // per axis
    // Each movement's ranking rows per (segment, parent's settings, own alignment, own branch
    // mode); the overall rows and the recommendation are recommendFromPairScores'.
    struct RankingEntry {
        std::vector<RankingRow> rows;
    };
    std::map<std::tuple<size_t, Key, int, int>, RankingEntry> ranking;
    int band = -1;
    bool excludeOutliers = true;
    int ksTwistRepair = -1;
    std::string learned, limits; // the signatures the frames and angles were computed with
};

Analysis::Analysis(std::shared_ptr<const SessionData> data)
    : m_data(std::move(data)), m_cache(std::make_unique<Cache>()) {
    m_cache->trials.resize(m_data->trials.size());
    for (auto& t : m_cache->trials) {
        t.frames.resize(m_data->model.segments.size());
        t.flags.resize(m_data->model.segments.size());
        t.angles.resize(m_data->model.joints.size());
    }
}

Analysis::~Analysis() = default;

namespace {

// Angles (degrees, unwrapped) of R_parentᵀ R_child per axis: 3 × 101.
// With reference (101 relative rotations), a fourth block follows: the geodesic error, the angle
// of referenceᵀ R_rel per sample in degrees (from the trace, cos θ = (tr(AᵀB) − 1) / 2).
std::vector<double> calcAngles(std::span<const Mat3> parent, size_t parentStride,
                               size_t parentOffset, std::span<const Mat3> child, size_t childStride,
                               size_t childOffset, const EulerSequence& seq, int* gimbal,
                               const std::vector<Mat3>* reference = nullptr) {
    std::vector<double> out((reference != nullptr ? 4 : 3) * kP, NAN);
    for (size_t p = 0; p < kP; ++p) {
        const Mat3& Rp = parent[p * parentStride + parentOffset];
        const Mat3& Rc = child[p * childStride + childOffset];
        if (!Rp.allFinite() || !Rc.allFinite()) {
            continue;
        }
        const Mat3 rel = Rp.transpose() * Rc;
        if (reference != nullptr && (*reference)[p].allFinite()) {
            const double c = (((*reference)[p].array() * rel.array()).sum() - 1.0) / 2.0;
            out[3 * kP + p] = std::acos(std::clamp(c, -1.0, 1.0)) * kRadToDeg;
        }
        const EulerAngles e = decomposeEuler(rel, seq);
        if (e.nearGimbal && gimbal != nullptr) {
            ++*gimbal;
        }
        const auto a = reportPerAxis(e, seq);
        for (size_t k = 0; k < 3; ++k) {
            out[k * kP + p] = a[k];
        }
    }
    for (size_t k = 0; k < 3; ++k) {
        unwrapInPlace(std::span<double>(out).subspan(k * kP, kP));
        for (size_t p = 0; p < kP; ++p) {
            out[k * kP + p] *= kRadToDeg;
        }
    }
    return out;
}

} // namespace

const std::vector<double>& Analysis::getMbAngles(size_t trial) const {
    return *findOrCalcMb(trial);
}

Analysis::Series Analysis::getMbAnglesShared(size_t trial) const {
    return findOrCalcMb(trial);
}

const Analysis::Series& Analysis::findOrCalcMb(size_t trial) const {
    auto& c = m_cache->trials[trial];
    if (!c.mb) {
        const PreparedTrial& t = m_data->trials[trial];
        const BodyModel& model = m_data->model;
        const size_t S = model.segments.size();
        const size_t J = model.joints.size();
        auto mb = std::make_shared<std::vector<double>>(J * 3 * kP, NAN);
        c.mbGimbal = 0;
        for (size_t j = 0; j < J; ++j) {
            const JointDef& jd = model.joints[j];
            const auto a = calcAngles(t.mbFrames, S, static_cast<size_t>(jd.parent), t.mbFrames, S,
                                      static_cast<size_t>(jd.child), m_settings.euler, &c.mbGimbal);
            std::copy(a.begin(), a.end(), mb->begin() + static_cast<long>(j * 3 * kP));
        }
        c.mb = std::move(mb);
    }
    return c.mb;
}

Analysis::Series Analysis::getJointSeries(size_t trial, const std::string& row,
                                          size_t joint) const {
    const JointDef& jd = m_data->model.joints[joint];
    return findOrCalcAngles(trial, joint,
                            rowSettings(m_settings, static_cast<size_t>(jd.parent), row),
                            rowSettings(m_settings, static_cast<size_t>(jd.child), row));
}

int Analysis::countImpossible(const std::vector<double>& series, const AnalysisSettings& settings,
                              const std::string& joint, int axis) {
    if (!settings.limits || settings.euler.isProperEuler()) {
        return 0;
    }
    if (series.size() >= 4 * kP + 3) { // clamped: what the clamp moved
        return static_cast<int>(series[4 * kP + static_cast<size_t>(axis)]);
    }
    return settings.limits->countOutside(
        joint, axis, std::span<const double>(series).subspan(static_cast<size_t>(axis) * kP, kP));
}

int Analysis::countImpossible(size_t trial, const std::string& row, size_t joint) const {
    const Series s = getJointSeries(trial, row, joint);
    int n = 0;
    for (int a = 0; a < 3; ++a) {
        n += countImpossible(*s, m_settings, m_data->model.joints[joint].name, a);
    }
    return n;
}

int Analysis::getMbGimbalCount(size_t trial) const {
    findOrCalcMb(trial);
    return m_cache->trials[trial].mbGimbal;
}

std::vector<Mat3> Analysis::getKinectFrames(size_t trial, size_t segment,
                                            const SegmentSettings& s) const {
    return findOrCalcFrames(trial, segment, s);
}

const std::vector<Mat3>& Analysis::findOrCalcFrames(size_t trial, size_t segment,
                                                    const SegmentSettings& s) const {
    auto& cache = m_cache->trials[trial].frames[segment];
    auto it = cache.find(makeKey(s));
    if (it != cache.end()) {
        return it->second.R;
    }
    const PreparedTrial& t = m_data->trials[trial];
    const StaticReference ref = getKinectReference(*m_data, trial, segment);
    const SegmentDef& seg = m_data->model.segments[segment];
    FrameSeries fs =
        s.method == Method::LM && m_settings.learned
            ? learn::calcLearnedSeries(*m_settings.learned, seg, t.kinectNorm, kP, ref)
            : calcKinectSegmentSeries(seg, t.kinectNorm, kP, s, ref, m_settings.ksTwistRepair);
    m_cache->trials[trial].flags[segment][makeKey(s)] = summariseFlags(fs.flags);
    return cache.emplace(makeKey(s), std::move(fs)).first->second.R;
}

const FrameQuality& Analysis::findOrCalcFlags(size_t trial, size_t segment,
                                              const SegmentSettings& s) const {
    auto& flags = m_cache->trials[trial].flags[segment];
    if (const auto it = flags.find(makeKey(s)); it != flags.end()) {
        return it->second;
    }
    (void)findOrCalcFrames(trial, segment, s);
    return flags.at(makeKey(s));
}

bool isRowComputed(const AnalysisSettings& s, std::string_view row) {
    return row != "LM" || s.learned != nullptr;
}

StaticReference getKinectReference(const SessionData& d, size_t trial, size_t segment) {
    const PreparedTrial& t = d.trials[trial];
    const PreparedSubject& subj = d.subjects[static_cast<size_t>(t.subjectIndex)];
    if (static_cast<size_t>(t.chosenKinect) < subj.staticRef.size()) {
        return subj.staticRef[static_cast<size_t>(t.chosenKinect)][segment];
    }
    if (segment < t.restRef.size()) {
        return t.restRef[segment]; // no Kinect static: the trial's rest windows
    }
    return {};
}

int Analysis::getTwistRepairCount(size_t trial) const {
    int n = 0;
    for (size_t s = 0; s < m_data->model.segments.size(); ++s) {
        if (m_data->model.segments[s].ksJoint < 0) {
            continue;
        }
        SegmentSettings ks = m_settings.selected[s];
        ks.method = Method::KS;
        n += findOrCalcFlags(trial, s, ks).twistRepairs;
    }
    return n;
}

FrameQuality Analysis::getKinectQuality(size_t trial) const {
    FrameQuality total;
    for (size_t s = 0; s < m_data->model.segments.size(); ++s) {
        const FrameQuality& q = findOrCalcFlags(trial, s, m_settings.selected[s]);
        total.samples += q.samples;
        total.invalid += q.invalid;
        total.illConditioned += q.illConditioned;
        total.branchSwitches += q.branchSwitches;
        total.held += q.held;
    }
    total.twistRepairs = getTwistRepairCount(trial);
    // PW's hand-overs over every segment (the PW row, whatever the segments' choice).
    for (size_t s = 0; s < m_data->model.segments.size(); ++s) {
        SegmentSettings pw = m_settings.selected[s];
        pw.method = Method::PW;
        total.methodSwitches += findOrCalcFlags(trial, s, pw).methodSwitches;
    }
    return total;
}

std::vector<double> Analysis::getJointBlocks(size_t trial, const std::string& row, size_t first,
                                             size_t count) const {
    const BodyModel& model = m_data->model;
    std::vector<double> out(model.joints.size() * count * kP, NAN);
    for (size_t j = 0; j < model.joints.size(); ++j) {
        const JointDef& jd = model.joints[j];
        const SegmentSettings ps = rowSettings(m_settings, static_cast<size_t>(jd.parent), row);
        const SegmentSettings cs = rowSettings(m_settings, static_cast<size_t>(jd.child), row);
        const std::vector<double>& a = *findOrCalcAngles(trial, j, ps, cs);
        std::copy(a.begin() + static_cast<long>(first * kP),
                  a.begin() + static_cast<long>((first + count) * kP),
                  out.begin() + static_cast<long>(j * count * kP));
    }
    return out;
}

std::vector<double> Analysis::getKinectAngles(size_t trial, const std::string& row) const {
    return getJointBlocks(trial, row, 0, 3); // the angles, not the geodesic
}

std::vector<double> Analysis::getGeodesicErrors(size_t trial, const std::string& row) const {
    return getJointBlocks(trial, row, 3, 1);
}

const Analysis::Series& Analysis::findOrCalcAngles(size_t trial, size_t joint,
                                                   const SegmentSettings& ps,
                                                   const SegmentSettings& cs) const {
    const JointDef& jd = m_data->model.joints[joint];
    auto& cache = m_cache->trials[trial].angles[joint];
    const auto key = makePairKey(makeKey(ps), makeKey(cs));
    auto it = cache.find(key);
    if (it == cache.end() && (ps.method == Method::IK || cs.method == Method::IK)) {
        // The fixed row of the trial's own angles file: no frames, the file's angles as they
        // are, and the geodesic error of the rotation they compose (an axis the map leaves
        // out turning by 0, as the tool's model has no such degree of freedom) against the MB.
        const PreparedTrial& t = m_data->trials[trial];
        auto out = std::make_shared<std::vector<double>>(4 * kP, NAN);
        const size_t S = m_data->model.segments.size();
        if (t.ikAngles.size() == m_data->model.joints.size() * 3 * kP) {
            std::copy_n(t.ikAngles.begin() + static_cast<long>(joint * 3 * kP), 3 * kP,
                        out->begin());
            const EulerSequence& seq = m_settings.euler;
            for (size_t p = 0; p < kP && !seq.isProperEuler() && t.mbFrames.size() >= kP * S; ++p) {
                std::array<double, 3> perAxis{}; // ξ ζ η, radians
                bool any = false;
                for (size_t k = 0; k < 3; ++k) {
                    const double v = (*out)[k * kP + p];
                    any = any || std::isfinite(v);
                    perAxis[k] = std::isfinite(v) ? v / kRadToDeg : 0.0;
                }
                if (!any) {
                    continue;
                }
                std::array<double, 3> ordered{}; // sequence order: axis x = η, y = ζ, z = ξ
                for (size_t k = 0; k < 3; ++k) {
                    ordered[k] = perAxis[static_cast<size_t>(2 - seq.axes[k])];
                }
                const Mat3 rel = composeEuler(ordered, seq);
                const Mat3 mb = t.mbFrames[p * S + static_cast<size_t>(jd.parent)].transpose() *
                                t.mbFrames[p * S + static_cast<size_t>(jd.child)];
                if (mb.allFinite()) {
                    const double c = ((mb.array() * rel.array()).sum() - 1.0) / 2.0;
                    (*out)[3 * kP + p] = std::acos(std::clamp(c, -1.0, 1.0)) * kRadToDeg;
                }
            }
        }
        it = cache.emplace(key, std::move(out)).first;
    }
    if (it == cache.end()) {
        const auto& Rp = findOrCalcFrames(trial, static_cast<size_t>(jd.parent), ps);
        const auto& Rc = findOrCalcFrames(trial, static_cast<size_t>(jd.child), cs);
        // A fourth block: the geodesic error against the joint's MB relative rotations
        // (degrees; decomposition-free, immune to Euler branches). Formed again each time (a
        // few microseconds) rather than kept: the cohort's would be a hundred megabytes.
        thread_local std::vector<Mat3> mbRel;
        const PreparedTrial& t = m_data->trials[trial];
        const size_t S = m_data->model.segments.size();
        mbRel.assign(kP, Mat3::Constant(NAN));
        for (size_t p = 0; p < kP && t.mbFrames.size() >= kP * S; ++p) {
            mbRel[p] = t.mbFrames[p * S + static_cast<size_t>(jd.parent)].transpose() *
                       t.mbFrames[p * S + static_cast<size_t>(jd.child)];
        }
        std::vector<double> angles =
            calcAngles(Rp, 1, 0, Rc, 1, 0, m_settings.euler, nullptr, &mbRel);
        // PW and LM never leave the joint's limits (docs/METHODS.md §16): their angles are
        // clamped into them (per axis; sequences that turn twice about one axis are left).
        const bool bounded = ps.method == Method::PW || ps.method == Method::LM ||
                             cs.method == Method::PW || cs.method == Method::LM;
        if (bounded && m_settings.limits && !m_settings.euler.isProperEuler()) {
            // What the clamp moves is counted first (after the four blocks), so that the row's
            // impossible samples say what the method produced, not 0 by construction.
            std::array<double, 3> outside{};
            for (int a = 0; a < 3; ++a) {
                const auto axis =
                    std::span<double>(angles).subspan(static_cast<size_t>(a) * kP, kP);
                outside[static_cast<size_t>(a)] = m_settings.limits->countOutside(jd.name, a, axis);
                m_settings.limits->clamp(jd.name, a, axis);
            }
            angles.insert(angles.end(), outside.begin(), outside.end());
        }
        it = cache.emplace(key, std::make_shared<const std::vector<double>>(std::move(angles)))
                 .first;
    }
    return it->second;
}

namespace {

// Agreement of one cell over its kept subjects' mean curves (METHODS.md §10): the pooled
// samples' differences, the per-subject range of motion, and its ICCs. n < 3 subjects: NaN.
void calcAgreement(const std::vector<std::vector<double>>& kinect,
                   const std::vector<std::vector<double>>& mb, StatRow& row) {
    const size_t n = kinect.size();
    std::vector<double> pooled, romDiff;
    std::vector<std::vector<double>> romPairs;
    auto range = [](const std::vector<double>& c) {
        double lo = INFINITY, hi = -INFINITY;
        for (double v : c) {
            if (std::isfinite(v)) {
                lo = std::min(lo, v);
                hi = std::max(hi, v);
            }
        }
        return hi >= lo ? hi - lo : NAN;
    };
    // The Kinect curves on the MB curves' branch, sample by sample: their differences are
    // wrapped to (−180°, 180°] for the pooled Bland–Altman and SPM{t}; range of motion reads each
    // curve as it is.
    std::vector<std::vector<double>> onBranch;
    for (size_t s = 0; s < n; ++s) {
        onBranch.push_back(alignBranch(kinect[s], mb[s]));
        for (size_t p = 0; p < onBranch[s].size(); ++p) {
            pooled.push_back(onBranch[s][p] - mb[s][p]);
        }
        const double rk = range(kinect[s]), rm = range(mb[s]);
        romDiff.push_back(rk - rm);
        romPairs.push_back({rk, rm});
        row.romKinect.push_back(rk);
        row.romMb.push_back(rm);
    }
    row.pooled = calcBlandAltman(n < 3 ? std::vector<double>{} : pooled);
    row.pooled.n = static_cast<int>(n);
    row.rom = calcBlandAltman(romDiff);
    row.romIcc = calcIcc(romPairs);
    row.spm = calcSpmPairedT(onBranch, mb);
}

} // namespace

// What one recomputation shares between its steps: the settings, the trials grouped by
// movement and subject, and pointers to each trial's cached angle series (std::map nodes do not
// move, so the pointers stay valid while the caches are only added to).
struct Analysis::Pass {
    Pass(const SessionData& data, const AnalysisSettings& s, const Cache& c)
        : d(data), settings(s), cache(c), S(data.model.segments.size()),
          J(data.model.joints.size()), T(data.trials.size()), M(data.movements.size()),
          NS(data.subjects.size()), R(kMethodRows.size()), rowAngles(T * R * J, nullptr),
          analysedJoints(findAnalysedJoints(data)), rankAngles(T),
          bySubject(M, std::vector<std::vector<size_t>>(NS)) {
        // Trials by movement and subject (excluded ones left out).
        for (size_t ti = 0; ti < T; ++ti) {
            const PreparedTrial& t = d.trials[ti];
            if (!t.excluded) {
                bySubject[static_cast<size_t>(t.movementIndex)][static_cast<size_t>(t.subjectIndex)]
                    .push_back(ti);
            }
        }
    }

    struct SubjectCurves {
        std::vector<std::string> ids;
        std::vector<std::vector<double>> mean, sd;
    };

    /// One curve of a trial: method row r (or MB when r < 0), joint j, axis a.
    [[nodiscard]] std::vector<double> curveOf(size_t ti, int r, size_t j, int a) const {
        const std::vector<double>& src =
            r < 0 ? *cache.trials[ti].mb : *rowAngles[(ti * R + static_cast<size_t>(r)) * J + j];
        const size_t off = (r < 0 ? j * 3 * kP : 0) + static_cast<size_t>(a) * kP;
        return std::vector<double>(src.begin() + static_cast<long>(off),
                                   src.begin() + static_cast<long>(off + kP));
    }
    /// The geodesic error curve of a trial: method row r, joint j (degrees).
    [[nodiscard]] std::vector<double> geodesicOf(size_t ti, int r, size_t j) const {
        const std::vector<double>& src = *rowAngles[(ti * R + static_cast<size_t>(r)) * J + j];
        return std::vector<double>(src.begin() + static_cast<long>(3 * kP),
                                   src.begin() + static_cast<long>(4 * kP));
    }
    /// Per subject of movement m: the mean and SD of its trials' curves.
    [[nodiscard]] SubjectCurves
    subjectCurves(size_t m, const std::function<std::vector<double>(size_t)>& curve) const {
        SubjectCurves sc;
        for (size_t s = 0; s < NS; ++s) {
            const auto& trials = bySubject[m][s];
            if (trials.empty()) {
                continue;
            }
            std::vector<std::vector<double>> cs;
            for (size_t ti : trials) {
                cs.push_back(curve(ti));
            }
            const MeanSdCurve ms = calcMeanSd(cs);
            sc.ids.push_back(d.subjects[s].id);
            sc.mean.push_back(ms.mean);
            sc.sd.push_back(ms.n >= 2 ? ms.sd : std::vector<double>(kP, 0.0));
        }
        return sc;
    }
    [[nodiscard]] size_t countSubjects(size_t m) const {
        size_t n = 0;
        for (const auto& trials : bySubject[m]) {
            n += trials.empty() ? 0 : 1;
        }
        return n;
    }

    const SessionData& d;
    const AnalysisSettings& settings;
    const Cache& cache;
    const size_t S, J, T, M, NS, R;
    std::vector<const std::vector<double>*> rowAngles; // (trial, row, joint)
    const std::set<int> analysedJoints;                // the joints some movement analyses
    // Per trial: for each joint its movement analyses, the angles of each method of the child.
    std::vector<std::map<int, std::vector<const std::vector<double>*>>> rankAngles;
    std::vector<std::vector<std::vector<size_t>>> bySubject; // movement, subject → trials
};

bool Analysis::fillCaches(Pass& p, const std::function<bool()>& cancelled) {
    const SessionData& d = p.d;
    const BodyModel& model = d.model;
    const AnalysisSettings& settings = p.settings;
    const size_t S = p.S, J = p.J, T = p.T, R = p.R;
    auto& rowAngles = p.rowAngles;
    auto& rankAngles = p.rankAngles;
    // Per trial, in parallel: each trial owns its cache.
    tbb::parallel_for(size_t(0), T, [&](size_t ti) {
        if (cancelled()) {
            return;
        }
        const PreparedTrial& t = d.trials[ti];
        auto& c = m_cache->trials[ti];
        findOrCalcMb(ti);
        auto anglesOf = [&](size_t j, const SegmentSettings& ps, const SegmentSettings& cs) {
            return findOrCalcAngles(ti, j, ps, cs).get();
        };
        for (size_t r = 0; r < R; ++r) {
            for (size_t j = 0; j < J; ++j) {
                const JointDef& jd = model.joints[j];
                rowAngles[(ti * R + r) * J + j] =
                    anglesOf(j, rowSettings(settings, static_cast<size_t>(jd.parent), r),
                             rowSettings(settings, static_cast<size_t>(jd.child), r));
            }
        }
        for (const std::string& name : d.movements[static_cast<size_t>(t.movementIndex)].joints) {
            const auto joint = model.findJoint(name);
            if (!joint) {
                continue;
            }
            const JointDef& jd = model.joints[static_cast<size_t>(*joint)];
            auto& perMethod = rankAngles[ti][*joint];
            for (Method m : kAllMethods) {
                SegmentSettings cs = settings.selected[static_cast<size_t>(jd.child)];
                cs.method = m;
                perMethod.push_back(anglesOf(static_cast<size_t>(*joint),
                                             settings.selected[static_cast<size_t>(jd.parent)],
                                             cs));
            }
        }
        // The recommendation's pair scores: each analysed joint with every method of its parent
        // and of its child, the trial's mean geodesic error (while every method's frames are
        // here; kept per alignment and branch mode, so a change of method reuses them).
        for (const std::string& name : d.movements[static_cast<size_t>(t.movementIndex)].joints) {
            const auto joint = model.findJoint(name);
            if (!joint) {
                continue;
            }
            const JointDef& jd = model.joints[static_cast<size_t>(*joint)];
            const size_t ps = static_cast<size_t>(jd.parent), cs = static_cast<size_t>(jd.child);
            const auto key = std::make_tuple(static_cast<size_t>(*joint),
                                             getAlignAndBranch(makeKey(settings.selected[ps])),
                                             getAlignAndBranch(makeKey(settings.selected[cs])));
            if (c.pairGeo.count(key) > 0 || t.mbFrames.size() < kP * S) {
                continue;
            }
            constexpr size_t K = std::size(kAllMethods);
            // Per pair: the mean geodesic error and the RMSE on the movement's primary axis
            // (wrapped differences, as calcAngleRmse) against the trial's MB curve.
            std::vector<double> geo(2 * K * K, NAN);
            std::vector<Mat3> a(kP);
            const int axis =
                std::clamp(d.movements[static_cast<size_t>(t.movementIndex)].primaryAxis, 0, 2);
            const double* mbCurve =
                c.mb->data() + (static_cast<size_t>(*joint) * 3 + static_cast<size_t>(axis)) * kP;
            // A segment's frames by method m (nullptr for a row not computed: LM without a model).
            auto framesBy = [&](size_t segment, size_t m) -> const std::vector<Mat3>* {
                if (!isRowComputed(settings, toString(kAllMethods[m]))) {
                    return nullptr;
                }
                SegmentSettings st = settings.selected[segment];
                st.method = kAllMethods[m];
                return &findOrCalcFrames(ti, segment, st);
            };
            for (size_t pm = 0; pm < K; ++pm) {
                const std::vector<Mat3>* parentFrames = framesBy(ps, pm);
                if (parentFrames == nullptr) {
                    continue;
                }
                const std::vector<Mat3>& Rp = *parentFrames;
                // A = Rp · R_mb,rel: then tr(R_mb,relᵀ · Rpᵀ Rc) = Σ A ∘ Rc.
                for (size_t q = 0; q < kP; ++q) {
                    a[q] = Rp[q] * (t.mbFrames[q * S + ps].transpose() * t.mbFrames[q * S + cs]);
                }
                for (size_t cm = 0; cm < K; ++cm) {
                    const std::vector<Mat3>* childFrames = framesBy(cs, cm);
                    if (childFrames == nullptr) {
                        continue;
                    }
                    const std::vector<Mat3>& Rc = *childFrames;
                    double sum = 0.0, ss = 0.0;
                    int n = 0, ne = 0;
                    for (size_t q = 0; q < kP; ++q) {
                        if (!a[q].allFinite() || !Rc[q].allFinite()) {
                            continue;
                        }
                        const double cosine = ((a[q].array() * Rc[q].array()).sum() - 1.0) / 2.0;
                        sum += std::acos(std::clamp(cosine, -1.0, 1.0));
                        ++n;
                        if (std::isfinite(mbCurve[q])) {
                            const Mat3 rel = Rp[q].transpose() * Rc[q];
                            const auto e =
                                reportPerAxis(decomposeEuler(rel, settings.euler), settings.euler);
                            const double diff =
                                wrapDegrees(e[static_cast<size_t>(axis)] * kRadToDeg - mbCurve[q]);
                            ss += diff * diff;
                            ++ne;
                        }
                    }
                    if (n > 0) {
                        geo[pm * K + cm] = sum / n * kRadToDeg;
                    }
                    if (ne > 0) {
                        geo[K * K + pm * K + cm] = std::sqrt(ss / ne);
                    }
                }
            }
            c.pairGeo.emplace(key, std::move(geo));
        }
        // Frames are cheap to rebuild and large to keep: the selected ones stay cached, and
        // every method's frames of the segments the ranking varies (the children of the
        // movement's analysed joints), which a change of their parent's method needs again.
        std::vector<bool> ranked(S, false);
        for (const std::string& name : d.movements[static_cast<size_t>(t.movementIndex)].joints) {
            if (const auto joint = model.findJoint(name)) {
                ranked[static_cast<size_t>(model.joints[static_cast<size_t>(*joint)].child)] = true;
            }
        }
        for (size_t s = 0; s < S; ++s) {
            auto& frames = c.frames[s];
            const Key selected = makeKey(settings.selected[s]);
            for (auto it = frames.begin(); it != frames.end();) {
                const bool keep =
                    it->first == selected ||
                    (ranked[s] && getAlignAndBranch(it->first) == getAlignAndBranch(selected));
                it = keep ? std::next(it) : frames.erase(it);
            }
        }
    });
    return !cancelled();
}

void Analysis::buildStatistics(const Pass& p, CohortTables& tables) {
    const SessionData& d = p.d;
    const BodyModel& model = d.model;
    const AnalysisSettings& settings = p.settings;
    const size_t J = p.J, M = p.M;
    using SubjectCurves = Pass::SubjectCurves;
    // Each (movement, joint) cell's rows, in axis and method row order: the cells in order are
    // the tables' order (movement, joint, axis, method row).
    std::vector<std::vector<StatRow>> statBlocks(M * J);
    std::vector<std::vector<CohortCurveRow>> curveBlocks(M * J);
    tbb::parallel_for(size_t(0), M * J, [&](size_t mj) {
        const size_t m = mj / J;
        const size_t j = mj % J;
        const JointDef& jd = model.joints[j];
        // Only what a movement analyses has statistics: its joints (METHODS.md §9).
        if (!d.movements[m].analyses(jd.name)) {
            return;
        }
        auto& cache = m_cache->stats[mj];
        auto& mbCache = m_cache->mbStats[mj];
        std::vector<CohortCurveRow> curves;
        std::vector<StatRow> stats;
        for (int a = 0; a < 3; ++a) {
            std::optional<SubjectCurves> mb; // built only when a row is not cached
            auto mbCurves = [&]() -> const SubjectCurves& {
                if (!mb) {
                    mb = p.subjectCurves(m, [&](size_t ti) { return p.curveOf(ti, -1, j, a); });
                }
                return *mb;
            };
            auto mbIt = mbCache.find(a);
            if (mbIt == mbCache.end()) {
                const SubjectCurves& c = mbCurves();
                const std::vector<bool> out =
                    c.ids.empty() ? std::vector<bool>{} : findOutlierCurves(c.mean);
                // The MB band on its own (method empty) leaves out the MB outliers; each method's
                // cell has its own MB band below, over that cell's subjects.
                std::optional<CohortCurveRow> curve;
                if (!c.ids.empty()) {
                    std::vector<std::vector<double>> keptMean, keptSd;
                    for (size_t s = 0; s < c.ids.size(); ++s) {
                        if (!(settings.excludeOutliers && out[s])) {
                            keptMean.push_back(c.mean[s]);
                            keptSd.push_back(c.sd[s]);
                        }
                    }
                    curve = CohortCurveRow{static_cast<int>(m),
                                           static_cast<int>(j),
                                           "mb",
                                           "",
                                           a,
                                           calcCohortCurve(keptMean, keptSd, settings.band)};
                }
                mbIt = mbCache.emplace(a, std::make_pair(out, curve)).first;
            }
            if (mbIt->second.second) {
                curves.push_back(*mbIt->second.second);
            }
            const std::vector<bool>& mbOut = mbIt->second.first;
            if (p.countSubjects(m) == 0) {
                continue;
            }
            for (size_t r = 0; r < kMethodRows.size(); ++r) {
                if (!isRowComputed(settings, kMethodRows[r])) {
                    continue;
                }
                const uint64_t key =
                    (static_cast<uint64_t>(a) << 60) |
                    makePairKey(makeKey(rowSettings(settings, static_cast<size_t>(jd.parent), r)),
                                makeKey(rowSettings(settings, static_cast<size_t>(jd.child), r)));
                auto it = cache.find(key);
                if (it == cache.end()) {
                    const SubjectCurves& mbc = mbCurves();
                    const SubjectCurves k = p.subjectCurves(
                        m, [&](size_t ti) { return p.curveOf(ti, static_cast<int>(r), j, a); });
                    const std::vector<bool> kOut = findOutlierCurves(k.mean);
                    Cache::StatEntry entry;
                    StatRow& row = entry.row;
                    row.movement = static_cast<int>(m);
                    row.joint = static_cast<int>(j);
                    row.axis = a;
                    // One set of subjects for every statistic of the cell: the table, both
                    // bands and (below) the ranking leave out the MB and the Kinect outliers.
                    // The geodesic error of each subject: the mean over its trials' samples.
                    const SubjectCurves geo = p.subjectCurves(
                        m, [&](size_t ti) { return p.geodesicOf(ti, static_cast<int>(r), j); });
                    std::vector<double> rs, rmses, geos;
                    std::vector<std::vector<double>> keptK, keptKSd, keptMb, keptMbSd;
                    for (size_t s = 0; s < k.ids.size(); ++s) {
                        if (settings.excludeOutliers && (mbOut[s] || kOut[s])) {
                            row.outliers.push_back(k.ids[s]);
                            continue;
                        }
                        rs.push_back(calcPearson(k.mean[s], mbc.mean[s]));
                        rmses.push_back(calcAngleRmse(k.mean[s], mbc.mean[s]));
                        geos.push_back(meanOfFinite(geo.mean[s]));
                        keptK.push_back(k.mean[s]);
                        keptKSd.push_back(k.sd[s]);
                        keptMb.push_back(mbc.mean[s]);
                        keptMbSd.push_back(mbc.sd[s]);
                    }
                    for (const auto& trials : p.bySubject[m]) {
                        for (size_t ti : trials) {
                            const auto curve = p.curveOf(ti, static_cast<int>(r), j, a);
                            row.jumpTrials += hasAngleJump(curve) ? 1 : 0;
                            row.impossible += Analysis::countImpossible(
                                *p.rowAngles[(ti * p.R + r) * p.J + j], settings, jd.name, a);
                        }
                    }
                    row.r = summarise(rs);
                    row.rmse = summarise(rmses);
                    row.geo = summarise(geos);
                    calcAgreement(keptK, keptMb, row);
                    // The IK row of trials without an angles file has no curve to show.
                    const bool emptyIk =
                        kMethodRows[r] == "IK" &&
                        std::none_of(keptK.begin(), keptK.end(), [](const auto& c) {
                            return std::any_of(c.begin(), c.end(),
                                               [](double v) { return std::isfinite(v); });
                        });
                    if (!keptK.empty() && !emptyIk) {
                        entry.curve =
                            CohortCurveRow{static_cast<int>(m),
                                           static_cast<int>(j),
                                           "kinect",
                                           "",
                                           a,
                                           calcCohortCurve(keptK, keptKSd, settings.band)};
                        entry.mbCurve =
                            CohortCurveRow{static_cast<int>(m),
                                           static_cast<int>(j),
                                           "mb",
                                           "",
                                           a,
                                           calcCohortCurve(keptMb, keptMbSd, settings.band)};
                    }
                    it = cache.emplace(key, std::move(entry)).first;
                }
                StatRow row = it->second.row;
                row.method = kMethodRows[r];
                stats.push_back(std::move(row));
                for (const auto* band : {&it->second.mbCurve, &it->second.curve}) {
                    if (*band) {
                        CohortCurveRow c = **band;
                        c.method = kMethodRows[r];
                        curves.push_back(std::move(c));
                    }
                }
            }
        }
        statBlocks[mj] = std::move(stats);
        curveBlocks[mj] = std::move(curves);
    });
    for (size_t mj = 0; mj < M * J; ++mj) {
        std::move(statBlocks[mj].begin(), statBlocks[mj].end(), std::back_inserter(tables.stats));
        std::move(curveBlocks[mj].begin(), curveBlocks[mj].end(),
                  std::back_inserter(tables.curves));
    }
}

// Ranking and recommendation (METHODS.md §8): per segment that is the child of an analysed
// joint, every method of the child with the parent at its selected settings.
void Analysis::buildRanking(const Pass& p, CohortTables& tables) const {
    const SessionData& d = p.d;
    const BodyModel& model = d.model;
    const AnalysisSettings& settings = p.settings;
    const size_t S = p.S, M = p.M;
    const auto& analysedJoints = p.analysedJoints;
    const auto& rankAngles = p.rankAngles;
    using SubjectCurves = Pass::SubjectCurves;
    // A segment's movement rows into the tables.
    auto apply = [&](const Cache::RankingEntry& e) {
        tables.ranking.insert(tables.ranking.end(), e.rows.begin(), e.rows.end());
    };
    for (size_t s = 0; s < S; ++s) {
        const std::string& seg = model.segments[s].name;
        const int joint = findRankedJoint(model, analysedJoints, s);
        if (joint < 0) {
            continue; // no movement rows; recommendFromPairScores gives its overall row
        }
        const std::string& jname = model.joints[static_cast<size_t>(joint)].name;
        // The segment's rows depend on its parent's settings and its own alignment and branch
        // mode (every method of it is ranked), not on the other segments': computed once.
        const JointDef& jd = model.joints[static_cast<size_t>(joint)];
        const auto key =
            std::make_tuple(s, makeKey(settings.selected[static_cast<size_t>(jd.parent)]),
                            static_cast<int>(settings.selected[s].align),
                            static_cast<int>(settings.selected[s].branch));
        if (const auto it = m_cache->ranking.find(key); it != m_cache->ranking.end()) {
            apply(it->second);
            continue;
        }
        Cache::RankingEntry entry;
        const std::string unavailableNote = findUnavailableNote(d, jd.parent, s);
        for (size_t m = 0; m < M; ++m) {
            if (!d.movements[m].analyses(jname)) {
                continue;
            }
            // The MB side of every method's comparison on the movement's primary axis: its
            // subject curves and outliers.
            const int a = std::clamp(d.movements[m].primaryAxis, 0, 2);
            const SubjectCurves mb = p.subjectCurves(
                m, [&](size_t ti) { return p.curveOf(ti, -1, static_cast<size_t>(joint), a); });
            const std::vector<bool> mbOutAll =
                mb.ids.empty() ? std::vector<bool>{} : findOutlierCurves(mb.mean);
            std::vector<MethodScore> scores;
            for (size_t mi = 0; mi < std::size(kAllMethods); ++mi) {
                if (!isRowComputed(settings, toString(kAllMethods[mi]))) {
                    continue;
                }
                const auto series = [&](size_t ti, long block) {
                    const auto& src = *rankAngles[ti].at(joint)[mi];
                    return std::vector<double>(src.begin() + block * static_cast<long>(kP),
                                               src.begin() + (block + 1) * static_cast<long>(kP));
                };
                const SubjectCurves k =
                    p.subjectCurves(m, [&](size_t ti) { return series(ti, a); });
                const SubjectCurves geo =
                    p.subjectCurves(m, [&](size_t ti) { return series(ti, 3); });
                // The same rule as the table's: MB and Kinect outliers left out.
                std::vector<bool> mbOut, kOut;
                if (settings.excludeOutliers && !k.ids.empty()) {
                    mbOut = mbOutAll;
                    kOut = findOutlierCurves(k.mean);
                }
                std::vector<double> rs, es, gs;
                for (size_t si = 0; si < k.ids.size(); ++si) {
                    if (!mbOut.empty() && (mbOut[si] || kOut[si])) {
                        continue;
                    }
                    rs.push_back(calcPearson(k.mean[si], mb.mean[si]));
                    es.push_back(calcAngleRmse(k.mean[si], mb.mean[si]));
                    gs.push_back(meanOfFinite(geo.mean[si]));
                }
                MethodScore score;
                score.method = std::string(toString(kAllMethods[mi]));
                const Summary r = summarise(rs);
                if (r.n > 0) {
                    score.meanR = r.mean;
                    score.meanRmse = summarise(es).mean;
                    const Summary g = summarise(gs);
                    score.meanGeo = g.n > 0 ? g.mean : NAN;
                }
                scores.push_back(score);
            }
            for (const MethodScore& ms : rankMethods(scores)) {
                RankingRow row = makeRankingRow(seg, jname, d.movements[m].id, ms);
                // A method without a value (an unavailable segment, no subject) is not ranked.
                row.note = row.rank == 0 ? unavailableNote : "";
                entry.rows.push_back(row);
            }
        }
        apply(m_cache->ranking.emplace(key, std::move(entry)).first->second);
    }
    buildPairScores(p, tables);
    recommendFromPairScores(model, d.movements, settings, findUnavailableNotes(d), tables);
}

// The recommendation's input: per movement, analysed joint whose reference moves and subject,
// each method pair's mean over the subject's trials of their mean geodesic error.
void Analysis::buildPairScores(const Pass& p, CohortTables& tables) const {
    const SessionData& d = p.d;
    const BodyModel& model = d.model;
    const AnalysisSettings& settings = p.settings;
    constexpr size_t K = std::size(kAllMethods);
    for (size_t m = 0; m < p.M; ++m) {
        const int a = std::clamp(d.movements[m].primaryAxis, 0, 2);
        for (const std::string& name : d.movements[m].joints) {
            const auto joint = model.findJoint(name);
            if (!joint) {
                continue;
            }
            const size_t j = static_cast<size_t>(*joint);
            const JointDef& jd = model.joints[j];
            // Does the reference move? The range of each subject's mean MB curve.
            const Pass::SubjectCurves mb =
                p.subjectCurves(m, [&](size_t ti) { return p.curveOf(ti, -1, j, a); });
            double range = 0.0;
            int n = 0;
            for (const auto& c : mb.mean) {
                double lo = INFINITY, hi = -INFINITY;
                for (double v : c) {
                    if (std::isfinite(v)) {
                        lo = std::min(lo, v);
                        hi = std::max(hi, v);
                    }
                }
                if (hi >= lo) {
                    range += hi - lo;
                    ++n;
                }
            }
            if (n == 0 || range / n < kRankMovingRangeDeg) {
                continue;
            }
            const auto key = std::make_tuple(
                j, getAlignAndBranch(makeKey(settings.selected[static_cast<size_t>(jd.parent)])),
                getAlignAndBranch(makeKey(settings.selected[static_cast<size_t>(jd.child)])));
            for (size_t s = 0; s < p.NS; ++s) {
                std::vector<double> sum(2 * K * K, 0.0);
                std::vector<int> count(2 * K * K, 0);
                for (size_t ti : p.bySubject[m][s]) {
                    const auto& cache = m_cache->trials[ti].pairGeo;
                    const auto it = cache.find(key);
                    if (it == cache.end()) {
                        continue;
                    }
                    for (size_t pc = 0; pc < 2 * K * K; ++pc) {
                        if (std::isfinite(it->second[pc])) {
                            sum[pc] += it->second[pc];
                            ++count[pc];
                        }
                    }
                }
                for (size_t pc = 0; pc < K * K; ++pc) {
                    if (count[pc] > 0 && count[K * K + pc] > 0) {
                        tables.pairScores.push_back(PairScore{
                            static_cast<int>(m), static_cast<int>(j), static_cast<int>(pc / K),
                            static_cast<int>(pc % K), d.subjects[s].id, sum[pc] / count[pc],
                            sum[K * K + pc] / count[K * K + pc]});
                    }
                }
            }
        }
    }
}

CohortTables joinMovementTables(const SessionData& whole, const AnalysisSettings& settings,
                                std::vector<CohortTables>&& parts) {
    const BodyModel& model = whole.model;
    const size_t M = whole.movements.size();
    if (parts.size() != M) {
        throw std::logic_error("joinMovementTables: one part per movement expected");
    }
    CohortTables out;
    // A part's statistics and curves are those of its movement only, sorted as the whole's.
    for (CohortTables& p : parts) {
        std::move(p.stats.begin(), p.stats.end(), std::back_inserter(out.stats));
        std::move(p.curves.begin(), p.curves.end(), std::back_inserter(out.curves));
    }
    // The ranking: each movement's rows from its part (the other parts, without its trials,
    // have no values for it); the overall rows and the recommendation from every part's pair
    // scores, as Analysis::buildRanking makes them.
    const std::set<int> analysedJoints = findAnalysedJoints(whole);
    for (size_t s = 0; s < model.segments.size(); ++s) {
        const std::string& seg = model.segments[s].name;
        const int joint = findRankedJoint(model, analysedJoints, s);
        if (joint < 0) {
            continue;
        }
        const JointDef& jd = model.joints[static_cast<size_t>(joint)];
        const std::string unavailableNote = findUnavailableNote(whole, jd.parent, s);
        for (size_t m = 0; m < M; ++m) {
            if (!whole.movements[m].analyses(jd.name)) {
                continue;
            }
            std::vector<const RankingRow*> rows;
            for (const RankingRow& r : parts[m].ranking) {
                if (r.segment == seg && r.movement == whole.movements[m].id) {
                    rows.push_back(&r);
                }
            }
            for (const RankingRow* r : rows) {
                out.ranking.push_back(*r);
                if (r->rank == 0) {
                    out.ranking.back().note = unavailableNote; // of the whole cohort's trials
                }
            }
        }
    }
    for (CohortTables& p : parts) {
        std::move(p.pairScores.begin(), p.pairScores.end(), std::back_inserter(out.pairScores));
    }
    recommendFromPairScores(model, whole.movements, settings, findUnavailableNotes(whole), out);
    return out;
}

bool Analysis::recompute(const AnalysisSettings& settings, const std::atomic<bool>* cancel) {
    const SessionData& d = *m_data;
    if (settings.selected.size() != d.model.segments.size()) {
        throw std::logic_error("Analysis::recompute: one SegmentSettings per segment expected");
    }
    const AnalysisSettings previous = m_settings;
    applySettings(settings);
    auto cancelled = [&] { return cancel != nullptr && cancel->load(); };

    Pass pass(d, m_settings, *m_cache);
    if (!fillCaches(pass, cancelled)) {
        m_settings = previous;
        return false;
    }
    CohortTables tables;
    buildStatistics(pass, tables);
    buildRanking(pass, tables);
    m_tables = std::make_shared<const CohortTables>(std::move(tables));
    m_complete = true;
    return true;
}

void Analysis::applySettings(const AnalysisSettings& settings) {
    const SessionData& d = *m_data;
    const size_t J = d.model.joints.size();
    m_settings = settings;
    if (m_cache->band != static_cast<int>(settings.band) ||
        m_cache->excludeOutliers != settings.excludeOutliers ||
        m_cache->euler != settings.euler.name()) {
        m_cache->stats.assign(d.movements.size() * J, {});
        m_cache->mbStats.assign(d.movements.size() * J, {});
        m_cache->ranking.clear();
        m_cache->band = static_cast<int>(settings.band);
        m_cache->excludeOutliers = settings.excludeOutliers;
    }
    const std::string learned = settings.learned ? settings.learned->signature : "";
    const std::string limits = settings.limits ? settings.limits->signature : "";
    const bool twistChanged = m_cache->ksTwistRepair != static_cast<int>(settings.ksTwistRepair) ||
                              m_cache->learned != learned || m_cache->limits != limits;
    m_cache->learned = learned;
    m_cache->limits = limits;
    if (twistChanged) { // every KS (LM, PW) frame and what was computed from it
        m_cache->stats.assign(d.movements.size() * J, {});
        m_cache->ranking.clear();
        for (auto& t : m_cache->trials) {
            for (auto& f : t.frames) {
                f.clear();
            }
            for (auto& f : t.flags) {
                f.clear();
            }
            for (auto& a : t.angles) {
                a.clear();
            }
            t.pairGeo.clear();
        }
        m_cache->ksTwistRepair = static_cast<int>(settings.ksTwistRepair);
    }
    if (m_cache->euler != settings.euler.name()) {
        for (auto& t : m_cache->trials) {
            for (auto& a : t.angles) {
                a.clear();
            }
            t.mb.reset();
            t.pairGeo.clear(); // their primary-axis RMSE decomposes with the sequence
        }
        m_cache->euler = settings.euler.name();
    }
}

bool Analysis::adoptTables(const AnalysisSettings& settings,
                           std::shared_ptr<const CohortTables> tables) {
    if (settings.selected.size() != m_data->model.segments.size() || tables == nullptr) {
        return false;
    }
    applySettings(settings);
    m_tables = std::move(tables);
    m_complete = false;
    return true;
}

std::string getAnalysisSignature(const SessionData& d, const AnalysisSettings& s) {
    if (d.signature.empty()) {
        return {};
    }
    Signature sig;
    sig.add(d.signature).add(s.euler.name()).add(static_cast<int64_t>(s.band));
    sig.add(static_cast<int64_t>(s.excludeOutliers)).add(static_cast<int64_t>(s.ksTwistRepair));
    sig.add(s.learned ? s.learned->signature : std::string("no learned model"));
    sig.add(s.limits ? s.limits->signature : std::string("no joint limits"));
    for (const SegmentSettings& seg : s.selected) {
        sig.add(static_cast<int64_t>(seg.method)).add(static_cast<int64_t>(seg.align));
        sig.add(static_cast<int64_t>(seg.branch));
    }
    return sig.getHex();
}

Status saveCachedTables(const Analysis& a) {
    if (!a.isComplete()) {
        return Ok{};
    }
    return saveCachedTables(a.getData(), a.getSettings(), a.getTables());
}

Status saveCachedTables(const SessionData& d, const AnalysisSettings& settings,
                        const CohortTables& tables) {
    const std::string sig = getAnalysisSignature(d, settings);
    if (sig.empty() || d.cacheDir.empty()) {
        return Ok{};
    }
    return util::writeFileAtomically(getTablesCachePath(d.cacheDir),
                                     encodeCohortTables(tables, sig), false);
}

std::shared_ptr<const CohortTables>
loadCachedTables(const SessionData& d, const AnalysisSettings& settings, std::string* warning) {
    const std::string sig = getAnalysisSignature(d, settings);
    if (sig.empty() || d.cacheDir.empty()) {
        return nullptr;
    }
    const std::string path = getTablesCachePath(d.cacheDir);
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) {
        return nullptr;
    }
    std::string bytes;
    if (!util::readWholeFileInto(path, bytes)) {
        return nullptr;
    }
    auto tables = decodeCohortTables(bytes, sig);
    if (!tables) {
        if (warning != nullptr && tables.error().message != "stale") {
            *warning = path + ": ignored (" + tables.error().message + "), analysed again";
        }
        return nullptr;
    }
    return std::make_shared<const CohortTables>(std::move(*tables));
}

} // namespace kinframe::pipeline
