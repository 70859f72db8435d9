// Paths the default settings never take, end to end on the ideal mini session against the
// simulator's truth: C3D input in every byte order and number type, the Butterworth filter, the
// svd cluster fit, and a non-ZYX Euler sequence.

#include "kinframe/io/recording.h"
#include "kinframe/io/session.h"
#include "kinframe/pipeline/analysis.h"
#include "kinframe/pipeline/exports.h"
#include "kinframe/pipeline/views.h"
#include "kinframe/util/files.h"
#include "pipeline_support.h"
#include "truth.h"

#include <gtest/gtest.h>

#include <array>

#include <algorithm>
#include <filesystem>
#include <functional>

using namespace kinframe;
using namespace kinframe::test;
namespace fs = std::filesystem;

namespace {

std::string idealMini() {
    return makeSession("ideal", "mini", true);
}

// A copy of a session whose MB recordings went through `change` (given the recording, it writes
// the new file and returns its path).
std::string
copySession(const std::string& src, const std::string& name,
            const std::function<std::string(const io::Recording&, const std::string&)>& change) {
    const std::string dst = kTemp + "/" + name;
    fs::remove_all(dst);
    fs::copy(src, dst, fs::copy_options::recursive);
    auto session = io::loadSession(dst);
    EXPECT_TRUE(session.ok()) << session.error().str();
    auto rewrite = [&](std::string& path) {
        auto rec = io::readRecording(path);
        ASSERT_TRUE(rec.ok()) << rec.error().str();
        const std::string written = change(*rec, path);
        if (written != path) {
            fs::remove(path); // the new file must be what is read
            path = written;
        }
    };
    for (auto& s : session->subjects) {
        rewrite(s.staticMb);
        for (auto& t : s.trials) {
            rewrite(t.mb);
        }
    }
    EXPECT_TRUE(io::saveSession(*session).ok());
    return dst;
}

// The largest difference, over every trial and axis of its analysed joint, between two runs.
double maxDiffOfAnalysedJoints(const Processed& a, const Processed& b) {
    double m = 0;
    const auto& d = *a.data;
    EXPECT_EQ(d.trials.size(), b.data->trials.size());
    for (size_t ti = 0; ti < d.trials.size(); ++ti) {
        const auto& mv = d.movements[static_cast<size_t>(d.trials[ti].movementIndex)];
        const size_t joint = static_cast<size_t>(*d.model.findJoint(mv.joint));
        for (int axis = 0; axis < 3; ++axis) {
            m = std::max(m, maxAbsDiff(slice(a.analysis->getMbAngles(ti), joint, axis),
                                       slice(b.analysis->getMbAngles(ti), joint, axis)));
        }
    }
    return m;
}

// The largest error of the MB angles of each trial's analysed joint against the truth, given
// the truth's angles per axis at the 101 normalised times (ξ ζ η).
double maxErrorAgainstTruth(
    const Processed& p,
    const std::function<std::array<std::vector<double>, 3>(const Truth&, const std::string& joint,
                                                           double start, double end)>& want) {
    double m = 0;
    const auto& d = *p.data;
    for (size_t ti = 0; ti < d.trials.size(); ++ti) {
        const auto& t = d.trials[ti];
        const auto& mv = d.movements[static_cast<size_t>(t.movementIndex)];
        const size_t joint = static_cast<size_t>(*d.model.findJoint(mv.joint));
        const auto truth =
            want(readTruth(t.truthPath), mv.joint, t.mbEvents.startS, t.mbEvents.endS);
        for (int axis = 0; axis < 3; ++axis) {
            m = std::max(m, maxAbsDiff(slice(p.analysis->getMbAngles(ti), joint, axis),
                                       truth[static_cast<size_t>(axis)]));
        }
    }
    return m;
}

std::array<std::vector<double>, 3> truthZyx(const Truth& truth, const std::string& joint,
                                            double start, double end) {
    return {truth.normalised(joint + ".xi", start, end),
            truth.normalised(joint + ".zeta", start, end),
            truth.normalised(joint + ".eta", start, end)};
}

} // namespace

