// Markerless trackers: the skeleton files, recognising a tracker from a file's labels, the
// Kinect v2 map (checked on the real Azure Kinect recording, not on the simulator), and the
// readers of the joint CSV, the JSON layouts and OpenSim storage files, on the shared files and
// on files written by hand from the layouts' documentation.

#include "real_samples.h"

#include "kinframe/io/angle_map.h"
#include "kinframe/io/motion.h"
#include "kinframe/io/readers.h"
#include "kinframe/io/recording.h"
#include "kinframe/io/session_init.h"
#include "kinframe/io/skeleton.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

using namespace kinframe;

namespace {

size_t v2(const std::string& name) {
    const auto& n = io::getKinectJointNames();
    return static_cast<size_t>(std::find(n.begin(), n.end(), name) - n.begin());
}

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.empty() ? NAN : v[v.size() / 2];
}

} // namespace

TEST(Skeletons, EveryTrackerLoadsAndMapsEveryJointItNames) {
    auto all = io::getSkeletons();
    ASSERT_TRUE(all.ok()) << all.error().str();
    std::vector<std::string> ids;
    for (const auto& s : **all) {
        ids.push_back(s.id);
        EXPECT_EQ(s.joints.size(), s.parents.size()) << s.id;
        // The joints every segment of the presets uses are found, or absent with a reason.
        for (const char* j : {"SpineBase", "SpineShoulder", "ShoulderRight", "ElbowRight",
                              "WristRight", "HipRight", "KneeRight", "AnkleRight"}) {
            const auto& src = s.kinect[v2(j)];
            EXPECT_NE(src.kind, io::KinectV2Source::Kind::Absent) << s.id << " " << j;
        }
        for (const auto& src : s.kinect) {
            if (src.kind == io::KinectV2Source::Kind::Absent) {
                EXPECT_FALSE(src.reason.empty()) << s.id;
            }
        }
    }
    for (const char* want :
         {"kinect_v2", "azure_kinect", "body25b", "halpe26", "coco17", "blazepose33", "opencap"}) {
        EXPECT_NE(std::find(ids.begin(), ids.end(), want), ids.end()) << want;
    }
    EXPECT_FALSE(io::findSkeleton("kinect_v3").ok());
}

TEST(Skeletons, TheMostSpecificLabelSetWinsAndTiesAreReported) {
    // Pose2Sim's BODY_25B TRC without the eyes and ears: body25b, with halpe26 as many.
    const std::vector<std::string> pose2sim = {
        "RHip",  "RKnee",     "RAnkle",  "RBigToe",   "RSmallToe", "RHeel",  "LHip",
        "LKnee", "LAnkle",    "LBigToe", "LSmallToe", "LHeel",     "Neck",   "Head",
        "Nose",  "RShoulder", "RElbow",  "RWrist",    "LShoulder", "LElbow", "LWrist"};
    auto m = io::recogniseTracker(pose2sim);
    ASSERT_TRUE(m.has_value());
    EXPECT_EQ(m->id, "body25b");
    EXPECT_EQ(m->matched, 21u);
    EXPECT_EQ(m->alsoMatches, std::vector<std::string>{"halpe26"});
    // With the mid-hip, HALPE_26 is the only set that holds every label.
    auto halpe = pose2sim;
    halpe.push_back("Hip");
    EXPECT_EQ(io::recogniseTracker(halpe)->id, "halpe26");
    // COCO's 17 in its own snake case.
    const std::vector<std::string> coco = {
        "nose",           "left_eye",   "right_eye",   "left_ear",   "right_ear",   "left_shoulder",
        "right_shoulder", "left_elbow", "right_elbow", "left_wrist", "right_wrist", "left_hip",
        "right_hip",      "left_knee",  "right_knee",  "left_ankle", "right_ankle"};
    EXPECT_EQ(io::recogniseTracker(coco)->id, "coco17");
    // Marker labels are no tracker's, even where a name looks like a joint's.
    EXPECT_FALSE(io::recogniseTracker({"R.Shoulder", "R.Elbow", "R.Wrist", "L.Shoulder", "L.Elbow",
                                       "L.Wrist", "R.Knee", "L.Knee", "R.Ankle", "L.Ankle",
                                       "R.Heel", "L.Heel", "R.ASIS", "L.ASIS"})
                     .has_value());
    EXPECT_FALSE(io::recogniseTracker({"RASI", "LASI", "RKNE", "LKNE", "RANK", "LANK"}));
}

