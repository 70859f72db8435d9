// End-to-end tests against the simulator's ground truth (sessions generated in the build folder).

#include "kinframe/io/recording.h"
#include "kinframe/io/session.h"
#include "kinframe/pipeline/analysis.h"
#include "kinframe/pipeline/cohort_stream.h"
#include "kinframe/pipeline/exports.h"
#include "kinframe/pipeline/statistics.h"
#include "kinframe/pipeline/trial_cache.h"
#include "kinframe/signal/gaps.h"
#include "kinframe/sim/simulator.h"
#include "kinframe/util/files.h"
#include "pipeline_support.h"
#include "streams.h"
#include "truth.h"

#include <gtest/gtest.h>

#include <array>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>

using namespace kinframe;
namespace fs = std::filesystem;

using namespace kinframe::test;

TEST(PipelineIdeal, MarkerBasedAnglesEqualTheTruthAndKinectTpCorrelates) {
    const std::string dir = makeSession("ideal", "mini", true);
    const Processed p = process(dir);
    const auto& d = *p.data;
    ASSERT_EQ(d.trials.size(), 6u);
    for (size_t ti = 0; ti < d.trials.size(); ++ti) {
        const auto& t = d.trials[ti];
        const test::Truth truth = test::readTruth(t.truthPath);
        const auto& mv = d.movements[static_cast<size_t>(t.movementIndex)];
        const size_t joint = static_cast<size_t>(*d.model.findJoint(mv.joint));
        const auto mb = p.analysis->getMbAngles(ti);
        const auto tp = p.analysis->getKinectAngles(ti, "TP");
        for (int axis = 0; axis < 3; ++axis) {
            const auto want = truth.normalised(mv.joint + "." + kAxisNames[axis], t.mbEvents.startS,
                                               t.mbEvents.endS);
            EXPECT_LT(maxAbsDiff(slice(mb, joint, axis), want), 0.5)
                << t.key << " " << kAxisNames[axis];
        }
        const auto want = truth.normalised(mv.joint + "." + kAxisNames[mv.primaryAxis],
                                           t.mbEvents.startS, t.mbEvents.endS);
        EXPECT_GT(calcPearson(slice(tp, joint, mv.primaryAxis), want), 0.99) << t.key;
        // The proposed events of the ideal streams are the true ones.
        EXPECT_NEAR(t.mbEvents.startS, truth.events.at("mb").first, 0.011) << t.key;
        EXPECT_NEAR(t.mbEvents.endS, truth.events.at("mb").second, 0.011) << t.key;
    }
}

TEST(PipelineIdeal, ProcessingTwiceGivesIdenticalExports) {
    const std::string dir = makeSession("ideal", "mini", true);
    const Processed a = process(dir);
    const Processed b = process(dir);
    ASSERT_TRUE(pipeline::writeExports(*a.analysis, kTemp + "/twice_a").ok());
    ASSERT_TRUE(pipeline::writeExports(*b.analysis, kTemp + "/twice_b").ok());
    for (const char* f :
         {"curves.csv", "cohort.csv", "stats.csv", "ranking.csv", "quality.csv", "summary.json"}) {
        EXPECT_EQ(*util::readWholeFile(kTemp + "/twice_a/" + f),
                  *util::readWholeFile(kTemp + "/twice_b/" + f))
            << f;
    }
}

TEST(PipelineNoisy, AnglesEventsAndKinectChoiceAgainstTheTruth) {
    const std::string dir = makeSession("noisy", "demo", false, 1);
    const Processed p = process(dir);
    const auto& d = *p.data;
    ASSERT_EQ(d.trials.size(), 50u);
    int chosenRight = 0;
    for (size_t ti = 0; ti < d.trials.size(); ++ti) {
        const auto& t = d.trials[ti];
        const test::Truth truth = test::readTruth(t.truthPath);
        const auto& mv = d.movements[static_cast<size_t>(t.movementIndex)];
        const size_t joint = static_cast<size_t>(*d.model.findJoint(mv.joint));
        const auto want = truth.normalised(mv.joint + "." + kAxisNames[mv.primaryAxis],
                                           t.mbEvents.startS, t.mbEvents.endS);
        EXPECT_LT(
            rmseWithoutOffset(slice(p.analysis->getMbAngles(ti), joint, mv.primaryAxis), want), 3.0)
            << t.key;
        EXPECT_NEAR(t.mbEvents.startS, truth.events.at("mb").first, 0.05) << t.key;
        EXPECT_NEAR(t.mbEvents.endS, truth.events.at("mb").second, 0.05) << t.key;
        const int better =
            truth.kinectError.at("kinect1") <= truth.kinectError.at("kinect2") ? 0 : 1;
        chosenRight += t.chosenKinect == better ? 1 : 0;
    }
    EXPECT_GE(chosenRight, 45)
        << "the Kinect with the smaller error must be chosen in 90 % of trials";
}

