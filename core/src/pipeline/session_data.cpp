#include "kinframe/pipeline/session_data.h"

#include "kinframe/io/angle_map.h"
#include "kinframe/io/motion.h"

#include "bodies.h"
#include "preparation_cache.h"
#include "streams.h"

#include "kinframe/signal/correlation.h"

#include "kinframe/build_id.h"
#include "kinframe/io/recording.h"
#include "kinframe/model/marker_match.h"
#include "kinframe/pipeline/trial_cache.h"
#include "kinframe/util/files.h"
#include "kinframe/version.h"

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <mutex>

namespace kinframe::pipeline {

namespace {

using namespace detail;

Result<PreparedSubject> prepareSubject(const io::SubjectRef& ref, const io::Session& session,
                                       const BodyModel& model, const ProcessingOptions& o,
                                       double& bytes) {
    PreparedSubject ps;
    ps.id = ref.id;
    ps.calibration.resize(model.segments.size());
    ps.calibrated.assign(model.segments.size(), false);
    if (ref.staticMb.empty()) {
        // Only a segment tracked by a cluster needs the static trial (its calibration); one
        // computed from markers in every frame (the Plug-in Gait preset) or by a body (aligned
        // at rest) does not.
        std::string needs;
        for (const SegmentDef& seg : model.segments) {
            if (seg.cluster >= 0 && session.bodies.count(seg.name) == 0) {
                needs += (needs.empty() ? "" : ", ") + seg.name;
            }
        }
        if (!needs.empty()) {
            return makeError("subject " + ref.id +
                                 " has no static trial; cluster calibration needs one (" +
                                 model.name + " model: " + needs + ")",
                             session.folder + "/session.json");
        }
        return ps; // FORMATS.md Additions: `static` may be absent
    }
    auto rec = io::readRecording(ref.staticMb);
    if (!rec) {
        return rec.error();
    }
    bytes += static_cast<double>(std::filesystem::file_size(ref.staticMb));
    TrialQuality q;
    applySessionRate(*rec, session, "mb", q);
    std::vector<bool> present;
    auto mb = prepareMb(*rec, model, session.markerMap, o, q, !session.bodies.empty(), present);
    if (!mb) {
        return withContext(mb.error(), ref.staticMb, "static trial of " + ref.id);
    }
    // Segments whose markers the static trial lacks are unavailable: never calibrated or
    // computed from other markers (a body tracks its segment without them).
    ps.unavailable.assign(model.segments.size(), "");
    for (size_t s = 0; s < model.segments.size(); ++s) {
        if (session.bodies.count(model.segments[s].name) == 0) {
            ps.unavailable[s] = describeMissingMarkers(
                model, getSegmentMarkers(model, model.segments[s], false), present);
        }
    }
    const size_t L = model.mbLabels.size();
    std::vector<std::vector<Vec3>> samples(mb->samples);
    for (size_t k = 0; k < mb->samples; ++k) {
        samples[k].assign(mb->data.begin() + static_cast<long>(k * L),
                          mb->data.begin() + static_cast<long>((k + 1) * L));
    }
    ps.staticMbFirst = samples.front();
    for (size_t s = 0; s < model.segments.size(); ++s) {
        const SegmentDef& seg = model.segments[s];
        if (seg.cluster < 0 || session.bodies.count(seg.name) != 0 || !ps.unavailable[s].empty()) {
            continue;
        }
        std::vector<Mat3> R(samples.size());
        for (size_t k = 0; k < samples.size(); ++k) {
            unsigned flags = 0;
            R[k] = calcThreePointFrame(seg.mb, samples[k], flags).R;
        }
        auto cal = calibrateCluster(model, seg, samples, R);
        if (!cal) {
            return withContext(cal.error(), ref.staticMb, "static trial of " + ref.id);
        }
        ps.calibration[s] = *cal;
        ps.calibrated[s] = true;
    }
    for (const auto& kpath : ref.staticKinect) {
        auto ks = loadKinect(kpath, session, o, q, bytes);
        if (!ks) {
            return withContext(ks.error(), kpath, "static trial of " + ref.id);
        }
        const std::span<const Vec3> first(ks->data.data(), ks->points);
        std::vector<StaticReference> refs;
        for (const SegmentDef& seg : model.segments) {
            refs.push_back(makeStaticReference(seg, first));
        }
        ps.staticRef.push_back(refs);
        ps.staticKinectFirst.emplace_back(first.begin(), first.end());
    }
    // Bodies: the static alignment against the anatomical frame from markers.
    const size_t S = model.segments.size();
    ps.bodyAlign.assign(S, makeNanMatrix());
    if (!session.bodies.empty() && rec->hasBodies()) {
        auto bs = prepareBodies(*rec, o, q);
        if (!bs) {
            return withContext(bs.error(), ref.staticMb, "static trial of " + ref.id);
        }
        for (size_t s = 0; s < S; ++s) {
            const auto it = session.bodies.find(model.segments[s].name);
            const int b = it == session.bodies.end() ? -1 : findBody(rec->labels, it->second);
            if (b < 0) {
                continue;
            }
            const Mat3 Rb = getBodyRotation(bs->data, bs->points, static_cast<size_t>(b), 0);
            unsigned flags = 0;
            const Frame m = calcThreePointFrame(model.segments[s].mb, samples.front(), flags);
            // Without the segment's markers the static trial cannot anchor the body (the
            // Kinect anchor needs the registration of a trial): the trial's rest windows do.
            if (m.isValid()) {
                ps.bodyAlign[s] = calcBodyAlignment({Rb}, {m.R});
            }
        }
    }
    return ps;
}

struct LoadedStreams {
    UniformStream mb;
    std::vector<UniformStream> kinect;
    UniformStream bodies; // 6-DoF input: 4 points per body
    std::vector<std::string> bodyLabels;
    std::vector<bool> markersPresent; // the model's measured markers the MB file has
    /// With onlyKinectJoint ≥ 0, the Kinect streams hold only that joint (the others checked,
    /// counted in the quality, NaN) and their recordings are kept for completeKinect.
    int onlyKinectJoint = -1;
    std::vector<io::Recording> kinectRecordings;
};

// Reads and prepares a trial's streams; with onlyKinectJoint ≥ 0, of the Kinect streams only
// that joint (see LoadedStreams).
Result<LoadedStreams> loadTrialStreams(const io::Session& session, const BodyModel& model,
                                       const io::TrialRef& t, const ProcessingOptions& o,
                                       TrialQuality& q, double& bytes, int onlyKinectJoint = -1) {
    LoadedStreams out;
    auto rec = io::readRecording(t.mb);
    if (!rec) {
        return rec.error();
    }
    bytes += static_cast<double>(std::filesystem::file_size(t.mb));
    applySessionRate(*rec, session, "mb", q);
    for (const auto& w : rec->warnings) {
        q.warnings.push_back(t.mb + ": " + w);
    }
    auto mb = prepareMb(*rec, model, session.markerMap, o, q, !session.bodies.empty(),
                        out.markersPresent);
    if (!mb) {
        return mb.error();
    }
    out.mb = std::move(*mb);
    if (!session.bodies.empty()) {
        auto b = prepareBodies(*rec, o, q);
        if (!b) {
            return b.error();
        }
        out.bodies = std::move(*b);
        out.bodyLabels = rec->labels;
    }
    out.onlyKinectJoint = onlyKinectJoint;
    for (const auto& kpath : t.kinect) {
        io::Recording* keep = nullptr;
        if (onlyKinectJoint >= 0) {
            keep = &out.kinectRecordings.emplace_back();
        }
        auto ks = loadKinect(kpath, session, o, q, bytes, onlyKinectJoint, keep);
        if (!ks) {
            return ks.error();
        }
        out.kinect.push_back(std::move(*ks));
    }
    return out;
}

// Every joint of Kinect stream k, where only one was prepared: the stream prepared again from
// its recording (its checks and quality counts were made the first time), the same bits.
Status completeKinect(LoadedStreams& s, size_t k, const ProcessingOptions& o) {
    if (s.onlyKinectJoint < 0) {
        return Ok{};
    }
    TrialQuality counted; // already in the trial's quality
    auto full = prepareKinect(s.kinectRecordings[k], o, counted);
    if (!full) {
        return full.error();
    }
    s.kinect[k] = std::move(*full);
    return Ok{};
}

// The movement's representative MB point: its cluster's centroid, or, where the cluster's
// segment is tracked by a body, that body's origin.
std::vector<Vec3> getRepresentativeMb(const LoadedStreams& s, const io::Session& session,
                                      const BodyModel& model, int cluster) {
    if (const int b = findClusterBody(model, session, s.bodyLabels, cluster); b >= 0) {
        return getBodyOriginTrajectory(s.bodies, static_cast<size_t>(b));
    }
    return calcCentroidTrajectory(s.mb, model.clusters[static_cast<size_t>(cluster)]);
}

// How far a trajectory moves: the RMS distance of its finite samples from their mean (m).
double calcMotionExtent(const std::vector<Vec3>& p) {
    Vec3 mean = Vec3::Zero();
    size_t n = 0;
    for (const Vec3& v : p) {
        if (v.allFinite()) {
            mean += v;
            ++n;
        }
    }
    if (n < 2) {
        return 0.0;
    }
    mean /= static_cast<double>(n);
    double ss = 0.0;
    for (const Vec3& v : p) {
        if (v.allFinite()) {
            ss += (v - mean).squaredNorm();
        }
    }
    return std::sqrt(ss / static_cast<double>(n));
}

// "R…" ↔ "L…" (RFA ↔ LFA, RW ↔ LW); "" for a name of neither side.
std::string mirrorSideName(const std::string& n) {
    if (n.size() < 2 || (n[0] != 'R' && n[0] != 'L')) {
        return "";
    }
    return (n[0] == 'R' ? "L" : "R") + n.substr(1);
}

// The side that moves (README "Sides", METHODS §12.4). A unilateral movement names one side's
// representative points (UI-PRMD's: the right); a subject who performs it with the other limb
// moves the mirrored cluster instead. Where the mirrored cluster (and Kinect joint) exists and
// moves more than kMirrorRatio times as far in this trial's MB recording, the movement's
// representative points are mirrored for this trial: its events, Kinect choice, lag and sync_r
// follow the limb that moves, and a note says so. A representative point that moves less than
// kStillExtentM is warned about whichever side it is.
MovementDef findMovingSide(LoadedStreams& s, const io::Session& session, const BodyModel& model,
                           const MovementDef& mv, const ProcessingOptions& o, TrialQuality& q) {
    constexpr double kMirrorRatio = 1.5;
    constexpr double kStillExtentM = 0.02;
    const auto cluster = model.findCluster(mv.mbCluster);
    if (!cluster) {
        return mv;
    }
    const double given = calcMotionExtent(getRepresentativeMb(s, session, model, *cluster));
    MovementDef out = mv;
    double used = given;
    const std::string mc = mirrorSideName(mv.mbCluster), mj = mirrorSideName(mv.kinectJoint);
    const int mirrorCluster = mc.empty() ? -1 : model.findCluster(mc).value_or(-1);
    const bool mirrorJoint = !mj.empty() && model.findKinectIndex(mj).has_value();
    if (mirrorCluster >= 0 && mirrorJoint) {
        const auto& markers = model.clusters[static_cast<size_t>(mirrorCluster)].markers;
        const bool present =
            !session.bodies.empty() ||
            describeMissingMarkers(model, {markers.begin(), markers.end()}, s.markersPresent)
                .empty();
        const double mirrored =
            present ? calcMotionExtent(getRepresentativeMb(s, session, model, mirrorCluster)) : 0.0;
        if (present && mirrored > kMirrorRatio * given) {
            out.mbCluster = mc;
            out.kinectJoint = mj;
            used = mirrored;
            char buf[256];
            std::snprintf(buf, sizeof buf,
                          "moving side: %s (%s moves %.0f mm RMS, %s %.0f mm): events, Kinect "
                          "choice and sync follow %s and %s",
                          mc[0] == 'L' ? "left" : "right", mc.c_str(), mirrored * 1000.0,
                          mv.mbCluster.c_str(), given * 1000.0, mc.c_str(), mj.c_str());
            q.notes.emplace_back(buf);
            if (s.onlyKinectJoint >= 0) { // only the given side's joint was prepared
                for (size_t k = 0; k < s.kinect.size(); ++k) {
                    if (auto st = completeKinect(s, k, o); !st) {
                        q.warnings.push_back(st.error().str());
                    }
                }
                s.onlyKinectJoint = -1;
            }
        }
    }
    if (used < kStillExtentM) {
        char buf[256];
        std::snprintf(buf, sizeof buf,
                      "the representative point %s barely moves (%.0f mm RMS): its events, "
                      "Kinect choice and sync_r may not follow the movement",
                      out.mbCluster.c_str(), used * 1000.0);
        q.warnings.emplace_back(buf);
    }
    return out;
}

// The movement's representative cluster drives the events and the Kinect choice: a trial
// whose MB file lacks one of its markers cannot be synchronised (where no body tracks it).
Status checkRepresentativeCluster(const LoadedStreams& s, const io::Session& session,
                                  const BodyModel& model, const MovementDef& mv,
                                  const std::string& key, const std::string& file) {
    const auto c = model.findCluster(mv.mbCluster);
    if (!c || !session.bodies.empty()) {
        return Ok{};
    }
    const auto& markers = model.clusters[static_cast<size_t>(*c)].markers;
    if (auto why =
            describeMissingMarkers(model, {markers.begin(), markers.end()}, s.markersPresent);
        !why.empty()) {
        return makeError(key + ": the movement's representative cluster " + mv.mbCluster +
                             " is needed for its events (" + why + ")",
                         file);
    }
    return Ok{};
}

// A segmented session's events (README "A real cohort"): each system's repetition was cut
// separately, so the lag is found from the motion itself — the distances between the joints
// both systems see (the model's registration pairs: a Kinect joint and the MB joint centre at
// the same place), which need no calibration between the systems — pooled over every pair of
// joints and searched within ±1.5 s; the events are the two recordings' overlap at that lag.
Result<io::TrialEvents> segmentedEvents(const LoadedStreams& s, const BodyModel& model,
                                        const io::TrialRef& t) {
    io::TrialEvents ev;
    ev.source = "auto";
    const auto& R = model.registration;
    for (size_t k = 0; k < s.kinect.size(); ++k) {
        const UniformStream& ks = s.kinect[k];
        std::vector<std::vector<double>> a, b;
        for (size_t i = 0; i < R.size(); ++i) {
            for (size_t j = i + 1; j < R.size(); ++j) {
                std::vector<double> da(s.mb.samples), db(ks.samples);
                for (size_t n = 0; n < s.mb.samples; ++n) {
                    const Vec3* p = s.mb.data.data() + n * s.mb.points;
                    da[n] = (p[R[i].mb] - p[R[j].mb]).norm();
                }
                for (size_t n = 0; n < ks.samples; ++n) {
                    const Vec3* p = ks.data.data() + n * ks.points;
                    db[n] = (p[R[i].kinect] - p[R[j].kinect]).norm();
                }
                a.push_back(std::move(da));
                b.push_back(std::move(db));
            }
        }
        const size_t shorter = std::min(s.mb.samples, ks.samples);
        // Both systems cut the same repetition: at the true lag most of the shorter recording
        // lies within the longer (UI-PRMD's durations differ by a median 0.06 s), so a lag
        // must pair at least 80 % of it (and 0.5 s), not a short edge of each that happens to
        // correlate.
        const PooledLag pl = findPooledLag(a, b, 150, std::max<size_t>(50, (shorter * 4 + 4) / 5));
        if (!std::isfinite(pl.correlation)) {
            Error e;
            e.file = t.kinect[k];
            e.expected = "a lag (within ±1.5 s) at which the distances between the joints both "
                         "systems see move together, over at least 80 % of the shorter recording";
            e.found = "none (no joint pair of the model's registration moves in both)";
            return e;
        }
        const double lag = ks.t0 - s.mb.t0 + pl.lag / 100.0; // t_kinect − t_mb
        EventPair mb{std::max(s.mb.t0, ks.t0 - lag), std::min(s.mb.endTime(), ks.endTime() - lag)};
        if (ev.mb) { // two Kinects: the window both overlap
            mb = {std::max(mb.startS, ev.mb->startS), std::min(mb.endS, ev.mb->endS)};
        }
        ev.mb = mb;
        (k == 0 ? ev.kinect1 : ev.kinect2) =
            EventPair{std::clamp(mb.startS + lag, ks.t0, ks.endTime()),
                      std::clamp(mb.endS + lag, ks.t0, ks.endTime())};
    }
    if (!ev.mb || !(ev.mb->endS > ev.mb->startS)) {
        return makeError("the recordings do not overlap at the lag found", t.mb);
    }
    return ev;
}

Result<io::TrialEvents> autoEvents(const LoadedStreams& s, const io::Session& session,
                                   const BodyModel& model, const MovementDef& m,
                                   const io::TrialRef& t) {
    if (session.segmented) {
        return segmentedEvents(s, model, t);
    }
    io::TrialEvents ev;
    ev.source = "auto";
    const auto cluster = model.findCluster(m.mbCluster);
    const auto joint = model.findKinectIndex(m.kinectJoint);
    if (!cluster || !joint) {
        // Name the entry, what the model has instead, and the file the movement comes from.
        Error e;
        e.file = session.movements.empty() ? getDefaultMovementsPath()
                                           : session.folder + "/session.json";
        std::string names;
        if (!cluster) {
            for (const auto& c : model.clusters) {
                names += (names.empty() ? "" : ", ") + c.name;
            }
            e.expected = "movement " + m.id + ": an mb_cluster of the " + model.name + " model (" +
                         names + ")";
            e.found = "\"" + m.mbCluster + "\"";
        } else {
            for (const auto& n : model.kinectLabels) {
                names += (names.empty() ? "" : ", ") + n;
            }
            e.expected = "movement " + m.id + ": a kinect_joint of the " + model.name + " model (" +
                         names + ")";
            e.found = "\"" + m.kinectJoint + "\"";
        }
        return e;
    }
    auto mbEv = proposeEvents(times(s.mb), getRepresentativeMb(s, session, model, *cluster));
    if (!mbEv) {
        return withContext(mbEv.error(), t.mb, "event proposal");
    }
    ev.mb = *mbEv;
    for (size_t k = 0; k < s.kinect.size(); ++k) {
        auto kEv = proposeEvents(times(s.kinect[k]),
                                 getPointTrajectory(s.kinect[k], static_cast<size_t>(*joint)));
        if (!kEv) {
            return withContext(kEv.error(), t.kinect[k], "event proposal");
        }
        (k == 0 ? ev.kinect1 : ev.kinect2) = *kEv;
    }
    return ev;
}

// The Kinect events that follow the MB events by lag (t_kinect − t_mb), clamped to both
// recordings: where the lag would put a Kinect event outside its recording, the MB event and the
// Kinect event move in together, so that both windows still span the same instants. Returns the
// warning that names the clamp ("" when none was needed), or an error when no window is left.
Result<std::string> followByLag(EventPair& mb, double lag, const UniformStream& mbStream,
                                const UniformStream& kinect, EventPair& out) {
    const double start = std::max({mb.startS, kinect.t0 - lag, mbStream.t0});
    const double end = std::min({mb.endS, kinect.endTime() - lag, mbStream.endTime()});
    if (!(end > start)) {
        char buf[200];
        std::snprintf(buf, sizeof buf,
                      "the MB events %.3f … %.3f s moved by the lag of %.3f s to lie within the "
                      "Kinect recording (%.3f … %.3f s)",
                      mb.startS, mb.endS, lag, kinect.t0, kinect.endTime());
        Error e;
        e.expected = buf;
        e.found = "no common window";
        return e;
    }
    std::string warning;
    if (start != mb.startS || end != mb.endS) {
        char buf[260];
        std::snprintf(buf, sizeof buf,
                      "events clamped to the recordings: the lag of %.3f s put the Kinect events "
                      "at %.3f … %.3f s, outside its recording (%.3f … %.3f s); MB events %.3f … "
                      "%.3f s became %.3f … %.3f s",
                      lag, mb.startS + lag, mb.endS + lag, kinect.t0, kinect.endTime(), mb.startS,
                      mb.endS, start, end);
        warning = buf;
    }
    mb = {start, end};
    out = {std::clamp(start + lag, kinect.t0, kinect.endTime()),
           std::clamp(end + lag, kinect.t0, kinect.endTime())};
    return warning;
}

// The lag (s) that best aligns the speed of the MB representative point with that of the
// Kinect joint (both on 100 Hz grids starting at mbT0 and kT0), searched within ±2 s, refined by
// a parabola through the peak; nullopt without a clear peak (r < 0.5).
std::optional<double> refineLag(const std::vector<Vec3>& mb, double mbT0,
                                const std::vector<Vec3>& kinect, double kT0) {
    auto speed = [](const std::vector<Vec3>& p) {
        std::vector<double> v(p.size(), NAN);
        for (size_t k = 1; k + 1 < p.size(); ++k) {
            v[k] = (p[k + 1] - p[k - 1]).norm() * 50.0;
        }
        return v;
    };
    const std::vector<double> vm = speed(mb), vk = speed(kinect);
    const int base = static_cast<int>(std::lround((mbT0 - kT0) * 100.0));
    std::vector<double> rs;
    std::vector<int> lags;
    for (int l = -200; l <= 200; ++l) {
        std::vector<double> a, b;
        for (size_t i = 1; i + 1 < vm.size(); ++i) {
            const long j = static_cast<long>(i) + base + l;
            if (j >= 1 && j + 1 < static_cast<long>(vk.size())) {
                a.push_back(vm[i]);
                b.push_back(vk[static_cast<size_t>(j)]);
            }
        }
        lags.push_back(l);
        rs.push_back(a.size() > 100 ? calcPearson(a, b) : NAN);
    }
    size_t best = rs.size();
    for (size_t i = 0; i < rs.size(); ++i) {
        if (std::isfinite(rs[i]) && (best == rs.size() || rs[i] > rs[best])) {
            best = i;
        }
    }
    if (best == rs.size() || rs[best] < 0.5) {
        return std::nullopt;
    }
    double offset = 0.0;
    if (best > 0 && best + 1 < rs.size() && std::isfinite(rs[best - 1]) &&
        std::isfinite(rs[best + 1])) {
        const double den = rs[best - 1] - 2.0 * rs[best] + rs[best + 1];
        if (den < 0) {
            offset = 0.5 * (rs[best - 1] - rs[best + 1]) / den;
        }
    }
    // The Kinect sample j of MB sample i at lag l (samples): j = i + base + l.
    return (static_cast<double>(lags[best]) + offset) / 100.0;
}

// Kinect references of several samples pooled into one (METHODS.md §4.4): the mean TP and KS
// rotations (projected back onto SO(3)) and the mean two-point direction.
struct ReferencePool {
    std::vector<Mat3> tp, ks;
    Vec3 n = Vec3::Zero();
    void add(const StaticReference& r) {
        tp.push_back(r.R_tp);
        n += r.n;
        if (r.R_ks.allFinite()) {
            ks.push_back(r.R_ks);
        }
    }
    /// The pooled reference; invalid when nothing was added.
    [[nodiscard]] StaticReference mean() const {
        StaticReference r;
        if (tp.empty() || !(n.norm() > 1e-9)) {
            return r;
        }
        r.valid = true;
        r.n = n.normalized();
        r.R_tp = calcMeanRotation(tp);
        if (!ks.empty()) {
            r.R_ks = calcMeanRotation(ks);
        }
        return r;
    }
};

// The body swap's warning: its fixed words, between which the names go.
constexpr std::string_view kSwapWords[] = {"bodies ", " and ", " look swapped: map ",    " to ",
                                           " and ",   " to ",  " in session.json bodies"};

} // namespace

std::string formatBodySwapWarning(const BodySwap& s) {
    const std::string* parts[] = {&s.bodyA, &s.bodyB, &s.segmentA, &s.bodyB, &s.segmentB, &s.bodyA};
    std::string out(kSwapWords[0]);
    for (size_t i = 0; i < 6; ++i) {
        out += *parts[i];
        out += kSwapWords[i + 1];
    }
    return out;
}

std::optional<BodySwap> parseBodySwapWarning(const std::string& warning) {
    // The six names between the seven fixed words, in order.
    std::vector<std::string> names;
    if (warning.rfind(kSwapWords[0], 0) != 0) {
        return std::nullopt;
    }
    size_t at = kSwapWords[0].size();
    for (size_t i = 1; i < 7; ++i) {
        const size_t next = warning.find(kSwapWords[i], at);
        if (next == std::string::npos || next == at) {
            return std::nullopt;
        }
        names.push_back(warning.substr(at, next - at));
        at = next + kSwapWords[i].size();
    }
    if (at != warning.size() || names[1] != names[3] || names[0] != names[5]) {
        return std::nullopt;
    }
    return BodySwap{names[2], names[0], names[4], names[1]};
}

io::Session applyBodySwap(const io::Session& session, const BodySwap& s) {
    io::Session out = session;
    out.bodies[s.segmentA] = s.bodyB;
    out.bodies[s.segmentB] = s.bodyA;
    return out;
}

namespace {

// 6-DoF body references: each mapped segment's MB frames are its body's rotations times a
// constant alignment (static trial, else rest windows against markers or the Kinect TP frame),
// after the check that the body rides on the segment.
Status applyBodies(const io::Session& session, const BodyModel& model,
                   const PreparedSubject& subject, const LoadedStreams& streams,
                   const io::TrialRef& t, PreparedTrial& pt) {
    const size_t S = model.segments.size();
    const size_t kc = static_cast<size_t>(pt.chosenKinect);
    const UniformStream& ks = streams.kinect[kc];
    const UniformStream& bs = streams.bodies;
    std::vector<int> bodyOf(S, -1);
    for (size_t s = 0; s < S; ++s) {
        const auto it = session.bodies.find(model.segments[s].name);
        if (it == session.bodies.end()) {
            continue;
        }
        bodyOf[s] = findBody(streams.bodyLabels, it->second);
        if (bodyOf[s] < 0) {
            std::string names;
            for (const auto& l : streams.bodyLabels) {
                names += (names.empty() ? "" : ", ") + l;
            }
            return makeError("session.json bodies: segment " + model.segments[s].name +
                                 " names body \"" + it->second + "\", which " + t.mb +
                                 " does not have (its bodies: " + names + ")",
                             session.folder + "/session.json");
        }
    }
    for (const auto& [seg, body] : session.bodies) {
        if (!model.findSegment(seg)) {
            return makeError("session.json bodies: no segment \"" + seg + "\" in model " +
                                 model.name,
                             session.folder + "/session.json");
        }
    }
    auto bN = normalise(bs, pt.mbEvents, 0, bs.points, t.mb);
    if (!bN) {
        return withContext(bN.error(), t.mb, pt.key + " (marker-based events)");
    }
    const size_t kPoints = pt.kinectNorm.size() / 101;
    const BodyReport report = checkBodies(model, bodyOf, *bN, bs.points, pt.kinectNorm, kPoints);
    if (report.kinectToMb.valid) {
        pt.kinectToMb = report.kinectToMb;
    }
    // Two bodies that each ride on the other's segment: their labels are swapped. Said first,
    // as its own warning (the fix), before each body's evidence.
    for (const BodyCheck& c : report.checks) {
        for (const BodyCheck& o : report.checks) {
            if (!c.rides && !o.rides && c.segment < o.segment && c.closestSegment == o.segment &&
                o.closestSegment == c.segment) {
                const BodySwap swap{model.segments[static_cast<size_t>(c.segment)].name,
                                    streams.bodyLabels[static_cast<size_t>(c.body)],
                                    model.segments[static_cast<size_t>(o.segment)].name,
                                    streams.bodyLabels[static_cast<size_t>(o.body)]};
                pt.quality.warnings.insert(pt.quality.warnings.begin(),
                                           formatBodySwapWarning(swap));
            }
        }
    }
    for (const BodyCheck& c : report.checks) {
        if (c.rides) {
            continue;
        }
        const std::string& seg = model.segments[static_cast<size_t>(c.segment)].name;
        // The segment is n/a in this trial: quality.csv's unavailable_segments says why.
        if (static_cast<size_t>(c.segment) < pt.unavailable.size()) {
            pt.unavailable[static_cast<size_t>(c.segment)] =
                "body " + streams.bodyLabels[static_cast<size_t>(c.body)] + " does not ride on it";
        }
        char buf[400];
        std::snprintf(buf, sizeof buf,
                      "body %s does not ride on %s, the segment it is mapped to: it stays "
                      "%.2f m from the Kinect %s (median) but %.2f m from %s; %s is left out "
                      "(n/a) — check the bodies map in session.json",
                      streams.bodyLabels[static_cast<size_t>(c.body)].c_str(), seg.c_str(),
                      c.ownDistance, seg.c_str(), c.closestDistance,
                      model.segments[static_cast<size_t>(c.closestSegment)].name.c_str(),
                      seg.c_str());
        pt.quality.warnings.emplace_back(buf);
    }
    for (const BodyCheck& c : report.checks) {
        if (!c.rides) {
            bodyOf[static_cast<size_t>(c.segment)] = -1;
        }
    }
    // Rest windows: 0.5 s before the start event and after the end event (MB clock), with the
    // Kinect sample of the same instant through the events' linear map.
    const EventPair& me = pt.mbEvents;
    const EventPair& ke = pt.kinectEvents[kc];
    std::vector<size_t> restMb, restK;
    for (size_t i = 0; i < bs.samples; ++i) {
        const double tm = bs.timeAt(i);
        const bool inRest = (tm >= me.startS - 0.5 && tm <= me.startS + 1e-9) ||
                            (tm >= me.endS - 1e-9 && tm <= me.endS + 0.5);
        if (!inRest) {
            continue;
        }
        const double tk = mapThroughEvents(me, ke, tm);
        const long j = std::lround((tk - ks.t0) * 100.0);
        if (j >= 0 && j < static_cast<long>(ks.samples)) {
            restMb.push_back(i);
            restK.push_back(static_cast<size_t>(j));
        }
    }
    auto kinectSample = [&](size_t j) {
        return std::span<const Vec3>(ks.data.data() + j * ks.points, ks.points);
    };
    // Kinect references at rest, for the methods' alignment where there is no Kinect static.
    pt.restRef.assign(S, StaticReference{});
    if (!restK.empty() && pt.anchor != "static") {
        pt.anchor = "rest";
    }
    for (size_t s = 0; s < S && !restK.empty(); ++s) {
        ReferencePool pool;
        for (size_t j : restK) {
            const StaticReference r = makeStaticReference(model.segments[s], kinectSample(j));
            if (r.valid) {
                pool.add(r);
            }
        }
        pt.restRef[s] = pool.mean();
    }
    const size_t L = model.mbLabels.size();
    bool anchoredToKinect = false;
    for (size_t s = 0; s < S; ++s) {
        if (bodyOf[s] < 0) {
            if (session.bodies.count(model.segments[s].name) != 0) {
                for (size_t p = 0; p < 101; ++p) {
                    pt.mbFrames[p * S + s] = makeNanMatrix();
                    pt.mbFlags[p * S + s] |= kFlagInvalid;
                }
            }
            continue;
        }
        const size_t b = static_cast<size_t>(bodyOf[s]);
        Mat3 A = makeNanMatrix();
        if (session.referenceAnchor == "static" && s < subject.bodyAlign.size() &&
            subject.bodyAlign[s].allFinite()) {
            A = subject.bodyAlign[s];
        } else {
            std::vector<Mat3> body, markers, kinect;
            for (size_t r = 0; r < restMb.size(); ++r) {
                body.push_back(getBodyRotation(bs.data, bs.points, b, restMb[r]));
                std::vector<Vec3> pts(streams.mb.data.begin() + static_cast<long>(restMb[r] * L),
                                      streams.mb.data.begin() +
                                          static_cast<long>((restMb[r] + 1) * L));
                unsigned flags = 0;
                markers.push_back(calcThreePointFrame(model.segments[s].mb, pts, flags).R);
                flags = 0;
                kinect.push_back(
                    calcThreePointFrame(model.segments[s].kinect, kinectSample(restK[r]), flags).R);
            }
            A = calcBodyAlignment(body, markers);
            if (!A.allFinite() && report.kinectToMb.valid) {
                // The Kinect TP frame carried into the MB world by the body check's
                // registration W: R_body · A = W · R_tp at rest, so that joint angles compare
                // rotations of one world.
                for (Mat3& R : kinect) {
                    R = report.kinectToMb.R * R;
                }
                A = calcBodyAlignment(body, kinect);
                anchoredToKinect = anchoredToKinect || A.allFinite();
            }
        }
        for (size_t p = 0; p < 101; ++p) {
            const Mat3 R = getBodyRotation(*bN, bs.points, b, p);
            const bool ok = R.allFinite() && A.allFinite();
            pt.mbFrames[p * S + s] = ok ? Mat3(R * A) : makeNanMatrix();
            pt.mbFlags[p * S + s] = ok ? 0u : kFlagInvalid;
        }
    }
    pt.reference = anchoredToKinect ? "anchored to Kinect" : "bodies";
    return Ok{};
}

bool isExcluded(const io::Edits& edits, const std::string& subject, const std::string& key) {
    return std::find(edits.excludedSubjects.begin(), edits.excludedSubjects.end(), subject) !=
               edits.excludedSubjects.end() ||
           std::find(edits.excludedTrials.begin(), edits.excludedTrials.end(), key) !=
               edits.excludedTrials.end();
}

// reference_anchor "repetition_start" (a segmented session without a Kinect static trial):
// each segment's Kinect reference (METHODS.md §4.4, and KS's alignment) is pooled over the
// first 0.5 s (50 samples) of well-conditioned TP frames from the start of the repetition's
// overlap; an ill-conditioned one (TP's leg with a straight knee) is skipped and counted, never
// used. A segment without any is named in the warnings: its frames anchor on their first
// sample, as without a reference.
void anchorAtRepetitionStart(const BodyModel& model, const UniformStream& ks,
                             const EventPair& kinectEvents, PreparedTrial& pt) {
    constexpr size_t kAnchorSamples = 50;
    const size_t S = model.segments.size();
    pt.anchor = "repetition_start";
    pt.restRef.assign(S, StaticReference{});
    std::string none;
    for (size_t s = 0; s < S; ++s) {
        const SegmentDef& seg = model.segments[s];
        ReferencePool pool;
        for (size_t i = 0; i < ks.samples && pool.tp.size() < kAnchorSamples; ++i) {
            const double t = ks.timeAt(i);
            if (t < kinectEvents.startS - 1e-9 || t > kinectEvents.endS + 1e-9) {
                continue;
            }
            const std::span<const Vec3> joints(ks.data.data() + i * ks.points, ks.points);
            unsigned flags = 0;
            const StaticReference r = makeStaticReference(seg, joints, &flags);
            if (!r.valid) {
                continue;
            }
            if ((flags & kFlagIllConditioned) != 0) {
                ++pt.alignSamplesSkipped;
                continue;
            }
            pool.add(r);
        }
        pt.restRef[s] = pool.mean();
        if (!pt.restRef[s].valid) {
            none += (none.empty() ? "" : ", ") + seg.name;
        }
    }
    if (!none.empty()) {
        pt.quality.warnings.push_back(
            "no well-conditioned Kinect TP frame in the repetition to anchor " + none +
            " (repetition_start): their alignment anchors on their first sample");
    }
}

// A markerless tool's own joint angles (the trial's "angles" file, in the clock of its first
// markerless stream) at the 101 normalised times of that stream's events, mapped to KinFrame's
// joints and axes by resources/angles: joints × 3 × 101 degrees, NaN where the map has no
// coordinate; and a note naming the map.
Result<std::pair<std::vector<double>, std::string>>
normaliseExternalAngles(const std::string& path, const BodyModel& model, const EventPair& events) {
    auto table = io::readOpenSimStorage(path);
    if (!table) {
        return table.error();
    }
    auto map = io::findAngleMapFor(*table);
    if (!map) {
        return map.error();
    }
    auto plan = TimeNormalisation::make(table->times, events);
    if (!plan) {
        Error e = plan.error();
        e.file = path;
        return e;
    }
    const size_t J = model.joints.size();
    std::vector<double> out(J * 3 * 101, NAN);
    std::vector<double> column(table->rowCount()), norm(101);
    size_t mapped = 0;
    for (const io::AngleMapEntry& e : (*map)->entries) {
        const auto joint = model.findJoint(e.joint);
        if (!joint || table->findColumn(e.column) < 0) {
            continue;
        }
        for (size_t k = 0; k < column.size(); ++k) {
            column[k] = io::getMappedAngle(*table, e, k);
        }
        plan->evaluate(column, norm);
        std::copy(norm.begin(), norm.end(),
                  out.begin() +
                      static_cast<long>(
                          (static_cast<size_t>(*joint) * 3 + static_cast<size_t>(e.axis)) * 101));
        ++mapped;
    }
    return std::make_pair(std::move(out), "angles " + path + ": " + std::to_string(mapped) +
                                              " coordinates by the " + (*map)->id + " map (IK)");
}

Result<PreparedTrial>
prepareTrial(const io::Session& session, const io::Edits& edits, const BodyModel& model,
             const std::vector<MovementDef>& movements, const PreparedSubject& subject,
             int subjectIndex, const io::TrialRef& t, const ProcessingOptions& o, double& bytes) {
    PreparedTrial pt;
    pt.subject = subject.id;
    pt.subjectIndex = subjectIndex;
    pt.movement = t.movement;
    pt.repetition = t.repetition;
    pt.key = io::Session::makeTrialKey(subject.id, t);
    pt.truthPath = t.truth;
    for (size_t i = 0; i < movements.size(); ++i) {
        if (movements[i].id == t.movement) {
            pt.movementIndex = static_cast<int>(i);
        }
    }
    if (pt.movementIndex < 0) {
        return makeError(pt.key + ": unknown movement \"" + t.movement + "\"",
                         session.folder + "/session.json");
    }
    const MovementDef& mvGiven = movements[static_cast<size_t>(pt.movementIndex)];
    pt.excluded = isExcluded(edits, subject.id, pt.key);
    // Of two Kinects, only the representative joint until one is chosen: the other's other
    // joints are checked but never needed (unless full-rate streams are kept for display).
    const auto repJoint = model.findKinectIndex(mvGiven.kinectJoint);
    // (A segmented session's lag needs every joint of each.)
    const int onlyKinectJoint =
        !o.keepFullRate && !session.segmented && t.kinect.size() > 1 && repJoint
            ? static_cast<int>(*repJoint)
            : -1;
    auto streams = loadTrialStreams(session, model, t, o, pt.quality, bytes, onlyKinectJoint);
    if (!streams) {
        return streams.error();
    }
    const std::vector<bool>& present = streams->markersPresent;
    // Unavailable segments: the static trial's, and those whose markers this trial lacks (a
    // calibrated cluster's four, else the three-point definition's).
    const size_t S = model.segments.size();
    pt.unavailable.assign(S, "");
    for (size_t s = 0; s < S; ++s) {
        if (session.bodies.count(model.segments[s].name) != 0) {
            continue;
        }
        pt.unavailable[s] = s < subject.unavailable.size() ? subject.unavailable[s] : "";
        if (pt.unavailable[s].empty()) {
            pt.unavailable[s] = describeMissingMarkers(
                model, getSegmentMarkers(model, model.segments[s], subject.calibrated[s]), present);
        }
    }
    const MovementDef mv = findMovingSide(*streams, session, model, mvGiven, o, pt.quality);
    pt.repCluster = mv.mbCluster;
    pt.repKinectJoint = mv.kinectJoint;
    if (auto st = checkRepresentativeCluster(*streams, session, model, mv, pt.key, t.mb); !st) {
        return st.error();
    }
    // Events: the user's, else proposed (and marked auto).
    io::TrialEvents ev;
    const auto found = edits.events.find(pt.key);
    const bool complete = found != edits.events.end() && found->second.mb &&
                          (t.kinect.size() < 1 || found->second.kinect1) &&
                          (t.kinect.size() < 2 || found->second.kinect2);
    if (complete) {
        ev = found->second;
    } else {
        auto a = autoEvents(*streams, session, model, mv, t);
        if (!a) {
            return a.error();
        }
        ev = *a;
    }
    pt.eventsAuto = ev.source == "auto";
    pt.mbEvents = *ev.mb;
    pt.kinectEvents.push_back(*ev.kinect1);
    if (t.kinect.size() > 1) {
        pt.kinectEvents.push_back(*ev.kinect2);
    }
    // Choice of Kinect on the cropped streams (METHODS.md §7).
    const auto cluster = model.findCluster(mv.mbCluster);
    const auto joint = model.findKinectIndex(mv.kinectJoint);
    std::vector<std::vector<Vec3>> clusterMarkers;
    if (session.bodies.empty()) {
        for (int m : model.clusters[static_cast<size_t>(*cluster)].markers) {
            clusterMarkers.push_back(crop(getPointTrajectory(streams->mb, static_cast<size_t>(m)),
                                          streams->mb, pt.mbEvents));
        }
    } else {
        clusterMarkers.push_back(crop(getRepresentativeMb(*streams, session, model, *cluster),
                                      streams->mb, pt.mbEvents));
    }
    std::vector<std::vector<Vec3>> kinectJoints;
    for (size_t k = 0; k < streams->kinect.size(); ++k) {
        kinectJoints.push_back(
            crop(getPointTrajectory(streams->kinect[k], static_cast<size_t>(*joint)),
                 streams->kinect[k], pt.kinectEvents[k]));
    }
    const KinectChoice choice = chooseKinect(clusterMarkers, kinectJoints);
    pt.kinectCorrelation = choice.correlations;
    pt.chosenKinect = std::max(0, choice.chosen);
    if (auto c = edits.kinectChoice.find(pt.key); c != edits.kinectChoice.end()) {
        const int wanted = c->second == "kinect2" ? 1 : 0;
        if (wanted < static_cast<int>(streams->kinect.size())) {
            pt.choiceOverridden = wanted != pt.chosenKinect;
            pt.chosenKinect = wanted;
        }
    }
    if (auto st = completeKinect(*streams, static_cast<size_t>(pt.chosenKinect), o); !st) {
        return withContext(st.error(), t.kinect[static_cast<size_t>(pt.chosenKinect)], pt.key);
    }
    // The Kinect–MB lag (t_kinect − t_mb): from the events, or, for streams started together,
    // refined by cross-correlating the speeds of the representative points; auto Kinect events
    // then follow the MB events by that lag.
    {
        const size_t kc = static_cast<size_t>(pt.chosenKinect);
        const EventPair& ke = pt.kinectEvents[kc];
        pt.kinectLagS = 0.5 * ((ke.startS - pt.mbEvents.startS) + (ke.endS - pt.mbEvents.endS));
        if (session.streamsStartedTogether) {
            const auto lag =
                refineLag(getRepresentativeMb(*streams, session, model, *cluster), streams->mb.t0,
                          getPointTrajectory(streams->kinect[kc], static_cast<size_t>(*joint)),
                          streams->kinect[kc].t0);
            if (lag) {
                pt.kinectLagS = *lag;
                pt.lagRefined = true;
                if (pt.eventsAuto) {
                    if (auto w = followByLag(pt.mbEvents, *lag, streams->mb, streams->kinect[kc],
                                             pt.kinectEvents[kc]);
                        !w) {
                        return withContext(w.error(), t.kinect[kc], pt.key + " (Kinect events)");
                    } else if (!w->empty()) {
                        pt.quality.warnings.push_back(*w);
                    }
                }
            } else {
                pt.quality.warnings.push_back("lag refinement: no clear cross-correlation peak; "
                                              "the events' lag is kept");
            }
        }
    }
    // Does the synchronisation hold? The representative points at zero lag over the events.
    {
        const size_t kc = static_cast<size_t>(pt.chosenKinect);
        pt.syncR = calcSyncCorrelation(
            crop(getRepresentativeMb(*streams, session, model, *cluster), streams->mb, pt.mbEvents),
            crop(getPointTrajectory(streams->kinect[kc], static_cast<size_t>(*joint)),
                 streams->kinect[kc], pt.kinectEvents[kc]));
    }
    // Time normalisation of the metric positions.
    auto mbN =
        normalise(streams->mb, pt.mbEvents, 0, static_cast<size_t>(model.measuredCount), t.mb);
    if (!mbN) {
        return withContext(mbN.error(), t.mb, pt.key + " (marker-based events)");
    }
    const size_t L = model.mbLabels.size();
    const size_t M = static_cast<size_t>(model.measuredCount);
    // The normalised MB points are needed only to build the frames: not kept (memory).
    std::vector<Vec3> mbNorm(101 * L, Vec3::Constant(NAN));
    for (size_t p = 0; p < 101; ++p) {
        std::copy(mbN->begin() + static_cast<long>(p * M),
                  mbN->begin() + static_cast<long>((p + 1) * M),
                  mbNorm.begin() + static_cast<long>(p * L));
    }
    const size_t k = static_cast<size_t>(pt.chosenKinect);
    auto kN = normalise(streams->kinect[k], pt.kinectEvents[k], 0, streams->kinect[k].points,
                        t.kinect[k]);
    if (!kN) {
        return withContext(kN.error(), t.kinect[k], pt.key + " (Kinect events)");
    }
    pt.kinectNorm = std::move(*kN);
    if (!t.angles.empty()) {
        auto ik = normaliseExternalAngles(t.angles, model, pt.kinectEvents.front());
        if (!ik) {
            return withContext(ik.error(), t.angles, pt.key + " (its angles file)");
        }
        pt.ikAngles = std::move(ik->first);
        pt.quality.notes.push_back(ik->second);
    }
    // Marker-based frames: clusters for the limbs (static calibration), markers for the rest.
    pt.mbFrames.assign(101 * S, makeNanMatrix());
    pt.mbFlags.assign(101 * S, 0u);
    for (size_t p = 0; p < 101; ++p) {
        const std::span<Vec3> pts(mbNorm.data() + p * L, L);
        std::vector<ClusterPose> poses(S);
        for (size_t s = 0; s < S; ++s) {
            if (subject.calibrated[s]) {
                poses[s] = calcClusterPose(model, model.segments[s], subject.calibration[s], pts,
                                           o.clusterFit);
                rebuildLandmarks(subject.calibration[s], poses[s], pts);
            }
        }
        calcDerivedPoints(model, pts);
        for (size_t s = 0; s < S; ++s) {
            unsigned& flags = pt.mbFlags[p * S + s];
            if (!pt.unavailable[s].empty()) {
                flags |= kFlagInvalid; // never from other markers
            } else if (subject.calibrated[s]) {
                pt.mbFrames[p * S + s] = poses[s].valid ? poses[s].R : makeNanMatrix();
                flags |= poses[s].valid ? 0u : kFlagInvalid;
            } else {
                pt.mbFrames[p * S + s] = calcThreePointFrame(model.segments[s].mb, pts, flags).R;
            }
        }
    }
    // The two skeletons registered over the trial: the Kinect joints of the model's
    // registration pairs fitted rigidly onto the MB joint centres at every normalised sample.
    {
        const size_t kP = pt.kinectNorm.size() / 101;
        std::vector<Vec3> src, dst;
        for (size_t p = 0; p < 101; ++p) {
            for (const RegistrationPair& pr : model.registration) {
                src.push_back(pt.kinectNorm[p * kP + static_cast<size_t>(pr.kinect)]);
                dst.push_back(mbNorm[p * L + static_cast<size_t>(pr.mb)]);
            }
        }
        const RigidFit fit = calcRigidFit(src, dst);
        if (fit.valid) {
            pt.registrationRmsMm = fit.rms * 1000.0;
            pt.kinectToMb = fit; // the body check's replaces it (applyBodies)
            // A Kinect skeleton this far from the markers' joint centres is not the same body
            // in the same pose (a wrong pairing, a swapped or lost skeleton): "⚠ check".
            constexpr double kRegistrationWarnMm = 150.0;
            if (pt.registrationRmsMm > kRegistrationWarnMm) {
                char buf[200];
                std::snprintf(buf, sizeof buf,
                              "registration RMS %.0f mm (above %.0f mm): the Kinect skeleton does "
                              "not sit on the markers' joint centres",
                              pt.registrationRmsMm, kRegistrationWarnMm);
                pt.quality.warnings.emplace_back(buf);
            }
        }
    }
    if (k < subject.staticRef.size()) {
        pt.anchor = "static";
    } else if (session.referenceAnchor == "repetition_start" && session.bodies.empty()) {
        anchorAtRepetitionStart(model, streams->kinect[k], pt.kinectEvents[k], pt);
    }
    if (!session.bodies.empty()) {
        auto st = applyBodies(session, model, subject, *streams, t, pt);
        if (!st) {
            return st.error();
        }
    }
    if (o.keepFullRate) {
        pt.mbFull = std::move(streams->mb);
        pt.kinectFull = std::move(streams->kinect);
        pt.bodiesFull = std::move(streams->bodies);
        pt.bodyLabels = std::move(streams->bodyLabels);
    }
    return pt;
}

} // namespace

ProcessingOptions makeProcessingOptions(const io::Edits& edits) {
    ProcessingOptions o;
    o.filter = edits.settings.filter;
    o.mbWavelet = {edits.settings.wavelet, edits.settings.mbLevel};
    o.kinectWavelet = {edits.settings.wavelet, edits.settings.kinectLevel};
    o.clusterFit = edits.settings.clusterFit == "svd" ? ClusterFit::Svd : ClusterFit::Basis3;
    o.butterworthCutoffHz = edits.settings.butterworthCutoffHz;
    return o;
}

namespace {

// One preparation of a session: its static trials, then its trials group by group, the
// failures and the progress shared by the worker threads.
class SessionPreparation {
  public:
    SessionPreparation(const io::Session& session, const io::Edits& edits,
                       const ProcessingOptions& options, const ProgressFn& progress,
                       const std::atomic<bool>* cancel, SessionData& d, PreparationCache& cache)
        : m_session(session), m_edits(edits), m_options(options), m_progress(progress),
          m_cancel(cancel), m_d(d), m_cache(cache),
          m_arena(options.jobs > 0 ? options.jobs : tbb::this_task_arena::max_concurrency()),
          m_readAhead([this](size_t i) { return getTrialFiles(i); }) {
        for (size_t s = 0; s < session.subjects.size(); ++s) {
            for (const auto& t : session.subjects[s].trials) {
                m_trials.push_back({static_cast<int>(s), &t});
            }
        }
        // Progress counts the static trials that exist and the trials (a subject without a
        // static trial is prepared too, but not reported as one).
        for (const auto& ref : session.subjects) {
            m_total += hasStatic(ref) ? 1 : 0;
        }
        m_total += m_trials.size();
        m_subjectSignatures.resize(session.subjects.size());
        m_subjectOk.assign(session.subjects.size(), false);
        m_bytes.assign(session.subjects.size() + m_trials.size(), 0.0);
        m_prepared.resize(m_trials.size());
        d.subjects.resize(session.subjects.size());
    }