TEST(PipelinePaths, C3dInEveryByteOrderAndNumberTypeGivesTheAnglesOfTheTsv) {
    const std::string mini = idealMini();
    const Processed tsv = process(mini);
    struct Case {
        const char* name;
        io::C3dWriteOptions options;
        double tolerance; // degrees
    };
    // Float data carry the TSV's 3 decimals exactly enough; int16 data round each coordinate to
    // the scale (largest coordinate / 32,000, about 0.06 mm here), which tilts a frame built
    // from markers 60 mm apart by up to about 0.05°, on each side of a joint.
    const Case cases[] = {
        {"c3d_mips_float", {io::C3dProcessor::Mips, true}, 1e-3},
        {"c3d_dec_float", {io::C3dProcessor::Dec, true}, 1e-3},
        {"c3d_intel_int16", {io::C3dProcessor::Intel, false}, 0.1},
        {"c3d_mips_int16", {io::C3dProcessor::Mips, false}, 0.1},
    };
    for (const Case& c : cases) {
        const std::string dir =
            copySession(mini, c.name, [&](const io::Recording& r, const std::string& path) {
                const std::string out = fs::path(path).replace_extension(".c3d").string();
                EXPECT_TRUE(io::writeC3d(r, out, c.options).ok());
                return out;
            });
        ASSERT_FALSE(fs::exists(dir + "/S01/static/mb.tsv"));
        const Processed p = process(dir);
        EXPECT_EQ(p.data->trials.size(), 6u) << c.name;
        EXPECT_LT(maxDiffOfAnalysedJoints(tsv, p), c.tolerance) << c.name;
        EXPECT_LT(maxErrorAgainstTruth(p, truthZyx), 0.5) << c.name;
    }
}

TEST(PipelinePaths, ButterworthFollowsTheTruth) {
    const std::string mini = idealMini();
    io::Edits edits;
    edits.settings.filter = "butterworth";
    const Processed butter = process(mini, edits);
    EXPECT_EQ(butter.data->options.filter, "butterworth");
    EXPECT_LT(maxErrorAgainstTruth(butter, truthZyx), 0.5);
    // It is another filter, not the wavelet under another name.
    EXPECT_GT(maxDiffOfAnalysedJoints(butter, process(mini)), 1e-3);
}

TEST(PipelinePaths, SvdClusterFitFollowsTheTruthAndUsesAllFourMarkers) {
    const std::string mini = idealMini();
    pipeline::ProcessingOptions svd;
    svd.clusterFit = ClusterFit::Svd;
    const Processed fitted = process(mini, {}, svd);
    EXPECT_LT(maxErrorAgainstTruth(fitted, truthZyx), 0.5);

    // Shake the fourth marker of every cluster by ±1 cm in the movement trials: the three-marker
    // basis (markers 1-3) does not see it, the least-squares fit of all four does.
    const std::string shaken = copySession(
        mini, "shaken_fourth_marker", [](const io::Recording& r, const std::string& path) {
            if (path.find("/static/") != std::string::npos) {
                return path;
            }
            io::Recording moved = r;
            const size_t nl = r.labels.size();
            for (size_t j = 0; j < nl; ++j) {
                if (r.labels[j].size() == 4 && r.labels[j][3] == '4') { // RTH4, LFA4, …
                    for (size_t k = 0; k < r.times.size(); ++k) {
                        moved.samples[k * nl + j].x() +=
                            0.01 * std::sin(2 * M_PI * 0.7 * r.times[k]);
                    }
                }
            }
            EXPECT_TRUE(io::writeQtmTsv(moved, path).ok());
            return path;
        });
    // The events stay where the unshaken run put them (auto events follow the cluster's
    // centroid, which the fourth marker moves).
    const Processed basis = process(mini);
    io::Edits fixed;
    for (const auto& t : basis.data->trials) {
        auto& ev = fixed.events[t.key]; // every stream's, or they are all proposed again
        ev.mb = t.mbEvents;
        ev.kinect1 = t.kinectEvents.at(0);
        ev.kinect2 = t.kinectEvents.at(1);
    }
    const Processed basisShaken = process(shaken, fixed);
    const Processed svdShaken = process(shaken, fixed, svd);
    EXPECT_LT(maxDiffOfAnalysedJoints(basisShaken, basis), 1e-6);
    EXPECT_GT(maxDiffOfAnalysedJoints(svdShaken, fitted), 0.1);
}

