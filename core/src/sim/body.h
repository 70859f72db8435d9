#pragma once
// The simulator's body: anthropometry, the kinematic chain, where its landmarks, clusters and
// Kinect joints sit, and the poses of the ten movements (SIMULATOR.md).
//
// Body coordinates: x anterior, y up, z right (metres), floor at y = 0; the lab frame is Z up
// with the subject facing +X (lab = (x, −z, y)). Every bone frame follows METHODS.md §1 (columns
// anterior, proximal, right) and is, in the start pose, the frame the thesis preset builds from
// the landmarks below: the landmarks are placed so that it is (the abdomen is the pelvis bone,
// the trunk bends at mid(STRN, T8), the neck at mid(CLAV, C7), the acromion marker sits above the
// glenohumeral centre, the head markers are symmetric about the head's long axis). Joint
// rotations are R_z(flexion) R_y(rotation) R_x(abduction) of the child relative to the parent;
// the left side is the mirror image (M R M with M = diag(1, 1, −1)).
//
// Nothing here calls core/geometry, core/model or core/signal functions: the ground truth is
// computed from this chain (truth.h), and it must not share code with what the tests judge.

#include "kinframe/model/body_model.h"
#include "kinframe/sim/rng.h"

#include <array>
#include <map>
#include <string>

namespace kinframe::sim {

constexpr double kDeg = M_PI / 180.0;

/// Rotation about body axis 0 (x), 1 (y) or 2 (z) by a radians.
Mat3 rotAbout(int axis, double a);
/// R_z(f) R_y(r) R_x(a).
Mat3 rotZYX(double f, double r, double a);
/// M R M with M = diag(1, 1, −1): the left side's rotation for a right-side one.
Mat3 mirrorRotation(const Mat3& R);
Vec3 mirror(const Vec3& v);
Vec3 bodyToLab(const Vec3& b);

struct Anthropometry {
    double height = 1.75;
    double thigh = 0, leg = 0, arm = 0, forearm = 0, hand = 0, pelvisWidth = 0;
};

/// Joint rotations of one instant (child relative to parent, body axes), right [0] and left [1].
struct Pose {
    Vec3 pelvisPos = Vec3::Zero(); // body coordinates of the pelvis origin (mid-ASIS)
    Mat3 pelvis = Mat3::Identity();
    Mat3 trunk = Mat3::Identity(); // chest relative to the abdomen (= pelvis bone)
    Mat3 head = Mat3::Identity();  // head relative to the chest
    std::array<Mat3, 2> shoulder{Mat3::Identity(), Mat3::Identity()};
    std::array<Mat3, 2> elbow{Mat3::Identity(), Mat3::Identity()};
    std::array<Mat3, 2> hip{Mat3::Identity(), Mat3::Identity()};
    std::array<Mat3, 2> knee{Mat3::Identity(), Mat3::Identity()};
};

struct SensorPose {
    Vec3 positionLab;
    Mat3 R_lab_camera; // columns: camera X, Y, Z in lab coordinates
    double yawDeg = 0;
    double noiseScale = 1.0;
};

struct Subject {
    std::string id;
    Anthropometry a;
    double kneeRestDeg = 6, elbowRestDeg = 15;
    std::map<std::string, Vec3> misplacement; // anatomical marker → offset (segment frame)
    std::map<std::string, std::array<Vec3, 4>> clusters; // cluster → markers in the segment frame
    std::map<std::string, Vec3> clusterArtefactDir;      // unit direction of soft-tissue motion
    std::array<SensorPose, 2> sensors;
    std::array<std::array<Vec3, 25>, 2> kinectOffset{}; // per sensor, per joint (body frame)
};

/// Bone frames (rotation and origin in body coordinates) of one instant.
struct Segments {
    Mat3 pelvis, chest, head;
    std::array<Mat3, 2> arm, forearm, thigh, leg;
    Vec3 pelvisO, chestO, headO;
    std::array<Vec3, 2> gh, elbowC, wristC, hjc, kneeC, ankleC;
};

/// Positions of one instant: measured MB labels (body.json order) and the 25 Kinect joint centres.
struct Positions {
    std::vector<Vec3> mb;     // misplaced landmarks, clusters with soft-tissue artefact
    std::vector<Vec3> mbTrue; // landmarks on their true places, rigid clusters
    std::array<Vec3, 25> kinect{};
};

/// One trial's plan: the movement and its timing and variation.
struct TrialPlan {
    std::string movement; // "" for the static trial
    double quiet1 = 1.5, duration = 4.0, quiet2 = 1.5;
    double amplitude = 1.0;            // the ±15 % factor
    std::array<double, 3> crossTalk{}; // secondary-axis factors
    double swayPhase1 = 0, swayPhase2 = 0;
    [[nodiscard]] double total() const { return quiet1 + duration + quiet2; }
};

/// Anatomical landmark: (bone, local position) of a label, right side; "L…" mirrors "R…".
struct Landmark {
    enum Seg { Pelvis, Chest, Head, Thigh, Leg, Arm, Forearm } seg;
    Vec3 local; // relative to the bone origin (joint centre), right side
};

Segments placeSegments(const Subject& s, const Pose& p);
std::map<std::string, Landmark> makeLandmarks(const Anthropometry& a);
std::array<Vec3, 25> placeKinectJoints(const Subject& s, const Segments& g);
/// The SDK-convention orientation (body coordinates) of the bones that end at Kinect joints:
/// each bone's frame with its y axis along the bone from the parent joint (distal for the limbs,
/// up for the trunk): limbs [right, −proximal, anterior], trunk [anterior, proximal, right].
/// Given for SpineMid (pelvis bone), SpineShoulder (chest), the elbows (arms), wrists
/// (forearms), knees (thighs) and ankles (legs); the other joints get none (false).
std::array<std::pair<bool, Mat3>, 25> placeKinectOrientations(const Segments& g);
/// The bone frame and origin a cluster ("RTH", "LFA", …) rides on.
std::pair<Mat3, Vec3> clusterSegment(const Segments& g, const std::string& cluster);
/// The pose at MB-clock time t.
Pose makePose(const Subject& s, const TrialPlan& plan, double t);
Subject makeSubject(int index, Rng& rng, bool ideal, const BodyModel& model);
Positions placeAll(const Subject& s, const BodyModel& model, const Pose& pose,
                   const std::map<std::string, Landmark>& lm, double artefactAngle, bool ideal);
/// The angle driving soft-tissue artefact: the largest joint rotation of the primary side.
double primaryAngle(const Pose& p);

} // namespace kinframe::sim