TEST(SimulatorTruth, TenPercentCrossingsLieWhereTheProfileSaysTheyMust) {
    // The truth carries two pairs of events: the profile's own onset and end, and the 10 %-of-peak
    // crossings of the noise-free representative point. A raised-cosine lobe 0.5 (1 − cos 2πu)
    // reaches 10 % of its peak at u = acos(0.8) / 2π = 0.1024 of the duration; a point's chord
    // grows slower than its angle, so large rotations cross a little earlier.
    const std::string dir = makeSession("noisy", "demo", false, 1);
    const auto session = io::loadSession(dir + "/session.json");
    ASSERT_TRUE(session.ok());
    const double uLobe = std::acos(0.8) / (2 * M_PI);
    int singleLobe = 0;
    for (const auto& subject : session->subjects) {
        for (const auto& trial : subject.trials) {
            const test::Truth truth = test::readTruth(trial.truth);
            ASSERT_TRUE(truth.events.count("mb")) << trial.truth;
            const auto [onset, end] = truth.repetition;
            const double d = end - onset;
            const auto [start, stop] = truth.events.at("mb");
            EXPECT_LT(start, stop) << trial.truth;
            EXPECT_LE(start, onset + 0.5 * d) << trial.truth;
            if (trial.movement == "forearm_pronation") {
                // The forearm cluster turns about its own long axis: its peak displacement is a
                // few centimetres, and the trunk sway alone can pass 10 % of it before the onset.
                continue;
            }
            // Nothing else moves the point before the profile starts, except the knee that hip
            // rotation bends during the quarter-duration before it.
            const double lead = trial.movement == "hip_rotation" ? 0.25 * d : 0.0;
            EXPECT_GE(start, onset - lead - 1e-9) << trial.truth;
            EXPECT_LE(stop, end + lead + 1e-9) << trial.truth;
            if (trial.movement == "elbow_flexion" || trial.movement == "knee_flexion" ||
                trial.movement == "shoulder_abduction" || trial.movement == "hip_abduction") {
                ++singleLobe;
                EXPECT_NEAR((start - onset) / d, uLobe, 0.04) << trial.truth;
                EXPECT_NEAR((end - stop) / d, uLobe, 0.04) << trial.truth;
            }
            // Each Kinect's events are the same instants in its own clock.
            for (const char* k : {"kinect1", "kinect2"}) {
                ASSERT_TRUE(truth.events.count(k)) << trial.truth;
                EXPECT_NEAR(truth.events.at(k).second - truth.events.at(k).first, stop - start,
                            1e-5)
                    << trial.truth;
            }
        }
    }
    EXPECT_EQ(singleLobe, 4 * 5);
}

TEST(PipelineDemo, ProcessWritesEveryExportAndAMethodChangeChangesOnlyWhatItShould) {
    const std::string dir = makeSession("demo", "demo", false);
    const Processed base = process(dir);
    ASSERT_TRUE(pipeline::writeExports(*base.analysis, kTemp + "/demo_out").ok());
    for (const char* f :
         {"curves.csv", "cohort.csv", "stats.csv", "ranking.csv", "quality.csv", "summary.json"}) {
        EXPECT_TRUE(fs::exists(kTemp + "/demo_out/" + std::string(f))) << f;
    }
    const auto& tables = base.analysis->getTables();
    // Rows only for what was computed: each of the 10 movements analyses one joint; every
    // method row but LM (no learned model).
    EXPECT_EQ(tables.stats.size(), 10u * 1u * (pipeline::kMethodRows.size() - 1) * 3u);
    for (const auto& row : tables.stats) {
        const auto& mv = base.data->movements[static_cast<size_t>(row.movement)];
        EXPECT_TRUE(mv.analyses(base.data->model.joints[static_cast<size_t>(row.joint)].name))
            << mv.id;
        EXPECT_TRUE(!std::isfinite(row.rmse.mean) || row.rmse.mean <= 180.0)
            << mv.id << " " << row.method;
    }
    // A recommendation has the lowest score of its segment's overall rows within the stated
    // tolerance, with the segments below it at their best (recommendation.h), and it is a fixed
    // point: applied and computed again, it recommends the same.
    int recommendedRows = 0;
    for (const auto& rec : tables.ranking) {
        if (!rec.recommended) {
            continue;
        }
        ++recommendedRows;
        EXPECT_TRUE(rec.movement.empty());
        EXPECT_EQ(rec.rank, 1);
        EXPECT_EQ(tables.recommendation.at(rec.segment), rec.method);
        for (const auto& o : tables.ranking) {
            if (o.segment == rec.segment && o.movement.empty() && std::isfinite(o.score)) {
                EXPECT_GE(o.score, rec.score - pipeline::kRecommendToleranceDeg)
                    << rec.segment << ": " << o.method << " scores lower than " << rec.method;
            }
        }
    }
    EXPECT_GE(recommendedRows, 4);
    {
        pipeline::Analysis again(base.data);
        again.recompute(pipeline::makeAnalysisSettings(
            base.data->model, pipeline::applyRecommendation(io::Edits{}, tables)));
        EXPECT_EQ(again.getTables().recommendation, tables.recommendation);
    }
    // Its pair scores follow a change of Euler sequence (their RMSE decomposes with it): an
    // analysis that computed ZYX first gives, after XZY, what a fresh one gives.
    {
        io::Edits xzy;
        xzy.settings.euler = "XZY";
        const auto s = pipeline::makeAnalysisSettings(base.data->model, xzy);
        pipeline::Analysis reused(base.data);
        reused.recompute(pipeline::makeAnalysisSettings(base.data->model, io::Edits{}));
        reused.recompute(s);
        pipeline::Analysis fresh(base.data);
        fresh.recompute(s);
        const auto& a = reused.getTables().pairScores;
        const auto& b = fresh.getTables().pairScores;
        ASSERT_EQ(a.size(), b.size());
        ASSERT_FALSE(a.empty());
        for (size_t i = 0; i < a.size(); ++i) {
            EXPECT_EQ(a[i].rmse, b[i].rmse) << i;
            EXPECT_EQ(a[i].geo, b[i].geo) << i;
        }
    }
    // Change the right thigh's method: only the "selected" rows of the joints with R_thigh change.
    io::Edits edits;
    edits.methods["R_thigh"] = {Method::EB, AlignMode::Off, BranchMode::Exact};
    auto settings = pipeline::makeAnalysisSettings(base.data->model, edits);
    pipeline::Analysis changed(base.data);
    changed.recompute(settings);
    const auto& after = changed.getTables().stats;
    ASSERT_EQ(after.size(), tables.stats.size());
    int differing = 0;
    for (size_t i = 0; i < after.size(); ++i) {
        const auto& a = tables.stats[i];
        const auto& b = after[i];
        const std::string joint = base.data->model.joints[static_cast<size_t>(a.joint)].name;
        const bool mayChange = a.method == "selected" && (joint == "R_hip" || joint == "R_knee");
        const bool same =
            (a.r.mean == b.r.mean || (std::isnan(a.r.mean) && std::isnan(b.r.mean))) &&
            (a.rmse.mean == b.rmse.mean || (std::isnan(a.rmse.mean) && std::isnan(b.rmse.mean)));
        if (!mayChange) {
            EXPECT_TRUE(same) << a.method << " " << joint;
        }
        differing += same ? 0 : 1;
    }
    EXPECT_GT(differing, 0);
}

