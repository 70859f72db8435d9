// Every markerless tracker end to end against the simulator's truth (README "Other trackers"):
// an ideal session of each, written in the tracker's own joints and file format, read, mapped
// onto the Kinect v2 joints and processed with every method its joints allow.

#include "kinframe/io/session.h"
#include "kinframe/io/skeleton.h"
#include "kinframe/pipeline/analysis.h"
#include "kinframe/pipeline/statistics.h"
#include "pipeline_support.h"
#include "truth.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>

using namespace kinframe;
using namespace kinframe::test;

namespace {

// Primary-axis r against the truth of every trial and method of a session.
std::map<std::pair<std::string, std::string>, double> primaryR(const Processed& p) {
    std::map<std::pair<std::string, std::string>, double> out;
    const auto& d = *p.data;
    for (size_t ti = 0; ti < d.trials.size(); ++ti) {
        const auto& t = d.trials[ti];
        const Truth truth = readTruth(t.truthPath);
        const auto& mv = d.movements[static_cast<size_t>(t.movementIndex)];
        const size_t joint = static_cast<size_t>(*d.model.findJoint(mv.joint));
        const auto want = truth.normalised(mv.joint + "." + kAxisNames[mv.primaryAxis],
                                           t.mbEvents.startS, t.mbEvents.endS);
        for (const char* m : {"TP", "HH", "EB", "SP", "SF", "PM", "PT", "KS"}) {
            const auto k = p.analysis->getKinectAngles(ti, m);
            const auto got = slice(k, joint, mv.primaryAxis);
            if (!got.empty() && std::isfinite(got.front())) {
                out[{t.key, m}] = calcPearson(got, want);
            }
        }
    }
    return out;
}

class Trackers : public ::testing::TestWithParam<const char*> {};

} // namespace

TEST_P(Trackers, IdealSessionAgainstTheTruthAndTheKinectV2) {
    const std::string tracker = GetParam();
    const Processed v2 = process(makeSession("ideal_kinect_v2", "mini", true, 0, "kinect_v2"));
    const std::string dir = makeSession("ideal_" + tracker, "mini", true, 0, tracker);
    auto session = io::loadSession(dir);
    ASSERT_TRUE(session.ok());
    EXPECT_EQ(session->tracker, tracker);
    const Processed p = process(dir);
    ASSERT_EQ(p.data->trials.size(), 6u);
    const auto want = primaryR(v2);
    const auto got = primaryR(p);
    const bool orientations = tracker == "azure_kinect";
    for (const auto& [key, r] : want) {
        const auto& [trial, method] = key;
        const auto it = got.find(key);
        if (method == "KS" && !orientations) {
            EXPECT_EQ(it, got.end()) << tracker << " has no orientations: KS is n/a";
            continue;
        }
        ASSERT_NE(it, got.end()) << tracker << " " << trial << " " << method;
        if (method == "TP" || method == "EB" || method == "PT" || method == "KS") {
            EXPECT_GT(it->second, 0.99) << tracker << " " << trial << " " << method;
            continue;
        }
        // HH, SP, SF and PM twist with n's direction in the camera's frame (METHODS §4.2):
        // where a keypoint off the joint centre moves n across a branch boundary, the curve's
        // sign follows the branch, so its size is compared, and the sign where n stays put. A
        // method far from the truth on both skeletons (|r| < 0.9) agrees with neither: nothing
        // to compare.
        const bool sameSign = (it->second > 0) == (r > 0);
        if (std::abs(r) < 0.9 && std::abs(it->second) < 0.9) {
            continue;
        }
        if (sameSign) {
            EXPECT_NEAR(it->second, r, 0.05) << tracker << " " << trial << " " << method;
        } else {
            EXPECT_NEAR(std::abs(it->second), std::abs(r), 0.05)
                << tracker << " " << trial << " " << method;
            EXPECT_NE(tracker, "azure_kinect") << "a depth tracker's joints are the centres";
        }
    }
    // The views name the device by its tracker ("Azure Kinect 1"), not "Kinect".
    EXPECT_NE(io::getTrackerDeviceName(p.data->session.tracker), "Kinect");
    // What the skeleton lacks is said once per file, not silently dropped.
    if (!orientations) {
        bool said = false;
        for (const auto& t : p.data->trials) {
            for (const auto& n : t.quality.notes) {
                said = said || n.find("SpineMid is") != std::string::npos;
            }
        }
        EXPECT_TRUE(said) << tracker;
    }
}