TEST(Skeletons, SharedMarkerlessFilesAreReadWithTheirTrackersNamed) {
    const std::string azure = test::sample("azure_kinect/pymocapviewer_azure_positions.csv");
    const std::string p2s = test::sample("pose2sim/S00_P00_T01_BalancingTrial_0-100.trc");
    const std::string cap = test::sample("opencap/walk.trc");
    const std::string gait = test::sample("trc/btk_Gait.trc");
    REQUIRE_SAMPLE(azure);
    REQUIRE_SAMPLE(p2s);
    REQUIRE_SAMPLE(cap);
    REQUIRE_SAMPLE(gait);
    auto a = io::readRecording(azure);
    ASSERT_TRUE(a.ok()) << a.error().str();
    EXPECT_EQ(a->format, "joint-csv");
    EXPECT_EQ(a->tracker, "azure_kinect");
    EXPECT_EQ(a->frameCount(), 1105u);
    EXPECT_EQ(a->labelCount(), 32u);
    EXPECT_TRUE(a->hasOrientations());
    EXPECT_NEAR(a->times.front(), 0.3335, 1e-9); // the timestamp is µs
    EXPECT_NEAR(a->rateHz, 30.0, 0.1);
    // mm → m: the subject stands about 2.3 m from the camera.
    EXPECT_NEAR(a->at(0, 0).z(), 2.3, 0.3);
    auto p = io::readRecording(p2s);
    ASSERT_TRUE(p.ok());
    EXPECT_EQ(p->tracker, "body25b");
    EXPECT_NE(p->trackerMatch.find("halpe26"), std::string::npos) << p->trackerMatch;
    auto c = io::readRecording(cap);
    ASSERT_TRUE(c.ok());
    EXPECT_EQ(c->tracker, "opencap");
    auto g = io::readRecording(gait);
    ASSERT_TRUE(g.ok());
    EXPECT_EQ(g->tracker, "");
    // The OpenPose JSON (2D pixels) is named, and a session refuses it.
    const std::string op = test::sample("pose2sim/cam01.0000.json");
    REQUIRE_SAMPLE(op);
    auto o = io::readRecording(op);
    ASSERT_TRUE(o.ok()) << o.error().str();
    EXPECT_EQ(o->format, "openpose-json");
    EXPECT_EQ(o->tracker, "body25b");
    EXPECT_TRUE(o->imagePlane);
    io::Recording copy = *o;
    const auto refused = io::convertToKinectV2(copy, "body25b");
    ASSERT_FALSE(refused.ok());
    EXPECT_NE(refused.error().str().find("2D"), std::string::npos);
}

// The Azure Kinect map on the real recording: the Kinect v2 orientation of each bone runs y
// along the bone toward its joint, as the Kinect v2's does, and x to the body's right on the
// legs (the knee's hinge), z to the right on the spine: what the presets' ks axes expect.
TEST(Skeletons, AzureKinectOrientationsBecomeKinectV2BonesOnTheRealRecording) {
    const std::string azure = test::sample("azure_kinect/pymocapviewer_azure_positions.csv");
    REQUIRE_SAMPLE(azure);
    auto a = io::readRecording(azure);
    ASSERT_TRUE(a.ok());
    io::Recording r = *a;
    ASSERT_TRUE(io::convertToKinectV2(r, "kinect_v2").ok()); // the file's own tracker decides
    EXPECT_EQ(r.labels, io::getKinectJointNames());
    EXPECT_EQ(r.tracker, "azure_kinect");
    ASSERT_TRUE(r.hasOrientations());
    const std::vector<std::pair<std::string, std::string>> bones = {
        {"KneeLeft", "HipLeft"},         {"AnkleLeft", "KneeLeft"},
        {"KneeRight", "HipRight"},       {"AnkleRight", "KneeRight"},
        {"ElbowLeft", "ShoulderLeft"},   {"WristLeft", "ElbowLeft"},
        {"ElbowRight", "ShoulderRight"}, {"WristRight", "ElbowRight"},
        {"SpineShoulder", "SpineMid"}};
    for (const auto& [joint, parent] : bones) {
        const bool upper = joint.find("Elbow") != std::string::npos ||
                           joint.find("Wrist") != std::string::npos || joint == "SpineShoulder";
        std::vector<double> along, right;
        for (size_t k = 0; k < r.frameCount(); ++k) {
            const auto& q = r.orientations[k * 25 + v2(joint)];
            ASSERT_TRUE(q.allFinite()) << joint;
            const Mat3 R = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).toRotationMatrix();
            const Vec3 bone = (r.at(k, v2(joint)) - r.at(k, v2(parent))).normalized();
            along.push_back(R.col(1).dot(bone));
            const Vec3 toRight = upper
                                     ? (r.at(k, v2("ShoulderRight")) - r.at(k, v2("ShoulderLeft")))
                                     : (r.at(k, v2("HipRight")) - r.at(k, v2("HipLeft")));
            right.push_back(
                (joint == "SpineShoulder" ? R.col(2) : R.col(0)).dot(toRight.normalized()));
        }
        // The spine's chest bone runs to NECK, not to SpineShoulder's mean: a little slack.
        EXPECT_GT(median(along), joint == "SpineShoulder" ? 0.95 : 0.99) << joint;
        // The arms are held turned about their bones in the squats: the hinge still points right.
        EXPECT_GT(median(right), upper && joint != "SpineShoulder" ? 0.5 : 0.85) << joint;
    }
}

