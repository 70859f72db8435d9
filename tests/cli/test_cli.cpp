// kinframe-cli as a user runs it (label cli).

#include "kinframe/version.h"
#include "snapshot.h"

#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

namespace {
const std::string kTemp = KINFRAME_TEST_TEMP;
const std::string kBaselines = KINFRAME_BASELINES_DIR;

struct CliRun {
    int code = -1;
    std::string output;
};

CliRun runCli(const std::string& args) {
    const std::string cmd = std::string("\"") + KINFRAME_CLI_EXE + "\" " + args + " 2>&1";
    CliRun r;
    FILE* p = popen(cmd.c_str(), "r");
    if (p == nullptr) {
        return r;
    }
    std::array<char, 4096> buf{};
    size_t n = 0;
    while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) {
        r.output.append(buf.data(), n);
    }
    const int status = pclose(p);
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return r;
}
}  // namespace

TEST(Cli, VersionPrintsTheVersion) {
    const CliRun r = runCli("--version");
    EXPECT_EQ(r.code, 0);
    EXPECT_NE(r.output.find(kinframe::kVersion), std::string::npos) << r.output;
}

TEST(Cli, HelpListsTheSubcommands) {
    const CliRun r = runCli("--help");
    EXPECT_EQ(r.code, 0);
    EXPECT_NE(r.output.find("snapshot"), std::string::npos) << r.output;
}

TEST(Cli, UnknownSubcommandIsAUsageError) {
    const CliRun r = runCli("frobnicate");
    EXPECT_EQ(r.code, 2) << r.output;
}

TEST(Cli, BadSizeIsAUsageError) {
    const CliRun r = runCli("snapshot --demo-scene --out " + kTemp + "/bad.png --size 12by5");
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(r.output.find("WxH"), std::string::npos) << r.output;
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