INSTANTIATE_TEST_SUITE_P(AllTrackers, Trackers,
                         ::testing::Values("azure_kinect", "body25b", "halpe26", "coco17",
                                           "opencap", "blazepose33"));

// A markerless tool's own angles as the method row IK: an OpenCap session whose trials carry an
// OpenSim .mot of their true joint angles in OpenSim's conventions (knee_angle and elbow_flex
// positive in flexion, hip_adduction in adduction, hip_rotation internally), written here from
// the simulator's truth, in the markerless stream's clock. The IK row follows the truth on the
// axes the LaiArnold map covers, is n/a where it covers none (the shoulder) and in the trial
// without a file, and the file's own sign convention is undone by the map (not by the test).
TEST(TrackerAngles, AnOpenSimMotBecomesTheIkRow) {
    const std::string src = makeSession("ideal_opencap", "mini", true, 0, "opencap");
    const std::string dir = kTemp + "/ideal_opencap_ik";
    std::filesystem::remove_all(dir);
    std::filesystem::copy(src, dir, std::filesystem::copy_options::recursive);
    std::filesystem::remove_all(dir + "/.kinframe-cache");
    auto session = io::loadSession(dir);
    ASSERT_TRUE(session.ok());
    std::string skipped;
    for (auto& sub : session->subjects) {
        for (auto& t : sub.trials) {
            const Truth truth = readTruth(t.truth);
            const double offset = truth.events.at("kinect1").first - truth.events.at("mb").first;
            std::string mot = "Coordinates\nversion=1\nnRows=" + std::to_string(truth.time.size()) +
                              "\nnColumns=7\ninDegrees=yes\nendheader\n"
                              "time\tpelvis_tilt\thip_flexion_r\thip_adduction_r\thip_rotation_r\t"
                              "knee_angle_r\telbow_flex_r\n";
            char buf[256];
            for (size_t k = 0; k < truth.time.size(); ++k) {
                std::snprintf(buf, sizeof buf, "%.6f\t0\t%.5f\t%.5f\t%.5f\t%.5f\t%.5f\n",
                              truth.time[k] + offset, truth.values.at("R_hip.xi")[k],
                              truth.values.at("R_hip.eta")[k], truth.values.at("R_hip.zeta")[k],
                              -truth.values.at("R_knee.xi")[k], truth.values.at("R_elbow.xi")[k]);
                mot += buf;
            }
            const std::string key = io::Session::makeTrialKey(sub.id, t);
            if (skipped.empty() && t.movement == "knee_flexion") {
                skipped = key; // one trial without an angles file
                continue;
            }
            const std::string path = std::filesystem::path(t.mb).parent_path().string() + "/ik.mot";
            ASSERT_TRUE(util::writeFileAtomically(path, mot).ok());
            t.angles = path;
        }
    }
    ASSERT_TRUE(io::saveSession(*session).ok());
    const Processed p = process(dir);
    const auto& d = *p.data;
    size_t checked = 0;
    for (size_t ti = 0; ti < d.trials.size(); ++ti) {
        const auto& t = d.trials[ti];
        const auto& mv = d.movements[static_cast<size_t>(t.movementIndex)];
        const size_t joint = static_cast<size_t>(*d.model.findJoint(mv.joint));
        const auto ik = slice(p.analysis->getKinectAngles(ti, "IK"), joint, mv.primaryAxis);
        if (t.key == skipped || mv.joint == "R_shoulder") {
            EXPECT_TRUE(std::isnan(ik.front())) << t.key << ": no coordinate for it";
            continue;
        }
        const Truth truth = readTruth(t.truthPath);
        const auto want = truth.normalised(mv.joint + "." + kAxisNames[mv.primaryAxis],
                                           t.mbEvents.startS, t.mbEvents.endS);
        EXPECT_GT(calcPearson(ik, want), 0.99) << t.key;
        // The same sign and size as the truth (a sign left in the map would give −1 and ~2×).
        double worst = 0;
        for (size_t q = 0; q < want.size(); ++q) {
            worst = std::max(worst, std::abs(ik[q] - want[q]));
        }
        EXPECT_LT(worst, 5.0) << t.key;
        ++checked;
    }
    EXPECT_EQ(checked, 3u); // elbow ×2, knee ×1
}