TEST(JointCsv, NamedColumnsInEverySpellingWithStatesAndTimeUnits) {
    // `SpineBase.x` with a state column, `;`, a time in ms.
    std::string text = "time_ms;SpineBase.x;SpineBase.y;SpineBase.z;SpineBase.state";
    for (const char* j : {"HipLeft", "HipRight", "KneeLeft"}) {
        text += std::string(";") + j + ".x;" + j + ".y;" + j + ".z";
    }
    text += "\n";
    for (int k = 0; k < 5; ++k) {
        text += std::to_string(1000 + 33 * k) + ";0.1;0.9;2.0;" + (k == 2 ? "1" : "2") +
                ";0.2;0.9;2.0;0;0.9;2.0;0.1;0.5;2.0\n";
    }
    auto r = io::parseJointCsv(text, "a.csv");
    ASSERT_TRUE(r.ok()) << r.error().str();
    EXPECT_EQ(r->labels,
              (std::vector<std::string>{"SpineBase", "HipLeft", "HipRight", "KneeLeft"}));
    EXPECT_NEAR(r->times[1] - r->times[0], 0.033, 1e-12);
    ASSERT_EQ(r->states.size(), 20u);
    EXPECT_EQ(r->states[2 * 4], 1); // inferred
    EXPECT_EQ(r->states[0], 2);
    // A zero triple is undetected (OpenPose writes 0, 0, 0), not a point at the origin.
    EXPECT_FALSE(r->isMissing(0, 2));
    // `SpineBase_X`, `,`, time in µs inferred from the step and said; millimetres.
    std::string mm = "timestamp,SpineBase_X,SpineBase_Y,SpineBase_Z,HipLeft_X,HipLeft_Y,HipLeft_Z,"
                     "HipRight_X,HipRight_Y,HipRight_Z\n";
    for (int k = 0; k < 4; ++k) {
        mm += std::to_string(500000 + 33333 * k) + ",100,900,2000,200,900,2000,0,900,2000\n";
    }
    auto m = io::parseJointCsv(mm, "b.csv");
    ASSERT_TRUE(m.ok()) << m.error().str();
    EXPECT_NEAR(m->times[0], 0.5, 1e-12);
    EXPECT_NEAR(m->at(0, 0).z(), 2.0, 1e-12);
    EXPECT_FALSE(m->warnings.empty());
    // Clock times of 1 s resolution repeat: spread by the rows per second, and said.
    std::string clock = "clock,A_x,A_y,A_z,B_x,B_y,B_z,C_x,C_y,C_z\n";
    for (int k = 0; k < 12; ++k) {
        const int sec = 10 + (k + 2) / 4; // 2 rows of 12:00:10, then 4 per second
        clock += "12:00:" + std::to_string(sec) + ",1,2,3,1,2,4,1,3,3\n";
    }
    auto c = io::parseJointCsv(clock, "c.csv");
    ASSERT_TRUE(c.ok()) << c.error().str();
    EXPECT_DOUBLE_EQ(c->rateHz, 4.0);
    EXPECT_NEAR(c->times[2] - c->times[0], 0.5, 1e-9);
    EXPECT_NEAR(c->times[2], 12 * 3600 + 11.0, 1e-9); // the first row of a whole second
    bool said = false;
    for (const auto& w : c->warnings) {
        said = said || w.find("spread") != std::string::npos;
    }
    EXPECT_TRUE(said);
}

