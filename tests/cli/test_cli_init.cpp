// `kinframe-cli init` on folders a lab might have: one simulated session laid out three ways
// must give the trials of the simulator's own session.json (per subject the static trial, and
// each trial's movement, repetition and Kinect files, the very same files); a folder with an
// unknown movement, a Kinect file without its MB partner and a C3D static whose labels carry a
// "Subject:" prefix is reported as such and still processes.

#include "cli_run.h"
#include "kinframe/io/recording.h"
#include "kinframe/io/session.h"
#include "kinframe/util/files.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <functional>
#include <sstream>

using kinframe::test::CliRun;
using kinframe::test::runCli;
namespace fs = std::filesystem;
namespace io = kinframe::io;
namespace util = kinframe::util;

namespace {
const std::string kTemp = KINFRAME_TEST_TEMP;

std::string tempDir(const std::string& name) {
    const std::string d = kTemp + "/cli_init/" + name;
    fs::remove_all(d);
    fs::create_directories(d);
    return d;
}

// The simulated session, once per test (ctest runs tests side by side, each in a folder of its
// own): 2 subjects × 3 movements × 2 repetitions.
const io::Session& simulated() {
    static const io::Session s = [] {
        const std::string dir =
            tempDir(std::string("simulated_") +
                    ::testing::UnitTest::GetInstance()->current_test_info()->name());
        const CliRun r =
            runCli("simulate --preset mini --subjects 2 --seed 5 --quiet --out \"" + dir + "\"");
        EXPECT_EQ(r.code, 0) << r.output;
        return io::loadSession(dir).value();
    }();
    return s;
}

void linkInto(const std::string& from, const std::string& to) {
    fs::create_directories(fs::path(to).parent_path());
    std::error_code ec;
    fs::create_hard_link(from, to, ec);
    if (ec) {
        fs::copy_file(from, to, fs::copy_options::overwrite_existing);
    }
}

std::string ext(const std::string& p) {
    return fs::path(p).extension().string();
}

// Lays the simulated recordings out in dir: name(subject, movement, repetition, device) gives
// each file's path without extension (repetition 0 and movement "static" for static trials).
using Namer =
    std::function<std::string(const std::string&, const std::string&, int, const std::string&)>;
void layOut(const io::Session& s, const std::string& dir, const Namer& name) {
    for (const auto& sub : s.subjects) {
        linkInto(sub.staticMb, dir + "/" + name(sub.id, "static", 0, "mb") + ext(sub.staticMb));
        for (size_t k = 0; k < sub.staticKinect.size(); ++k) {
            const std::string d = "kinect" + std::to_string(k + 1);
            linkInto(sub.staticKinect[k],
                     dir + "/" + name(sub.id, "static", 0, d) + ext(sub.staticKinect[k]));
        }
        for (const auto& t : sub.trials) {
            linkInto(t.mb, dir + "/" + name(sub.id, t.movement, t.repetition, "mb") + ext(t.mb));
            for (size_t k = 0; k < t.kinect.size(); ++k) {
                const std::string d = "kinect" + std::to_string(k + 1);
                linkInto(t.kinect[k],
                         dir + "/" + name(sub.id, t.movement, t.repetition, d) + ext(t.kinect[k]));
            }
        }
    }
}

std::string twoDigits(int n) {
    char b[16];
    std::snprintf(b, sizeof b, "%02d", n);
    return b;
}

// "knee_flexion" → "KneeFlex": how a lab might abbreviate it.
std::string camel(const std::string& id) {
    std::string out;
    bool up = true;
    for (char c : id) {
        if (c == '_') {
            up = true;
            continue;
        }
        out += up ? static_cast<char>(std::toupper(static_cast<unsigned char>(c))) : c;
        up = false;
    }
    const auto f = out.find("Flexion");
    return f == std::string::npos ? out : out.substr(0, f) + "Flex";
}

// The same trials, the same files: init's session against the simulator's, subject by subject.
void expectSameTrials(const io::Session& got, const io::Session& want) {
    ASSERT_EQ(got.subjects.size(), want.subjects.size());
    for (size_t i = 0; i < want.subjects.size(); ++i) {
        const auto& g = got.subjects[i];
        const auto& w = want.subjects[i];
        SCOPED_TRACE(w.id + " as " + g.id);
        ASSERT_FALSE(g.staticMb.empty());
        EXPECT_TRUE(fs::equivalent(g.staticMb, w.staticMb)) << g.staticMb;
        ASSERT_EQ(g.staticKinect.size(), w.staticKinect.size());
        for (size_t k = 0; k < w.staticKinect.size(); ++k) {
            EXPECT_TRUE(fs::equivalent(g.staticKinect[k], w.staticKinect[k]));
        }
        ASSERT_EQ(g.trials.size(), w.trials.size());
        for (const auto& wt : w.trials) {
            const auto gt = std::find_if(g.trials.begin(), g.trials.end(), [&](const auto& t) {
                return t.movement == wt.movement && t.repetition == wt.repetition;
            });
            ASSERT_NE(gt, g.trials.end()) << wt.movement << " " << wt.repetition;
            EXPECT_TRUE(fs::equivalent(gt->mb, wt.mb)) << gt->mb;
            ASSERT_EQ(gt->kinect.size(), wt.kinect.size());
            for (size_t k = 0; k < wt.kinect.size(); ++k) {
                EXPECT_TRUE(fs::equivalent(gt->kinect[k], wt.kinect[k])) << gt->kinect[k];
            }
        }
    }
}

io::Session initAndLoad(const std::string& dir, const std::string& extra = "") {
    const CliRun r = runCli("init \"" + dir + "\" " + extra);
    EXPECT_EQ(r.code, 0) << r.output;
    EXPECT_EQ(r.output.find("Not placed"), std::string::npos) << r.output;
    auto s = io::loadSession(dir);
    EXPECT_TRUE(s) << (s ? "" : s.error().str());
    return s ? *s : io::Session{};
}

} // namespace