TEST(PipelineErrors, EventOutsideTheRecordingNamesTheFile) {
    const std::string src = makeSession("ideal", "mini", true);
    const std::string dir = kTemp + "/bad_event";
    fs::remove_all(dir);
    fs::copy(src, dir, fs::copy_options::recursive);
    io::Edits edits;
    edits.events["S01/elbow_flexion/1"] = {EventPair{1.0, 99.0}, EventPair{1.0, 2.0},
                                           EventPair{1.0, 2.0}, "manual"};
    auto session = io::loadSession(dir);
    ASSERT_TRUE(session.ok());
    auto data = pipeline::prepareSession(*session, edits, {});
    ASSERT_FALSE(data.ok());
    EXPECT_NE(data.error().str().find("elbow_flexion/1/mb.tsv"), std::string::npos)
        << data.error().str();
    EXPECT_NE(data.error().str().find("within the recording"), std::string::npos)
        << data.error().str();
    // --keep-going: the other trials are still processed.
    auto kept = pipeline::prepareSession(*session, edits, {}, true);
    ASSERT_TRUE(kept.ok());
    EXPECT_EQ(kept->trials.size(), 5u);
    ASSERT_EQ(kept->failures.size(), 1u);
    EXPECT_EQ(kept->failures[0].key, "S01/elbow_flexion/1");
}

TEST(PipelineErrors, MissingFileAndMissingClusterMarker) {
    const std::string src = makeSession("ideal", "mini", true);
    const std::string dir = kTemp + "/bad_files";
    fs::remove_all(dir);
    fs::copy(src, dir, fs::copy_options::recursive);
    fs::remove(dir + "/S01/knee_flexion/2/kinect2.csv");
    auto missing = io::loadSession(dir);
    ASSERT_FALSE(missing.ok());
    EXPECT_NE(missing.error().str().find("knee_flexion/2/kinect2.csv"), std::string::npos)
        << missing.error().str();
    EXPECT_NE(missing.error().str().find("session.json"), std::string::npos);
    fs::copy(src + "/S01/knee_flexion/2/kinect2.csv", dir + "/S01/knee_flexion/2/kinect2.csv");
    // Rename a cluster marker in the static trial.
    std::string text = *util::readWholeFile(dir + "/S01/static/mb.tsv");
    for (size_t p = text.find("RTH3"); p != std::string::npos; p = text.find("RTH3", p)) {
        text.replace(p, 4, "XTH3");
    }
    ASSERT_TRUE(util::writeFileAtomically(dir + "/S01/static/mb.tsv", text).ok());
    auto session = io::loadSession(dir);
    ASSERT_TRUE(session.ok());
    // The static trial lacks a marker of the right thigh's cluster: the session is prepared,
    // the right thigh is unavailable in every trial (never calibrated, never computed from
    // other markers), every other segment is as before.
    auto data = pipeline::prepareSession(*session, {}, {});
    ASSERT_TRUE(data.ok()) << data.error().str();
    const auto thigh = static_cast<size_t>(*data->model.findSegment("R_thigh"));
    const auto forearm = static_cast<size_t>(*data->model.findSegment("R_forearm"));
    const size_t S = data->model.segments.size();
    EXPECT_FALSE(data->subjects[0].calibrated[thigh]);
    for (const auto& t : data->trials) {
        ASSERT_EQ(t.unavailable.size(), S);
        for (size_t s = 0; s < S; ++s) {
            EXPECT_EQ(t.unavailable[s], s == thigh ? "no RTH3" : "") << t.key << " " << s;
        }
        for (size_t p = 0; p < 101; ++p) {
            EXPECT_FALSE(t.mbFrames[p * S + thigh].allFinite());
            EXPECT_TRUE(t.mbFrames[p * S + forearm].allFinite());
        }
    }
}

TEST(Simulator, SameSeedSameBytes) {
    auto o = sim::makePreset("mini");
    ASSERT_TRUE(o.ok());
    o->movements = {"elbow_flexion"};
    o->repetitions = 1;
    o->outDir = kTemp + "/det_a";
    fs::remove_all(o->outDir);
    ASSERT_TRUE(sim::simulateSession(*o).ok());
    o->outDir = kTemp + "/det_b";
    fs::remove_all(o->outDir);
    ASSERT_TRUE(sim::simulateSession(*o).ok());
    for (const char* f :
         {"S01/static/mb.tsv", "S01/elbow_flexion/1/mb.tsv", "S01/elbow_flexion/1/kinect1.csv",
          "S01/elbow_flexion/1/truth.csv", "S01/subject.json"}) {
        EXPECT_EQ(*util::readWholeFile(kTemp + "/det_a/" + f),
                  *util::readWholeFile(kTemp + "/det_b/" + f))
            << f;
    }
}

TEST(Simulator, CommittedMiniSessionMatchesTheSimulator) {
    const std::string committed = std::string(KINFRAME_SAMPLE_SESSIONS_DIR) + "/mini";
    ASSERT_TRUE(fs::exists(committed + "/session.json")) << "sample_sessions/mini is missing";
    auto o = sim::makePreset("mini");
    o->outDir = kTemp + "/mini_regenerated";
    fs::remove_all(o->outDir);
    ASSERT_TRUE(sim::simulateSession(*o).ok());
    size_t compared = 0;
    // What KinFrame writes into a session folder (the user's edits, the prepared-trial cache
    // the window and `process` keep there) is not the simulator's.
    for (auto it = fs::recursive_directory_iterator(committed);
         it != fs::recursive_directory_iterator(); ++it) {
        const auto& e = *it;
        if (e.is_directory() && e.path().filename() == ".kinframe-cache") {
            it.disable_recursion_pending();
            continue;
        }
        if (!e.is_regular_file() || e.path().filename() == "kinframe.json") {
            continue;
        }
        const std::string rel = fs::relative(e.path(), committed).string();
        if (rel == "session.json") {
            continue; // absolute folder differs; its content is checked by loading it
        }
        EXPECT_EQ(*util::readWholeFile(e.path().string()),
                  *util::readWholeFile(o->outDir + "/" + rel))
            << rel;
        ++compared;
    }
    EXPECT_GT(compared, 20u);
    EXPECT_TRUE(io::loadSession(committed).ok());
}