TEST(JointCsv, BadCellsNameTheirLineAndColumn) {
    const std::string text = "frame,time_s,NOSE_x,NOSE_y,NOSE_z,A_x,A_y,A_z,B_x,B_y,B_z\n"
                             "0,0.0,1,2,3,1,2,3,1,2,3\n"
                             "1,0.1,1,2,x3,1,2,3,1,2,3\n";
    auto r = io::parseJointCsv(text, "bad.csv");
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().file, "bad.csv");
    EXPECT_EQ(r.error().line, 3);
    EXPECT_EQ(r.error().column, 11); // "1,0.1,1,2," then x3
    auto fields = io::parseJointCsv("frame,time_s,NOSE_x,NOSE_y,NOSE_z,A_x,A_y,A_z,B_x,B_y,B_z\n"
                                    "0,0.0,1,2,3\n",
                                    "short.csv");
    ASSERT_FALSE(fields.ok());
    EXPECT_EQ(fields.error().line, 2);
    auto partial =
        io::parseJointCsv("t,A_x,A_y,B_x,B_y,B_z,C_x,C_y,C_z\n0,1,2,3,4,5,6,7,8\n", "p.csv");
    ASSERT_FALSE(partial.ok());
    EXPECT_NE(partial.error().str().find("\"A\""), std::string::npos) << partial.error().str();
}

// The MediaPipe layouts of FORMATS, written by hand: 33 world landmarks, metres, visibility.
TEST(MediaPipe, CsvAndJsonOfTheDefinedLayout) {
    const auto& names = (*io::findSkeleton("blazepose33"))->joints;
    ASSERT_EQ(names.size(), 33u);
    std::string csv = "frame,time_s";
    for (const auto& n : names) {
        csv += "," + n + "_x," + n + "_y," + n + "_z," + n + "_visibility";
    }
    csv += "\n";
    std::string json = "{\"frames\": [";
    for (int k = 0; k < 3; ++k) {
        csv += std::to_string(k) + "," + std::to_string(k / 30.0);
        json += std::string(k ? "," : "") + "{\"time_s\": " + std::to_string(k / 30.0) +
                ", \"world_landmarks\": [";
        for (size_t i = 0; i < 33; ++i) {
            const double x = 0.01 * static_cast<double>(i);
            const double vis = i == 5 && k == 1 ? 0.2 : 0.95;
            csv += "," + std::to_string(x) + ",-0.5,0.1," + std::to_string(vis);
            json += std::string(i ? "," : "") + "{\"x\": " + std::to_string(x) +
                    ", \"y\": -0.5, \"z\": 0.1, \"visibility\": " + std::to_string(vis) + "}";
        }
        csv += "\n";
        json += "]}";
    }
    json += "]}";
    auto c = io::parseJointCsv(csv, "pose.csv");
    ASSERT_TRUE(c.ok()) << c.error().str();
    auto j = io::parsePoseJson(json, "pose.json");
    ASSERT_TRUE(j.ok()) << j.error().str();
    for (const io::Recording* r : {&*c, &*j}) {
        EXPECT_EQ(r->labels, names);
        EXPECT_EQ(r->frameCount(), 3u);
        EXPECT_NEAR(r->at(2, 10).x(), 0.10, 1e-9); // metres, not taken for mm
        EXPECT_EQ(r->states[33 + 5], 1);           // low visibility: inferred
        EXPECT_EQ(r->states[33 + 6], 2);
        EXPECT_NEAR(r->rateHz, 30.0, 1e-3); // times of 6 decimals
    }
    EXPECT_EQ(j->tracker, "blazepose33");
    EXPECT_EQ(io::recogniseTracker(c->labels)->id, "blazepose33");
    auto bad =
        io::parsePoseJson("{\"frames\": [{\"time_s\": 0, \"world_landmarks\": [1]}]}", "x.json");
    ASSERT_FALSE(bad.ok());
    EXPECT_EQ(bad.error().file, "x.json");
    auto broken = io::parsePoseJson("{\"frames\": [\n  {\"time_s\": 0,, }]}", "y.json");
    ASSERT_FALSE(broken.ok());
    EXPECT_EQ(broken.error().line, 2);
}

