// LM, the learned method, and PW on simulated sessions: features from the Kinect data alone, the
// model file's round trip, cross-validated LM against its own base frame, and the rows it adds.
#include "kinframe/learn/learned.h"
#include "kinframe/pipeline/learning.h"
#include "pipeline_support.h"

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>

using namespace kinframe;
using namespace kinframe::test;

namespace {

// A noisy three-subject session of three movements, processed once.
const Processed& getNoisy() {
    static const Processed p = process(makeSession("learn_noisy", "mini", false, 3));
    return p;
}

learn::LearnedModel trainOn(const pipeline::SessionData& d, const std::string& learner,
                            const pipeline::TrialFilter& keep = {}) {
    learn::TrainOptions o;
    o.learner = learner;
    o.rounds = 20;
    auto m = pipeline::trainLearnedModel({&d}, {keep}, o);
    EXPECT_TRUE(m.ok()) << m.error().str();
    return std::move(*m);
}

std::shared_ptr<const learn::LearnedModel> share(learn::LearnedModel&& m,
                                                 const std::string& signature) {
    m.signature = signature;
    return std::make_shared<const learn::LearnedModel>(std::move(m));
}

size_t findSegment(const BodyModel& m, const std::string& name) {
    for (size_t s = 0; s < m.segments.size(); ++s) {
        if (m.segments[s].name == name) {
            return s;
        }
    }
    ADD_FAILURE() << name;
    return 0;
}

} // namespace

TEST(Learned, LmReadsTheKinectDataOnlyNotTheReference) {
    const Processed& p = getNoisy();
    auto model = share(trainOn(*p.data, "ridge"), "ridge on the noisy session");
    auto settings = pipeline::makeAnalysisSettings(p.data->model, {});
    settings.learned = model;
    pipeline::Analysis a(p.data);
    ASSERT_TRUE(a.recompute(settings));
    const size_t thigh = findSegment(p.data->model, "R_thigh");
    SegmentSettings lm = settings.selected[thigh];
    lm.method = Method::LM;
    const std::vector<Mat3> before = a.getKinectFrames(0, thigh, lm);
    ASSERT_EQ(before.size(), 101u);
    ASSERT_TRUE(before[50].allFinite());
    const std::vector<double> mbBefore = a.getMbAngles(0);

    // The reference of trial 0 changed: every MB frame turned by 30° and the registration too.
    auto changed = std::make_shared<pipeline::SessionData>(*p.data);
    const Mat3 turn =
        Eigen::AngleAxisd(0.5236, Vec3(0.3, 0.8, 0.5).normalized()).toRotationMatrix();
    for (size_t k = 0; k < changed->trials[0].mbFrames.size(); ++k) {
        changed->trials[0].mbFrames[k] =
            turn * changed->trials[0].mbFrames[k] *
            Eigen::AngleAxisd(0.01 * static_cast<double>(k % 101), Vec3::UnitX())
                .toRotationMatrix();
    }
    changed->trials[0].kinectToMb.R = turn * changed->trials[0].kinectToMb.R;
    pipeline::Analysis b(changed);
    ASSERT_TRUE(b.recompute(settings));
    EXPECT_GT(maxAbsDiff(b.getMbAngles(0), mbBefore), 0.5) << "the reference did change";
    const std::vector<Mat3> after = b.getKinectFrames(0, thigh, lm);
    for (size_t k = 0; k < 101; ++k) {
        EXPECT_EQ(std::memcmp(before[k].data(), after[k].data(), sizeof(double) * 9), 0)
            << "sample " << k;
    }
}