TEST(CliInit, NestedFoldersAsTheSimulatorWritesThem) {
    const std::string dir = tempDir("nested");
    layOut(simulated(), dir,
           [](const std::string& s, const std::string& m, int rep, const std::string& d) {
               std::string path = s + "/" + m;
               if (rep > 0) {
                   path += '/';
                   path += std::to_string(rep);
               }
               return path + "/" + d;
           });
    expectSameTrials(initAndLoad(dir), simulated());
}

TEST(CliInit, FlatFileNamesWithTwoDigitRepetitions) {
    const std::string dir = tempDir("flat");
    const Namer flat = [](const std::string& s, const std::string& m, int rep,
                          const std::string& d) {
        std::string name = s + "_" + m;
        if (rep > 0) {
            name += '_';
            name += twoDigits(rep);
        }
        return name + "_" + d;
    };
    layOut(simulated(), dir, flat);
    expectSameTrials(initAndLoad(dir), simulated());
    // The same layout through an explicit pattern (statics have no repetition: they fail it).
    const CliRun r = runCli(
        "init \"" + dir + "\" --dry-run --pattern \"{subject}_{movement}_{repetition}_{device}\"");
    EXPECT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find("S01_static_mb.tsv: the path does not match the pattern"),
              std::string::npos)
        << r.output;
}

TEST(CliInit, SubjectFoldersWithAbbreviatedMovementsAndAStaticFile) {
    const std::string dir = tempDir("subject_folders");
    layOut(simulated(), dir,
           [](const std::string& s, const std::string& m, int rep, const std::string& d) {
               const std::string subject = "subject" + s.substr(1); // S01 → subject01
               const std::string dev = d == "mb" ? std::string() : std::string("_") + d;
               return subject + "/" + (rep > 0 ? camel(m) + "_" + twoDigits(rep) : "static") + dev;
           });
    const io::Session got = initAndLoad(dir);
    expectSameTrials(got, simulated());
    ASSERT_FALSE(got.subjects.empty());
    EXPECT_EQ(got.subjects[0].id, "subject01"); // ids as the folders give them
}

