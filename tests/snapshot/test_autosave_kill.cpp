// Kills a process while it saves kinframe.json many times and checks that the file is always
// the old or the new complete file (the atomic write of FORMATS.md).

#include "kinframe/io/session.h"

#include <gtest/gtest.h>

#include <csignal>
#include <filesystem>
#include <sys/wait.h>
#include <unistd.h>

using namespace kinframe;

TEST(Autosave, AKilledWriterLeavesACompleteFile) {
    const std::string dir = std::string(KINFRAME_TEST_TEMP) + "/autosave_kill";
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    const std::string path = dir + "/kinframe.json";
    io::Edits first;
    first.events["S01/m/1"] = {EventPair{1.0, 2.0}, EventPair{3.0, 4.0}, std::nullopt, "manual"};
    ASSERT_TRUE(io::saveEdits(first, path).ok());
    for (int round = 0; round < 20; ++round) {
        const pid_t pid = fork();
        ASSERT_GE(pid, 0);
        if (pid == 0) {
            // The child rewrites the file as fast as it can, each version a bit larger.
            io::Edits e = first;
            for (int i = 0;; ++i) {
                e.events["S01/m/" + std::to_string(i % 500 + 2)] = {
                    EventPair{0.1 * i, 0.1 * i + 1.0}, std::nullopt, std::nullopt, "auto"};
                (void)io::saveEdits(e, path);
            }
        }
        usleep(static_cast<useconds_t>(3000 + 1700 * round));
        kill(pid, SIGKILL);
        int status = 0;
        waitpid(pid, &status, 0);
        auto loaded = io::loadEdits(path);
        ASSERT_TRUE(loaded.ok()) << "round " << round << ": " << loaded.error().str();
        EXPECT_TRUE(loaded->events.count("S01/m/1") == 1);
    }
    // Temporary files of killed writers may remain beside it, but never replace it.
    EXPECT_TRUE(io::loadEdits(path).ok());
}