namespace {

// Six subjects (seed 1) of elbow flexion, two repetitions each, simulated once; "" on failure.
std::string makeSixSubjectElbow() {
    auto o = sim::makePreset("demo");
    if (!o) {
        return "";
    }
    o->subjects = 6;
    o->repetitions = 2;
    o->movements = {"elbow_flexion"};
    o->seed = 1;
    const std::string dir = kTemp + "/outlier_clean";
    return test::simulateOnce(*o, dir) ? dir : "";
}

} // namespace

// One subject's Kinect made an outlier (its right elbow and wrist joints swapped in every
// elbow-flexion recording): the table, both bands and the ranking leave out the same subject.
TEST(PipelineOutliers, OneSetOfSubjectsForTheTableTheBandsAndTheRanking) {
    // Simulated once; the test works on a fresh copy each run.
    const std::string clean = makeSixSubjectElbow();
    ASSERT_FALSE(clean.empty());
    const auto elbowJoint = [](const pipeline::SessionData& d) {
        return *d.model.findJoint("R_elbow");
    };
    {
        // The premise: no subject of the clean session is an outlier of the elbow's TP cells,
        // so the one made below is the only one.
        const auto c = process(clean);
        for (const auto& row : c.analysis->getTables().stats) {
            if (row.method == "TP" && row.joint == elbowJoint(*c.data)) {
                ASSERT_TRUE(row.outliers.empty()) << "axis " << row.axis << ": " << row.outliers[0];
            }
        }
    }
    const std::string dir = kTemp + "/outlier";
    fs::remove_all(dir);
    fs::copy(clean, dir, fs::copy_options::recursive);
    {
        auto session = io::loadSession(dir);
        ASSERT_TRUE(session.ok());
        const auto& names = io::getKinectJointNames();
        const size_t elbow = static_cast<size_t>(
            std::find(names.begin(), names.end(), "ElbowRight") - names.begin());
        const size_t wrist = static_cast<size_t>(
            std::find(names.begin(), names.end(), "WristRight") - names.begin());
        for (const auto& t : session->subjects.back().trials) {
            for (const auto& k : t.kinect) {
                auto rec = io::readKinectCsv(k);
                ASSERT_TRUE(rec.ok());
                for (size_t f = 0; f < rec->frameCount(); ++f) {
                    std::swap(rec->samples[f * 25 + elbow], rec->samples[f * 25 + wrist]);
                }
                ASSERT_TRUE(io::writeKinectCsv(*rec, k).ok());
            }
        }
    }
    const auto p = process(dir);
    const auto& tables = p.analysis->getTables();
    const std::string outlier = p.data->subjects.back().id;
    int movement = -1;
    for (size_t m = 0; m < p.data->movements.size(); ++m) {
        if (p.data->movements[m].id == "elbow_flexion") {
            movement = static_cast<int>(m);
        }
    }
    const auto joint = p.data->model.findJoint("R_elbow");
    ASSERT_GE(movement, 0);
    ASSERT_TRUE(joint);
    double tpR = 0;
    double tpPrimaryR = NAN;
    int tpAxes = 0;
    const int primary = p.data->movements[static_cast<size_t>(movement)].primaryAxis;
    for (const auto& row : tables.stats) {
        if (row.movement != movement || row.joint != *joint || row.method != "TP") {
            continue;
        }
        // The table: the outlier is named and left out.
        ASSERT_EQ(row.outliers, std::vector<std::string>{outlier}) << "axis " << row.axis;
        EXPECT_EQ(row.r.n, 5);
        // Both bands of the cell: over the same five subjects.
        int bands = 0;
        for (const auto& c : tables.curves) {
            if (c.movement == movement && c.joint == *joint && c.axis == row.axis &&
                c.method == "TP") {
                EXPECT_EQ(c.curve.n, 5) << c.system << " band, axis " << row.axis;
                ++bands;
            }
        }
        EXPECT_EQ(bands, 2) << "an MB and a Kinect band for the TP cell";
        if (row.r.n > 0) {
            tpR += row.r.mean;
            ++tpAxes;
            if (row.axis == primary) {
                tpPrimaryR = row.r.mean;
            }
        }
    }
    ASSERT_EQ(tpAxes, 3);
    ASSERT_TRUE(std::isfinite(tpPrimaryR));
    // The ranking: with every segment at TP, the forearm's TP score for elbow flexion is the
    // table's TP cell's r on the movement's primary axis, over the same subjects.
    bool ranked = false;
    for (const auto& r : tables.ranking) {
        if (r.segment == "R_forearm" && r.movement == "elbow_flexion" && r.method == "TP") {
            EXPECT_NEAR(r.meanR, tpPrimaryR, 1e-12);
            ranked = true;
        }
    }
    EXPECT_TRUE(ranked);
    // NaN-safe percentiles (numpy.nanpercentile's values).
    EXPECT_DOUBLE_EQ(calcPercentile({1.0, NAN, 3.0, 2.0}, 50.0), 2.0);
    EXPECT_TRUE(std::isnan(calcPercentile({NAN, NAN}, 50.0)));
}

