// kinframe-cli as a user runs it (label cli).

#include "cli_run.h"
#include "snapshot.h"

#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <string>

namespace {
const std::string kTemp = KINFRAME_TEST_TEMP;
const std::string kBaselines = KINFRAME_BASELINES_DIR;

using kinframe::test::CliRun;
using kinframe::test::runCli;
} // namespace

TEST(Cli, BadSizeIsAUsageError) {
    const CliRun r = runCli("snapshot --demo-scene --out " + kTemp + "/bad.png --size 12by5");
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(r.output.find("WxH"), std::string::npos) << r.output;
}

// A picture's name says what it holds: plot --out x.jpg used to write PNG bytes into x.jpg and
// exit 0; it now writes a JPEG. Every drawing command refuses a name its format does not have (exit
// 2, nothing written); the extension may be in any case.
TEST(Cli, AnOutputNameItsFormatDoesNotHaveIsAUsageError) {
    std::filesystem::create_directories(kTemp);
    const std::string session = std::string(KINFRAME_SAMPLE_SESSIONS_DIR) + "/mini";
    const std::string trial = " --subject S01 --movement elbow_flexion --trial 1";
    struct Case {
        std::string args, out, expected;
    };
    const Case cases[] = {
        {"plot \"" + session + "\"" + trial, kTemp + "/panel.bmp", ".png or .svg or .jpg or .jpeg"},
        {"snapshot --demo-scene", kTemp + "/scene.jpeg", ".png"},
        {"report \"" + session + "\"", kTemp + "/report.png", ".pdf"},
        {"video \"" + session + "\"" + trial, kTemp + "/trial.avi", ".mp4"},
    };
    for (const Case& c : cases) {
        std::filesystem::remove(c.out);
        const CliRun r = runCli(c.args + " --out \"" + c.out + "\"");
        EXPECT_EQ(r.code, 2) << c.args << "\n" << r.output;
        EXPECT_NE(r.output.find("expected a " + c.expected + " file name"), std::string::npos)
            << r.output;
        EXPECT_FALSE(std::filesystem::exists(c.out)) << c.out;
    }
    const CliRun upper = runCli("snapshot --demo-scene --out \"" + kTemp + "/SCENE.PNG\"");
    EXPECT_EQ(upper.code, 0) << upper.output;
    // plot --out x.jpg writes a JPEG (its SOI marker FF D8 FF), as asked.
    const std::string jpg = kTemp + "/panel.jpg";
    std::filesystem::remove(jpg);
    const CliRun j = runCli("plot \"" + session + "\"" + trial + " --out \"" + jpg + "\"");
    ASSERT_EQ(j.code, 0) << j.output;
    std::ifstream in(jpg, std::ios::binary);
    unsigned char magic[3] = {0, 0, 0};
    in.read(reinterpret_cast<char*>(magic), 3);
    EXPECT_EQ(magic[0], 0xFF);
    EXPECT_EQ(magic[1], 0xD8);
    EXPECT_EQ(magic[2], 0xFF);
}

// plot printed Qt's offscreen noise on stderr ("QStandardPaths: XDG_RUNTIME_DIR not set", "This
// plugin does not support propagateSizeHints()"): none of it now.
TEST(Cli, PlotPrintsNoQtNoise) {
    std::filesystem::create_directories(kTemp);
    const std::string session = std::string(KINFRAME_SAMPLE_SESSIONS_DIR) + "/mini";
    const CliRun r = kinframe::test::runCommand(
        std::string("env -u XDG_RUNTIME_DIR \"") + KINFRAME_CLI_EXE + "\" plot \"" + session +
        "\" --subject S01 --movement elbow_flexion --trial 1 --out \"" + kTemp + "/quiet.png\"");
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_EQ(r.output.find("XDG_RUNTIME_DIR"), std::string::npos) << r.output;
    EXPECT_EQ(r.output.find("propagateSizeHints"), std::string::npos) << r.output;
    EXPECT_TRUE(std::filesystem::exists(kTemp + "/quiet.png"));
}