TEST(PipelinePaths, NonZyxSequenceGivesTheTruthInThatSequence) {
    // The truth's ZYX angles rebuilt into the rotation and decomposed as XYZ by this test's own
    // formulas: R = R_x(α) R_y(β) R_z(γ) has R₀₂ = sin β, R₁₂ = −sin α cos β, R₂₂ = cos α cos β,
    // R₀₁ = −cos β sin γ, R₀₀ = cos β cos γ. Reported per axis: about ξ (z) γ, ζ (y) β, η (x) α.
    const auto truthXyz = [](const Truth& truth, const std::string& joint, double start,
                             double end) {
        const auto zyx = truthZyx(truth, joint, start, end);
        std::array<std::vector<double>, 3> out;
        const double deg = M_PI / 180;
        for (size_t p = 0; p < zyx[0].size(); ++p) {
            const double z = zyx[0][p] * deg, y = zyx[1][p] * deg, x = zyx[2][p] * deg;
            const Eigen::Matrix3d R = (Eigen::AngleAxisd(z, Eigen::Vector3d::UnitZ()) *
                                       Eigen::AngleAxisd(y, Eigen::Vector3d::UnitY()) *
                                       Eigen::AngleAxisd(x, Eigen::Vector3d::UnitX()))
                                          .toRotationMatrix();
            const double beta = std::asin(std::clamp(R(0, 2), -1.0, 1.0));
            const double alpha = std::atan2(-R(1, 2), R(2, 2));
            const double gamma = std::atan2(-R(0, 1), R(0, 0));
            out[0].push_back(gamma / deg);
            out[1].push_back(beta / deg);
            out[2].push_back(alpha / deg);
        }
        return out;
    };
    const std::string mini = idealMini();
    io::Edits edits;
    edits.settings.euler = "XYZ";
    const Processed xyz = process(mini, edits);
    EXPECT_LT(maxErrorAgainstTruth(xyz, truthXyz), 0.5);
    // And it is not the ZYX result: shoulder flexion to 150° with cross-talk tells them apart.
    EXPECT_GT(maxDiffOfAnalysedJoints(xyz, process(mini)), 1.0);
}