// The Body Tracking SDK's offline_processor JSON, written by hand from its documentation.
TEST(AzureKinectJson, OfflineProcessorFramesBodiesPositionsAndOrientations) {
    std::string json = "{\"k4abt_sdk_version\": \"1.1.2\", \"source_file\": \"a.mkv\", "
                       "\"frames\": [";
    for (int k = 0; k < 4; ++k) {
        json += std::string(k ? "," : "") + "{\"frame_id\": " + std::to_string(k) +
                ", \"num_bodies\": " + (k == 2 ? "0" : "1") +
                ", \"timestamp_usec\": " + std::to_string(200000 + 33333 * k) + ", \"bodies\": [";
        if (k != 2) {
            json += "{\"body_id\": 1, \"joint_positions\": [";
            for (int i = 0; i < 32; ++i) {
                json +=
                    std::string(i ? "," : "") + "[" + std::to_string(10 * i) + ", -500.0, 2300.0]";
            }
            json += "], \"joint_orientations\": [";
            for (int i = 0; i < 32; ++i) {
                json += std::string(i ? "," : "") + "[0.7071068, 0.0, 0.7071068, 0.0]";
            }
            json += "]}";
        }
        json += "]}";
    }
    json += "]}";
    auto r = io::parsePoseJson(json, "bt.json");
    ASSERT_TRUE(r.ok()) << r.error().str();
    EXPECT_EQ(r->format, "azure-kinect-json");
    EXPECT_EQ(r->tracker, "azure_kinect");
    EXPECT_EQ(r->labelCount(), 32u);
    EXPECT_EQ(r->labels[1], "SPINE_NAVEL");
    EXPECT_NEAR(r->times[0], 0.2, 1e-12);
    EXPECT_NEAR(r->at(0, 3).x(), 0.030, 1e-12);
    EXPECT_NEAR(r->at(0, 3).z(), 2.3, 1e-12);
    EXPECT_TRUE(r->isMissing(2, 0)); // no body in that frame
    // w first: (w, x, y, z) = (0.707, 0, 0.707, 0) is 90° about y.
    const auto& q = r->orientations[0];
    EXPECT_NEAR(q[0], std::sqrt(0.5), 1e-6);
    EXPECT_NEAR(q[2], std::sqrt(0.5), 1e-6);
}

TEST(OpenSimStorage, TheSharedOpenCapMotAndItsFaults) {
    const std::string mot = test::sample("opencap/walk.mot");
    REQUIRE_SAMPLE(mot);
    EXPECT_EQ(io::sniffFormat(mot), "opensim-storage");
    auto t = io::readOpenSimStorage(mot);
    ASSERT_TRUE(t.ok()) << t.error().str();
    EXPECT_EQ(t->columns.size(), 41u);
    EXPECT_EQ(t->rowCount(), 222u);
    EXPECT_TRUE(t->inDegrees);
    EXPECT_GE(t->findColumn("knee_angle_r"), 0);
    EXPECT_NEAR(t->times.back(), 3.6833333, 1e-6);
    EXPECT_NEAR(t->at(0, static_cast<size_t>(t->findColumn("pelvis_tilt"))), -14.47661079, 1e-9);
    // The LaiArnold map: OpenSim's knee_angle (0 to 63° in this walk, positive in flexion)
    // becomes KinFrame's knee ξ, negative in flexion.
    auto map = io::findAngleMapFor(*t);
    ASSERT_TRUE(map.ok()) << map.error().str();
    EXPECT_EQ((*map)->id, "opencap_laiarnold");
    double lo = INFINITY, hi = -INFINITY;
    for (const auto& e : (*map)->entries) {
        if (e.joint == "R_knee" && e.axis == 0) {
            for (size_t k = 0; k < t->rowCount(); ++k) {
                lo = std::min(lo, io::getMappedAngle(*t, e, k));
                hi = std::max(hi, io::getMappedAngle(*t, e, k));
            }
        }
    }
    EXPECT_NEAR(lo, -63.10, 0.01);
    EXPECT_NEAR(hi, -0.09, 0.01);
    io::MotionTable other = *t;
    other.columns.assign(other.columns.size(), "x");
    EXPECT_FALSE(io::findAngleMapFor(other).ok());
    auto bad =
        io::parseOpenSimStorage("x\nnRows=2\nendheader\ntime a b\n0 1 2\n0.1 1 q\n", "m.mot");
    ASSERT_FALSE(bad.ok());
    EXPECT_EQ(bad.error().line, 6);
    EXPECT_EQ(bad.error().column, 7);
    auto rows = io::parseOpenSimStorage("x\nnRows=3\nendheader\ntime a\n0 1\n0.1 1\n", "n.mot");
    ASSERT_FALSE(rows.ok());
    EXPECT_NE(rows.error().str().find("nRows=3"), std::string::npos);
}

