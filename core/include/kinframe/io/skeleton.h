#pragma once
// Markerless trackers' skeletons as data (resources/skeletons/*.json, README "Other trackers"):
// each tracker's joints and parents, whether it gives orientations, and how the 25 Kinect v2
// joints that KinFrame's segment definitions are written over are found in it — a joint, the
// mean of joints (the mid-hip of a tracker without a spine base), or absent with a reason.

#include "kinframe/geometry/frame.h"
#include "kinframe/io/recording.h"
#include "kinframe/util/result.h"

#include <array>
#include <optional>
#include <string>
#include <vector>

namespace kinframe::io {

/// How one Kinect v2 joint is found in a tracker's skeleton.
struct KinectV2Source {
    enum class Kind { Joint, Mean, Absent };
    Kind kind = Kind::Absent;
    std::vector<int> inputs; // tracker joints (one for Joint, two or more for Mean)
    std::string reason;      // Absent: why
    std::string note;        // what a derived joint means for the angles (trackerNotes)
    /// The tracker joint whose orientation is this Kinect v2 joint's (the bone from its parent),
    /// or −1; axes maps it to the Kinect v2 convention (y along the bone toward this joint):
    /// R_kinect = R_tracker · axes.
    int orientation = -1;
    Mat3 axes = Mat3::Identity();
};

struct Skeleton {
    std::string id;   // "kinect_v2", "azure_kinect", "body25b" …
    std::string name; // what the GUI calls the device: "Kinect", "Azure Kinect" …
    std::string about;
    std::vector<std::string> devices;
    bool orientations = false;
    std::string boneAxis; // the tracker's own axis along the bone ("y", "x"), "" without
    std::vector<std::string> joints;
    std::vector<int> parents;                      // −1 for a root
    std::vector<std::vector<std::string>> aliases; // per joint: other names files use
    /// Per joint, its name and aliases as findJoint compares them (made by loadSkeleton).
    std::vector<std::vector<std::string>> keys;
    std::array<KinectV2Source, 25> kinect; // by Kinect v2 JointType

    /// Index of a joint by its name or an alias, ignoring case and a "Subject:" prefix.
    [[nodiscard]] std::optional<int> findJoint(const std::string& label) const;
    [[nodiscard]] bool isKinectV2() const { return id == "kinect_v2"; }
};

/// Reads one skeleton file; errors name the file and the key at fault.
Result<Skeleton> loadSkeleton(const std::string& path);

/// The skeletons folder of the source tree's resources (set at build time).
std::string getDefaultSkeletonsDir();

/// Every skeleton of getDefaultSkeletonsDir(), sorted by id, loaded once. An error when one of
/// them is invalid.
Result<const std::vector<Skeleton>*> getSkeletons();

/// The skeleton of a tracker id, or an error listing the known ids.
Result<const Skeleton*> findSkeleton(const std::string& id);

/// A tracker recognised from a recording's labels.
struct TrackerMatch {
    std::string id;
    size_t matched = 0;                   // labels that are the tracker's joints
    size_t joints = 0;                    // the tracker's joint count
    std::vector<std::string> alsoMatches; // other trackers with as many matching labels
    /// "body25b (21 of its 25 joints; also matches halpe26: a session's tracker decides)".
    [[nodiscard]] std::string describe() const;
};

/// The tracker whose joint names a recording's labels are: among the skeletons with at least
/// 6 labels and 75 % of their joints matched, the most labels matched, then the fewest joints
/// (the most specific set). Others matching as many labels are reported in alsoMatches. nullopt
/// when none matches (marker data).
std::optional<TrackerMatch> recogniseTracker(const std::vector<std::string>& labels);

/// A tracker's recording as the 25 Kinect v2 joints (getKinectJointNames order): joints copied,
/// means of joints computed (missing where an input is), absent joints NaN and missing with the
/// skeleton's reason in trackerNotes, orientations re-axed where the tracker has them. Labels
/// the skeleton does not know (OpenCap's augmented markers) are dropped. An error names the
/// file when the recording has none of the joints a segment needs.
Result<Recording> mapToKinectV2(const Recording& r, const Skeleton& s);

} // namespace kinframe::io

namespace kinframe::io {

/// A Kinect-side recording as the 25 Kinect v2 joints, in place: unchanged when it already is
/// one; else mapped (mapToKinectV2) with the skeleton of sessionTracker when that is not the
/// default "kinect_v2", or the tracker recognised from the file's labels. An error naming the
/// file when neither gives a skeleton.
Status convertToKinectV2(Recording& r, const std::string& sessionTracker);

} // namespace kinframe::io

namespace kinframe::io {

/// What the GUI and the report call the markerless device of a tracker: "Kinect" for the
/// Kinect v2 (and an unknown id), else the skeleton's name ("Azure Kinect", "OpenCap" …).
std::string getTrackerDeviceName(const std::string& trackerId);

} // namespace kinframe::io
