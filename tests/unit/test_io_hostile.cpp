// Hostile and off-the-beaten-track input (each case on a file written for it): header counts
// that no file could hold, float counts out of range, wild timestamps, Kinect CSV columns out of
// order or missing, labels that are not UTF-8, and the TRC variants real exporters write. Each
// gives a recording (with a warning where something was left out) or an error naming the file,
// line and column; never a crash, a hang or an allocation sized by a header alone.

#include "c3d_builder.h"
#include "kinframe/io/recording.h"
#include "kinframe/io/text.h"
#include "kinframe/signal/gaps.h"
#include "kinframe/util/files.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

using namespace kinframe;
using namespace kinframe::io;

namespace {

std::string writeFile(const std::string& name, const std::string& text) {
    const std::string dir = std::string(KINFRAME_TEST_TEMP) + "/hostile";
    std::filesystem::create_directories(dir);
    const std::string path = dir + "/" + name;
    EXPECT_TRUE(util::writeFileAtomically(path, text).ok());
    return path;
}

bool hasWarning(const Recording& r, const std::string& part) {
    for (const auto& w : r.warnings) {
        if (w.find(part) != std::string::npos) {
            return true;
        }
    }
    return false;
}

std::string kinectHeader(const std::vector<std::string>& comps = {"x", "y", "z", "state"}) {
    std::string h = "# kinframe-kinect 1\ntime_s";
    for (const auto& j : getKinectJointNames()) {
        for (const auto& c : comps) {
            h += "," + j + "." + c;
        }
    }
    return h + "\n";
}

std::string kinectRow(double t, double x = 0.1, double y = 0.2, double z = 2.5) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.6f", t);
    std::string s = buf;
    for (size_t j = 0; j < 25; ++j) {
        std::snprintf(buf, sizeof buf, ",%.4f,%.4f,%.4f,2", x + 0.01 * static_cast<double>(j), y,
                      z);
        s += buf;
    }
    return s + "\n";
}

} // namespace

TEST(HostileTrc, HugeNumMarkersIsClampedToTheColumnsTheFileHas) {
    const std::string path =
        writeFile("huge_markers.trc", "PathFileType\t4\t(X/Y/Z)\th.trc\n"
                                      "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\n"
                                      "100\t100\t2\t999999999999\tmm\n"
                                      "Frame#\tTime\tA\t\t\n"
                                      "\t\tX1\tY1\tZ1\n\n"
                                      "1\t0.00\t1\t2\t3\n2\t0.01\t4\t5\t6\n");
    auto r = readTrc(path);
    ASSERT_TRUE(r.ok()) << r.error().str();
    EXPECT_EQ(r->labelCount(), 1u);
    EXPECT_EQ(r->frameCount(), 2u);
    EXPECT_TRUE(hasWarning(*r, "999999999999")) << r->warnings.size();
    EXPECT_NEAR(r->at(1, 0).y(), 0.005, 1e-12);
}

TEST(HostileTrc, RowsWiderThanTheNamesAddUnnamedMarkersUpToNumMarkers) {
    const std::string path = writeFile("unnamed.trc", "PathFileType\t4\t(X/Y/Z)\tu.trc\n"
                                                      "DataRate\tNumFrames\tNumMarkers\tUnits\n"
                                                      "50\t2\t3\tm\n"
                                                      "Frame#\tTime\tA\t\t\n"
                                                      "\t\tX1\tY1\tZ1\n"
                                                      "1\t0.00\t1\t2\t3\n"
                                                      "2\t0.02\t4\t5\t6\t7\t8\t9\t1\t1\t1\t5\t5\n");
    auto r = readTrc(path);
    ASSERT_TRUE(r.ok()) << r.error().str();
    ASSERT_EQ(r->labelCount(), 3u);
    EXPECT_EQ(r->labels[1], "M2");
    EXPECT_TRUE(r->isMissing(0, 1));
    EXPECT_NEAR(r->at(1, 1).x(), 7.0, 1e-12);
    EXPECT_NEAR(r->at(1, 2).x(), 1.0, 1e-12);
    EXPECT_TRUE(hasWarning(*r, "data rows have values past NumMarkers"));
}

