// The whole main window, grabbed under Xvfb by `kinframe --smoke-test` (label widgets).

#include "snapshot.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

namespace {
const std::string kTemp = KINFRAME_TEST_TEMP;
const std::string kBaselines = KINFRAME_BASELINES_DIR;
} // namespace

TEST(WindowSnapshot, EmptyMainWindowMatchesBaseline) {
    std::filesystem::create_directories(kTemp);
    const std::string out = kTemp + "/main_window_empty.png";
    std::filesystem::remove(out);
    const std::string cmd =
        std::string("\"") + KINFRAME_GUI_EXE + "\" --smoke-test \"" + out + "\" --size 1280x800";
    const int rc = std::system(cmd.c_str());
    ASSERT_EQ(rc, 0) << cmd;
    ASSERT_TRUE(std::filesystem::exists(out));
    const auto outcome =
        kinframe::snapshot::checkSnapshot("main_window_empty", out, kBaselines, kTemp);
    std::cout << outcome.message << '\n';
    EXPECT_TRUE(outcome.passed) << outcome.message;
}

TEST(WindowSnapshot, BadSizeIsAUsageError) {
    const std::string cmd =
        std::string("\"") + KINFRAME_GUI_EXE + "\" --smoke-test x.png --size 12 2>/dev/null";
    const int rc = std::system(cmd.c_str());
    ASSERT_TRUE(WIFEXITED(rc));
    EXPECT_EQ(WEXITSTATUS(rc), 2);
}
