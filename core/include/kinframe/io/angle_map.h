#pragma once
// How a markerless tool's own joint angles (an OpenSim .mot of OpenCap's inverse kinematics)
// become KinFrame's joint angles: resources/angles/*.json, each a table from the tool's
// coordinates to KinFrame's joints and axes, signs and offsets as data (README "Other
// trackers", "A tool's own angles").

#include "kinframe/io/motion.h"
#include "kinframe/util/result.h"

#include <string>
#include <vector>

namespace kinframe::io {

struct AngleMapEntry {
    std::string joint;  // a joint of the body model ("R_knee")
    int axis = 0;       // 0 xi, 1 zeta, 2 eta: the order of KinFrame's joint angles
    std::string column; // the coordinate ("knee_angle_r")
    double sign = 1.0;
    double offsetDeg = 0.0; // value = sign · coordinate (in degrees) + offset
};

struct AngleMap {
    std::string id;
    std::string about;
    std::vector<std::string> recognise; // columns a file must have for this map to apply
    std::vector<AngleMapEntry> entries;
};

/// Every map of resources/angles, sorted by id, loaded once; an error names a bad file.
Result<const std::vector<AngleMap>*> getAngleMaps();

/// The map whose `recognise` columns the table has all of, or an error naming the file and
/// the maps tried.
Result<const AngleMap*> findAngleMapFor(const MotionTable& table);

/// The value of entry e at row k of the table, in degrees (radians converted when the table
/// is not inDegrees); NaN when the column is absent.
double getMappedAngle(const MotionTable& table, const AngleMapEntry& e, size_t row);

} // namespace kinframe::io
