// README "A real cohort": `import uiprmd`, `events auto` and `process` on UI-PRMD files as a
// user types them, on a folder of the dataset's layout made from the shared subjects (a few
// repetitions each, to stay quick): every movement's moving joints get a finite primary-axis
// row, a repetition without its Vicon file is named and left out, and the lag found per
// repetition follows a shift this test puts into one Vicon file.

#include "cli_run.h"
#include "kinframe/io/recording.h"
#include "kinframe/io/text.h"
#include "kinframe/learn/learned.h"
#include "kinframe/util/files.h"

#include <Eigen/Geometry>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

using kinframe::test::CliRun;
using kinframe::test::runCli;
namespace fs = std::filesystem;

namespace {

const std::string kUiPrmd = std::string(KINFRAME_REAL_SAMPLES_DIR) + "/ui_prmd";

std::string name(int m, const std::string& s, int e, const char* kind) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "m%02d_%s_e%02d_%s.txt.gz", m, s.c_str(), e, kind);
    return buf;
}

// Links one repetition's files of subject `from` into dir's layout as subject `as`; the Vicon
// file only when withVicon.
void linkRepetition(const std::string& dir, int m, const std::string& from, const std::string& as,
                    int e, bool withVicon) {
    const std::pair<const char*, const char*> files[] = {{"Kinect/Positions", "positions"},
                                                         {"Kinect/Angles", "angles"},
                                                         {"Vicon/Positions", "positions"}};
    for (const auto& [sub, kind] : files) {
        if (!withVicon && std::string(sub) == "Vicon/Positions") {
            continue;
        }
        fs::create_directories(dir + "/" + sub);
        fs::create_symlink(kUiPrmd + "/" + sub + "/" + name(m, from, e, kind),
                           dir + "/" + sub + "/" + name(m, as, e, kind));
    }
}

// Per trial key, summary.json's trial record.
std::map<std::string, nlohmann::json> readTrials(const std::string& out) {
    const auto text = kinframe::util::readWholeFile(out + "/summary.json");
    std::map<std::string, nlohmann::json> trials;
    if (text.ok()) {
        const nlohmann::json summary = nlohmann::json::parse(*text); // outlives the loop
        for (const auto& t : summary.at("trials")) {
            trials[t.at("key").get<std::string>()] = t;
        }
    }
    return trials;
}

} // namespace