TEST(PipelineRanking, AnInputOnlyTpAndPtReadMovesTheRankingAsConstructed) {
    // The right thigh's methods for the hip (child R_thigh, parent abdomen): every method uses the
    // thigh's n = RH − RK; only TP reads the left hip joint (a = LH − RH), PT through the static
    // trial's TP frame it starts from, and KS (the sensor's orientations) through the TP frame it
    // is aligned to; the abdomen (SM − SB, RH − SB) never does. Shaking LH in every Kinect file
    // must therefore leave the five other methods' scores for the right thigh exactly as they
    // were, worsen TP's and PT's (their geodesic error grows), move KS's, and move the
    // recommendation away from TP and PT to an undominated method. Segments that never read LH
    // (arm, forearm) keep theirs.
    const std::string clean = makeSession("ideal_demo", "demo", true, 1);
    io::Edits edits; // every segment TP: what the recommendation must move away from
    const Processed before = process(clean, edits);
    const auto scores = [](const pipeline::CohortTables& t, const std::string& seg) {
        std::map<std::string, std::array<double, 3>> out;
        for (const auto& row : t.ranking) {
            if (row.segment == seg && row.movement.empty()) {
                out[row.method] = {row.meanR, row.meanRmse, row.meanGeo};
            }
        }
        return out;
    };
    const auto thighBefore = scores(before.analysis->getTables(), "R_thigh");
    // Every method but LM, which needs a learned model.
    ASSERT_EQ(thighBefore.size(), std::size(kAllMethods) - 1);
    ASSERT_EQ(thighBefore.count("LM"), 0u);
    const std::string shaken =
        copySession(clean, "shaken_left_hip",
                    [](const io::Recording&, const std::string& path) { return path; });
    auto session = io::loadSession(shaken);
    ASSERT_TRUE(session.ok());
    const size_t hipLeft = 12;
    ASSERT_EQ(io::getKinectJointNames()[hipLeft], "HipLeft");
    auto shake = [&](const std::string& path) {
        auto k = io::readRecording(path);
        ASSERT_TRUE(k.ok()) << k.error().str();
        for (size_t f = 0; f < k->times.size(); ++f) {
            k->samples[f * 25 + hipLeft] += Vec3(0.08 * std::sin(2 * M_PI * 0.9 * k->times[f]),
                                                 0.06 * std::cos(2 * M_PI * 1.3 * k->times[f]),
                                                 0.05 * std::sin(2 * M_PI * 0.4 * k->times[f]));
        }
        ASSERT_TRUE(io::writeKinectCsv(*k, path).ok());
    };
    for (const auto& s : session->subjects) {
        for (const auto& path : s.staticKinect) {
            shake(path);
        }
        for (const auto& t : s.trials) {
            for (const auto& path : t.kinect) {
                shake(path);
            }
        }
    }
    const Processed after = process(shaken, edits);
    const auto& t = after.analysis->getTables();
    const auto thighAfter = scores(t, "R_thigh");
    for (const auto& [method, score] : thighBefore) {
        const auto& got = thighAfter.at(method);
        std::printf("R_thigh %s: r %.4f -> %.4f, RMSE %.2f -> %.2f, geodesic %.2f -> %.2f\n",
                    method.c_str(), score[0], got[0], score[1], got[1], score[2], got[2]);
        if (method == "KS") {
            EXPECT_TRUE(std::isfinite(score[0])); // the simulator writes orientations
            EXPECT_GT(std::abs(got[2] - score[2]), 1e-6) << "KS is aligned to the shaken TP frame";
            continue;
        }
        if (method == "PW") { // it follows TP where TP is well conditioned
            EXPECT_GT(std::abs(got[2] - score[2]), 1e-6) << "PW reads the shaken TP frame";
            continue;
        }
        if (method == "TP" || method == "PT") {
            EXPECT_GT(got[2], score[2] + 1.0) << method << " must lose";
        } else {
            for (size_t k = 0; k < 3; ++k) {
                EXPECT_NEAR(got[k], score[k], 1e-9) << method << " score " << k;
            }
        }
    }
    const std::string recommendedThigh = t.recommendation.at("R_thigh");
    EXPECT_NE(recommendedThigh, "TP");
    EXPECT_NE(recommendedThigh, "PT");
    const auto& best = thighAfter.at(recommendedThigh);
    for (const auto& [method, score] : thighAfter) {
        EXPECT_FALSE(score[0] > best[0] && score[1] < best[1] && score[2] < best[2])
            << method << " dominates the recommended " << recommendedThigh;
    }
    for (const char* seg : {"R_arm", "R_forearm"}) {
        // Exactly, but KS: the rewritten files' quaternions are the read ones (normalised) at 4
        // decimals again, a change of ~1e-6 in its scores.
        const auto a = scores(t, seg);
        const auto b = scores(before.analysis->getTables(), seg);
        ASSERT_EQ(a.size(), b.size());
        for (const auto& [method, score] : b) {
            const double tol = method == "KS" ? 1e-4 : 0.0;
            for (size_t k = 0; k < 3; ++k) {
                EXPECT_NEAR(a.at(method)[k], score[k], tol) << seg << " " << method << " " << k;
            }
        }
    }

    // Recommend applies it: the hip's "selected" rows on each hip movement's primary axis, with
    // the thigh by its recommended method (the abdomen kept, as the movement rows keep the
    // parent), are the recommended method's ranking scores of that movement.
    const io::Edits all = pipeline::applyRecommendation(edits, t);
    EXPECT_EQ(std::string(toString(all.getSegmentSettings("R_thigh").method)), recommendedThigh);
    io::Edits recommended = edits;
    recommended.methods["R_thigh"] = all.getSegmentSettings("R_thigh");
    pipeline::Analysis applied(after.data);
    applied.recompute(pipeline::makeAnalysisSettings(after.data->model, recommended));
    const auto& d = *after.data;
    const int hip = *d.model.findJoint("R_hip");
    int compared = 0;
    for (const auto& row : t.ranking) {
        if (row.segment != "R_thigh" || row.movement.empty() || row.method != recommendedThigh) {
            continue;
        }
        for (const auto& sel : applied.getTables().stats) {
            const auto& mv = d.movements[static_cast<size_t>(sel.movement)];
            if (sel.joint == hip && sel.method == "selected" && mv.id == row.movement &&
                sel.axis == mv.primaryAxis) {
                EXPECT_NEAR(sel.r.mean, row.meanR, 1e-12) << row.movement;
                EXPECT_NEAR(sel.rmse.mean, row.meanRmse, 1e-12) << row.movement;
                EXPECT_NEAR(sel.geo.mean, row.meanGeo, 1e-12) << row.movement;
                ++compared;
            }
        }
    }
    EXPECT_EQ(compared, 3); // hip flexion, abduction and rotation
}

