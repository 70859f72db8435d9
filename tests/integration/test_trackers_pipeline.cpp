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