    [[nodiscard]] bool isCancelled() const { return m_cancel != nullptr && m_cancel->load(); }
    [[nodiscard]] const std::optional<Error>& getFirstError() const { return m_firstError; }

    /// Every subject's static trial (its calibration and Kinect references), in parallel.
    void prepareStatics() {
        m_arena.execute([&] {
            tbb::parallel_for(size_t(0), m_session.subjects.size(),
                              [&](size_t s) { prepareStatic(s); });
        });
    }

    /// The trials in groups prepared one after the other: all at once, or (byMovement) each
    /// movement's in the movements' order, then those of an unknown movement (which fail).
    [[nodiscard]] std::vector<std::vector<size_t>> groupTrials(bool byMovement) const {
        std::vector<std::vector<size_t>> groups(byMovement ? m_d.movements.size() + 1 : 1);
        for (size_t i = 0; i < m_trials.size(); ++i) {
            size_t g = 0;
            if (byMovement) {
                g = m_d.movements.size();
                for (size_t m = 0; m < m_d.movements.size(); ++m) {
                    if (m_d.movements[m].id == m_trials[i].trial->movement) {
                        g = m;
                    }
                }
            }
            groups[g].push_back(i);
        }
        return groups;
    }

    /// A group's trials, in parallel, their files read ahead.
    void prepareGroup(const std::vector<size_t>& group) {
        m_readAhead.start(group);
        m_arena.execute([&] {
            tbb::parallel_for(size_t(0), group.size(), [&](size_t gi) {
                if (!isCancelled()) {
                    m_readAhead.advance(group, gi);
                    prepareOne(group[gi]);
                }
            });
        });
    }