TEST(HostileTrc, ShortRowsCannotInflateTheRecordingPastTheFileSize) {
    // A million named markers (a few bytes each) and rows of a frame number and a time:
    // padding every row to a million gaps would take gigabytes.
    std::string names = "Frame#\tTime";
    std::string text = "PathFileType\t4\t(X/Y/Z)\tp.trc\nDataRate\tNumFrames\tNumMarkers\n";
    const size_t m = 1000000;
    text += "100\t2000\t" + std::to_string(m) + "\n";
    names.reserve(m * 5);
    for (size_t j = 0; j < m; ++j) {
        names += "\ta\t\t";
    }
    text += names + "\n\t\tX1\tY1\tZ1\n";
    for (int k = 0; k < 2000; ++k) {
        text += std::to_string(k + 1) + "\t" + std::to_string(0.01 * k) + "\n";
    }
    auto r = parseTrc(text, "p.trc");
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().file, "p.trc");
    EXPECT_NE(r.error().expected.find("bytes can hold"), std::string::npos) << r.error().str();
    EXPECT_GT(r.error().line, 5);
}

TEST(HostileTrc, HeaderValuesPaddedWithDoubledTabsAndSpaces) {
    // As some Motion Analysis exports write the value line.
    const std::string path =
        writeFile("padded.trc", "PathFileType\t4\t(X/Y/Z)\tpadded.trc\n"
                                "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\t"
                                "OrigDataStartFrame\tOrigNumFrames\n"
                                "  100.0\t\t  100.0\t\t    3\t\t    2\t\tmm\t\t  100.0\t\t    1\t\t"
                                "    3\n"
                                "Frame#\tTime\tRKNE\t\t\tLKNE\t\t\n"
                                "\t\tX1\tY1\tZ1\tX2\tY2\tZ2\n\n"
                                "1\t0.000\t1.0\t2.0\t3.0\t4.0\t5.0\t6.0\n"
                                "2\t0.010\t1.1\t2.1\t3.1\t4.1\t5.1\t6.1\n"
                                "3\t0.020\t1.2\t2.2\t3.2\t4.2\t5.2\t6.2\n");
    auto r = readTrc(path);
    ASSERT_TRUE(r.ok()) << r.error().str();
    EXPECT_DOUBLE_EQ(r->rateHz, 100.0);
    EXPECT_EQ(r->frameCount(), 3u);
    ASSERT_EQ(r->labelCount(), 2u);
    EXPECT_EQ(r->labels[1], "LKNE");
    EXPECT_NEAR(r->at(2, 1).z(), 0.0062, 1e-12);
    EXPECT_TRUE(r->warnings.empty()) << r->warnings.front();
}

TEST(HostileTrc, CommaSeparatedWithALineOfOnlySeparators) {
    // A spreadsheet round trip writes the blank line after X1,Y1,Z1 as commas.
    const std::string path =
        writeFile("comma.trc", "PathFileType,4,(X/Y/Z),comma.trc\n"
                               "DataRate,CameraRate,NumFrames,NumMarkers,Units\n"
                               "60,60,2,2,mm\n"
                               "Frame#,Time,A,,,B,,\n"
                               ",,X1,Y1,Z1,X2,Y2,Z2\n"
                               ",,,,,,,\n"
                               "1,0.0,1,2,3,4,5,6\n"
                               "2,0.0166667,1,2,3,4,5,7\n");
    auto r = readTrc(path);
    ASSERT_TRUE(r.ok()) << r.error().str();
    EXPECT_EQ(r->frameCount(), 2u);
    EXPECT_EQ(r->firstDataLine, 7);
    EXPECT_NEAR(r->at(1, 1).z(), 0.007, 1e-12);
}