TEST(Learned, ModelFileRoundTripPredictsBitForBit) {
    const Processed& p = getNoisy();
    const std::string dir = kTemp + "/learned_round_trip";
    std::filesystem::create_directories(dir);
    const size_t leg = findSegment(p.data->model, "R_leg");
    const auto& t = p.data->trials.at(1);
    const auto ref = pipeline::getKinectReference(*p.data, 1, leg);
    const auto x = learn::calcFeatures(p.data->model.segments[leg], t.kinectNorm, 101, ref);
    for (const char* learner : {"ridge", "xgboost"}) {
        learn::LearnedModel m = trainOn(*p.data, learner);
        const learn::Regressor* reg = m.find("R_leg");
        ASSERT_NE(reg, nullptr) << learner;
        const std::vector<double> y = reg->predict(x, 101);
        const std::string path = dir + "/" + learner + ".json";
        ASSERT_TRUE(learn::saveModel(m, path).ok());
        auto loaded = learn::loadModel(path);
        ASSERT_TRUE(loaded.ok()) << loaded.error().str();
        EXPECT_EQ((*loaded)->learner, learner);
        EXPECT_EQ((*loaded)->segments, m.segments);
        const learn::Regressor* back = (*loaded)->find("R_leg");
        ASSERT_NE(back, nullptr);
        const std::vector<double> y2 = back->predict(x, 101);
        ASSERT_EQ(y.size(), y2.size());
        EXPECT_EQ(std::memcmp(y.data(), y2.data(), y.size() * sizeof(double)), 0) << learner;
        EXPECT_TRUE(std::all_of(y.begin(), y.end(), [](double v) { return std::isfinite(v); }));
        // Written again from what was read: the same bytes.
        const std::string again = dir + "/" + learner + "_again.json";
        ASSERT_TRUE(learn::saveModel(**loaded, again).ok());
        EXPECT_EQ(util::readWholeFile(path).value(), util::readWholeFile(again).value()) << learner;
    }
    // Not a model: a clear error naming the file.
    const std::string bad = dir + "/not_a_model.json";
    ASSERT_TRUE(util::writeFileAtomically(bad, "{\"format\": \"something else\"}").ok());
    auto refused = learn::loadModel(bad);
    ASSERT_FALSE(refused.ok());
    EXPECT_NE(refused.error().str().find("not_a_model.json"), std::string::npos);
    EXPECT_NE(refused.error().str().find("learned model"), std::string::npos);
}

// A segment the cross-validation gates off (base_only) gets its base's frames, bit for bit
// (the base computed as a fixed method row); the others keep LM's own; the gate survives the
// file, and a gate naming a segment the model has no regressor for is refused.
TEST(Learned, AGatedSegmentGetsItsBaseFramesAndTheGateIsKeptInTheFile) {
    const Processed& p = getNoisy();
    learn::LearnedModel m = trainOn(*p.data, "ridge");
    m.baseOnly = {"R_leg"};
    const std::string dir = kTemp + "/learned_gate";
    std::filesystem::create_directories(dir);
    ASSERT_TRUE(learn::saveModel(m, dir + "/gated.json").ok());
    auto loaded = learn::loadModel(dir + "/gated.json");
    ASSERT_TRUE(loaded.ok()) << loaded.error().str();
    EXPECT_EQ((*loaded)->baseOnly, std::vector<std::string>{"R_leg"});
    auto settings = pipeline::makeAnalysisSettings(p.data->model, {});
    settings.learned = *loaded;
    pipeline::Analysis a(p.data);
    ASSERT_TRUE(a.recompute(settings));
    for (const char* name : {"R_leg", "R_thigh"}) {
        const size_t s = findSegment(p.data->model, name);
        SegmentSettings lm = settings.selected[s], base = settings.selected[s];
        lm.method = Method::LM;
        base.method = (*loaded)->base;
        const auto fl = a.getKinectFrames(0, s, lm);
        const auto fb = a.getKinectFrames(0, s, base);
        ASSERT_EQ(fl.size(), fb.size());
        size_t same = 0;
        for (size_t k = 0; k < fl.size(); ++k) {
            same += std::memcmp(fl[k].data(), fb[k].data(), sizeof(double) * 9) == 0 ? 1 : 0;
        }
        if (std::string(name) == "R_leg") {
            EXPECT_EQ(same, fl.size()) << "the gated segment is its base";
        } else {
            EXPECT_LT(same, fl.size() / 2) << "LM corrects the other segments";
        }
    }
    std::string text = util::readWholeFile(dir + "/gated.json").value();
    const auto at = text.find("\"R_leg\"", text.find("\"base_only\""));
    ASSERT_NE(at, std::string::npos);
    text.replace(at, 7, "\"R_tail\"");
    ASSERT_TRUE(util::writeFileAtomically(dir + "/bad_gate.json", text).ok());
    auto refused = learn::loadModel(dir + "/bad_gate.json");
    ASSERT_FALSE(refused.ok());
    EXPECT_NE(refused.error().str().find("base_only"), std::string::npos) << refused.error().str();
}

