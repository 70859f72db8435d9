#pragma once
// 6-DoF body references, internal to the pipeline (FORMATS.md Additions `bodies`,
// `reference_anchor`; README "A real recording"): body lookup, the constant rotation that
// aligns a body to its segment's anatomical frame, and the check that a body rides on the
// segment it is mapped to.

#include "kinframe/geometry/fit.h"
#include "kinframe/model/body_model.h"
#include "kinframe/pipeline/session_data.h"

#include <string>
#include <vector>

namespace kinframe::pipeline::detail {

/// Index of the body a session names (its label, else a 0-based index), or −1.
int findBody(const std::vector<std::string>& labels, const std::string& name);

/// Origin and rotation (projected onto SO(3)) of body b at sample k of a body stream (4 points
/// per body: origin, rotation columns); NaN where missing.
Vec3 getBodyOrigin(const std::vector<Vec3>& data, size_t points, size_t b, size_t k);
Mat3 getBodyRotation(const std::vector<Vec3>& data, size_t points, size_t b, size_t k);

/// The body standing for the segment of cluster (session `bodies`: the cluster's segment mapped
/// to a body among labels), or −1.
int findClusterBody(const BodyModel& model, const io::Session& session,
                    const std::vector<std::string>& labels, int cluster);
/// The origin trajectory of body b in a body stream.
std::vector<Vec3> getBodyOriginTrajectory(const UniformStream& s, size_t b);

/// The constant rotation A with R_body · A ≈ R_anchor over pairs of samples (the chordal mean
/// of R_bodyᵀ R_anchor); NaN without a finite pair.
Mat3 calcBodyAlignment(const std::vector<Mat3>& body, const std::vector<Mat3>& anchor);

/// Whether one mapped body rides on its segment.
struct BodyCheck {
    int segment = -1;
    int body = -1;
    double ownDistance = 0.0; // median distance (m) to the segment's Kinect centre
    int closestSegment = -1;  // the segment whose Kinect centre is nearest (median)
    double closestDistance = 0.0;
    double ownSpread = 0.0;     // median spread (°) of the own segment's bone in the body frame
    double closestSpread = 0.0; // the same for the closest segment's bone
    bool rides = true;
};

/// The check of every mapped body of a trial, and the rigid registration (Kinect camera → MB
/// world) it is made in.
struct BodyReport {
    std::vector<BodyCheck> checks;
    RigidFit kinectToMb;
};

/// Compares each mapped body's origin with the Kinect centre (mid of the two ends of the Kinect
/// three-point definition) of every segment over the 101 normalised samples, after a robust
/// rigid registration of the Kinect skeleton onto the bodies (the worst-fitting bodies are
/// left out of the fit, down to half of them). A body farther than 0.15 m (median) from its
/// own segment while another segment's centre is within 0.6 of that distance — or within 0.8
/// with that segment's bone also steadier in the body's frame (median spread under 0.8 of its
/// own's) — does not ride on it. bodyOfSegment: per segment the body index or −1; bodyNorm: 101 ×
/// 4B; kinectNorm: 101 × kinectPoints.
BodyReport checkBodies(const BodyModel& model, const std::vector<int>& bodyOfSegment,
                       const std::vector<Vec3>& bodyNorm, size_t bodyPoints,
                       const std::vector<Vec3>& kinectNorm, size_t kinectPoints);

} // namespace kinframe::pipeline::detail
