#include "kinframe/model/cluster.h"

#include "kinframe/geometry/fit.h"

#include <limits>

namespace kinframe {

Mat3 calcClusterBasis(const Vec3& r1, const Vec3& r2, const Vec3& r3) {
    const auto u1 = findUnit(r2 - r1);
    if (!u1) {
        return makeNanMatrix();
    }
    const auto u2 = findUnit((r3 - r1).cross(*u1));
    if (!u2) {
        return makeNanMatrix();
    }
    Mat3 U;
    U.col(0) = *u1;
    U.col(1) = *u2;
    U.col(2) = u1->cross(*u2);
    return U;
}

namespace {
const Vec3& at(std::span<const Vec3> p, int i) {
    return p[static_cast<size_t>(i)];
}
} // namespace

Result<ClusterCalibration> calibrateCluster(const BodyModel& model, const SegmentDef& segment,
                                            std::span<const std::vector<Vec3>> staticPoints,
                                            std::span<const Mat3> R_segment) {
    if (segment.cluster < 0) {
        return makeError("segment " + segment.name + " has no cluster");
    }
    const ClusterDef& c = model.clusters[static_cast<size_t>(segment.cluster)];
    ClusterCalibration cal;
    cal.landmarkIndices = segment.landmarks;
    cal.landmarksLocal.assign(segment.landmarks.size(), Vec3::Zero());
    cal.markersLocal.fill(Vec3::Zero()); // Eigen does not zero-initialise
    std::vector<Mat3> Ui;
    for (size_t k = 0; k < staticPoints.size() && k < R_segment.size(); ++k) {
        const std::span<const Vec3> p(staticPoints[k]);
        bool ok = R_segment[k].allFinite();
        for (int m : c.markers) {
            ok = ok && at(p, m).allFinite();
        }
        for (int l : segment.landmarks) {
            ok = ok && at(p, l).allFinite();
        }
        if (!ok) {
            continue;
        }
        const Vec3& r1 = at(p, c.markers[0]);
        const Mat3 U = calcClusterBasis(r1, at(p, c.markers[1]), at(p, c.markers[2]));
        if (!U.allFinite()) {
            continue;
        }
        Ui.push_back(R_segment[k].transpose() * U);
        for (size_t j = 0; j < 4; ++j) {
            cal.markersLocal[j] += U.transpose() * (at(p, c.markers[j]) - r1);
        }
        for (size_t j = 0; j < segment.landmarks.size(); ++j) {
            cal.landmarksLocal[j] += U.transpose() * (at(p, segment.landmarks[j]) - r1);
        }
    }
    if (Ui.empty()) {
        return makeError("static trial: no sample with all markers of cluster " + c.name +
                         " and a valid " + segment.name + " frame");
    }
    const double n = static_cast<double>(Ui.size());
    // (deviation, METHODS.md §5) the mean of rotations is projected back onto SO(3).
    cal.U_i = calcMeanRotation(Ui);
    for (auto& v : cal.markersLocal) {
        v /= n;
    }
    for (auto& v : cal.landmarksLocal) {
        v /= n;
    }
    cal.samplesUsed = static_cast<int>(Ui.size());
    return cal;
}

ClusterPose calcClusterPose(const BodyModel& model, const SegmentDef& segment,
                            const ClusterCalibration& cal, std::span<const Vec3> points,
                            ClusterFit fit) {
    ClusterPose pose;
    const ClusterDef& c = model.clusters[static_cast<size_t>(segment.cluster)];
    if (fit == ClusterFit::Basis3) {
        const Vec3& r1 = at(points, c.markers[0]);
        const Mat3 U = calcClusterBasis(r1, at(points, c.markers[1]), at(points, c.markers[2]));
        if (!U.allFinite() || !r1.allFinite()) {
            pose.R = makeNanMatrix();
            return pose;
        }
        pose.U = U;
        pose.r1 = r1;
    } else {
        std::array<Vec3, 4> current{};
        for (size_t j = 0; j < 4; ++j) {
            current[j] = at(points, c.markers[j]);
        }
        const RigidFit f = calcRigidFit(cal.markersLocal, current);
        if (!f.valid) {
            pose.R = makeNanMatrix();
            return pose;
        }
        pose.U = f.R;
        pose.r1 = f.t;
    }
    pose.R = pose.U * cal.U_i.transpose(); // R_i = U U_iᵀ
    pose.valid = true;
    return pose;
}

void rebuildLandmarks(const ClusterCalibration& cal, const ClusterPose& pose,
                      std::span<Vec3> points) {
    if (!pose.valid) {
        return;
    }
    for (size_t j = 0; j < cal.landmarkIndices.size(); ++j) {
        points[static_cast<size_t>(cal.landmarkIndices[j])] =
            pose.r1 + pose.U * cal.landmarksLocal[j];
    }
}

} // namespace kinframe
