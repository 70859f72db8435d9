#pragma once
// What the GUI tests share: a fresh copy of the committed mini session, and a main() that
// lists tests without a display and runs them under a QApplication.

#include <QApplication>

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

namespace kinframe::test {

/// sample_sessions/mini copied to KINFRAME_TEST_TEMP/<group>/<name>, without kinframe.json.
inline std::string copyMiniSession(const std::string& group, const std::string& name) {
    namespace fs = std::filesystem;
    const std::string dir = std::string(KINFRAME_TEST_TEMP) + "/" + group + "/" + name;
    fs::remove_all(dir);
    fs::create_directories(dir);
    fs::copy(std::string(KINFRAME_SAMPLE_SESSIONS_DIR) + "/mini", dir, fs::copy_options::recursive);
    fs::remove(dir + "/kinframe.json");
    return dir;
}

inline int runGuiTests(int argc, char** argv) {
    // Listing the tests (ctest's discovery at build time) needs no display.
    for (int i = 1; i < argc; ++i) {
        if (std::string(argv[i]) == "--gtest_list_tests") {
            testing::InitGoogleTest(&argc, argv);
            return RUN_ALL_TESTS();
        }
    }
    QApplication app(argc, argv);
    QApplication::setOrganizationName(QStringLiteral("KinFrameTests"));
    testing::InitGoogleTest(&argc, argv);
    return RUN_ALL_TESTS();
}

} // namespace kinframe::test