// KS on a simulated cohort (SIMULATOR.md: the Kinect files carry SDK-convention orientations):
// the ideal session's KS angles follow the truth of every axis of each movement's joint, to the
// constant that the static twist alignment leaves; the noisy demo's (2° orientation error) to a
// few degrees. KS reads the orientations only: its frames do not depend on the joint positions
// of the segment's own bone.
TEST(PipelineKs, SensorOrientationsFollowTheTruthOnSimulatedSessions) {
    for (const bool ideal : {true, false}) {
        const std::string dir =
            ideal ? makeSession("ideal", "mini", true) : makeSession("noisy", "demo", false, 1);
        const Processed p = process(dir);
        const auto& d = *p.data;
        ASSERT_FALSE(d.trials.empty());
        // Per movement: the lowest r and the largest RMSE (offset removed) on the primary axis,
        // and the largest RMSE on the other two.
        std::map<std::string, std::array<double, 3>> worst;
        for (size_t ti = 0; ti < d.trials.size(); ++ti) {
            const auto& t = d.trials[ti];
            ASSERT_EQ(t.kinectNorm.size(), 101u * 100u) << "orientations ride with the joints";
            const test::Truth truth = test::readTruth(t.truthPath);
            const auto& mv = d.movements[static_cast<size_t>(t.movementIndex)];
            const size_t joint = static_cast<size_t>(*d.model.findJoint(mv.joint));
            const auto ks = p.analysis->getKinectAngles(ti, "KS");
            auto& w = worst.try_emplace(mv.id, std::array<double, 3>{1.0, 0.0, 0.0}).first->second;
            for (int axis = 0; axis < 3; ++axis) {
                const auto want = truth.normalised(mv.joint + "." + kAxisNames[axis],
                                                   t.mbEvents.startS, t.mbEvents.endS);
                const double e = rmseWithoutOffset(slice(ks, joint, axis), want);
                if (axis == mv.primaryAxis) {
                    w[0] = std::min(w[0], calcPearson(slice(ks, joint, axis), want));
                    w[1] = std::max(w[1], e);
                } else {
                    w[2] = std::max(w[2], e);
                }
            }
        }
        for (const auto& [movement, w] : worst) {
            std::printf("KS, %s %s: primary r ≥ %.3f, RMSE ≤ %.1f°; other axes ≤ %.1f°\n",
                        ideal ? "ideal" : "noisy", movement.c_str(), w[0], w[1], w[2]);
            if (ideal) {
                EXPECT_GT(w[0], 0.998) << movement;
                EXPECT_LT(w[1], 3.5) << movement;
                EXPECT_LT(w[2], 7.5) << movement; // the twist the alignment to TP leaves
            } else if (movement != "forearm_pronation") {
                EXPECT_GT(w[0], 0.93) << movement;
                EXPECT_LT(w[1], 10.0) << movement;
            }
            // (forearm pronation is the forearm's twist itself, which the static alignment takes
            // from the TP forearm frame at rest: ill-conditioned with the elbow nearly straight.)
        }
        // What alignment cannot blur: each limb's KS ζ lies along its Kinect bone (n).
        for (const char* name :
             {"R_arm", "R_forearm", "R_thigh", "R_leg", "L_arm", "L_forearm", "L_thigh", "L_leg"}) {
            const SegmentDef& seg =
                d.model.segments[static_cast<size_t>(*d.model.findSegment(name))];
            std::vector<double> zetaError;
            for (const auto& t : d.trials) {
                for (size_t k = 0; k < 101; ++k) {
                    const std::span<const Vec3> sample(t.kinectNorm.data() + k * 100, 100);
                    const Mat3 R = calcKsFrame(seg, sample);
                    const Vec3 n = calcTwoPointDirection(seg, sample);
                    zetaError.push_back(std::acos(std::clamp(R.col(1).dot(n), -1.0, 1.0)) * 180 /
                                        M_PI);
                }
            }
            std::sort(zetaError.begin(), zetaError.end());
            const double medianZeta = zetaError[zetaError.size() / 2];
            EXPECT_LT(medianZeta, ideal ? 0.5 : 12.0)
                << name; // noisy: the joints are off the bones
            std::printf("KS, %s %s: median angle of ζ to the Kinect bone %.2f°\n",
                        ideal ? "ideal" : "noisy", name, medianZeta);
        }
    }
}

namespace {

// Bit for bit (NaN equal to NaN).
bool sameBits(double a, double b) {
    return std::memcmp(&a, &b, sizeof a) == 0;
}
bool sameBits(const std::vector<double>& a, const std::vector<double>& b) {
    return a.size() == b.size() &&
           (a.empty() || std::memcmp(a.data(), b.data(), 8 * a.size()) == 0);
}
bool sameSummary(const Summary& a, const Summary& b) {
    return sameBits(a.mean, b.mean) && sameBits(a.sd, b.sd) && a.n == b.n &&
           a.excluded == b.excluded;
}
bool sameBa(const BlandAltman& a, const BlandAltman& b) {
    return a.n == b.n && sameBits(a.bias, b.bias) && sameBits(a.sd, b.sd) &&
           sameBits(a.loaLow, b.loaLow) && sameBits(a.loaHigh, b.loaHigh) &&
           sameBits(a.biasCiLow, b.biasCiLow) && sameBits(a.biasCiHigh, b.biasCiHigh) &&
           sameBits(a.loaLowCiLow, b.loaLowCiLow) && sameBits(a.loaLowCiHigh, b.loaLowCiHigh) &&
           sameBits(a.loaHighCiLow, b.loaHighCiLow) && sameBits(a.loaHighCiHigh, b.loaHighCiHigh);
}
bool sameIcc(const Icc& a, const Icc& b) {
    return sameBits(a.value, b.value) && sameBits(a.ciLow, b.ciLow) && sameBits(a.ciHigh, b.ciHigh);
}

} // namespace