TEST(CliUiPrmd, ImportEventsProcessOnTheDatasetLayout) {
    if (!fs::exists(kUiPrmd + "/Kinect/Positions/" + name(1, "s01", 1, "positions"))) {
        GTEST_SKIP() << "real sample not found: " << kUiPrmd;
    }
    const std::string dir = (fs::temp_directory_path() / "kinframe_cli_uiprmd").string();
    fs::remove_all(dir);
    const std::string in = dir + "/UI-PRMD";
    for (const char* s : {"s01", "s02"}) {
        for (const int m : {1, 7}) {
            for (int e = 1; e <= 3; ++e) {
                linkRepetition(in, m, s, s, e, true);
            }
        }
    }
    linkRepetition(in, 3, "s03", "s03", 1, false); // the dataset has no Vicon file for it
    // Subject s09: s01's first squat with the first 30 Vicon rows (0.30 s) cut off.
    linkRepetition(in, 1, "s01", "s09", 1, false);
    {
        auto text = kinframe::io::readMaybeGzip(kUiPrmd + "/Vicon/Positions/" +
                                                name(1, "s01", 1, "positions"));
        ASSERT_TRUE(text.ok());
        std::stringstream lines(*text);
        std::ofstream cut(in + "/Vicon/Positions/m01_s09_e01_positions.txt");
        int row = 0;
        for (std::string l; std::getline(lines, l); ++row) {
            if (row >= 30) {
                cut << l << '\n';
            }
        }
    }
    const std::string session = dir + "/session";
    const CliRun imp = runCli("import uiprmd \"" + in + "\" --out \"" + session + "\"");
    ASSERT_EQ(imp.code, 0) << imp.output;
    EXPECT_NE(imp.output.find("3 subject(s), 13 trial(s), 2 movement(s)"), std::string::npos)
        << imp.output;
    EXPECT_NE(imp.output.find("m03_s03_e01: no Vicon positions; left out"), std::string::npos)
        << imp.output;
    const auto manifest =
        nlohmann::json::parse(*kinframe::util::readWholeFile(session + "/session.json"));
    EXPECT_EQ(manifest.at("model"), "plugin_gait");
    EXPECT_TRUE(manifest.at("segmented").get<bool>());
    EXPECT_EQ(manifest.at("rates_hz").at("kinect").get<double>(), 30.0);
    EXPECT_EQ(runCli("import uiprmd \"" + in + "\" --out \"" + session + "\"").code, 1)
        << "a second import replaces the session only with --force";

    const CliRun ev = runCli("events auto \"" + session + "\"");
    ASSERT_EQ(ev.code, 0) << ev.output;
    EXPECT_NE(ev.output.find("proposed events for 13 trials"), std::string::npos) << ev.output;
    const auto edits =
        nlohmann::json::parse(*kinframe::util::readWholeFile(session + "/kinframe.json"));
    EXPECT_EQ(edits.at("settings").at("euler"), "ZXY");
    // The events are the overlap: the same length in both clocks.
    for (const auto& [key, e] : edits.at("events").items()) {
        const double mb = e.at("mb")[1].get<double>() - e.at("mb")[0].get<double>();
        const double k = e.at("kinect1")[1].get<double>() - e.at("kinect1")[0].get<double>();
        EXPECT_NEAR(mb, k, 0.011) << key;
        EXPECT_GT(mb, 0.5) << key;
    }

    const std::string out = dir + "/out";
    const CliRun pr = runCli("process \"" + session + "\" --out \"" + out + "\" --quiet");
    ASSERT_EQ(pr.code, 0) << pr.output;
    const auto stats = kinframe::util::readWholeFile(out + "/stats.csv");
    ASSERT_TRUE(stats.ok());
    // A finite primary-axis row of every method for each moving joint.
    std::stringstream rows(*stats);
    std::map<std::string, int> finite;
    for (std::string l; std::getline(rows, l);) {
        std::vector<std::string> f;
        std::stringstream fields(l);
        for (std::string x; std::getline(fields, x, ',');) {
            f.push_back(x);
        }
        auto number = [](const std::string& x) {
            char* end = nullptr;
            const double v = std::strtod(x.c_str(), &end);
            return !x.empty() && end == x.c_str() + x.size() && std::isfinite(v);
        };
        if (f.size() > 6 && number(f[4]) && number(f[6])) {
            ++finite[f[0] + "," + f[1] + "," + f[3]];
        }
    }
    for (const char* j : {"R_hip", "L_hip", "R_knee", "L_knee"}) {
        EXPECT_GE(finite["m01," + std::string(j) + ",xi"], 8) << j;
    }
    EXPECT_GE(finite["m07,R_shoulder,eta"], 8);
    // The right knee in the deep squat: r of the Kinect TP knee against Plug-in Gait.
    EXPECT_NE(stats->find("m01,R_knee,TP,xi,0.9"), std::string::npos) << *stats;

    const auto trials = readTrials(out);
    ASSERT_EQ(trials.size(), 13u);
    const double lag = trials.at("s01/m01/1").at("kinect_lag_s").get<double>();
    const double shifted = trials.at("s09/m01/1").at("kinect_lag_s").get<double>();
    EXPECT_NEAR(shifted - lag, 0.30, 0.02) << "lag " << lag << ", with 0.30 s cut: " << shifted;
    const auto summary =
        nlohmann::json::parse(*kinframe::util::readWholeFile(out + "/summary.json"));
    EXPECT_EQ(summary.at("reference_anchor"), "repetition_start");
    EXPECT_TRUE(summary.at("segmented").get<bool>());
    int skipped = 0;
    std::vector<double> rms;
    for (const auto& [key, t] : trials) {
        EXPECT_FALSE(t.at("lag_refined").get<bool>()) << key;
        EXPECT_TRUE(t.at("sync_r").is_number()) << key;
        EXPECT_EQ(t.at("anchor"), "repetition_start") << key;
        skipped += t.at("align_samples_skipped").get<int>();
        // The reconstructed Kinect skeleton registered onto the Plug-in Gait joint centres:
        // a few centimetres (the two systems put a joint centre in different places).
        ASSERT_TRUE(t.at("registration_rms_mm").is_number()) << key;
        rms.push_back(t.at("registration_rms_mm").get<double>());
    }
    // The UI-PRMD Kinect places the hips closer together and the ankles farther from the
    // markers' joint centres than Plug-in Gait (README "A real cohort"): centimetres, not
    // millimetres, but a registered skeleton, not two unrelated point sets.
    std::sort(rms.begin(), rms.end());
    EXPECT_GT(rms[rms.size() / 2], 20.0);
    EXPECT_LT(rms[rms.size() / 2], 100.0);
    // Standing with straight knees at the start: TP's leg is ill-conditioned there and those
    // samples do not anchor the alignment.
    EXPECT_GT(skipped, 0);
    fs::remove_all(dir);
}