TEST(CliInit, ReportsAnUnknownMovementAnOrphanKinectAndMapsPrefixedC3dLabels) {
    const io::Session& sim = simulated();
    const std::string dir = tempDir("lab");
    const auto& sub = sim.subjects[0];
    // The static trial as a C3D whose labels carry the subject's name, as Vicon writes them.
    auto st = io::readRecording(sub.staticMb);
    ASSERT_TRUE(st) << st.error().str();
    for (auto& l : st->labels) {
        l = "Jane:" + l;
    }
    fs::create_directories(dir + "/S01/static");
    const auto written = io::writeC3d(*st, dir + "/S01/static/mb.c3d");
    ASSERT_TRUE(written) << written.error().str();
    for (size_t k = 0; k < sub.staticKinect.size(); ++k) {
        linkInto(sub.staticKinect[k], dir + "/S01/static/kinect" + std::to_string(k + 1) + ".csv");
    }
    // Repetition 1 of every movement, one of them renamed to a movement KinFrame does not know;
    // repetition 2 of knee flexion without its MB file.
    int n = 0;
    for (const auto& t : sub.trials) {
        const bool unknown = t.movement == "elbow_flexion";
        const std::string m = unknown ? "jumping_jacks" : t.movement;
        const std::string base = dir + "/S01/" + m + "/" + std::to_string(t.repetition) + "/";
        if (t.repetition == 1 || (t.movement == "knee_flexion" && t.repetition == 2)) {
            if (t.repetition == 1) {
                linkInto(t.mb, base + "mb.tsv");
                n += unknown ? 0 : 1;
            }
            linkInto(t.kinect[0], base + "kinect1.csv");
        }
    }
    linkInto(sub.trials[0].truth, dir + "/S01/notes.csv"); // not a recording: ignored
    const CliRun r = runCli("init \"" + dir + "\"");
    ASSERT_EQ(r.code, 0) << r.output;
    for (const char* want :
         {"S01/jumping_jacks/1/mb.tsv: unknown movement 'jumping_jacks'",
          "S01/jumping_jacks/1/kinect1.csv: unknown movement 'jumping_jacks'",
          "S01/knee_flexion/2/kinect1.csv: Kinect file without its MB partner (S01/knee_flexion/2)",
          "Not placed (3)", "RASI <- Jane:RASI", "62 marker(s) matched, 0 unmatched",
          "1 other file(s) ignored"}) {
        EXPECT_NE(r.output.find(want), std::string::npos) << want << "\n" << r.output;
    }
    auto s = io::loadSession(dir);
    ASSERT_TRUE(s) << s.error().str();
    ASSERT_EQ(s->subjects.size(), 1U);
    EXPECT_EQ(s->subjects[0].trials.size(), static_cast<size_t>(n));
    // The prefix differs from subject to subject: the map does not store it (every label here
    // is KinFrame's own name behind it), and the session processes, static and trials alike.
    EXPECT_TRUE(s->markerMap.empty());
    const CliRun p = runCli("process \"" + dir + "\" --out \"" + dir + "/out\" --quiet");
    EXPECT_EQ(p.code, 0) << p.output;
    EXPECT_TRUE(fs::exists(dir + "/out/stats.csv"));

    // --strict: the unplaced files are an error and nothing is written; an existing
    // session.json is not replaced without --force; --dry-run writes nothing.
    const std::string before = *util::readWholeFile(dir + "/session.json");
    EXPECT_EQ(runCli("init \"" + dir + "\"").code, 1);
    EXPECT_EQ(runCli("init \"" + dir + "\" --force --strict").code, 1);
    EXPECT_EQ(runCli("init \"" + dir + "\" --force --dry-run").code, 0);
    EXPECT_EQ(*util::readWholeFile(dir + "/session.json"), before);
}