// The analysis cache gives back every field of the tables, and an analysis that takes them
// computes per-trial series equal to those of one that computed everything.
TEST(AnalysisCache, TablesComeBackFieldForFieldAndSeriesFollowOnFirstUse) {
    // Six subjects: enough for SPM clusters and ICCs.
    const std::string dir = makeSixSubjectElbow();
    ASSERT_FALSE(dir.empty());
    auto session = io::loadSession(dir);
    ASSERT_TRUE(session.ok());
    pipeline::ProcessingOptions o = pipeline::makeProcessingOptions({});
    o.useCache = true;
    o.cacheDir = kTemp + "/analysis_cache";
    fs::remove_all(o.cacheDir);
    auto prepared = pipeline::prepareSession(*session, {}, o);
    ASSERT_TRUE(prepared.ok()) << prepared.error().str();
    ASSERT_FALSE(prepared->signature.empty());
    auto data = std::make_shared<const pipeline::SessionData>(std::move(*prepared));
    const auto settings = pipeline::makeAnalysisSettings(data->model, {});
    EXPECT_EQ(pipeline::loadCachedTables(*data, settings), nullptr); // nothing saved yet
    pipeline::Analysis full(data);
    full.recompute(settings);
    ASSERT_TRUE(pipeline::saveCachedTables(full).ok());
    const auto loaded = pipeline::loadCachedTables(*data, settings);
    ASSERT_NE(loaded, nullptr);
    const auto& a = full.getTables();
    const auto& b = *loaded;

    ASSERT_EQ(a.curves.size(), b.curves.size());
    for (size_t i = 0; i < a.curves.size(); ++i) {
        const auto& x = a.curves[i];
        const auto& y = b.curves[i];
        EXPECT_TRUE(x.movement == y.movement && x.joint == y.joint && x.system == y.system &&
                    x.method == y.method && x.axis == y.axis && x.curve.n == y.curve.n &&
                    sameBits(x.curve.mean, y.curve.mean) && sameBits(x.curve.sd, y.curve.sd))
            << "curve " << i;
    }
    ASSERT_EQ(a.stats.size(), b.stats.size());
    size_t withClusters = 0, withRom = 0;
    for (size_t i = 0; i < a.stats.size(); ++i) {
        const auto& x = a.stats[i];
        const auto& y = b.stats[i];
        EXPECT_TRUE(
            x.movement == y.movement && x.joint == y.joint && x.method == y.method &&
            x.axis == y.axis && sameSummary(x.r, y.r) && sameSummary(x.rmse, y.rmse) &&
            sameSummary(x.geo, y.geo) && x.outliers == y.outliers && sameBa(x.pooled, y.pooled) &&
            sameBa(x.rom, y.rom) && sameIcc(x.romIcc.icc21, y.romIcc.icc21) &&
            sameIcc(x.romIcc.icc31, y.romIcc.icc31) && sameBits(x.romKinect, y.romKinect) &&
            sameBits(x.romMb, y.romMb) && x.spm.n == y.spm.n && sameBits(x.spm.fwhm, y.spm.fwhm) &&
            sameBits(x.spm.threshold, y.spm.threshold) && sameBits(x.spm.t, y.spm.t) &&
            x.spm.clusters.size() == y.spm.clusters.size())
            << "stats row " << i;
        for (size_t k = 0; k < std::min(x.spm.clusters.size(), y.spm.clusters.size()); ++k) {
            const auto& c = x.spm.clusters[k];
            const auto& e = y.spm.clusters[k];
            EXPECT_TRUE(sameBits(c.start, e.start) && sameBits(c.end, e.end) &&
                        sameBits(c.p, e.p) && c.sign == e.sign)
                << "stats row " << i << " cluster " << k;
        }
        withClusters += x.spm.clusters.empty() ? 0 : 1;
        withRom += x.romKinect.empty() ? 0 : 1;
    }
    EXPECT_GT(withClusters, 0u); // the premise: the fields compared are not all empty
    EXPECT_GT(withRom, 0u);
    ASSERT_EQ(a.ranking.size(), b.ranking.size());
    for (size_t i = 0; i < a.ranking.size(); ++i) {
        const auto& x = a.ranking[i];
        const auto& y = b.ranking[i];
        EXPECT_TRUE(x.segment == y.segment && x.joint == y.joint && x.movement == y.movement &&
                    x.method == y.method && x.rank == y.rank && sameBits(x.meanR, y.meanR) &&
                    sameBits(x.meanRmse, y.meanRmse) && x.recommended == y.recommended &&
                    x.note == y.note)
            << "ranking row " << i;
    }
    EXPECT_FALSE(a.recommendation.empty());
    EXPECT_EQ(a.recommendation, b.recommendation);

    // An analysis that adopts the tables: not complete, and its series, computed on first use,
    // are the full analysis's, bit for bit.
    pipeline::Analysis quick(data);
    ASSERT_TRUE(quick.adoptTables(settings, loaded));
    EXPECT_FALSE(quick.isComplete());
    EXPECT_TRUE(full.isComplete());
    for (size_t t = 0; t < data->trials.size(); t += 7) {
        EXPECT_TRUE(sameBits(quick.getMbAngles(t), full.getMbAngles(t))) << t;
        for (const auto& row : pipeline::kMethodRows) {
            for (size_t j = 0; j < data->model.joints.size(); ++j) {
                const auto q = quick.getJointSeries(t, row, j);
                const auto f = full.getJointSeries(t, row, j);
                ASSERT_TRUE(q && f);
                EXPECT_TRUE(sameBits(*q, *f)) << t << " " << row << " " << j;
            }
        }
    }

    // Other settings, or other data: not these tables.
    auto other = settings;
    other.selected[0].method = other.selected[0].method == Method::EB ? Method::HH : Method::EB;
    EXPECT_EQ(pipeline::loadCachedTables(*data, other), nullptr);
    other = settings;
    other.band = other.band == BandMode::Thesis ? BandMode::Between : BandMode::Thesis;
    EXPECT_EQ(pipeline::loadCachedTables(*data, other), nullptr);
    pipeline::SessionData changed = *data;
    changed.signature += "x";
    EXPECT_EQ(pipeline::loadCachedTables(changed, settings), nullptr);
    EXPECT_NE(pipeline::getAnalysisSignature(*data, settings), "");
    changed.signature.clear(); // prepared without the cache: no analysis cache either
    EXPECT_EQ(pipeline::getAnalysisSignature(changed, settings), "");
}