TEST(PipelineViews, ScopeCurvesAndSyncTracesComeFromTheTrialsInScope) {
    const std::string mini = idealMini();
    pipeline::ProcessingOptions full;
    full.keepFullRate = true;
    const Processed p = process(mini, {}, full);
    const auto& d = *p.data;
    size_t knee1 = d.trials.size();
    for (size_t i = 0; i < d.trials.size(); ++i) {
        if (d.trials[i].key == "S01/knee_flexion/1") {
            knee1 = i;
        }
    }
    ASSERT_LT(knee1, d.trials.size());
    const auto subject = pipeline::selectScopeTrials(d, knee1, pipeline::Scope::Subject);
    ASSERT_EQ(subject.size(), 2u); // both knee-flexion repetitions of S01
    EXPECT_EQ(pipeline::selectScopeTrials(d, knee1, pipeline::Scope::Trial),
              std::vector<size_t>{knee1});
    const int knee = *d.model.findJoint("R_knee");
    std::vector<const std::vector<double>*> mb;
    for (size_t i : subject) {
        mb.push_back(&p.analysis->getMbAngles(i));
    }
    const MeanSdCurve c = pipeline::calcScopeCurve(mb, knee, 0);
    const auto a0 = slice(*mb[0], static_cast<size_t>(knee), 0);
    const auto a1 = slice(*mb[1], static_cast<size_t>(knee), 0);
    ASSERT_EQ(c.mean.size(), 101u);
    for (size_t k = 0; k < 101; ++k) {
        EXPECT_NEAR(c.mean[k], 0.5 * (a0[k] + a1[k]), 1e-9);
        EXPECT_NEAR(c.sd[k], std::abs(a0[k] - a1[k]) / std::sqrt(2.0), 1e-9); // ddof = 1
    }
    EXPECT_TRUE(pipeline::calcScopeCurve(std::span(mb).first(1), knee, 0).sd.empty());

    // The Sync tab's MB trace is the RSK centroid's component of largest range, at full rate,
    // with the trial's events; then one trace per Kinect.
    const auto traces = pipeline::makeSyncTraces(d, knee1);
    ASSERT_EQ(traces.size(), 3u);
    const auto& t = d.trials[knee1];
    EXPECT_EQ(traces[0].stream, "mb");
    EXPECT_EQ(traces[0].point, "RSK");
    EXPECT_EQ(traces[1].stream, "kinect1");
    EXPECT_EQ(traces[0].startS, t.mbEvents.startS);
    EXPECT_EQ(traces[2].endS, t.kinectEvents[1].endS);
    ASSERT_EQ(traces[0].v.size(), t.mbFull.samples);
    const auto& rsk = d.model.clusters[static_cast<size_t>(*d.model.findCluster("RSK"))];
    double lo[3] = {1e9, 1e9, 1e9}, hi[3] = {-1e9, -1e9, -1e9};
    std::vector<Vec3> centroid;
    for (size_t k = 0; k < t.mbFull.samples; ++k) {
        Vec3 sum = Vec3::Zero();
        for (int m : rsk.markers) {
            sum += t.mbFull.data[k * t.mbFull.points + static_cast<size_t>(m)];
        }
        centroid.push_back(sum / 4.0);
        for (int c3 = 0; c3 < 3; ++c3) {
            lo[c3] = std::min(lo[c3], centroid.back()[c3]);
            hi[c3] = std::max(hi[c3], centroid.back()[c3]);
        }
    }
    int axis = 0;
    for (int c3 = 1; c3 < 3; ++c3) {
        axis = hi[c3] - lo[c3] > hi[axis] - lo[axis] ? c3 : axis;
    }
    for (size_t k = 0; k < centroid.size(); k += 37) {
        EXPECT_NEAR(traces[0].v[k], centroid[k][axis], 1e-12);
    }
}

