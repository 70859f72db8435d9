#pragma once
// The body model as data (METHODS.md §2-§4, §6): labels, derived points, segment definitions
// and joints, loaded from resources/models/body.json and a segment preset such as thesis.json.

#include "kinframe/geometry/correction.h"
#include "kinframe/geometry/methods.h"
#include "kinframe/util/result.h"

#include <array>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace kinframe {

/// A difference of two points, p[from] − p[to], by index into a point array.
struct PointDiff {
    int from = -1;
    int to = -1;
    [[nodiscard]] Vec3 calc(std::span<const Vec3> p) const {
        return p[static_cast<size_t>(from)] - p[static_cast<size_t>(to)];
    }
};

/// A three-point definition (§4.1) over one skeleton's points.
struct ThreePointDef {
    std::array<int, 2> ends{-1, -1}; // the origin is their centroid
    PointDiff zeta;
    PointDiff a;
    ThreePointKind kind = ThreePointKind::Eta;
    double s = 1.0;
};

struct SegmentDef {
    std::string name;
    ThreePointDef mb;               // indices into BodyModel::mbLabels
    ThreePointDef kinect;           // indices into BodyModel::kinectLabels
    PointDiff kinectN;              // the two-point n (proximal-pointing)
    int cluster = -1;               // index into BodyModel::clusters, or −1 (trunk, head)
    std::vector<int> landmarks;     // anatomical markers rebuilt from the cluster (§5)
    int ksJoint = -1;               // Kinect joint whose SDK orientation KS uses, or −1 (§10)
    Mat3 ksAxes = Mat3::Identity(); // SDK axes → [η ζ ξ]: frame = R_sdk · ksAxes
};

struct JointDef {
    std::string name;
    int parent = -1; // segment indices
    int child = -1;
};

struct ClusterDef {
    std::string name;
    std::array<int, 4> markers{}; // indices into mbLabels
};

/// How a derived MB point is computed from others (§3, and the Plug-in Gait section).
struct DerivedPoint {
    enum class Kind {
        Mean,      // the mean of inputs
        BellRight, // Bell's hip joint centres from the model's pelvis markers
        BellLeft,
        Chord,  // inputs A, B, C: the point J of plane ABC at distance from B with AJ ⟂ BJ,
                // on C's side (side +1) or the other (side −1)
        Offset, // inputs P, A, B: P + distance · u(A − B)
        Normal  // inputs O, A, B, C, D: O + distance · u((A − B) × (C − D))
    };
    int index = -1;
    Kind kind = Kind::Mean;
    std::vector<int> inputs; // indices into mbLabels, each defined before this point
    double distance = 0.0;   // metres (Chord, Offset, Normal)
    double side = 1.0;       // Chord: +1 toward C, −1 away from it
};

/// A Kinect joint and the MB point at the same place, for the rigid registration of the two
/// skeletons (display, registration RMS).
struct RegistrationPair {
    int kinect = -1; // index into kinectLabels
    int mb = -1;     // index into mbLabels
};

struct BodyModel {
    std::string name;                  // the preset's name, e.g. "thesis"
    std::vector<std::string> mbLabels; // anatomical, then cluster, then derived points
    int anatomicalCount = 0;           // the first labels are the anatomical markers
    int measuredCount = 0;             // anatomical + cluster markers (read from files)
    std::vector<DerivedPoint> derived; // in evaluation order
    std::vector<ClusterDef> clusters;
    std::vector<std::string> kinectLabels;   // thesis labels in SDK JointType order
    std::vector<std::string> kinectSdkNames; // SDK names, same order
    std::vector<SegmentDef> segments;
    std::vector<JointDef> joints;
    std::array<int, 4> pelvis{};                // RASI, LASI, RPSI, LPSI for Bell's HJC
    std::vector<RegistrationPair> registration; // body.json's, or the preset's own
    std::vector<std::array<int, 2>> mbSticks;   // MB points joined in the 3D view

    /// Index of an MB label, or nullopt.
    [[nodiscard]] std::optional<int> findMbIndex(const std::string& label) const;
    /// Index of a Kinect label (thesis label or SDK name), or nullopt.
    [[nodiscard]] std::optional<int> findKinectIndex(const std::string& label) const;
    /// Index of a segment by name, or nullopt.
    [[nodiscard]] std::optional<int> findSegment(const std::string& name) const;
    /// Index of a joint by name, or nullopt.
    [[nodiscard]] std::optional<int> findJoint(const std::string& name) const;
    /// Index of a cluster by name ("RTH" …), or nullopt.
    [[nodiscard]] std::optional<int> findCluster(const std::string& name) const;
};

/// Loads body.json and <preset>.json from modelsDir; errors name the file and the key at fault.
/// A preset may bring its own marker set ("markers", "clusters" over them or new labels,
/// "derived", "registration", "sticks"), replacing body.json's; the Kinect joints and the
/// joints are always body.json's.
Result<BodyModel> loadBodyModel(const std::string& modelsDir, const std::string& preset);

/// The models folder of the source tree's resources (set at build time).
std::string getDefaultModelsDir();

/// Fills the derived entries of points (size mbLabels.size()) from the measured ones; a derived
/// point with a non-finite input is NaN.
void calcDerivedPoints(const BodyModel& model, std::span<Vec3> points);

/// Plug-in Gait's chord: the point J of the plane through a, b and c at distance d from b such
/// that a − J ⟂ b − J (J on the circle of diameter ab), on c's side of the line ab (side +1)
/// or the other (side −1). NaN when the points are degenerate or d ≥ |a − b|.
Vec3 calcChordPoint(const Vec3& a, const Vec3& b, const Vec3& c, double d, double side);

/// Bell et al. (1990) hip joint centres from RASI, LASI, RPSI, LPSI (§3): {right, left}.
std::array<Vec3, 2> calcBellHipJointCentres(const Vec3& rasi, const Vec3& lasi, const Vec3& rpsi,
                                            const Vec3& lpsi);

/// A segment frame from a three-point definition; flags get kFlagInvalid or kFlagIllConditioned.
Frame calcThreePointFrame(const ThreePointDef& def, std::span<const Vec3> points, unsigned& flags);

/// u(n) of a segment's two-point vector over Kinect joints; NaN when shorter than kMinNorm.
Vec3 calcTwoPointDirection(const SegmentDef& seg, std::span<const Vec3> kinectPoints);

} // namespace kinframe