// Prepared and analysed movement by movement (kinframe-cli process): the tables of the whole
// cohort analysed at once, bit for bit, and each trial's exported series and counts.
TEST(PipelineStreaming, MovementByMovementGivesTheWholeCohortsTablesAndSeries) {
    auto o = sim::makePreset("demo");
    ASSERT_TRUE(o.ok());
    o->subjects = 4;
    o->repetitions = 2;
    // Two movements of the shoulder: its ranking sums over them.
    o->movements = {"shoulder_flexion", "shoulder_abduction", "elbow_flexion"};
    o->seed = 11;
    const std::string dir = kTemp + "/streaming";
    ASSERT_TRUE(test::simulateOnce(*o, dir));
    auto session = io::loadSession(dir);
    ASSERT_TRUE(session.ok()) << session.error().str();
    // Settings other than the defaults, and a trial and a subject left out.
    io::Edits edits;
    edits.methods["forearm"] = SegmentSettings{Method::EB};
    edits.excludedTrials.push_back(session->subjects[1].id + "~elbow_flexion~2");
    edits.excludedSubjects.push_back(session->subjects[3].id);
    const auto options = pipeline::makeProcessingOptions(edits);

    auto prepared = pipeline::prepareSession(*session, edits, options);
    ASSERT_TRUE(prepared.ok()) << prepared.error().str();
    auto data = std::make_shared<const pipeline::SessionData>(std::move(*prepared));
    pipeline::Analysis whole(data);
    const auto settings = pipeline::makeAnalysisSettings(data->model, edits);
    ASSERT_TRUE(whole.recompute(settings));

    auto streamed = pipeline::analyseByMovement(*session, edits, options, false);
    ASSERT_TRUE(streamed.ok()) << streamed.error().str();

    // Every field of the tables (the cache's encoding writes each one).
    const auto& a = whole.getTables();
    const auto& b = streamed->tables;
    EXPECT_EQ(a.stats.size(), b.stats.size());
    EXPECT_EQ(a.curves.size(), b.curves.size());
    EXPECT_EQ(a.ranking.size(), b.ranking.size());
    EXPECT_EQ(a.recommendation, b.recommendation);
    EXPECT_TRUE(pipeline::encodeCohortTables(a, "") == pipeline::encodeCohortTables(b, ""));
    size_t ranked = 0;
    for (size_t i = 0; i < a.ranking.size() && i < b.ranking.size(); ++i) {
        const auto& x = a.ranking[i];
        const auto& y = b.ranking[i];
        EXPECT_TRUE(x.segment == y.segment && x.movement == y.movement && x.method == y.method &&
                    x.rank == y.rank && sameBits(x.meanR, y.meanR) && x.note == y.note)
            << "ranking row " << i << ": " << x.segment << " " << x.movement << " " << x.method;
        ranked += x.rank > 0 && !x.movement.empty() ? 1 : 0;
    }
    EXPECT_GT(ranked, 0u);

    // The trials: the same, in the same order, with their frames and positions dropped.
    ASSERT_EQ(streamed->data.trials.size(), data->trials.size());
    ASSERT_EQ(streamed->trials.size(), data->trials.size());
    EXPECT_EQ(streamed->data.trials.size(), 4u * 3u * 2u);
    for (size_t ti = 0; ti < data->trials.size(); ++ti) {
        const auto& t = data->trials[ti];
        const auto& s = streamed->data.trials[ti];
        EXPECT_EQ(t.key, s.key);
        EXPECT_EQ(t.excluded, s.excluded) << t.key;
        EXPECT_TRUE(s.mbFrames.empty() && s.kinectNorm.empty()) << t.key;
        const auto& r = streamed->trials[ti];
        const size_t j = static_cast<size_t>(
            *data->model.findJoint(data->movements[static_cast<size_t>(t.movementIndex)].joint));
        const auto& mb = whole.getMbAngles(ti);
        EXPECT_TRUE(
            sameBits(r.mb, std::vector<double>(mb.begin() + static_cast<long>(j * 303),
                                               mb.begin() + static_cast<long>(j * 303 + 303))))
            << t.key;
        ASSERT_EQ(r.rows.size(), pipeline::kMethodRows.size() * 303);
        for (size_t row = 0; row < pipeline::kMethodRows.size(); ++row) {
            const auto series = whole.getJointSeries(ti, pipeline::kMethodRows[row], j);
            EXPECT_TRUE(
                sameBits(std::vector<double>(r.rows.begin() + static_cast<long>(row * 303),
                                             r.rows.begin() + static_cast<long>(row * 303 + 303)),
                         std::vector<double>(series->begin(), series->begin() + 303)))
                << t.key << " " << pipeline::kMethodRows[row];
        }
        const auto q = whole.getKinectQuality(ti);
        EXPECT_TRUE(q.samples == r.kinectQuality.samples && q.invalid == r.kinectQuality.invalid &&
                    q.illConditioned == r.kinectQuality.illConditioned &&
                    q.branchSwitches == r.kinectQuality.branchSwitches)
            << t.key;
        EXPECT_EQ(whole.getMbGimbalCount(ti), r.mbGimbalCount) << t.key;
    }
}

namespace {

// A committed Kinect recording (positions, states and SDK orientations) with gaps added: joint 5
// (the left elbow) untracked for a run, joint 9 (the right elbow) twice.
io::Recording kinectWithGaps() {
    auto rec = io::readRecording(std::string(KINFRAME_SAMPLE_SESSIONS_DIR) +
                                 "/mini/S01/elbow_flexion/1/kinect1.csv");
    EXPECT_TRUE(rec) << (rec ? "" : rec.error().str());
    EXPECT_TRUE(rec->hasOrientations());
    const size_t n = rec->frameCount();
    for (size_t k = 20; k < 31; ++k) {
        rec->states[k * 25 + 5] = kNotTracked;
    }
    for (size_t k : {std::size_t{5}, std::size_t{6}, n / 2, n / 2 + 1, n / 2 + 2}) {
        rec->states[k * 25 + 9] = kNotTracked;
    }
    return std::move(*rec);
}

std::string describe(const Result<pipeline::UniformStream>& r) {
    return r ? std::string("prepared") : r.error().str();
}

} // namespace