TEST(HostileText, Windows1252LabelsAreDecodedInEveryReader) {
    // "Épaule" and "Genou€" as a Windows lab writes them (0xC9, 0x80).
    const std::string ep = "\xC9paule";
    const std::string ge = "Genou\x80";
    {
        const std::string path =
            writeFile("latin1.tsv", "NO_OF_FRAMES\t2\nNO_OF_MARKERS\t2\nFREQUENCY\t100\n"
                                    "MARKER_NAMES\t" +
                                        ep + "\t" + ge +
                                        "\n"
                                        "Frame\tTime\t" +
                                        ep + " X\t" + ep + " Y\t" + ep + " Z\t" + ge + " X\t" + ge +
                                        " Y\t" + ge +
                                        " Z\n"
                                        "1\t0.00\t1\t2\t3\t4\t5\t6\n2\t0.01\t1\t2\t3\t4\t5\t6\n");
        auto r = readRecording(path);
        ASSERT_TRUE(r.ok()) << r.error().str();
        EXPECT_EQ(r->labels[0], "\u00C9paule");
        EXPECT_EQ(r->labels[1], "Genou\u20AC");
    }
    {
        const std::string path =
            writeFile("latin1.trc", "PathFileType\t4\t(X/Y/Z)\tl.trc\nDataRate\tNumMarkers\n"
                                    "100\t1\nFrame#\tTime\t" +
                                        ep +
                                        "\t\t\n\t\tX1\tY1\tZ1\n"
                                        "1\t0\t1\t2\t3\n2\t0.01\t1\t2\t3\n");
        auto r = readRecording(path);
        ASSERT_TRUE(r.ok()) << r.error().str();
        EXPECT_EQ(r->labels[0], "\u00C9paule");
    }
    {
        test::C3dBuilder b;
        b.group(1, "POINT");
        b.paramI16(1, "USED", 1);
        b.paramStrings(1, "LABELS", {ep});
        test::C3dBuilder::Header h;
        h.points = 1;
        h.lastFrame = 2;
        const std::string path = writeFile("latin1.c3d", b.build(h, test::floatPointData(2, 1)));
        auto r = readRecording(path);
        ASSERT_TRUE(r.ok()) << r.error().str();
        EXPECT_EQ(r->labels[0], "\u00C9paule");
    }
    {
        std::string text = kinectHeader();
        text.insert(text.find('\n') + 1, "# sensor: Kin\xE9"
                                         "ct\n");
        text += kinectRow(0.0) + kinectRow(0.033);
        auto r = readRecording(writeFile("latin1.csv", text));
        ASSERT_TRUE(r.ok()) << r.error().str();
        EXPECT_EQ(r->sensor, "Kin\u00E9ct");
    }
    // Valid UTF-8 is left alone; quote() in errors never splits or keeps a bad byte.
    EXPECT_EQ(toUtf8("\u00C9paule"), "\u00C9paule");
    EXPECT_TRUE(isValidUtf8(quote(std::string(60, '\xE9'))));
    EXPECT_TRUE(isValidUtf8(quote(std::string(39, 'a') + "\u00C9\u00C9")));
    EXPECT_FALSE(isValidUtf8("\xED\xA0\x80")); // a surrogate
    EXPECT_FALSE(isValidUtf8("\xC0\xAF"));     // overlong
}

TEST(HostileQtm, HugeFrameCountWithManyMarkersReservesOnlyWhatTheFileHolds) {
    std::string names = "MARKER_NAMES";
    std::string cols = "Frame\tTime";
    std::string row = "1\t0.0";
    for (int j = 0; j < 2000; ++j) {
        names += "\tm" + std::to_string(j);
        cols += "\tm" + std::to_string(j) + " X\tm" + std::to_string(j) + " Y\tm" +
                std::to_string(j) + " Z";
        row += "\t1\t2\t3";
    }
    const std::string text = "NO_OF_FRAMES\t1000000000000\nNO_OF_MARKERS\t2000\nFREQUENCY\t100\n" +
                             names + "\n" + cols + "\n" + row + "\n";
    auto r = parseQtmTsv(text, "huge.tsv");
    ASSERT_TRUE(r.ok()) << r.error().str();
    EXPECT_EQ(r->frameCount(), 1u);
    EXPECT_TRUE(hasWarning(*r, "NO_OF_FRAMES says 1000000000000"));
    EXPECT_LT(r->samples.capacity(), 100000u);
}

