#include "kinframe/pipeline/session_data.h"

#include "streams.h"

#include "kinframe/io/recording.h"

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <cmath>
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
        return makeError("subject " + ref.id +
                             " has no static trial; cluster calibration needs one",
                         session.folder + "/session.json");
    }
    auto rec = io::readRecording(ref.staticMb);
    if (!rec) {
        return rec.error();
    }
    bytes += static_cast<double>(std::filesystem::file_size(ref.staticMb));
    TrialQuality q;
    applySessionRate(*rec, session, "mb", q);
    auto mb = prepareMb(*rec, model, session.markerMap, true, o, q);
    if (!mb) {
        return withContext(mb.error(), ref.staticMb, "static trial of " + ref.id);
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
        if (seg.cluster < 0) {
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
        const std::span<const Vec3> first(ks->data.data(), 25);
        std::vector<StaticReference> refs;
        for (const SegmentDef& seg : model.segments) {
            refs.push_back(makeStaticReference(seg, first));
        }
        ps.staticRef.push_back(refs);
        ps.staticKinectFirst.emplace_back(first.begin(), first.end());
    }
    return ps;
}

struct LoadedStreams {
    UniformStream mb;
    std::vector<UniformStream> kinect;
};

Result<LoadedStreams> loadTrialStreams(const io::Session& session, const BodyModel& model,
                                       const io::TrialRef& t, const ProcessingOptions& o,
                                       TrialQuality& q, double& bytes) {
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
    auto mb = prepareMb(*rec, model, session.markerMap, false, o, q);
    if (!mb) {
        return mb.error();
    }
    out.mb = std::move(*mb);
    for (const auto& kpath : t.kinect) {
        auto ks = loadKinect(kpath, session, o, q, bytes);
        if (!ks) {
            return ks.error();
        }
        out.kinect.push_back(std::move(*ks));
    }
    return out;
}