TEST(Readers, OneTableBehindSniffingAndFuzzing) {
    std::vector<std::string> fuzz;
    for (const auto& e : io::getReaders()) {
        EXPECT_TRUE(e.read || e.parseMotion) << e.format;
        EXPECT_FALSE(e.description.empty()) << e.format;
        if (!e.fuzzName.empty()) {
            EXPECT_TRUE(e.parse || e.parseMotion) << e.format;
            fuzz.push_back(e.fuzzName);
        }
    }
    for (const char* want : {"joint_csv", "pose_json", "opensim_storage", "trc", "c3d"}) {
        EXPECT_NE(std::find(fuzz.begin(), fuzz.end(), want), fuzz.end()) << want;
    }
    // Every fuzzable reader keeps its hand-made hostile inputs.
    for (const auto& f : fuzz) {
        EXPECT_TRUE(
            std::filesystem::is_directory(std::string(KINFRAME_FUZZ_REGRESSIONS_DIR) + "/" + f))
            << f;
    }
}

// Pose2Sim names its files S<session>_P<participant>_T<trial>_<name>: the subject is the
// participant (P00), not Pose2Sim's session (S00), and T01 is the repetition.
TEST(Trackers, Pose2SimNamesGiveTheParticipantAndTheTrial) {
    const std::string p2s = test::sample("pose2sim/S00_P00_T01_BalancingTrial_0-100.trc");
    REQUIRE_SAMPLE(p2s);
    const std::string dir = std::string(KINFRAME_TEST_TEMP) + "/pose2sim_names";
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    std::filesystem::copy_file(p2s, dir + "/S00_P00_T01_BalancingTrial_0-100.trc");
    auto r = io::scanRecordingsFolder(dir, io::InitOptions{});
    ASSERT_TRUE(r.ok()) << r.error().str();
    ASSERT_EQ(r->files.size(), 1u);
    EXPECT_EQ(r->files[0].subject, "P00");
    EXPECT_EQ(r->files[0].repetition, 1);
}

// The Kinect v2 log of the "Kinect Data Collection Tool": Timestamp, Session, Index, BodyID,
// the 25 joints as Joint_X, _Y, _Z, _inferred, then Lean_X and Lean_Y, hand states, movement
// and angle columns. Lean has no _Z: it is no joint, and the file is read, not refused; what was
// left out is named in the notes.
TEST(JointCsv, TheKinectDataCollectionToolsLogIsReadAndItsLeanIgnored) {
    const auto& joints = io::getKinectJointNames();
    std::string text = "Timestamp,Session,Index,BodyID";
    for (const auto& j : joints) {
        text += "," + j + "_X," + j + "_Y," + j + "_Z," + j + "_inferred";
    }
    text += ",Lean_X,Lean_Y,HandLeftState,HandRightState,Head_movement,KneeAngleLeft,FaceYaw\n";
    for (int k = 0; k < 10; ++k) {
        text += std::to_string(k / 30.0) + ",1," + std::to_string(k) + ",72057594037935000";
        for (size_t j = 0; j < joints.size(); ++j) {
            text += "," + std::to_string(0.1 * static_cast<double>(j)) + ",0.5," +
                    std::to_string(2.0 + 0.01 * k) + "," + (j == 3 ? "1" : "0");
        }
        text += ",0.01,0.02,Open,Closed,0.1,170.5,3.2\n";
    }
    auto r = io::parseJointCsv(text, "kdct.csv");
    ASSERT_TRUE(r.ok()) << r.error().str();
    EXPECT_EQ(r->labels.size(), joints.size());
    EXPECT_EQ(std::find(r->labels.begin(), r->labels.end(), "Lean"), r->labels.end());
    bool named = false;
    for (const auto& n : r->trackerNotes) {
        named = named || n.find("Lean") != std::string::npos;
    }
    EXPECT_TRUE(named);
    EXPECT_NEAR(r->at(1, 0).z(), 2.01, 1e-9);
    // Its other columns are named as not used; BodyID is the body column.
    bool unused = false;
    for (const auto& n : r->trackerNotes) {
        unused = unused || (n.find("HandLeftState") != std::string::npos &&
                            n.find("BodyID") == std::string::npos);
    }
    EXPECT_TRUE(unused);
}