TEST(HostileC3d, FloatCountsOutOfRangeAreRefusedNotCast) {
    for (float bad : {1e30f, -5.0f, 2.5f, std::nanf("")}) {
        test::C3dBuilder b;
        b.group(1, "POINT");
        b.paramF32(1, "USED", bad);
        test::C3dBuilder::Header h;
        h.points = 1;
        h.lastFrame = 2;
        auto r = parseC3d(b.build(h, test::floatPointData(2, 1)), "used.c3d");
        ASSERT_FALSE(r.ok()) << bad;
        EXPECT_NE(r.error().str().find("used.c3d"), std::string::npos);
        EXPECT_NE(r.error().expected.find("POINT:USED"), std::string::npos) << r.error().str();
    }
    for (float bad : {1e12f, std::nanf("")}) {
        test::C3dBuilder b;
        b.group(1, "POINT");
        b.paramF32(1, "DATA_START", bad);
        test::C3dBuilder::Header h;
        h.points = 1;
        auto r = parseC3d(b.build(h, test::floatPointData(1, 1)), "start.c3d");
        ASSERT_FALSE(r.ok());
        EXPECT_NE(r.error().expected.find("POINT:DATA_START"), std::string::npos)
            << r.error().str();
    }
    // POINT:FRAMES as a huge float: the frames the file holds are read, with a warning.
    test::C3dBuilder b;
    b.group(1, "POINT");
    b.paramF32(1, "FRAMES", 4e9f);
    test::C3dBuilder::Header h;
    h.points = 2;
    h.lastFrame = 3;
    auto r = parseC3d(b.build(h, test::floatPointData(3, 2)), "frames.c3d");
    ASSERT_TRUE(r.ok()) << r.error().str();
    EXPECT_EQ(r->frameCount(), 3u);
    EXPECT_TRUE(hasWarning(*r, "the file holds 3"));
    EXPECT_NEAR(r->at(2, 1).x(), 0.102, 1e-9);
}

TEST(HostileC3d, PointCountsAndEndFieldsPastTheFile) {
    {
        // 32767 points claimed by the header of a 2-kB file.
        test::C3dBuilder::Header h;
        h.points = 32767;
        h.lastFrame = 2;
        auto r = parseC3d(test::C3dBuilder().build(h, test::floatPointData(2, 1)), "used.c3d");
        ASSERT_FALSE(r.ok());
        EXPECT_NE(r.error().expected.find("point count the file can hold"), std::string::npos)
            << r.error().str();
    }
    {
        // TRIAL:ACTUAL_END_FIELD claiming 2^32 − 1 frames of a file that holds 4.
        test::C3dBuilder b;
        b.group(2, "TRIAL");
        b.paramI16Array(2, "ACTUAL_END_FIELD", {-1, -1});
        test::C3dBuilder::Header h;
        h.points = 1;
        h.lastFrame = 4;
        auto r = parseC3d(b.build(h, test::floatPointData(4, 1)), "end.c3d");
        ASSERT_TRUE(r.ok()) << r.error().str();
        EXPECT_EQ(r->frameCount(), 4u);
        EXPECT_FALSE(r->warnings.empty());
    }
    {
        // No point and no analog word, 65535 frames claimed: nothing to read, and nothing sized.
        test::C3dBuilder::Header h;
        h.points = 0;
        h.lastFrame = 65535;
        auto r = parseC3d(test::C3dBuilder().build(h, ""), "empty.c3d");
        ASSERT_FALSE(r.ok());
        EXPECT_NE(r.error().expected.find("at least one 3D point"), std::string::npos)
            << r.error().str();
    }
}

TEST(HostileKinect, OneWildTimestampIsDroppedWithItsLine) {
    std::string text = kinectHeader();
    for (int k = 0; k < 60; ++k) {
        text += kinectRow(k == 20 ? 1.0e11 : 1.0 + k / 30.0);
    }
    const std::string path = writeFile("wild.csv", text);
    auto r = readKinectCsv(path);
    ASSERT_TRUE(r.ok()) << r.error().str();
    EXPECT_EQ(r->frameCount(), 59u);
    // Header comment, column line, then rows: sample 20 is on line 23.
    EXPECT_TRUE(hasWarning(*r, "line 23")) << (r->warnings.empty() ? "" : r->warnings[0]);
    EXPECT_LT(r->times.back() - r->times.front(), 3.0);
    // The same with a wild first sample, and one far in the past.
    std::string first = kinectHeader() + kinectRow(-5.0e10);
    std::string past = kinectHeader();
    for (int k = 1; k < 60; ++k) {
        first += kinectRow(1.0 + k / 30.0);
        past += kinectRow(k == 30 ? -3.0 : 1.0 + k / 30.0);
    }
    auto f = parseKinectCsv(first, "first.csv");
    ASSERT_TRUE(f.ok()) << f.error().str();
    EXPECT_EQ(f->frameCount(), 59u);
    EXPECT_TRUE(hasWarning(*f, "line 3"));
    auto p = parseKinectCsv(past, "past.csv");
    ASSERT_TRUE(p.ok()) << p.error().str();
    EXPECT_EQ(p->frameCount(), 58u);
    // A clock that runs backwards for good is refused at the first such line.
    std::string backwards = kinectHeader();
    for (int k = 0; k < 60; ++k) {
        backwards += kinectRow(k < 30 ? 10.0 + k / 30.0 : 1.0 + k / 30.0);
    }
    auto b = parseKinectCsv(backwards, "back.csv");
    ASSERT_FALSE(b.ok());
    EXPECT_EQ(b.error().line, 2 + 31);
    EXPECT_NE(b.error().expected.find("timestamps that increase"), std::string::npos);
}