TEST(CliInit, NothingUsableIsExitOneAndWritesNothing) {
    const std::string dir = tempDir("nothing");
    linkInto(simulated().subjects[0].trials[0].kinect[0], dir + "/S01/knee_flexion/1/kinect1.csv");
    const CliRun r = runCli("init \"" + dir + "\"");
    EXPECT_EQ(r.code, 1) << r.output;
    EXPECT_NE(r.output.find("Kinect file without its MB partner"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(dir + "/session.json"));
    EXPECT_EQ(runCli("init \"" + dir + "/missing\"").code, 1);
    const CliRun bad = runCli("init \"" + dir + "\" --pattern \"{subject}/{take}\"");
    EXPECT_EQ(bad.code, 1);
    EXPECT_NE(bad.output.find("unknown placeholder {take}"), std::string::npos) << bad.output;
    EXPECT_EQ(runCli("init \"" + dir + "\" --model nonsense").code, 2);
}

namespace {
std::vector<std::string> readLines(const std::string& path) {
    std::vector<std::string> out;
    std::istringstream ss(*util::readWholeFile(path));
    for (std::string l; std::getline(ss, l);) {
        out.push_back(l);
    }
    return out;
}
} // namespace

TEST(CliInit, AMarkerTheLabLacksMakesItsSegmentUnavailableNotTheTrialFail) {
    // The committed mini session, once as it is and once with RANKM mapped to a label its
    // files do not have (a lab without medial malleolus markers).
    const std::string dir = tempDir("unavailable");
    fs::copy(std::string(KINFRAME_SAMPLE_SESSIONS_DIR) + "/mini", dir + "/full",
             fs::copy_options::recursive);
    fs::copy(std::string(KINFRAME_SAMPLE_SESSIONS_DIR) + "/mini", dir + "/lacking",
             fs::copy_options::recursive);
    auto j = nlohmann::json::parse(*util::readWholeFile(dir + "/lacking/session.json"));
    j["marker_map"] = {{"RANKM", "R_MEDIAL_MALLEOLUS"}};
    ASSERT_TRUE(util::writeFileAtomically(dir + "/lacking/session.json", j.dump(2)));
    for (const char* s : {"full", "lacking"}) {
        const CliRun r = runCli("process \"" + dir + "/" + s + "\" --out \"" + dir + "/" + s +
                                "/out\" --quiet --no-cache");
        ASSERT_EQ(r.code, 0) << s << ": " << r.output;
    }
    const auto full = readLines(dir + "/full/out/stats.csv");
    const auto lacking = readLines(dir + "/lacking/out/stats.csv");
    ASSERT_EQ(full.size(), lacking.size());
    size_t knee = 0;
    for (size_t i = 0; i < full.size(); ++i) {
        if (full[i].find(",IK,") != std::string::npos) {
            EXPECT_EQ(lacking[i], full[i]); // the row of an angles file: none here, empty
            continue;
        }
        if (full[i].find(",R_knee,") == std::string::npos) {
            EXPECT_EQ(lacking[i], full[i]); // every other joint exactly as before
            continue;
        }
        // R_knee: no r, no RMSE, n = 0 (the right leg's frame needs RANKM).
        ++knee;
        const auto c = full[i].find(",R_knee,");
        EXPECT_EQ(lacking[i].substr(0, c), full[i].substr(0, c));
        EXPECT_NE(lacking[i].find(",,,,,0,"), std::string::npos) << lacking[i];
        EXPECT_EQ(full[i].find(",,,,,0,"), std::string::npos) << full[i];
    }
    EXPECT_GT(knee, 0U);
    // Left out of the ranking, and said why; the quality report names the segment per trial.
    for (const auto& l : readLines(dir + "/lacking/out/ranking.csv")) {
        if (l.rfind("R_leg,", 0) == 0) {
            EXPECT_NE(l.find(",,,,,\"segment R_leg unavailable (no RANKM)"), std::string::npos)
                << l;
        }
    }
    const auto quality = readLines(dir + "/lacking/out/quality.csv");
    ASSERT_GT(quality.size(), 1U);
    EXPECT_NE(quality[0].find(",warnings,unavailable_segments"), std::string::npos);
    for (size_t i = 1; i < quality.size(); ++i) {
        EXPECT_NE(quality[i].find(",\"R_leg: no RANKM\""), std::string::npos) << quality[i];
    }
    EXPECT_NE(readLines(dir + "/full/out/quality.csv")[1].find(",\"\""), std::string::npos);
}

TEST(CliInit, AStaticTrialNamedOtherwiseIsTheRecordingWithLeastMotion) {
    // The static trials under a name init does not know ("pose"), beside a movement it does not
    // know either ("jumping_jacks", really elbow flexion): the one that moves least is taken.
    const io::Session& sim = simulated();
    const std::string dir = tempDir("least_motion");
    layOut(sim, dir, [](const std::string& s, const std::string& m, int rep, const std::string& d) {
        const std::string name = m == "static"          ? "pose"
                                 : m == "elbow_flexion" ? "jumping_jacks"
                                                        : m;
        return s + "/" + name + "/" + std::to_string(std::max(rep, 1)) + "/" + d;
    });
    const CliRun r = runCli("init \"" + dir + "\"");
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find("S01/pose/1/mb.tsv taken as the static trial (least motion"),
              std::string::npos)
        << r.output;
    EXPECT_NE(r.output.find("unknown movement 'jumping_jacks'"), std::string::npos) << r.output;
    auto got = io::loadSession(dir);
    ASSERT_TRUE(got) << got.error().str();
    ASSERT_EQ(got->subjects.size(), sim.subjects.size());
    for (size_t i = 0; i < sim.subjects.size(); ++i) {
        EXPECT_TRUE(fs::equivalent(got->subjects[i].staticMb, sim.subjects[i].staticMb));
        EXPECT_EQ(got->subjects[i].staticKinect.size(), sim.subjects[i].staticKinect.size());
        EXPECT_EQ(got->subjects[i].trials.size(), sim.subjects[i].trials.size() - 2);
    }
}

