#include "bodies.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace kinframe::pipeline::detail {

int findBody(const std::vector<std::string>& labels, const std::string& name) {
    for (size_t i = 0; i < labels.size(); ++i) {
        if (labels[i] == name) {
            return static_cast<int>(i);
        }
    }
    if (!name.empty() && std::all_of(name.begin(), name.end(), ::isdigit) && name.size() < 6) {
        const int i = std::stoi(name);
        return i < static_cast<int>(labels.size()) ? i : -1;
    }
    return -1;
}

Vec3 getBodyOrigin(const std::vector<Vec3>& data, size_t points, size_t b, size_t k) {
    return data[k * points + 4 * b];
}

Mat3 getBodyRotation(const std::vector<Vec3>& data, size_t points, size_t b, size_t k) {
    Mat3 R;
    for (size_t c = 0; c < 3; ++c) {
        R.col(static_cast<long>(c)) = data[k * points + 4 * b + 1 + c];
    }
    if (!R.allFinite() || std::abs(R.determinant()) < 0.5) {
        return makeNanMatrix();
    }
    return projectToRotation(R);
}

int findClusterBody(const BodyModel& model, const io::Session& session,
                    const std::vector<std::string>& labels, int cluster) {
    for (const SegmentDef& seg : model.segments) {
        const auto it = session.bodies.find(seg.name);
        if (seg.cluster == cluster && it != session.bodies.end()) {
            if (const int b = findBody(labels, it->second); b >= 0) {
                return b;
            }
        }
    }
    return -1;
}

std::vector<Vec3> getBodyOriginTrajectory(const UniformStream& s, size_t b) {
    std::vector<Vec3> t(s.samples);
    for (size_t k = 0; k < t.size(); ++k) {
        t[k] = getBodyOrigin(s.data, s.points, b, k);
    }
    return t;
}

Mat3 calcBodyAlignment(const std::vector<Mat3>& body, const std::vector<Mat3>& anchor) {
    Mat3 sum = Mat3::Zero();
    int n = 0;
    for (size_t i = 0; i < body.size() && i < anchor.size(); ++i) {
        if (body[i].allFinite() && anchor[i].allFinite()) {
            sum += body[i].transpose() * anchor[i];
            ++n;
        }
    }
    return n == 0 ? makeNanMatrix() : projectToRotation(sum / n);
}

namespace {

double median(std::vector<double> v) {
    v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); }),
            v.end());
    if (v.empty()) {
        return NAN;
    }
    std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
    return v[v.size() / 2];
}

// Median angle (degrees) between the segment's Kinect bone direction, carried into the MB world
// and into the body's frame, and its mean direction over the 101 samples.
double calcBoneSpread(const SegmentDef& seg, int body, const RigidFit& fit,
                      const std::vector<Vec3>& bodyNorm, size_t bodyPoints,
                      const std::vector<Vec3>& kinectNorm, size_t kinectPoints) {
    std::vector<Vec3> local;
    Vec3 mean = Vec3::Zero();
    for (size_t p = 0; p < 101; ++p) {
        const Vec3 n = calcTwoPointDirection(
            seg, std::span<const Vec3>(kinectNorm.data() + p * kinectPoints, kinectPoints));
        const Mat3 R = getBodyRotation(bodyNorm, bodyPoints, static_cast<size_t>(body), p);
        if (n.allFinite() && R.allFinite()) {
            local.push_back(R.transpose() * fit.R * n);
            mean += local.back();
        }
    }
    if (local.empty() || mean.norm() < 1e-9) {
        return NAN;
    }
    mean.normalize();
    std::vector<double> angles;
    for (const Vec3& v : local) {
        angles.push_back(std::acos(std::clamp(v.dot(mean), -1.0, 1.0)) * 180.0 / M_PI);
    }
    return median(angles);
}

} // namespace