TEST(PipelineGeodesic, TheGeodesicErrorIsTheAngleBetweenTheMbAndKinectRotations) {
    // The joint's MB and Kinect relative rotations rebuilt here from their ZYX angles (the
    // default sequence, per axis ξ ζ η) with Eigen, and the angle of R_mbᵀ R_kinect averaged over
    // each trial's samples and the subject's trials: the stats row's geo_mean.
    const std::string mini = idealMini();
    const Processed p = process(mini);
    const auto& d = *p.data;
    const auto rot = [](const std::vector<double>& a, size_t joint, size_t k) {
        const double deg = M_PI / 180;
        const size_t o = joint * 3 * 101;
        return Eigen::Matrix3d(Eigen::AngleAxisd(a[o + k] * deg, Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(a[o + 101 + k] * deg, Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(a[o + 202 + k] * deg, Eigen::Vector3d::UnitX()));
    };
    int checked = 0;
    for (size_t m = 0; m < d.movements.size(); ++m) {
        const size_t joint = static_cast<size_t>(*d.model.findJoint(d.movements[m].joint));
        for (const char* method : {"TP", "HH", "PT"}) {
            double sum = 0;
            int trials = 0;
            for (size_t ti = 0; ti < d.trials.size(); ++ti) {
                if (static_cast<size_t>(d.trials[ti].movementIndex) != m) {
                    continue;
                }
                const auto& mb = p.analysis->getMbAngles(ti);
                const auto k = p.analysis->getKinectAngles(ti, method);
                double trialSum = 0;
                for (size_t s = 0; s < 101; ++s) {
                    const Eigen::Matrix3d diff = rot(mb, joint, s).transpose() * rot(k, joint, s);
                    trialSum +=
                        std::acos(std::clamp((diff.trace() - 1) / 2, -1.0, 1.0)) * 180 / M_PI;
                }
                sum += trialSum / 101;
                ++trials;
            }
            if (trials == 0) {
                continue; // a movement the mini session does not record
            }
            for (const auto& row : p.analysis->getTables().stats) {
                if (static_cast<size_t>(row.movement) == m &&
                    static_cast<size_t>(row.joint) == joint && row.method == method) {
                    EXPECT_NEAR(row.geo.mean, sum / trials, 1e-6)
                        << d.movements[m].id << " " << method;
                    EXPECT_EQ(row.geo.n, 1); // one subject
                    ++checked;
                }
            }
        }
    }
    EXPECT_EQ(checked, 3 * 3 * 3); // movements × methods × axis rows
}

TEST(PipelinePaths, StreamsWithoutTimeColumnsTakeTheSessionsNominalRate) {
    // One trial's Kinect files rewritten as KERAAL text (positions, identity orientations, no
    // time column): read at the nominal 30 Hz, or at the session's rates_hz.
    const std::string mini = idealMini();
    const auto writeKeraal = [](const io::Recording& k, const std::string& path) {
        std::string text;
        char buf[64];
        for (size_t f = 0; f < k.frameCount(); ++f) {
            for (size_t j = 0; j < 25; ++j) {
                const Vec3 p = k.isMissing(f, j) ? Vec3::Zero() : k.at(f, j);
                std::snprintf(buf, sizeof buf, "%s%.6f %.6f %.6f 1 0 0 0", j ? " " : "", p.x(),
                              p.y(), p.z());
                text += buf;
            }
            text += "\n";
        }
        ASSERT_TRUE(util::writeFileAtomically(path, text).ok());
    };
    const auto kinectSamples = [&](double rate) {
        const std::string dir =
            copySession(mini, "no_time_column",
                        [](const io::Recording&, const std::string& path) { return path; });
        auto session = io::loadSession(dir);
        EXPECT_TRUE(session.ok());
        for (auto& s : session->subjects) {
            for (auto& t : s.trials) {
                if (t.movement == "knee_flexion" && t.repetition == 1) {
                    for (auto& k : t.kinect) {
                        auto rec = io::readRecording(k);
                        EXPECT_TRUE(rec.ok());
                        const std::string txt = k + ".txt";
                        writeKeraal(*rec, txt);
                        std::filesystem::remove(k);
                        k = txt;
                    }
                }
            }
        }
        if (rate > 0) {
            session->ratesHz["kinect"] = rate;
        }
        EXPECT_TRUE(io::saveSession(*session).ok());
        pipeline::ProcessingOptions full;
        full.keepFullRate = true;
        const Processed p = process(dir, {}, full);
        for (const auto& t : p.data->trials) {
            if (t.key == "S01/knee_flexion/1") {
                EXPECT_EQ(t.kinectFull.size(), 2u);
                bool noted = false;
                for (const auto& w : t.quality.warnings) {
                    noted = noted || w.find("rates_hz") != std::string::npos;
                }
                EXPECT_EQ(noted, rate > 0 && rate != 30.0);
                return t.kinectFull.at(0).samples;
            }
        }
        ADD_FAILURE() << "the trial was not prepared";
        return size_t{0};
    };
    const size_t nominal = kinectSamples(0);
    ASSERT_GT(nominal, 300u);
    EXPECT_EQ(kinectSamples(30), nominal);
    // At 15 Hz the same frames span twice the time: about twice the 100 Hz samples.
    const size_t slow = kinectSamples(15);
    EXPECT_NEAR(static_cast<double>(slow) / static_cast<double>(nominal), 2.0, 0.01);
}

// agreement.csv (METHODS.md §10): each cell's Bland–Altman and ICC are taken over the same
// subjects as its r and RMSE (outliers left out), from the subject-mean curves: recomputed here
// from each trial's angles with plain means (the functions themselves are checked against scipy
// in test_agreement.cpp).
TEST(PipelineAgreement, EachCellAgreesOverItsOwnSubjects) {
    const std::string dir = makeSession("agreement4", "mini", false, 4);
    const Processed p = process(dir);
    const auto& d = *p.data;
    ASSERT_EQ(d.subjects.size(), 4u);
    int checked = 0;
    for (const auto& row : p.analysis->getTables().stats) {
        const auto& mv = d.movements[static_cast<size_t>(row.movement)];
        if (d.model.joints[static_cast<size_t>(row.joint)].name != mv.joint ||
            (row.method != "TP" && row.method != "KS" && row.method != "selected")) {
            continue;
        }
        std::vector<std::vector<double>> kMeans, mbMeans;
        for (const auto& subj : d.subjects) {
            if (std::find(row.outliers.begin(), row.outliers.end(), subj.id) !=
                row.outliers.end()) {
                continue;
            }
            std::vector<double> k(101, 0.0), m(101, 0.0);
            int trials = 0;
            for (size_t ti = 0; ti < d.trials.size(); ++ti) {
                const auto& t = d.trials[ti];
                if (t.subject != subj.id || t.movementIndex != row.movement || t.excluded) {
                    continue;
                }
                const auto ka = slice(p.analysis->getKinectAngles(ti, row.method),
                                      static_cast<size_t>(row.joint), row.axis);
                const auto ma =
                    slice(p.analysis->getMbAngles(ti), static_cast<size_t>(row.joint), row.axis);
                for (size_t q = 0; q < 101; ++q) {
                    k[q] += ka[q];
                    m[q] += ma[q];
                }
                ++trials;
            }
            ASSERT_GT(trials, 0);
            for (size_t q = 0; q < 101; ++q) {
                k[q] /= trials;
                m[q] /= trials;
            }
            kMeans.push_back(k);
            mbMeans.push_back(m);
        }
        const size_t n = kMeans.size();
        ASSERT_GE(n, 3u);
        EXPECT_EQ(row.rom.n, static_cast<int>(n));
        double sum = 0, sumSq = 0;
        std::vector<double> romDiff;
        std::vector<std::vector<double>> romPairs;
        for (size_t s = 0; s < n; ++s) {
            for (size_t q = 0; q < 101; ++q) {
                sum += kMeans[s][q] - mbMeans[s][q];
            }
            const auto [klo, khi] = std::minmax_element(kMeans[s].begin(), kMeans[s].end());
            const auto [mlo, mhi] = std::minmax_element(mbMeans[s].begin(), mbMeans[s].end());
            romDiff.push_back((*khi - *klo) - (*mhi - *mlo));
            romPairs.push_back({*khi - *klo, *mhi - *mlo});
        }
        const double bias = sum / (101.0 * static_cast<double>(n));
        for (size_t s = 0; s < n; ++s) {
            for (size_t q = 0; q < 101; ++q) {
                const double e = kMeans[s][q] - mbMeans[s][q] - bias;
                sumSq += e * e;
            }
        }
        const double sd = std::sqrt(sumSq / (101.0 * static_cast<double>(n) - 1.0));
        EXPECT_NEAR(row.pooled.bias, bias, 1e-9) << mv.id << " " << row.method;
        EXPECT_NEAR(row.pooled.sd, sd, 1e-9);
        EXPECT_NEAR(row.pooled.loaHigh, bias + 1.96 * sd, 1e-9);
        double romMean = 0;
        for (double v : romDiff) {
            romMean += v / static_cast<double>(n);
        }
        EXPECT_NEAR(row.rom.bias, romMean, 1e-9);
        const IccPair icc = calcIcc(romPairs);
        EXPECT_NEAR(row.romIcc.icc21.value, icc.icc21.value, 1e-12);
        EXPECT_NEAR(row.romIcc.icc31.ciHigh, icc.icc31.ciHigh, 1e-12);
        ++checked;
    }
    EXPECT_EQ(checked, 3 * 3 * 3); // movements × rows × axes
    // The export: FORMATS.md's columns; every row of a 4-subject cell has numbers.
    const std::string csv = pipeline::formatAgreementCsv(*p.analysis);
    EXPECT_EQ(csv.substr(0, csv.find('\n')),
              "movement,joint,method,axis,n,bias,sd_diff,loa_low,loa_high,rom_bias,rom_sd_diff,"
              "rom_loa_low,rom_loa_high,rom_bias_ci_low,rom_bias_ci_high,rom_loa_low_ci_low,"
              "rom_loa_low_ci_high,rom_loa_high_ci_low,rom_loa_high_ci_high,icc21,icc21_ci_low,"
              "icc21_ci_high,icc31,icc31_ci_low,icc31_ci_high");
    EXPECT_NE(csv.find("\nelbow_flexion,R_elbow,selected,xi,4,"), std::string::npos);
}

// A Kinect skeleton far from the markers' joint centres (here one trial's skeleton grown to
// 1.8 times its size about its spine base, which no rigid fit removes) is "⚠ check": its
// registration RMS is named in the warnings; the other trials have none of it.
TEST(PipelineQuality, ARegistrationFarFromTheMarkersIsWarnedAbout) {
    const std::string clean = idealMini();
    const std::string grown =
        copySession(clean, "grown_skeleton",
                    [](const io::Recording&, const std::string& path) { return path; });
    auto session = io::loadSession(grown);
    ASSERT_TRUE(session.ok());
    const std::string target = session->subjects.front().trials.front().kinect.front();
    {
        auto k = io::readRecording(target);
        ASSERT_TRUE(k.ok()) << k.error().str();
        const size_t J = k->labelCount();
        for (size_t f = 0; f < k->times.size(); ++f) {
            const Vec3 root = k->samples[f * J];
            for (size_t j = 0; j < J; ++j) {
                Vec3& p = k->samples[f * J + j];
                p = root + 1.8 * (p - root);
            }
        }
        ASSERT_TRUE(io::writeKinectCsv(*k, target).ok());
    }
    const Processed p = process(grown);
    ASSERT_NE(p.data, nullptr);
    int warned = 0;
    for (const auto& t : p.data->trials) {
        bool has = false;
        for (const auto& w : t.quality.warnings) {
            has = has || w.find("registration RMS") != std::string::npos;
        }
        const bool isTarget =
            t.key == io::Session::makeTrialKey(session->subjects.front().id,
                                               session->subjects.front().trials.front());
        EXPECT_EQ(has, isTarget) << t.key << " registration " << t.registrationRmsMm << " mm";
        if (isTarget) {
            EXPECT_GT(t.registrationRmsMm, 150.0);
        }
        warned += has ? 1 : 0;
    }
    EXPECT_EQ(warned, 1);
}