// Folders of markerless trackers' files: the tracker is recognised from each file's content
// (TRC keypoint labels, the Azure Kinect CSV pair with its orientations partner beside it, the
// MediaPipe CSV), written into session.json, and the session processes.
TEST(CliInit, FoldersOfOtherTrackersMakeSessionsWithTheirTracker) {
    for (const char* tracker : {"azure_kinect", "opencap", "blazepose33"}) {
        const std::string src = tempDir(std::string("tracker_sim_") + tracker);
        const CliRun sim = runCli("simulate --preset mini --seed 3 --quiet --ideal --tracker " +
                                  std::string(tracker) + " --out \"" + src + "\"");
        ASSERT_EQ(sim.code, 0) << sim.output;
        const std::string dir = tempDir(std::string("tracker_") + tracker);
        for (const auto& e : fs::recursive_directory_iterator(src)) {
            const std::string name = e.path().filename().string();
            if (e.is_regular_file() && name != "session.json" && name != "truth.csv" &&
                name != "subject.json") {
                linkInto(e.path().string(), dir + "/" + fs::relative(e.path(), src).string());
            }
        }
        const CliRun r = runCli("init \"" + dir + "\"");
        ASSERT_EQ(r.code, 0) << r.output;
        EXPECT_NE(r.output.find(std::string("tracker ") + tracker), std::string::npos) << r.output;
        EXPECT_NE(r.output.find("6 trial(s) and 1 static trial(s) placed"), std::string::npos)
            << r.output;
        auto s = io::loadSession(dir);
        ASSERT_TRUE(s.ok()) << s.error().str();
        EXPECT_EQ(s->tracker, tracker);
        const CliRun p = runCli("process \"" + dir + "\" --out \"" + dir + "/out\"");
        EXPECT_EQ(p.code, 0) << p.output;
        EXPECT_NE(p.output.find("processed 6 trials"), std::string::npos) << p.output;
    }
}