    /// The movement's data (every subject, the group's prepared trials in the session's order)
    /// handed to consume, then given back to their places.
    Status handOver(size_t g, const std::vector<size_t>& group, const MovementConsumer& consume) {
        SessionData part;
        part.session = m_session;
        part.model = m_d.model;
        part.movements = m_d.movements;
        part.options = m_options;
        part.subjects = m_d.subjects;
        std::vector<size_t> slots;
        for (size_t i : group) {
            if (m_prepared[i]) {
                slots.push_back(i);
                part.trials.push_back(std::move(*m_prepared[i]));
            }
        }
        if (auto st = consume(g, part); !st) {
            return st.error();
        }
        if (part.trials.size() != slots.size()) {
            throw std::logic_error("prepareSessionByMovement: consume removed trials");
        }
        for (size_t k = 0; k < slots.size(); ++k) {
            m_prepared[slots[k]] = std::move(part.trials[k]);
        }
        return Ok{};
    }

    /// The trials in the session's order, the counts and the signatures.
    void finish() {
        for (auto& p : m_prepared) {
            if (p) {
                m_d.trials.push_back(std::move(*p));
            }
        }
        m_d.commonSignature = m_cache.getCommonSignature();
        for (double b : m_bytes) {
            m_d.inputBytes += b;
        }
        m_d.cacheHits = m_cache.getHits();
        m_d.cacheMisses = m_cache.getMisses();
        std::sort(m_d.cacheWarnings.begin(), m_d.cacheWarnings.end());
        std::sort(m_d.failures.begin(), m_d.failures.end(),
                  [](const TrialFailure& a, const TrialFailure& b) { return a.key < b.key; });
        m_d.signature = signPreparedData(m_d);
    }