// What the real cohort found (README "A real cohort"): s02 performs the hurdle step (m02) with
// the left leg, so its trials follow the left thigh and say so, while s01's follow the right;
// s05's first scaption (m10 e01) has no STRN marker, so no thorax and no shoulder reference,
// and it is left out of m10's curves sample by sample instead of emptying them (the cohort
// reference had been NaN at all 101 samples with n = 2).
TEST(CliUiPrmd, TheMovingSideIsFollowedAndAMissingMarkerLeavesOnlyItsRepetitionOut) {
    if (!fs::exists(kUiPrmd + "/Vicon/Positions/" + name(10, "s05", 1, "positions"))) {
        GTEST_SKIP() << "real sample not found: " << kUiPrmd;
    }
    const std::string dir = (fs::temp_directory_path() / "kinframe_cli_uiprmd_sides").string();
    fs::remove_all(dir);
    const std::string in = dir + "/UI-PRMD";
    for (const char* s : {"s01", "s02"}) {
        for (int e = 1; e <= 2; ++e) {
            linkRepetition(in, 2, s, s, e, true);
        }
    }
    for (const char* s : {"s01", "s05"}) {
        for (int e = 1; e <= 2; ++e) {
            linkRepetition(in, 10, s, s, e, true);
        }
    }
    const std::string session = dir + "/session";
    ASSERT_EQ(runCli("import uiprmd \"" + in + "\" --out \"" + session + "\"").code, 0);
    ASSERT_EQ(runCli("events auto \"" + session + "\"").code, 0);
    const std::string out = dir + "/out";
    const CliRun pr = runCli("process \"" + session + "\" --out \"" + out + "\" --quiet");
    ASSERT_EQ(pr.code, 0) << pr.output;
    const auto trials = readTrials(out);
    auto notes = [&](const std::string& key) {
        std::string all;
        for (const auto& n : trials.at(key).at("notes")) {
            all += n.get<std::string>() + "\n";
        }
        return all;
    };
    for (int e = 1; e <= 2; ++e) {
        const std::string rep = std::to_string(e);
        EXPECT_NE(notes("s02/m02/" + rep).find("moving side: left"), std::string::npos)
            << notes("s02/m02/" + rep);
        EXPECT_EQ(notes("s01/m02/" + rep).find("moving side"), std::string::npos)
            << notes("s01/m02/" + rep);
        EXPECT_GT(trials.at("s02/m02/" + rep).at("sync_r").get<double>(), 0.8);
    }
    EXPECT_TRUE(trials.at("s05/m10/1").at("unavailable_segments").contains("chest"));
    // m10's reference of the right shoulder on its primary axis: whole, over both subjects.
    const auto cohort = kinframe::util::readWholeFile(out + "/cohort.csv");
    ASSERT_TRUE(cohort.ok());
    std::stringstream lines(*cohort);
    int samples = 0;
    for (std::string l; std::getline(lines, l);) {
        if (l.rfind("m10,R_shoulder,mb,,xi,", 0) != 0) {
            continue;
        }
        std::vector<std::string> f;
        std::stringstream fields(l);
        for (std::string x; std::getline(fields, x, ',');) {
            f.push_back(x);
        }
        ASSERT_EQ(f.size(), 9u) << l;
        EXPECT_FALSE(f[6].empty()) << l;
        EXPECT_TRUE(std::isfinite(std::strtod(f[6].c_str(), nullptr))) << l;
        EXPECT_EQ(f[8], "2") << l;
        ++samples;
    }
    EXPECT_EQ(samples, 101);
    fs::remove_all(dir);
}