// The three layouts a lab tried (README "Your own lab's recordings"): a session folder between
// the subject's and the files, a subject named both by its folder and in the file names, and a
// repetition after a space; and a pattern with an optional part.
TEST(CliInit, SessionFoldersSubjectsNamedTwiceAndSpacesBeforeTheRepetition) {
    const io::Session& sim = simulated();
    auto kinectTag = [](const std::string& d) {
        return d == "mb" ? std::string() : "_K" + d.substr(std::string("kinect").size());
    };
    // 1. lab/P01/Session1/ElbowFlex_01.tsv + ElbowFlex_01_K1.csv: P01 and P02, not Session1.
    const std::string one = tempDir("layout_session_folders");
    layOut(sim, one,
           [&](const std::string& s, const std::string& m, int rep, const std::string& d) {
               return "P" + s.substr(1) + "/Session1/" +
                      (rep > 0 ? camel(m) + "_" + twoDigits(rep) : "static") + kinectTag(d);
           });
    const io::Session a = initAndLoad(one);
    expectSameTrials(a, sim);
    ASSERT_EQ(a.subjects.size(), 2u);
    EXPECT_EQ(a.subjects[0].id, "P01");
    EXPECT_EQ(a.subjects[1].id, "P02");
    // 2. subject01/S01_KneeFlex_01_mb.tsv beside subject01/static.tsv: one subject, S01.
    const std::string two = tempDir("layout_subject_twice");
    layOut(sim, two,
           [&](const std::string& s, const std::string& m, int rep, const std::string& d) {
               const std::string folder = "subject" + s.substr(1) + "/";
               if (rep == 0) {
                   return folder + "static" + kinectTag(d);
               }
               return folder + s + "_" + camel(m) + "_" + twoDigits(rep) +
                      (d == "mb" ? "_mb" : kinectTag(d));
           });
    const CliRun r2 = runCli("init \"" + two + "\"");
    ASSERT_EQ(r2.code, 0) << r2.output;
    EXPECT_NE(r2.output.find("subject01 (folder) and S01 (its files' names) are one subject"),
              std::string::npos)
        << r2.output;
    EXPECT_EQ(r2.output.find("has no static trial"), std::string::npos) << r2.output;
    auto b = io::loadSession(two);
    ASSERT_TRUE(b.ok());
    expectSameTrials(*b, sim);
    EXPECT_EQ(b->subjects[0].id, "S01");
    // 3. S01/knee flexion 1.tsv + knee flexion 1_K1.csv: the repetition after a space.
    const std::string three = tempDir("layout_spaces");
    auto spaced = [&](const std::string& s, const std::string& m, int rep, const std::string& d) {
        std::string words = m;
        std::replace(words.begin(), words.end(), '_', ' ');
        return s + "/" + (rep > 0 ? words + " " + std::to_string(rep) : "static") + kinectTag(d);
    };
    layOut(sim, three, spaced);
    expectSameTrials(initAndLoad(three), sim);
    // The same layout through a pattern whose device part is optional.
    const CliRun p = runCli("init \"" + three +
                            "\" --dry-run --pattern \"{subject}/{movement} "
                            "{repetition}[_{device}]\"");
    EXPECT_EQ(p.code, 0) << p.output;
    EXPECT_NE(p.output.find("S01/knee flexion 1_K1.csv"), std::string::npos) << p.output;
    EXPECT_NE(p.output.find("S01/knee flexion 1.tsv"), std::string::npos) << p.output;
    const CliRun bad =
        runCli("init \"" + three + "\" --dry-run --pattern \"{subject}/{movement}[_{device}\"");
    EXPECT_NE(bad.code, 0);
    EXPECT_NE(bad.output.find("'[' without ']'"), std::string::npos) << bad.output;
}

// A .mot beside a trial's files (OpenCap's inverse kinematics) is found by content and becomes
// the trial's "angles" file; a second one for a trial is listed with its reason.
TEST(CliInit, AnOpenSimMotBesideATrialBecomesItsAnglesFile) {
    const std::string mot = std::string(KINFRAME_REAL_SAMPLES_DIR) + "/opencap/walk.mot";
    if (!fs::exists(mot)) {
        GTEST_SKIP() << "real sample not found: " << mot;
    }
    const io::Session& sim = simulated();
    const std::string dir = tempDir("angles_files");
    layOut(sim, dir, [](const std::string& s, const std::string& m, int rep, const std::string& d) {
        return s + "/" + m + (rep > 0 ? "/" + std::to_string(rep) : std::string()) + "/" + d;
    });
    const auto& t = sim.subjects[0].trials[0];
    const std::string folder =
        dir + "/" + sim.subjects[0].id + "/" + t.movement + "/" + std::to_string(t.repetition);
    fs::copy_file(mot, folder + "/ik.mot");
    fs::copy_file(mot, folder + "/angles.sto");
    const CliRun r = runCli("init \"" + dir + "\"");
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find("2 angles"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("a second angles file"), std::string::npos) << r.output;
    auto s = io::loadSession(dir);
    ASSERT_TRUE(s.ok()) << s.error().str();
    size_t with = 0;
    for (const auto& sub : s->subjects) {
        for (const auto& tr : sub.trials) {
            if (!tr.angles.empty()) {
                ++with;
                EXPECT_EQ(fs::path(tr.angles).parent_path(), fs::path(folder));
            }
        }
    }
    EXPECT_EQ(with, 1u);
}
