// Replays every input kept under tests/fuzz/regressions/<reader>/ (crashes the fuzzers found,
// and hand-made hostile files) through its reader on every build: each must give an error
// naming the file or a consistent recording (fuzz_check.h), never a crash.

#include "fuzz_check.h"
#include "kinframe/io/readers.h"
#include "kinframe/util/files.h"

#include <gtest/gtest.h>

#include <filesystem>

namespace fs = std::filesystem;
using namespace kinframe;

TEST(FuzzRegressions, EveryKeptInputIsHandled) {
    const fs::path root = fs::path(KINFRAME_FUZZ_REGRESSIONS_DIR);
    ASSERT_TRUE(fs::is_directory(root)) << root;
    size_t replayed = 0;
    for (const auto& dir : fs::directory_iterator(root)) {
        if (!dir.is_directory()) {
            continue;
        }
        const std::string reader = dir.path().filename().string();
        const io::ReaderEntry* entry = io::findFuzzReader(reader);
        ASSERT_NE(entry, nullptr) << "no reader called " << reader;
        for (const auto& f : fs::directory_iterator(dir.path())) {
            if (!f.is_regular_file() || f.path().filename().string().front() == '.') {
                continue;
            }
            const auto bytes = util::readWholeFile(f.path().string());
            ASSERT_TRUE(bytes.ok()) << f.path();
            const std::string name = f.path().filename().string();
            EXPECT_EQ(fuzz::problemOf(*entry, *bytes, name), "") << reader << "/" << name;
            ++replayed;
        }
    }
    // The hand-made hostile inputs are always there: an empty replay would prove nothing.
    EXPECT_GE(replayed, 6u);
}