  private:
    struct TrialJob {
        int subject;
        const io::TrialRef* trial;
    };

    static bool hasStatic(const io::SubjectRef& ref) {
        return !ref.staticMb.empty() || !ref.staticKinect.empty();
    }

    void fail(const std::string& key, const Error& e) {
        m_d.failures.push_back({key, e});
        if (!m_firstError) {
            m_firstError = e;
        }
    }

    void prepareStatic(size_t s) {
        if (isCancelled()) {
            return;
        }
        const io::SubjectRef& ref = m_session.subjects[s];
        if (m_cache.enabled()) {
            m_subjectSignatures[s] = m_cache.signSubject(ref); // its files hashed once
        }
        bool fromCache = false;
        Result<PreparedSubject> ps = m_cache.through(
            m_cache.enabled() ? getSubjectCachePath(m_cache.getDir(), ref.id) : std::string(),
            m_subjectSignatures[s], decodePreparedSubject, encodePreparedSubject,
            [&] { return prepareSubject(ref, m_session, m_d.model, m_options, m_bytes[s]); },
            fromCache);
        std::lock_guard lock(m_mutex);
        if (ps) {
            ps->signature = m_subjectSignatures[s];
            m_d.subjects[s] = std::move(*ps);
            m_subjectOk[s] = true;
        } else {
            fail(ref.id + "/static", ps.error());
        }
        if (m_progress && hasStatic(ref)) {
            m_progress(++m_done, m_total, ref.id + "/static");
        }
    }