BodyReport checkBodies(const BodyModel& model, const std::vector<int>& bodyOfSegment,
                       const std::vector<Vec3>& bodyNorm, size_t bodyPoints,
                       const std::vector<Vec3>& kinectNorm, size_t kinectPoints) {
    constexpr size_t P = 101;
    const size_t S = model.segments.size();
    auto centre = [&](size_t s, size_t p) {
        const ThreePointDef& d = model.segments[s].kinect;
        return Vec3(0.5 * (kinectNorm[p * kinectPoints + static_cast<size_t>(d.ends[0])] +
                           kinectNorm[p * kinectPoints + static_cast<size_t>(d.ends[1])]));
    };
    BodyReport report;
    std::vector<size_t> mapped;
    for (size_t s = 0; s < S; ++s) {
        if (bodyOfSegment[s] >= 0) {
            mapped.push_back(s);
        }
    }
    if (mapped.empty()) {
        return report;
    }
    // Robust registration: fit, leave out the worst body while it fits clearly worse than the
    // others, refit.
    std::vector<bool> used(mapped.size(), true);
    std::vector<double> residual(mapped.size(), NAN);
    RigidFit fit;
    for (size_t round = 0; round <= mapped.size() / 2; ++round) {
        std::vector<Vec3> src, dst;
        for (size_t i = 0; i < mapped.size(); ++i) {
            if (!used[i]) {
                continue;
            }
            for (size_t p = 0; p < P; ++p) {
                src.push_back(centre(mapped[i], p));
                dst.push_back(getBodyOrigin(bodyNorm, bodyPoints,
                                            static_cast<size_t>(bodyOfSegment[mapped[i]]), p));
            }
        }
        fit = calcRigidFit(src, dst);
        if (!fit.valid) {
            return report;
        }
        for (size_t i = 0; i < mapped.size(); ++i) {
            std::vector<double> d(P);
            for (size_t p = 0; p < P; ++p) {
                d[p] = (fit.R * centre(mapped[i], p) + fit.t -
                        getBodyOrigin(bodyNorm, bodyPoints,
                                      static_cast<size_t>(bodyOfSegment[mapped[i]]), p))
                           .norm();
            }
            residual[i] = median(d);
        }
        std::vector<double> kept;
        size_t worst = mapped.size();
        for (size_t i = 0; i < mapped.size(); ++i) {
            if (used[i]) {
                kept.push_back(residual[i]);
                if (worst == mapped.size() || residual[i] > residual[worst]) {
                    worst = i;
                }
            }
        }
        if (kept.size() < 4 || worst == mapped.size() ||
            !(residual[worst] > 0.15 && residual[worst] > 2.0 * median(kept))) {
            break;
        }
        used[worst] = false;
    }
    report.kinectToMb = fit;
    for (size_t i = 0; i < mapped.size(); ++i) {
        BodyCheck c;
        c.segment = static_cast<int>(mapped[i]);
        c.body = bodyOfSegment[mapped[i]];
        c.ownDistance = residual[i];
        c.closestDistance = INFINITY;
        for (size_t s = 0; s < S; ++s) {
            std::vector<double> d(P);
            for (size_t p = 0; p < P; ++p) {
                d[p] = (fit.R * centre(s, p) + fit.t -
                        getBodyOrigin(bodyNorm, bodyPoints, static_cast<size_t>(c.body), p))
                           .norm();
            }
            const double m = median(d);
            if (m < c.closestDistance) {
                c.closestDistance = m;
                c.closestSegment = static_cast<int>(s);
            }
        }
        // Second evidence, from the rotations: a body riding on a segment sees that segment's
        // bone (the Kinect n, in the MB world) in a fixed direction of its own frame.
        c.ownSpread = calcBoneSpread(model.segments[mapped[i]], c.body, fit, bodyNorm, bodyPoints,
                                     kinectNorm, kinectPoints);
        c.closestSpread =
            calcBoneSpread(model.segments[static_cast<size_t>(c.closestSegment)], c.body, fit,
                           bodyNorm, bodyPoints, kinectNorm, kinectPoints);
        const bool elsewhere = c.ownDistance > 0.15 && c.closestSegment != c.segment;
        c.rides =
            !(elsewhere &&
              (c.closestDistance < 0.6 * c.ownDistance ||
               (c.closestDistance < 0.8 * c.ownDistance && c.closestSpread < 0.8 * c.ownSpread)));
        report.checks.push_back(c);
    }
    return report;
}

} // namespace kinframe::pipeline::detail