// plot --joint: any joint the movement analyses (the KERAAL ELK trial analyses four), not one it
// does not (exit 2, naming the ones it does), and not on the sync panel.
TEST(Cli, PlotJointChoosesAnAnalysedJoint) {
    const std::string keraal = std::string(KINFRAME_REAL_SAMPLES_DIR) + "/keraal";
    if (!std::filesystem::exists(keraal)) {
        GTEST_SKIP() << "real sample not found: " << keraal;
    }
    const std::string dir = kTemp + "/plot_joint";
    std::filesystem::remove_all(dir);
    ASSERT_EQ(runCli("import keraal \"" + keraal + "\" --out \"" + dir + "\"").code, 0);
    ASSERT_EQ(runCli("events auto \"" + dir + "\"").code, 0);
    const std::string trial = "\"" + dir + "\" --subject P1 --movement ELK --trial 1";
    auto bytes = [](const std::string& path) {
        std::ifstream in(path, std::ios::binary);
        return std::string(std::istreambuf_iterator<char>(in), {});
    };
    for (const char* panel : {"angles", "statistics", "agreement"}) {
        const std::string first = dir + "/" + panel + "_first.png";
        const std::string other = dir + "/" + panel + "_L_shoulder.png";
        const std::string named = dir + "/" + panel + "_R_elbow.png";
        ASSERT_EQ(runCli("plot " + trial + " --panel " + panel + " --out \"" + first + "\"").code,
                  0);
        const CliRun r = runCli("plot " + trial + " --panel " + panel +
                                " --joint L_shoulder --out \"" + other + "\"");
        ASSERT_EQ(r.code, 0) << r.output;
        ASSERT_EQ(runCli("plot " + trial + " --panel " + panel + " --joint R_elbow --out \"" +
                         named + "\"")
                      .code,
                  0);
        EXPECT_NE(bytes(first), bytes(other)) << panel << ": --joint L_shoulder drew the same";
        EXPECT_EQ(bytes(first), bytes(named)) << panel << ": the default is the first joint";
    }
    const CliRun no = runCli("plot " + trial + " --joint R_knee --out \"" + dir + "/no.png\"");
    EXPECT_EQ(no.code, 2) << no.output;
    EXPECT_NE(no.output.find("R_elbow, L_elbow, R_shoulder, L_shoulder"), std::string::npos)
        << no.output;
    const CliRun sync =
        runCli("plot " + trial + " --panel sync --joint R_elbow --out \"" + dir + "/s.png\"");
    EXPECT_EQ(sync.code, 2) << sync.output;
}

TEST(Cli, SnapshotDemoSceneMatchesTheRenderBaseline) {
    std::filesystem::create_directories(kTemp);
    const std::string out = kTemp + "/demo_scene.cli.png";
    std::filesystem::remove(out);
    const CliRun r = runCli("snapshot --demo-scene --out " + out + " --size 640x480");
    ASSERT_EQ(r.code, 0) << r.output;
    const auto outcome = kinframe::snapshot::checkSnapshot("demo_scene", out, kBaselines, kTemp);
    EXPECT_TRUE(outcome.passed) << outcome.message;
}

namespace {
const std::string kMini = std::string(KINFRAME_SAMPLE_SESSIONS_DIR) + "/mini";

void expectPictureMatches(const std::string& name, const std::string& args) {
    std::filesystem::create_directories(kTemp);
    const std::string out = kTemp + "/" + name + ".png";
    std::filesystem::remove(out);
    const CliRun r = runCli(args + " --out " + out);
    ASSERT_EQ(r.code, 0) << r.output;
    const auto outcome = kinframe::snapshot::checkSnapshot(name, out, kBaselines, kTemp);
    std::cout << outcome.message << '\n';
    EXPECT_TRUE(outcome.passed) << outcome.message;
}
} // namespace

TEST(CliPictures, TrialFrameWithBothSkeletonsAndTriads) {
    expectPictureMatches("trial_knee_side", "snapshot " + kMini +
                                                " --subject S01 --movement knee_flexion --trial 1 "
                                                "--frame 330 --size 640x480 --camera side");
}

TEST(CliPictures, AnglesPanels) {
    expectPictureMatches(
        "panel_angles",
        "plot " + kMini +
            " --subject S01 --movement elbow_flexion --trial 1 --panel angles --size 1200x400");
}

TEST(CliPictures, SyncPlotWithEvents) {
    expectPictureMatches(
        "panel_sync",
        "plot " + kMini +
            " --subject S01 --movement elbow_flexion --trial 1 --panel sync --size 1200x400");
}

TEST(CliPictures, StatisticsTable) {
    expectPictureMatches(
        "panel_statistics",
        "plot " + kMini +
            " --subject S01 --movement elbow_flexion --trial 1 --panel statistics --size 900x380");
}

namespace {
// A 6-subject session of knee flexion (agreement needs at least 3 subjects; the shipped mini
// session has one). The simulator writes the same bytes for the same seed.
std::string makeAgreementSession() {
    const std::string dir = kTemp + "/agreement_session";
    std::filesystem::remove_all(dir);
    EXPECT_EQ(runCli("simulate --preset demo --subjects 6 --repetitions 3 --movements "
                     "knee_flexion --seed 5 --quiet --out " +
                     dir)
                  .code,
              0);
    EXPECT_EQ(runCli("events auto " + dir).code, 0);
    return dir;
}
} // namespace

TEST(CliPictures, AgreementPanel) {
    // Bland–Altman of ROM and SPM{t} of two methods side by side, the ICC table below.
    expectPictureMatches("panel_agreement",
                         "plot " + makeAgreementSession() +
                             " --subject S01 --movement knee_flexion --trial 1 --panel agreement "
                             "--rows selected PT --size 1200x640");
}

TEST(CliPictures, VideoOfThePlayback) {
    const std::string out = kTemp + "/knee.mp4";
    std::filesystem::remove(out);
    const CliRun r =
        runCli("video " + kMini +
               " --subject S01 --movement knee_flexion --trial 1 --size 320x240 --out " + out);
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_GT(std::filesystem::file_size(out), 10000u);
}

TEST(CliPictures, UnknownTrialIsAClearError) {
    const CliRun r =
        runCli("plot " + kMini + " --subject S09 --movement elbow_flexion --trial 1 --out " +
               kTemp + "/x.png");
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.output.find("no trial S09/elbow_flexion/1"), std::string::npos) << r.output;
}