// `convert`: a recording KinFrame reads written in one of its formats and read back as the same
// points; the UI-PRMD skeleton as a Kinect CSV has the 25 SDK joints, those it does not have
// (the hands) state 0 with empty coordinates; markers cannot become a Kinect CSV (exit 2).
// LM from the command line on real recordings: train with leave-one-subject-out, the model's
// record, process with it (the LM row in the exports), the session setting, and a file that is
// no model.
TEST(CliLearned, TrainCrossValidateAndProcessOnRealSubjects) {
    if (!fs::exists(kUiPrmd + "/Kinect/Positions/" + name(1, "s01", 1, "positions"))) {
        GTEST_SKIP() << "real sample not found: " << kUiPrmd;
    }
    const std::string dir = (fs::temp_directory_path() / "kinframe_cli_learned").string();
    fs::remove_all(dir);
    const std::string in = dir + "/UI-PRMD";
    for (const char* s : {"s01", "s02", "s03"}) {
        for (int e = 1; e <= 3; ++e) {
            linkRepetition(in, 1, s, s, e, true); // the deep squat: hips and knees move
        }
    }
    const std::string session = dir + "/session";
    ASSERT_EQ(runCli("import uiprmd \"" + in + "\" --out \"" + session + "\"").code, 0);
    ASSERT_EQ(runCli("events auto \"" + session + "\"").code, 0);
    const std::string model = dir + "/lm.json";
    const CliRun train =
        runCli("train \"" + session + "\" --out \"" + model + "\" --cv subject --learner ridge");
    ASSERT_EQ(train.code, 0) << train.output;
    for (const char* fold : {"  s01: LM r", "  s02: LM r", "  s03: LM r", "  all folds: LM r"}) {
        EXPECT_NE(train.output.find(fold), std::string::npos) << fold << "\n" << train.output;
    }
    EXPECT_NE(train.output.find("best fixed"), std::string::npos);
    // Progress: each session prepared, each fold and the final model, with the time so far.
    for (const char* step :
         {"kinframe-cli train: preparing", "kinframe-cli train: fold s02: training",
          "kinframe-cli train: training the model on every trial"}) {
        EXPECT_NE(train.output.find(step), std::string::npos) << step << "\n" << train.output;
    }
    const auto m = nlohmann::json::parse(*kinframe::util::readWholeFile(model));
    EXPECT_EQ(m.at("format"), "kinframe learned model");
    EXPECT_EQ(m.at("model"), "plugin_gait");
    EXPECT_EQ(m.at("sessions").size(), 1u);
    EXPECT_EQ(m.at("sessions").at(0).at("subjects").size(), 3u);
    EXPECT_EQ(m.at("features").size(), kinframe::learn::getFeatureNames().size());
    const auto& cv = m.at("cross_validation");
    EXPECT_EQ(cv.at("scheme"), "leave-one-subject-out");
    ASSERT_EQ(cv.at("folds").size(), 3u);
    for (const auto& f : cv.at("folds")) {
        bool lm = false;
        for (const auto& s : f.at("methods")) {
            lm = lm || (s.at("method") == "LM" && s.at("rows").get<int>() > 0 &&
                        s.at("mean_r").is_number());
        }
        EXPECT_TRUE(lm) << f.dump();
        EXPECT_FALSE(f.at("best_fixed").get<std::string>().empty());
    }

    const std::string out = dir + "/out";
    const CliRun proc = runCli("process \"" + session + "\" --out \"" + out +
                               "\" --quiet --learned-model \"" + model + "\"");
    ASSERT_EQ(proc.code, 0) << proc.output;
    const auto stats = kinframe::util::readWholeFile(out + "/stats.csv");
    ASSERT_TRUE(stats.ok());
    // The rows in the one order: … KS, PW, LM, IK, selected.
    const size_t ks = stats->find("m01,R_knee,KS,xi,");
    const size_t pw = stats->find("m01,R_knee,PW,xi,");
    const size_t lm = stats->find("m01,R_knee,LM,xi,");
    const size_t ik = stats->find("m01,R_knee,IK,xi,");
    ASSERT_NE(lm, std::string::npos);
    EXPECT_TRUE(ks < pw && pw < lm && lm < ik) << *stats;
    const std::string lmRow = stats->substr(lm, stats->find('\n', lm) - lm);
    const double r = std::stod(lmRow.substr(std::string("m01,R_knee,LM,xi,").size()));
    EXPECT_GT(r, 0.5) << lmRow;
    const auto ranking = kinframe::util::readWholeFile(out + "/ranking.csv");
    EXPECT_NE(ranking->find(",LM,"), std::string::npos);
    const auto curves = kinframe::util::readWholeFile(out + "/curves.csv");
    EXPECT_NE(curves->find(",kinect,LM,"), std::string::npos);

    // The setting: saved relative to the session, and used by a plain process.
    ASSERT_EQ(runCli("process \"" + session + "\" --out \"" + out +
                     "2\" --quiet --learned-model \"" + model + "\" --save-settings")
                  .code,
              0);
    const auto edits =
        nlohmann::json::parse(*kinframe::util::readWholeFile(session + "/kinframe.json"));
    EXPECT_EQ(edits.at("settings").at("learned_model"), "../lm.json");
    ASSERT_EQ(runCli("process \"" + session + "\" --out \"" + out + "3\" --quiet").code, 0);
    EXPECT_EQ(*kinframe::util::readWholeFile(out + "3/stats.csv"), *stats);

    // A file that is no model: a clear error naming it, before any processing.
    ASSERT_TRUE(kinframe::util::writeFileAtomically(dir + "/bad.json", "{\"format\": 1}").ok());
    const CliRun bad = runCli("process \"" + session + "\" --out \"" + out +
                              "4\" --quiet "
                              "--learned-model \"" +
                              dir + "/bad.json\"");
    EXPECT_EQ(bad.code, 1);
    EXPECT_NE(bad.output.find("bad.json"), std::string::npos) << bad.output;
    EXPECT_NE(bad.output.find("learned model"), std::string::npos) << bad.output;
    EXPECT_FALSE(fs::exists(out + "4/stats.csv"));
}