// Of two Kinects only the representative joint is prepared before the choice: that joint's
// values must be the bits of preparing every joint, with the same quality counts and warnings.
TEST(KinectPreparation, OneJointHasTheBitsOfEveryJointAndTheSameCounts) {
    const io::Recording rec = kinectWithGaps();
    const pipeline::ProcessingOptions o;
    pipeline::TrialQuality qAll;
    auto all = pipeline::detail::prepareKinect(rec, o, qAll);
    ASSERT_TRUE(all) << describe(all);
    EXPECT_GT(qAll.kinectSamplesFilled, 0u);
    for (int only : {5, 9, 1}) {
        pipeline::TrialQuality q;
        auto one = pipeline::detail::prepareKinect(rec, o, q, only);
        ASSERT_TRUE(one) << describe(one);
        EXPECT_EQ(q.kinectSamplesFilled, qAll.kinectSamplesFilled);
        EXPECT_EQ(q.kinectInferred, qAll.kinectInferred);
        EXPECT_EQ(q.kinectDuplicates, qAll.kinectDuplicates);
        EXPECT_EQ(q.warnings, qAll.warnings);
        ASSERT_EQ(one->samples, all->samples);
        ASSERT_EQ(one->points, all->points);
        EXPECT_EQ(one->t0, all->t0);
        size_t same = 0, nan = 0, finite = 0;
        for (size_t k = 0; k < one->samples; ++k) {
            for (size_t p = 0; p < one->points; ++p) {
                const size_t joint = p < 25 ? p : (p - 25) / 3;
                const Vec3& a = one->data[k * one->points + p];
                const Vec3& b = all->data[k * all->points + p];
                if (joint == static_cast<size_t>(only)) {
                    same += std::memcmp(a.data(), b.data(), sizeof(double) * 3) == 0 ? 1 : 0;
                    finite += a.allFinite() ? 1 : 0;
                } else {
                    nan += a.array().isNaN().all() ? 1 : 0;
                }
            }
        }
        // The joint's position and its orientation's three columns.
        const size_t wantedPoints = 4;
        EXPECT_EQ(same, one->samples * wantedPoints) << "joint " << only;
        EXPECT_EQ(finite, one->samples * wantedPoints) << "joint " << only;
        EXPECT_EQ(nan, one->samples * (one->points - wantedPoints)) << "joint " << only;
    }
}

// A joint that is only checked fails as it would fail when prepared: too few valid samples, a
// sample that is not finite inside a gap-filled point, and one in a point without gaps (the
// resampling's check).
TEST(KinectPreparation, AJointOnlyCheckedFailsAsItWouldWhenPrepared) {
    const pipeline::ProcessingOptions o;
    auto expectSameFailure = [&](const io::Recording& rec, const std::string& what) {
        pipeline::TrialQuality qa, qb;
        auto all = pipeline::detail::prepareKinect(rec, o, qa);
        auto one = pipeline::detail::prepareKinect(rec, o, qb, 0);
        ASSERT_FALSE(all) << what;
        EXPECT_EQ(describe(one), describe(all)) << what;
        EXPECT_NE(describe(all).find(what), std::string::npos) << describe(all);
    };
    io::Recording fewValid = kinectWithGaps();
    for (size_t k = 1; k < fewValid.frameCount(); ++k) {
        fewValid.states[k * 25 + 13] = kNotTracked;
    }
    // A joint tracked in one frame only is absent (NaN, named in the warnings), whether it is
    // prepared or only checked (UI-PRMD's skeleton has no hands: README "A real cohort").
    {
        pipeline::TrialQuality qa, qb;
        auto all = pipeline::detail::prepareKinect(fewValid, o, qa);
        auto one = pipeline::detail::prepareKinect(fewValid, o, qb, 0);
        ASSERT_TRUE(all) << describe(all);
        ASSERT_TRUE(one) << describe(one);
        for (size_t k = 0; k < all->samples; ++k) {
            EXPECT_FALSE(all->data[k * all->points + 13].allFinite()) << k;
        }
        const std::string joint = fewValid.labels[13];
        // A note (absent by the file's design), not a warning to check.
        auto names = [&](const pipeline::TrialQuality& q) {
            return std::any_of(q.notes.begin(), q.notes.end(), [&](const std::string& w) {
                return w.find("absent: " + joint) != std::string::npos;
            });
        };
        EXPECT_TRUE(names(qa));
        EXPECT_TRUE(names(qb));
    }
    io::Recording infGap = kinectWithGaps();
    infGap.samples[40 * 25 + 5].y() = std::numeric_limits<double>::infinity();
    expectSameFailure(infGap, "not finite");
    io::Recording infNoGap = kinectWithGaps();
    infNoGap.samples[40 * 25 + 12].z() = std::numeric_limits<double>::infinity();
    expectSameFailure(infNoGap, "resample: channel 38");
}

// Sync that says when it fails: on the demo's first trial, sync_r (the zero-lag r of the two
// representative points over their events) is above the threshold; with the MB start event
// dragged by 0.3 s (the user's events, kept as given) it falls below it, the trial is not
// excluded, and the other trials keep theirs.
TEST(PipelineSync, AnEventMovedByHandIsFlaggedBySyncR) {
    const std::string dir = makeSession("sync_demo", "demo", false, 1);
    const Processed before = process(dir);
    const auto& t0 = before.data->trials.front();
    ASSERT_GE(t0.syncR, kSyncThreshold) << t0.key;
    io::Edits edits;
    io::TrialEvents ev;
    ev.mb = EventPair{t0.mbEvents.startS + 0.3, t0.mbEvents.endS};
    ev.kinect1 = t0.kinectEvents[0];
    if (t0.kinectEvents.size() > 1) {
        ev.kinect2 = t0.kinectEvents[1];
    }
    edits.events[t0.key] = ev;
    const Processed after = process(dir, edits);
    const auto& moved = after.data->trials.front();
    ASSERT_EQ(moved.key, t0.key);
    std::printf("%s: sync_r %.3f, with the MB start moved by 0.3 s %.3f\n", t0.key.c_str(),
                t0.syncR, moved.syncR);
    EXPECT_LT(moved.syncR, kSyncThreshold);
    EXPECT_FALSE(moved.excluded);
    for (size_t i = 1; i < after.data->trials.size(); ++i) {
        EXPECT_EQ(after.data->trials[i].syncR, before.data->trials[i].syncR)
            << after.data->trials[i].key;
    }
}
