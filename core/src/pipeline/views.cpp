// What the panels show (views.h).

#include "kinframe/pipeline/views.h"

#include "kinframe/io/skeleton.h"

#include "bodies.h"

#include "kinframe/signal/sync.h"

namespace kinframe::pipeline {

std::vector<size_t> selectScopeTrials(const SessionData& d, size_t trial, Scope scope) {
    std::vector<size_t> out;
    if (trial >= d.trials.size()) {
        return out;
    }
    const PreparedTrial& t = d.trials[trial];
    for (size_t i = 0; i < d.trials.size(); ++i) {
        const PreparedTrial& o = d.trials[i];
        const bool inScope = scope == Scope::Trial ? i == trial
                             : scope == Scope::Subject
                                 ? o.subject == t.subject && o.movement == t.movement
                                 : o.movement == t.movement;
        if (inScope && (scope == Scope::Trial || !o.excluded)) {
            out.push_back(i);
        }
    }
    return out;
}

MeanSdCurve calcScopeCurve(std::span<const std::vector<double>* const> perTrial, int joint,
                           int axis) {
    return calcScopeCurveAt(perTrial,
                            (static_cast<size_t>(joint) * 3 + static_cast<size_t>(axis)) * 101);
}

MeanSdCurve calcScopeCurveAt(std::span<const std::vector<double>* const> perTrial, size_t off) {
    constexpr size_t kP = 101;
    std::vector<std::vector<double>> curves;
    for (const auto* a : perTrial) {
        if (a != nullptr && a->size() >= off + kP) {
            curves.emplace_back(a->begin() + static_cast<long>(off),
                                a->begin() + static_cast<long>(off + kP));
        }
    }
    MeanSdCurve m = calcMeanSd(curves);
    if (curves.size() < 2) {
        m.sd.clear();
    }
    return m;
}

namespace {

SyncTrace makeTrace(const std::string& stream, const std::string& point, const UniformStream& s,
                    const std::vector<Vec3>& p, const EventPair& events) {
    SyncTrace out;
    out.stream = stream;
    out.point = point;
    const int axis = findLargestRangeAxis(p);
    for (size_t k = 0; k < p.size(); ++k) {
        out.t.push_back(s.timeAt(k));
        out.v.push_back(p[k][axis]);
    }
    out.startS = events.startS;
    out.endS = events.endS;
    return out;
}

} // namespace

std::vector<SyncTrace> makeSyncTraces(const SessionData& d, size_t trial) {
    std::vector<SyncTrace> out;
    if (trial >= d.trials.size()) {
        return out;
    }
    const PreparedTrial& t = d.trials[trial];
    MovementDef mv = d.movements[static_cast<size_t>(t.movementIndex)];
    if (!t.repCluster.empty()) { // the side that moved in this trial
        mv.mbCluster = t.repCluster;
        mv.kinectJoint = t.repKinectJoint;
    }
    const auto cluster = d.model.findCluster(mv.mbCluster);
    // A cluster whose segment is tracked by a body: the body's origin stands for it, found as
    // event proposal finds it.
    const int body =
        cluster ? detail::findClusterBody(d.model, d.session, t.bodyLabels, *cluster) : -1;
    if (body >= 0 && t.bodiesFull.samples > 0) {
        out.push_back(makeTrace(
            "mb", t.bodyLabels[static_cast<size_t>(body)] + " body", t.bodiesFull,
            detail::getBodyOriginTrajectory(t.bodiesFull, static_cast<size_t>(body)), t.mbEvents));
    } else if (cluster && t.mbFull.samples > 0) {
        out.push_back(makeTrace(
            "mb", mv.mbCluster, t.mbFull,
            calcCentroidTrajectory(t.mbFull, d.model.clusters[static_cast<size_t>(*cluster)]),
            t.mbEvents));
    }
    for (auto& trace : out) {
        trace.device = "MB";
    }
    if (const auto joint = d.model.findKinectIndex(mv.kinectJoint)) {
        const std::string device = io::getTrackerDeviceName(d.session.tracker);
        for (size_t k = 0; k < t.kinectFull.size() && k < t.kinectEvents.size(); ++k) {
            out.push_back(
                makeTrace("kinect" + std::to_string(k + 1), mv.kinectJoint, t.kinectFull[k],
                          getPointTrajectory(t.kinectFull[k], static_cast<size_t>(*joint)),
                          t.kinectEvents[k]));
            out.back().device = device + " " + std::to_string(k + 1);
        }
    }
    return out;
}

} // namespace kinframe::pipeline