TEST(CliConvert, UiPrmdRecordingsToEveryFormatAndBack) {
    const std::string kinect = kUiPrmd + "/Kinect/Positions/" + name(1, "s01", 1, "positions");
    const std::string vicon = kUiPrmd + "/Vicon/Positions/" + name(1, "s01", 1, "positions");
    if (!fs::exists(kinect) || !fs::exists(vicon)) {
        GTEST_SKIP() << "real sample not found: " << kUiPrmd;
    }
    const std::string dir = (fs::temp_directory_path() / "kinframe_cli_convert").string();
    fs::remove_all(dir);
    fs::create_directories(dir);
    auto samePoints = [](const kinframe::io::Recording& a, const kinframe::io::Recording& b,
                         double tol, const std::string& what) {
        ASSERT_EQ(a.labels, b.labels) << what;
        ASSERT_EQ(a.frameCount(), b.frameCount()) << what;
        size_t compared = 0;
        for (size_t i = 0; i < a.samples.size(); ++i) {
            ASSERT_EQ(a.missing[i], b.missing[i]) << what << " sample " << i;
            if (!a.missing[i]) {
                EXPECT_LT((a.samples[i] - b.samples[i]).cwiseAbs().maxCoeff(), tol)
                    << what << " sample " << i;
                ++compared;
            }
        }
        EXPECT_GT(compared, a.samples.size() / 2) << what;
    };
    // The Kinect skeleton.
    const std::string csv = dir + "/kinect.csv";
    const CliRun k = runCli("convert \"" + kinect + "\" --to kinect-csv --out \"" + csv + "\"");
    ASSERT_EQ(k.code, 0) << k.output;
    auto original = kinframe::io::readRecording(kinect);
    auto back = kinframe::io::readRecording(csv);
    ASSERT_TRUE(original.ok() && back.ok()) << (back.ok() ? "" : back.error().str());
    EXPECT_EQ(back->format, "kinframe-kinect");
    EXPECT_EQ(back->labels.size(), 25u);
    samePoints(*original, *back, 6e-5, "kinect-csv");
    ASSERT_TRUE(back->hasOrientations());
    for (size_t i = 0; i < original->orientations.size(); ++i) {
        const auto& q = original->orientations[i];
        if (!q.allFinite()) {
            continue;
        }
        const Eigen::Quaterniond a(q[0], q[1], q[2], q[3]);
        const auto& p = back->orientations[i];
        const Eigen::Quaterniond b(p[0], p[1], p[2], p[3]);
        EXPECT_LT(a.angularDistance(b), 1e-3) << "orientation " << i;
    }
    {
        std::ifstream in(csv);
        std::string header, row;
        std::getline(in, header); // # kinframe-kinect 1
        std::getline(in, header);
        std::getline(in, row);
        EXPECT_NE(header.find(",HandLeft.x,HandLeft.y,HandLeft.z,HandLeft.state"),
                  std::string::npos);
        EXPECT_NE(row.find(",,,,0"), std::string::npos) << "an absent joint: state 0, empty x y z";
    }
    // The markers, into every point format.
    auto markers = kinframe::io::readRecording(vicon);
    ASSERT_TRUE(markers.ok());
    for (const char* to : {"trc", "c3d", "qtm-tsv"}) {
        const std::string out = dir + "/markers." + (std::string(to) == "qtm-tsv" ? "tsv" : to);
        const CliRun c = runCli("convert \"" + vicon + "\" --to " + to + " --out \"" + out + "\"");
        ASSERT_EQ(c.code, 0) << to << ": " << c.output;
        auto again = kinframe::io::readRecording(out);
        ASSERT_TRUE(again.ok()) << to << ": " << again.error().str();
        samePoints(*markers, *again, 1e-4, to);
    }
    const CliRun bad =
        runCli("convert \"" + vicon + "\" --to kinect-csv --out \"" + dir + "/no.csv\"");
    EXPECT_EQ(bad.code, 2) << bad.output;
    EXPECT_NE(bad.output.find("25 Kinect SDK joints"), std::string::npos) << bad.output;
    EXPECT_FALSE(fs::exists(dir + "/no.csv"));
    fs::remove_all(dir);
}