TEST(HostileKinect, ResamplingRefusesASpanTheSamplesCannotCover) {
    std::vector<double> t = {0.0, 0.033, 0.066, 1.0e9};
    std::vector<double> v = {1, 2, 3, 4};
    auto r = kinframe::resampleUniform(t, v, 1, 100.0, 2, "span.csv");
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().file, "span.csv");
    EXPECT_NE(r.error().found.find("span"), std::string::npos) << r.error().str();
}

TEST(HostileKinect, KinectReaderTicksThatWouldOverflow) {
    auto row = [](const std::string& ticks) {
        std::string s = ticks;
        for (int j = 0; j < 25; ++j) {
            s += ",0.01,-0.36,2.6,2";
        }
        return s + ",\n";
    };
    const std::string text =
        row("-9223372036854775807") + row("9223372036854775807") + row("9223372036854775806");
    auto r = parseKinectReaderCsv(text, "ticks.csv");
    if (r.ok()) {
        for (double t : r->times) {
            EXPECT_TRUE(std::isfinite(t));
        }
        EXPECT_EQ(r->samples.size(), r->frameCount() * 25);
    } else {
        EXPECT_EQ(r.error().file, "ticks.csv");
    }
    // Wild ticks in a real-looking stream: dropped with a warning naming the line.
    std::string wild;
    for (int k = 0; k < 40; ++k) {
        wild += row(std::to_string(k == 10 ? 8000000000000000000LL : 89810293609LL + 333333LL * k));
    }
    auto w = parseKinectReaderCsv(wild, "wild.csv");
    ASSERT_TRUE(w.ok()) << w.error().str();
    EXPECT_EQ(w->frameCount(), 39u);
    EXPECT_TRUE(hasWarning(*w, "line 11"));
    EXPECT_DOUBLE_EQ(w->rateHz, 30.0);
}

TEST(HostileKinect, ColumnsAreFoundByNameAndEveryOneIsRequired) {
    // Header that ends in a .x column: SpineBase has x only.
    std::string cut = "# kinframe-kinect 1\ntime_s";
    for (const auto& j : getKinectJointNames()) {
        cut += "," + j + ".x";
    }
    cut += "\n0.0";
    for (int j = 0; j < 25; ++j) {
        cut += ",0.1";
    }
    auto e = parseKinectCsv(cut + "\n", "cut.csv");
    ASSERT_FALSE(e.ok());
    EXPECT_EQ(e.error().line, 2);
    EXPECT_EQ(e.error().expected, "a column SpineBase.y");
    // Columns in another order (.state .z .y .x) are read by name.
    std::string text = kinectHeader({"state", "z", "y", "x"});
    for (int k = 0; k < 3; ++k) {
        text += std::to_string(k / 30.0);
        for (int j = 0; j < 25; ++j) {
            text += ",2,2.5,0.2,0.1";
        }
        text += "\n";
    }
    auto r = parseKinectCsv(text, "order.csv");
    ASSERT_TRUE(r.ok()) << r.error().str();
    EXPECT_DOUBLE_EQ(r->at(2, 24).x(), 0.1);
    EXPECT_DOUBLE_EQ(r->at(2, 24).y(), 0.2);
    EXPECT_DOUBLE_EQ(r->at(2, 24).z(), 2.5);
    // A column named twice.
    std::string twice = kinectHeader();
    twice.replace(twice.find("SpineMid.x"), 10, "SpineBase.x");
    auto t = parseKinectCsv(twice + kinectRow(0), "twice.csv");
    ASSERT_FALSE(t.ok());
    EXPECT_NE(t.error().expected.find("one column SpineBase.x"), std::string::npos)
        << t.error().str();
}