TEST(Learned, OnASubjectItNeverSawLmIsCloserToTheReferenceThanItsBaseFrame) {
    // Leave one subject out: the model learns the Kinect-to-marker offsets of the other two
    // subjects' segment frames; on the third, LM's geodesic error over the analysed joints must
    // be below that of the frame it corrects (EB, statically aligned).
    const Processed& p = getNoisy();
    const std::string held = p.data->trials.front().subject;
    auto model = share(trainOn(*p.data, "ridge",
                               [&](const pipeline::PreparedTrial& t) { return t.subject != held; }),
                       "ridge without " + held);
    auto settings = pipeline::makeAnalysisSettings(p.data->model, {});
    settings.learned = model;
    for (auto& s : settings.selected) {
        s = {Method::EB, AlignMode::Static, BranchMode::Exact};
    }
    const auto tables = pipeline::analyseSubset(
        *p.data, [&](const pipeline::PreparedTrial& t) { return t.subject == held; }, settings);
    double lmSum = 0, ebSum = 0;
    int compared = 0;
    for (const auto& lm : tables.stats) {
        if (lm.method != "LM" || lm.axis != 0 || lm.r.n == 0) {
            continue;
        }
        for (const auto& eb : tables.stats) {
            if (eb.method == "selected" && eb.movement == lm.movement && eb.joint == lm.joint &&
                eb.axis == 0) {
                std::printf("%s of movement %d, held-out %s: geodesic error LM %.2f°, its base "
                            "EB %.2f°\n",
                            p.data->model.joints[static_cast<size_t>(lm.joint)].name.c_str(),
                            lm.movement, held.c_str(), lm.geo.mean, eb.geo.mean);
                lmSum += lm.geo.mean;
                ebSum += eb.geo.mean;
                ++compared;
            }
        }
    }
    ASSERT_EQ(compared, 3); // the three movements' joints
    EXPECT_LT(lmSum / compared, ebSum / compared);
}

TEST(Learned, LmAndPwRowsInEveryTableWithAModelAndLmNowhereWithout) {
    const Processed& p = getNoisy();
    auto count = [](const pipeline::CohortTables& t, const std::string& m) {
        size_t stats = 0, ranking = 0, curves = 0;
        for (const auto& s : t.stats) {
            stats += s.method == m ? 1 : 0;
        }
        for (const auto& r : t.ranking) {
            ranking += r.method == m ? 1 : 0;
        }
        for (const auto& c : t.curves) {
            curves += c.method == m ? 1 : 0;
        }
        return std::array<size_t, 3>{stats, ranking, curves};
    };
    const auto& without = p.analysis->getTables();
    EXPECT_EQ(count(without, "LM"), (std::array<size_t, 3>{0, 0, 0}));
    const auto pw = count(without, "PW");
    EXPECT_GT(pw[0], 0u);
    EXPECT_GT(pw[1], 0u);
    EXPECT_GT(pw[2], 0u);
    auto settings = pipeline::makeAnalysisSettings(p.data->model, {});
    settings.learned = share(trainOn(*p.data, "ridge"), "ridge on all");
    pipeline::Analysis a(p.data);
    ASSERT_TRUE(a.recompute(settings));
    const auto lm = count(a.getTables(), "LM");
    EXPECT_EQ(lm[0], pw[0]);
    EXPECT_EQ(lm[1], pw[1]);
    EXPECT_GT(lm[2], 0u);
    // PW's and LM's angles never leave the joints' limits, and what their clamp moved is
    // counted: per trial and joint, the samples the same rows give outside the limits when the
    // analysis has no limits to clamp into.
    ASSERT_NE(settings.limits, nullptr);
    auto unclamped = settings;
    unclamped.limits = nullptr;
    pipeline::Analysis raw(p.data);
    ASSERT_TRUE(raw.recompute(unclamped));
    int clamped = 0;
    for (size_t ti = 0; ti < p.data->trials.size(); ++ti) {
        const auto& mv = p.data->movements[static_cast<size_t>(p.data->trials[ti].movementIndex)];
        for (const std::string& name : mv.joints) {
            const auto j = static_cast<size_t>(*p.data->model.findJoint(name));
            for (const char* row : {"PW", "LM"}) {
                const auto bounded = a.getJointSeries(ti, row, j);
                const auto free = raw.getJointSeries(ti, row, j);
                int outside = 0;
                for (int ax = 0; ax < 3; ++ax) {
                    const auto off = static_cast<size_t>(ax) * 101;
                    EXPECT_EQ(settings.limits->countOutside(
                                  name, ax, std::span<const double>(*bounded).subspan(off, 101)),
                              0)
                        << row << " " << name << " trial " << ti;
                    outside += settings.limits->countOutside(
                        name, ax, std::span<const double>(*free).subspan(off, 101));
                }
                EXPECT_EQ(a.countImpossible(ti, row, j), outside)
                    << row << " " << name << " trial " << ti;
                clamped += outside;
            }
        }
    }
    EXPECT_GT(clamped, 0); // the noisy cohort leaves the limits somewhere
    int inStats = 0;
    for (const auto& s : a.getTables().stats) {
        inStats += s.method == "PW" || s.method == "LM" ? s.impossible : 0;
    }
    EXPECT_GT(inStats, 0);
}
