// The whole main window, grabbed under Xvfb by `kinframe --smoke-test` (label widgets).

#include "snapshot.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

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

// On a 1366 × 768 screen (a common laptop's) the window opens within it: its default size is
// bounded by the screen, and what it shows still fits (the picture is the whole window).
TEST(WindowSnapshot, TheWindowFitsASmallLaptopScreen) {
    const std::string dir = kTemp + "/small_screen";
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir + "/config");
    const std::string out = dir + "/window.png";
    const std::string cmd = "xvfb-run -a -s \"-screen 0 1366x768x24 -nolisten tcp\" env "
                            "XDG_CONFIG_HOME=\"" +
                            dir + "/config\" \"" + KINFRAME_GUI_EXE + "\" --smoke-test \"" + out +
                            "\" > /dev/null 2>&1";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
    std::ifstream in(out, std::ios::binary);
    unsigned char header[24] = {};
    in.read(reinterpret_cast<char*>(header), sizeof header);
    ASSERT_TRUE(in) << out;
    auto be32 = [&](int at) {
        return (header[at] << 24) | (header[at + 1] << 16) | (header[at + 2] << 8) | header[at + 3];
    };
    EXPECT_LE(be32(16), 1366) << "width";
    EXPECT_LE(be32(20), 768) << "height";
    EXPECT_GE(be32(16), 1000) << "the room the screen has is used";
}

TEST(WindowSnapshot, BadSizeIsAUsageError) {
    const std::string cmd =
        std::string("\"") + KINFRAME_GUI_EXE + "\" --smoke-test x.png --size 12 2>/dev/null";
    const int rc = std::system(cmd.c_str());
    ASSERT_TRUE(WIFEXITED(rc));
    EXPECT_EQ(WEXITSTATUS(rc), 2);
}

// `kinframe --help` answers without a display (it aborted in Qt's platform plugin), and the
// window without one says what to do instead of aborting.
TEST(WindowSnapshot, HelpNeedsNoDisplayAndNoDisplayIsAClearError) {
    const std::string env = "env -u DISPLAY -u WAYLAND_DISPLAY -u QT_QPA_PLATFORM ";
    const std::string out = kTemp + "/help.txt";
    std::filesystem::create_directories(kTemp);
    const std::string help = env + "\"" + KINFRAME_GUI_EXE + "\" --help > \"" + out + "\" 2>&1";
    const int rc = std::system(help.c_str());
    ASSERT_TRUE(WIFEXITED(rc)) << help;
    EXPECT_EQ(WEXITSTATUS(rc), 0);
    std::ifstream in(out);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_NE(text.find("--smoke-test"), std::string::npos) << text;
    const std::string bare = env + "\"" + KINFRAME_GUI_EXE + "\" > \"" + out + "\" 2>&1";
    const int rc2 = std::system(bare.c_str());
    ASSERT_TRUE(WIFEXITED(rc2)) << bare;
    EXPECT_EQ(WEXITSTATUS(rc2), 1);
    std::ifstream in2(out);
    const std::string said((std::istreambuf_iterator<char>(in2)), std::istreambuf_iterator<char>());
    EXPECT_NE(said.find("xvfb-run"), std::string::npos) << said;
}
