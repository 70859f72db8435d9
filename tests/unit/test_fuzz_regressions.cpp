// Replays every input kept under tests/fuzz/regressions/<reader>/ (crashes the fuzzers found,
// and hand-made hostile files) through its reader on every build: each must give an error
// naming the file or a consistent recording (fuzz_check.h), never a crash.

#include "fuzz_check.h"
#include "kinframe/io/atomic_file.h"
#include "kinframe/io/recording.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <functional>
#include <map>

namespace fs = std::filesystem;
using namespace kinframe;

TEST(FuzzRegressions, EveryKeptInputIsHandled) {
    using Parser = std::function<Result<io::Recording>(std::string_view, const std::string&)>;
    const std::map<std::string, Parser> readers = {
        {"qtm_tsv", io::parseQtmTsv},
        {"trc", io::parseTrc},
        {"kinect_csv", io::parseKinectCsv},
        {"kinectreader_csv", io::parseKinectReaderCsv},
        {"ntu_skeleton",
         [](std::string_view t, const std::string& n) { return io::parseNtuSkeleton(t, n); }},
        {"c3d", io::parseC3d},
        {"keraal_kinect", io::parseKeraalKinect},
        {"keraal_vicon", io::parseKeraalVicon},
        {"kinect_sdk_text", io::parseKinectSdkText},
        {"uiprmd_kinect",
         [](std::string_view t, const std::string& n) {
             const auto [positions, angles] = fuzz::splitPair(t);
             return io::parseUiPrmdKinect(positions, angles, n);
         }},
        {"uiprmd_vicon", io::parseUiPrmdVicon},
    };
    const fs::path root = fs::path(KINFRAME_FUZZ_REGRESSIONS_DIR);
    ASSERT_TRUE(fs::is_directory(root)) << root;
    size_t replayed = 0;
    for (const auto& dir : fs::directory_iterator(root)) {
        if (!dir.is_directory()) {
            continue;
        }
        const std::string reader = dir.path().filename().string();
        const auto parser = readers.find(reader);
        ASSERT_NE(parser, readers.end()) << "no reader called " << reader;
        for (const auto& f : fs::directory_iterator(dir.path())) {
            if (!f.is_regular_file() || f.path().filename().string().front() == '.') {
                continue;
            }
            const auto bytes = io::readWholeFile(f.path().string());
            ASSERT_TRUE(bytes.ok()) << f.path();
            const std::string name = f.path().filename().string();
            const auto r = parser->second(*bytes, name);
            EXPECT_EQ(fuzz::problem(r, name), "") << reader << "/" << name;
            ++replayed;
        }
    }
    // The hand-made hostile inputs are always there: an empty replay would prove nothing.
    EXPECT_GE(replayed, 6u);
}
