#pragma once
// Markerless trackers' joints on the simulated body (trackers.cpp).

#include "body.h"

#include <optional>
#include <string>
#include <vector>

namespace kinframe::sim {

/// One instant of a tracker's skeleton in body coordinates: each named joint's position (NaN
/// where the name is not one the simulator places) and, for a depth tracker, its orientation in
/// the Azure Kinect's axes.
struct TrackerFrame {
    std::vector<Vec3> points;
    std::vector<Mat3> rotations;
};

/// Places the joints called `names` (any tracker's spelling: "LShoulder", "LEFT_SHOULDER",
/// "SHOULDER_LEFT"): a depth tracker's (depth) at the joint centres, video keypoints off them.
/// kinect holds the Kinect v2 joint centres of the same instant (placeKinectJoints).
TrackerFrame placeTrackerJoints(const std::vector<std::string>& names, bool depth, const Subject& s,
                                const Segments& g, const std::array<Vec3, 25>& kinect);

} // namespace kinframe::sim