    void prepareOne(size_t i) {
        const TrialJob& job = m_trials[i];
        const auto subject = static_cast<size_t>(job.subject);
        const std::string key =
            io::Session::makeTrialKey(m_session.subjects[subject].id, *job.trial);
        if (!m_subjectOk[subject]) {
            std::lock_guard lock(m_mutex);
            m_d.failures.push_back({key, makeError("skipped: the subject's static trial failed")});
            return;
        }
        const std::string signature =
            m_cache.enabled()
                ? m_cache.signTrial(m_subjectSignatures[subject], *job.trial, key, m_edits)
                : std::string();
        bool fromCache = false;
        Result<PreparedTrial> pt = m_cache.through(
            m_cache.enabled() ? getTrialCachePath(m_cache.getDir(), key) : std::string(), signature,
            decodePreparedTrial, encodePreparedTrial,
            [&] {
                return prepareTrial(m_session, m_edits, m_d.model, m_d.movements,
                                    m_d.subjects[subject], job.subject, *job.trial, m_options,
                                    m_bytes[m_session.subjects.size() + i]);
            },
            fromCache);
        if (pt && fromCache) {
            // Exclusion and the subject's place in the session are not part of the signature:
            // they are applied here.
            pt->excluded = isExcluded(m_edits, pt->subject, pt->key);
            pt->subjectIndex = job.subject;
        }
        std::lock_guard lock(m_mutex);
        if (pt) {
            pt->signature = signature;
            m_prepared[i] = std::move(*pt);
        } else {
            fail(key, pt.error());
        }
        if (m_progress) {
            m_progress(++m_done, m_total, key);
        }
    }