Result<io::TrialEvents> autoEvents(const LoadedStreams& s, const BodyModel& model,
                                   const MovementDef& m, const io::TrialRef& t) {
    io::TrialEvents ev;
    ev.source = "auto";
    const auto cluster = model.findCluster(m.mbCluster);
    const auto joint = model.findKinectIndex(m.kinectJoint);
    if (!cluster || !joint) {
        return makeError("movement " + m.id + ": unknown representative cluster or joint");
    }
    auto mbEv = proposeEvents(
        times(s.mb), calcCentroidTrajectory(s.mb, model.clusters[static_cast<size_t>(*cluster)]));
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
    const MovementDef& mv = movements[static_cast<size_t>(pt.movementIndex)];
    for (const auto& ex : edits.excludedSubjects) {
        pt.excluded = pt.excluded || ex == subject.id;
    }
    for (const auto& ex : edits.excludedTrials) {
        pt.excluded = pt.excluded || ex == pt.key;
    }
    auto streams = loadTrialStreams(session, model, t, o, pt.quality, bytes);
    if (!streams) {
        return streams.error();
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
        auto a = autoEvents(*streams, model, mv, t);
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
    for (int m : model.clusters[static_cast<size_t>(*cluster)].markers) {
        clusterMarkers.push_back(crop(getPointTrajectory(streams->mb, static_cast<size_t>(m)),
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
    auto kN = normalise(streams->kinect[k], pt.kinectEvents[k], 0, 25, t.kinect[k]);
    if (!kN) {
        return withContext(kN.error(), t.kinect[k], pt.key + " (Kinect events)");
    }
    pt.kinectNorm = std::move(*kN);
    // Marker-based frames: clusters for the limbs (static calibration), markers for the rest.
    const size_t S = model.segments.size();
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
            if (subject.calibrated[s]) {
                pt.mbFrames[p * S + s] = poses[s].valid ? poses[s].R : makeNanMatrix();
                flags |= poses[s].valid ? 0u : kFlagInvalid;
            } else {
                pt.mbFrames[p * S + s] = calcThreePointFrame(model.segments[s].mb, pts, flags).R;
            }
        }
    }
    if (o.keepFullRate) {
        pt.mbFull = std::move(streams->mb);
        pt.kinectFull = std::move(streams->kinect);
    }
    return pt;
}

} // namespace

ProcessingOptions makeProcessingOptions(const io::Edits& edits) {
    ProcessingOptions o;
    o.filter = edits.settings.filter;
    return o;
}

Result<SessionData> prepareSession(const io::Session& session, const io::Edits& edits,
                                   const ProcessingOptions& options, bool keepGoing,
                                   const ProgressFn& progress, const std::atomic<bool>* cancel) {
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
    d.movements = std::move(*movements);

    struct Job {
        int subject;
        const io::TrialRef* trial; // null: the subject's static trial
    };
    std::vector<Job> staticJobs, trialJobs;
    for (size_t s = 0; s < session.subjects.size(); ++s) {
        staticJobs.push_back({static_cast<int>(s), nullptr});
        for (const auto& t : session.subjects[s].trials) {
            trialJobs.push_back({static_cast<int>(s), &t});
        }
    }
    const size_t total = staticJobs.size() + trialJobs.size();
    std::atomic<size_t> done{0};
    std::mutex mutex;
    std::optional<Error> firstError;
    const int threads = options.jobs > 0 ? options.jobs : tbb::this_task_arena::max_concurrency();
    tbb::task_arena arena(threads);
    d.subjects.resize(session.subjects.size());
    std::vector<bool> subjectOk(session.subjects.size(), false);
    std::vector<double> bytes(total, 0.0);
    auto cancelled = [&] { return cancel != nullptr && cancel->load(); };
    arena.execute([&] {
        tbb::parallel_for(size_t(0), staticJobs.size(), [&](size_t i) {
            if (cancelled()) {
                return;
            }
            const auto& ref = session.subjects[static_cast<size_t>(staticJobs[i].subject)];
            auto ps = prepareSubject(ref, session, d.model, options, bytes[i]);
            std::lock_guard lock(mutex);
            if (ps) {
                d.subjects[static_cast<size_t>(staticJobs[i].subject)] = std::move(*ps);
                subjectOk[static_cast<size_t>(staticJobs[i].subject)] = true;
            } else {
                d.failures.push_back({ref.id + "/static", ps.error()});
                if (!firstError) {
                    firstError = ps.error();
                }
            }
            if (progress) {
                progress(++done, total, ref.id + "/static");
            }
        });
    });
    if (cancelled()) {
        return makeError("cancelled");
    }
    if (firstError && !keepGoing) {
        return *firstError;
    }
    std::vector<std::optional<PreparedTrial>> prepared(trialJobs.size());
    arena.execute([&] {
        tbb::parallel_for(size_t(0), trialJobs.size(), [&](size_t i) {
            if (cancelled()) {
                return;
            }
            const Job& job = trialJobs[i];
            const auto& sref = session.subjects[static_cast<size_t>(job.subject)];
            const std::string key = io::Session::makeTrialKey(sref.id, *job.trial);
            if (!subjectOk[static_cast<size_t>(job.subject)]) {
                std::lock_guard lock(mutex);
                d.failures.push_back(
                    {key, makeError("skipped: the subject's static trial failed")});
                return;
            }
            auto pt = prepareTrial(session, edits, d.model, d.movements,
                                   d.subjects[static_cast<size_t>(job.subject)], job.subject,
                                   *job.trial, options, bytes[staticJobs.size() + i]);
            std::lock_guard lock(mutex);
            if (pt) {
                prepared[i] = std::move(*pt);
            } else {
                d.failures.push_back({key, pt.error()});
                if (!firstError) {
                    firstError = pt.error();
                }
            }
            if (progress) {
                progress(++done, total, key);
            }
        });
    });
    if (cancelled()) {
        return makeError("cancelled");
    }
    if (firstError && !keepGoing) {
        return *firstError;
    }
    for (auto& p : prepared) {
        if (p) {
            d.trials.push_back(std::move(*p));
        }
    }
    for (double b : bytes) {
        d.inputBytes += b;
    }
    std::sort(d.failures.begin(), d.failures.end(),
              [](const TrialFailure& a, const TrialFailure& b) { return a.key < b.key; });
    return d;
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
    auto streams = loadTrialStreams(session, model, trial, options, q, bytes);
    if (!streams) {
        return streams.error();
    }
    return autoEvents(*streams, model, *mv, trial);
}

} // namespace kinframe::pipeline