    // A trial's files for the read-ahead: its cache file when there is one, else its
    // recordings.
    [[nodiscard]] std::vector<std::string> getTrialFiles(size_t i) const {
        const TrialJob& job = m_trials[i];
        if (m_cache.enabled()) {
            std::string cached = getTrialCachePath(
                m_cache.getDir(),
                io::Session::makeTrialKey(m_session.subjects[static_cast<size_t>(job.subject)].id,
                                          *job.trial));
            std::error_code ec;
            if (std::filesystem::exists(cached, ec)) {
                return {cached};
            }
        }
        std::vector<std::string> paths{job.trial->mb};
        paths.insert(paths.end(), job.trial->kinect.begin(), job.trial->kinect.end());
        return paths;
    }

    const io::Session& m_session;
    const io::Edits& m_edits;
    const ProcessingOptions& m_options;
    const ProgressFn& m_progress;
    const std::atomic<bool>* m_cancel;
    SessionData& m_d;
    PreparationCache& m_cache;
    tbb::task_arena m_arena;
    ReadAhead m_readAhead;
    std::vector<TrialJob> m_trials;
    size_t m_total = 0;
    std::atomic<size_t> m_done{0};
    std::mutex m_mutex;
    std::optional<Error> m_firstError;
    std::vector<std::string> m_subjectSignatures;
    std::vector<bool> m_subjectOk;
    std::vector<double> m_bytes; // subjects' static trials, then the trials
    std::vector<std::optional<PreparedTrial>> m_prepared;
};

// prepareSession, and prepareSessionByMovement when consume is set: the model and movements,
// the cache, every subject's static trial, then the trials (all at once, or movement by
// movement, each handed to consume), then the session's signature.
Result<SessionData> prepareParts(const io::Session& session, const io::Edits& edits,
                                 const ProcessingOptions& options, bool keepGoing,
                                 const MovementConsumer& consume, const ProgressFn& progress,
                                 const std::atomic<bool>* cancel) {
    SessionData d;
    d.session = session;
    d.options = options;
    auto model = loadBodyModel(getDefaultModelsDir(), session.model);
    if (!model) {
        return model.error();
    }
    d.model = std::move(*model);
    auto movements = loadMovements(getDefaultMovementsPath());
    if (!movements) {
        return movements.error();
    }
    d.movements = session.movements.empty() ? std::move(*movements) : session.movements;
    // A movement's joints and representative points must be the model's: a name it does not
    // have ("R_hipp") would otherwise leave the joint silently out of every table.
    for (const MovementDef& mv : d.movements) {
        for (const std::string& name : mv.joints) {
            if (!d.model.findJoint(name)) {
                std::string joints;
                for (const JointDef& j : d.model.joints) {
                    joints += (joints.empty() ? "" : ", ") + j.name;
                }
                return makeError("movement " + mv.id + ": \"" + name +
                                     "\" is no joint of the model " + session.model + " (" +
                                     joints + ")",
                                 session.folder + "/session.json");
            }
        }
    }
    PreparationCache cache(session, options, d.cacheWarnings);
    d.cacheDir = cache.getDir();
    SessionPreparation run(session, edits, options, progress, cancel, d, cache);

    run.prepareStatics();
    if (run.isCancelled()) {
        return makeError("cancelled");
    }
    if (run.getFirstError() && !keepGoing) {
        return *run.getFirstError();
    }
    const auto groups = run.groupTrials(static_cast<bool>(consume));
    for (size_t g = 0; g < groups.size(); ++g) {
        run.prepareGroup(groups[g]);
        if (run.isCancelled()) {
            return makeError("cancelled");
        }
        if (run.getFirstError() && !keepGoing) {
            return *run.getFirstError();
        }
        if (consume && g < d.movements.size()) {
            if (auto st = run.handOver(g, groups[g], consume); !st) {
                return st.error();
            }
        }
    }
    run.finish();
    return d;
}

} // namespace

Result<SessionData> prepareSession(const io::Session& session, const io::Edits& edits,
                                   const ProcessingOptions& options, bool keepGoing,
                                   const ProgressFn& progress, const std::atomic<bool>* cancel) {
    return prepareParts(session, edits, options, keepGoing, {}, progress, cancel);
}

Result<SessionData> prepareSessionByMovement(const io::Session& session, const io::Edits& edits,
                                             const ProcessingOptions& options, bool keepGoing,
                                             const MovementConsumer& consume,
                                             const ProgressFn& progress,
                                             const std::atomic<bool>* cancel) {
    if (!consume) {
        throw std::logic_error("prepareSessionByMovement: no consumer");
    }
    return prepareParts(session, edits, options, keepGoing, consume, progress, cancel);
}

std::string signPreparedData(const SessionData& d) {
    if (d.commonSignature.empty()) {
        return {};
    }
    Signature whole;
    whole.add(d.commonSignature);
    for (const PreparedSubject& s : d.subjects) {
        whole.add(s.signature.empty() ? std::string("failed") : s.signature);
    }
    for (const PreparedTrial& t : d.trials) {
        if (t.signature.empty()) {
            return {};
        }
        // Exclusion and the subject's index are applied after the cache: part of this key.
        whole.add(t.signature);
        whole.add(static_cast<int64_t>(t.excluded)).add(static_cast<int64_t>(t.subjectIndex));
    }
    for (const TrialFailure& f : d.failures) {
        whole.add(f.key);
    }
    return whole.getHex();
}

Result<io::TrialEvents> proposeTrialEvents(const io::Session& session, const BodyModel& model,
                                           const std::vector<MovementDef>& movements,
                                           const std::string& subject, const io::TrialRef& trial,
                                           const ProcessingOptions& options) {
    const auto mv = findMovement(movements, trial.movement);
    if (!mv) {
        return makeError(subject + ": unknown movement \"" + trial.movement + "\"");
    }
    TrialQuality q;
    double bytes = 0;
    // The events need only the representative Kinect joint (a segmented session's lag: all).
    const auto repJoint = model.findKinectIndex(mv->kinectJoint);
    auto streams =
        loadTrialStreams(session, model, trial, options, q, bytes,
                         repJoint && !session.segmented ? static_cast<int>(*repJoint) : -1);
    if (!streams) {
        return streams.error();
    }
    const MovementDef side = findMovingSide(*streams, session, model, *mv, options, q);
    if (auto st = checkRepresentativeCluster(*streams, session, model, side,
                                             io::Session::makeTrialKey(subject, trial), trial.mb);
        !st) {
        return st.error();
    }
    return autoEvents(*streams, session, model, side, trial);
}

std::string describeUnavailableSegments(const BodyModel& model, const PreparedTrial& t) {
    std::string out;
    for (size_t s = 0; s < t.unavailable.size() && s < model.segments.size(); ++s) {
        if (!t.unavailable[s].empty()) {
            out += (out.empty() ? "" : "; ") + model.segments[s].name + ": " + t.unavailable[s];
        }
    }
    return out;
}

Result<PreparedTrial> prepareDisplayTrial(const SessionData& d, size_t trial,
                                          const io::Edits& edits) {
    if (trial >= d.trials.size()) {
        return makeError("no trial " + std::to_string(trial));
    }
    const PreparedTrial& t = d.trials[trial];
    const auto si = static_cast<size_t>(t.subjectIndex);
    if (si >= d.subjects.size()) {
        return makeError(t.key + ": its subject is not prepared");
    }
    const io::Session one =
        d.session.selectTrials([&t](const std::string& k) { return k == t.key; });
    if (one.subjects.empty()) {
        return makeError(t.key + ": not in the session", d.session.folder + "/session.json");
    }
    ProcessingOptions o = d.options;
    o.keepFullRate = true;
    o.useCache = false;
    double bytes = 0;
    auto full = prepareTrial(d.session, edits, d.model, d.movements, d.subjects[si], t.subjectIndex,
                             one.subjects.front().trials.front(), o, bytes);
    if (full) {
        full->subjectIndex = t.subjectIndex;
    }
    return full;
}

SessionData mergePreparedTrials(const SessionData& d, const std::vector<std::string>& keys,
                                SessionData* part, const std::vector<TrialFailure>& failed) {
    auto inPart = [&keys](const std::string& key) {
        return std::find(keys.begin(), keys.end(), key) != keys.end();
    };
    SessionData copy = d;
    std::erase_if(copy.failures, [&](const TrialFailure& f) { return inPart(f.key); });
    std::vector<TrialFailure> now = failed;
    if (part != nullptr) {
        now.insert(now.end(), part->failures.begin(), part->failures.end());
    }
    for (const auto& f : now) {
        std::erase_if(copy.trials, [&](const PreparedTrial& t) { return t.key == f.key; });
        copy.failures.push_back(f);
    }
    if (part != nullptr) {
        for (auto& pt : part->trials) {
            bool replaced = false;
            for (auto& old : copy.trials) {
                if (old.key == pt.key) {
                    const int subjectIndex = old.subjectIndex;
                    old = std::move(pt);
                    old.subjectIndex = subjectIndex;
                    replaced = true;
                    break;
                }
            }
            if (!replaced) {
                // A trial that had failed before and now prepares: its subject in the data.
                for (size_t s = 0; s < copy.subjects.size(); ++s) {
                    if (copy.subjects[s].id == pt.subject) {
                        pt.subjectIndex = static_cast<int>(s);
                        copy.trials.push_back(std::move(pt));
                        break;
                    }
                }
            }
        }
    }
    copy.signature = signPreparedData(copy);
    return copy;
}

} // namespace kinframe::pipeline
