// Fault injection for every reader (STYLE.md, Tests): empty files, truncation at many points,
// garbage, wrong counts, NaN and huge numbers, BOM, CRLF, lying headers. Each gives a clear
// error naming the file, or a recording with warnings; never a crash.

#include "kinframe/io/recording.h"
#include "kinframe/util/files.h"

#include <gtest/gtest.h>

#include <cstdio>

#include <cstdlib>
#include <filesystem>
#include <functional>
#include <sstream>

using namespace kinframe;
using namespace kinframe::io;

namespace {

using Parser = std::function<Result<Recording>(std::string_view, const std::string&)>;

Recording makeMarkers(size_t frames, size_t markers) {
    Recording r;
    r.rateHz = 100.0;
    for (size_t j = 0; j < markers; ++j) {
        r.labels.push_back("M " + std::to_string(j));
    }
    for (size_t k = 0; k < frames; ++k) {
        r.times.push_back(static_cast<double>(k) / 100.0);
        for (size_t j = 0; j < markers; ++j) {
            const bool gap = (k == 3 && j == 1);
            r.samples.push_back(gap ? Vec3(NAN, NAN, NAN)
                                    : Vec3(0.1 * j + 0.001 * k, 0.5, 1.0 + 0.01 * j));
            r.missing.push_back(gap ? 1 : 0);
        }
    }
    return r;
}

Recording makeKinect(size_t frames) {
    Recording r;
    r.labels = getKinectJointNames();
    r.sensor = "kinect1";
    for (size_t k = 0; k < frames; ++k) {
        r.times.push_back(0.5 + static_cast<double>(k) / 30.0);
        for (size_t j = 0; j < 25; ++j) {
            r.samples.push_back(Vec3(0.01 * j, 0.02 * j - 0.3, 2.5));
            r.missing.push_back(0);
            r.states.push_back(2);
        }
    }
    return r;
}

std::string writeAndRead(const std::function<Status(const std::string&)>& writer,
                         const std::string& name) {
    const std::string dir = std::string(KINFRAME_TEST_TEMP) + "/faults";
    std::filesystem::create_directories(dir);
    const std::string path = dir + "/" + name;
    EXPECT_TRUE(writer(path).ok());
    return *util::readWholeFile(path);
}

std::string ntuText() {
    std::string s = "2\r\n";
    for (int f = 0; f < 2; ++f) {
        s += "1\r\n72057594037931648 0 1 1 1 1 0 -0.11 0.14 2\r\n25\r\n";
        for (int j = 0; j < 25; ++j) {
            s += "0.2 " + std::to_string(0.05 * j) +
                 " 3.8 276 190 1032 514 -0.17 0.04 0.97 -0.15 2\r\n";
        }
    }
    return s;
}

std::string kinectReaderText() {
    std::string s;
    for (int f = 0; f < 3; ++f) {
        s += std::to_string(89810293609LL + 333333LL * f);
        for (int j = 0; j < 25; ++j) {
            s += ",0.01,-0.36," + std::to_string(2.6 + 0.01 * j) + ",2";
        }
        s += ",\r\n";
    }
    return s;
}

// Where a numeric field of a reader's text is: its line, its field (split on sep, or on white
// space when sep is 0), and the frame and label whose value it is.
struct Spot {
    int line = 0;
    size_t field = 0;
    char sep = '\t';
    size_t frame = 0;
    size_t label = 0;
    bool emptyIsMissing = true;     // formats where an empty field is a gap (TRC, QTM TSV)
    bool emptyShiftsFields = false; // white-space formats: an empty field is no field at all
};

// valid with the field at spot replaced by value; column (1-based) of that field.
std::string replaceField(const std::string& valid, const Spot& spot, const std::string& value,
                         int& column) {
    size_t start = 0;
    for (int l = 1; l < spot.line; ++l) {
        start = valid.find('\n', start);
        if (start == std::string::npos) {
            ADD_FAILURE() << "the text has no line " << spot.line;
            return valid;
        }
        ++start;
    }
    size_t end = valid.find('\n', start);
    end = end == std::string::npos ? valid.size() : end;
    if (end > start && valid[end - 1] == '\r') {
        --end;
    }
    size_t p = start;
    for (size_t i = 0; i <= spot.field; ++i) {
        if (spot.sep == 0) {
            while (p < end && valid[p] == ' ') {
                ++p;
            }
        }
        const size_t q = spot.sep == 0 ? std::min(valid.find(' ', p), end)
                                       : std::min(valid.find(spot.sep, p), end);
        if (i == spot.field) {
            const std::string old = valid.substr(p, q - p);
            char* stop = nullptr;
            std::strtod(old.c_str(), &stop);
            EXPECT_TRUE(!old.empty() && *stop == '\0')
                << "line " << spot.line << " field " << spot.field << " is not a number: \"" << old
                << "\"";
            column = static_cast<int>(p - start) + 1;
            std::string t = valid;
            t.replace(p, q - p, value);
            EXPECT_NE(t, valid) << "the mutation to \"" << value << "\" changed nothing";
            return t;
        }
        p = q + 1;
    }
    return valid;
}

// Every mutation of a valid text must give a recording or an error naming the file.
void checkMutations(const std::string& valid, const Parser& parse, const std::string& format,
                    const Spot& spot) {
    const std::string name = "input." + format;
    auto ok = parse(valid, name);
    ASSERT_TRUE(ok.ok()) << format << ": " << ok.error().str();
    auto expectSane = [&](const std::string& text, const std::string& what) {
        auto r = parse(text, name);
        if (!r.ok()) {
            EXPECT_NE(r.error().str().find(name), std::string::npos)
                << format << " " << what << ": " << r.error().str();
        } else {
            EXPECT_EQ(r->samples.size(), r->frameCount() * r->labelCount())
                << format << " " << what;
            EXPECT_EQ(r->missing.size(), r->samples.size());
        }
    };
    expectSane("", "empty");
    expectSane("\n\n\n", "blank lines");
    for (size_t cut = 1; cut < valid.size(); cut += std::max<size_t>(1, valid.size() / 97)) {
        expectSane(valid.substr(0, cut), "truncated at " + std::to_string(cut));
    }
    std::string garbage = valid;
    for (size_t i = 7; i < garbage.size(); i += 53) {
        garbage[i] = static_cast<char>(0x80 + (i % 90));
    }
    expectSane(garbage, "garbage bytes");
    expectSane("\xEF\xBB\xBF" + valid, "BOM");
    std::string lf;
    for (char c : valid) {
        if (c != '\r') {
            lf += c;
        }
    }
    expectSane(lf, "LF only");
    std::string crlf;
    for (char c : lf) {
        if (c == '\n') {
            crlf += '\r';
        }
        crlf += c;
    }
    expectSane(crlf, "CRLF");
    // A real numeric field replaced by NaN (a value documented as missing), by numbers out of
    // range or text (an error at that line and column), or emptied (a gap where the format
    // has empty fields for gaps, else an error at that line).
    ASSERT_FALSE(ok->isMissing(spot.frame, spot.label)) << format << ": the spot is a gap";
    for (const char* bad : {"nan", "1e999", "-1e400", "abc", "", "0x1p3"}) {
        const std::string what = std::string(format) + " value \"" + bad + "\"";
        int column = 0;
        const std::string t = replaceField(valid, spot, bad, column);
        auto r = parse(t, name);
        const bool missing =
            std::string(bad) == "nan" || (std::string(bad).empty() && spot.emptyIsMissing);
        if (missing) {
            ASSERT_TRUE(r.ok()) << what << ": " << r.error().str();
            EXPECT_TRUE(r->isMissing(spot.frame, spot.label)) << what;
            EXPECT_EQ(r->frameCount(), ok->frameCount()) << what;
            continue;
        }
        ASSERT_FALSE(r.ok()) << what << " was accepted";
        EXPECT_EQ(r.error().file, name) << what;
        EXPECT_EQ(r.error().line, spot.line) << what << ": " << r.error().str();
        if (!(std::string(bad).empty() && spot.emptyShiftsFields)) {
            EXPECT_EQ(r.error().column, column) << what << ": " << r.error().str();
            EXPECT_NE(r.error().expected.find("coordinate"), std::string::npos)
                << what << ": " << r.error().str();
        }
    }
}

} // namespace

TEST(ReaderFaults, QtmTsv) {
    const std::string valid = writeAndRead(
        [](const std::string& p) { return writeQtmTsv(makeMarkers(6, 3), p); }, "a.tsv");
    auto r = parseQtmTsv(valid, "a.tsv");
    ASSERT_TRUE(r.ok());
    // Frame 2, marker 2, z: field 2 + 3·2 + 2 of the third data row.
    checkMutations(valid, parseQtmTsv, "tsv", {r->firstDataLine + 2, 10, '\t', 2, 2});
    // The writer's gap (0.000 triple) reads back as missing.
    EXPECT_TRUE(r->isMissing(3, 1));
    EXPECT_EQ(r->labels[1], "M 1");
    EXPECT_NEAR(r->at(2, 2).x(), 0.202, 1e-12);
    // Header claiming more frames: a warning. More data than claimed, or a wrong marker count:
    // errors.
    std::string more = valid;
    more.replace(more.find("NO_OF_FRAMES\t6"), 14, "NO_OF_FRAMES\t9");
    auto w = parseQtmTsv(more, "a.tsv");
    ASSERT_TRUE(w.ok());
    ASSERT_EQ(w->warnings.size(), 1u);
    std::string fewer = valid;
    fewer.replace(fewer.find("NO_OF_FRAMES\t6"), 14, "NO_OF_FRAMES\t4");
    auto e = parseQtmTsv(fewer, "a.tsv");
    ASSERT_FALSE(e.ok());
    EXPECT_NE(e.error().str().find("NO_OF_FRAMES"), std::string::npos) << e.error().str();
    std::string markers = valid;
    markers.replace(markers.find("NO_OF_MARKERS\t3"), 15, "NO_OF_MARKERS\t4");
    EXPECT_FALSE(parseQtmTsv(markers, "a.tsv").ok());
    // A bad value names line and column.
    std::string bad = valid;
    const auto p = bad.find("202.000");
    ASSERT_NE(p, std::string::npos);
    bad.replace(p, 7, "20x.000");
    auto be = parseQtmTsv(bad, "a.tsv");
    ASSERT_FALSE(be.ok());
    EXPECT_GT(be.error().line, 10);
    EXPECT_GT(be.error().column, 1);
    EXPECT_NE(be.error().str().find("expected a coordinate in mm for M 2, found \"20x.000\""),
              std::string::npos)
        << be.error().str();
}

TEST(ReaderFaults, QtmTsvVariants) {
    // FILE_VERSION and EVENT lines, no TRAJECTORY_TYPES, no Frame/Time line, empty fields as gaps.
    const std::string text =
        "FILE_VERSION\t2\nNO_OF_FRAMES\t3\nNO_OF_MARKERS\t2\nFREQUENCY\t50\n"
        "EVENT\tstart\t2\t0.02\nMARKER_NAMES\tA B\tC\n"
        "1.0\t2.0\t3.0\t4.0\t5.0\t6.0\n\t\t\t4.1\t5.1\t6.1\n1.2\t2.2\t3.2\t4.2\t5.2\t6.2\t\n";
    auto r = parseQtmTsv(text, "old.tsv");
    ASSERT_TRUE(r.ok()) << r.error().str();
    EXPECT_EQ(r->frameCount(), 3u);
    EXPECT_EQ(r->labels[0], "A B");
    EXPECT_TRUE(r->isMissing(1, 0));
    EXPECT_NEAR(r->times[2], 0.04, 1e-15);
    ASSERT_EQ(r->events.size(), 1u);
    EXPECT_EQ(r->events[0].name, "start");
}

TEST(ReaderFaults, Trc) {
    const std::string valid =
        writeAndRead([](const std::string& p) { return writeTrc(makeMarkers(5, 3), p); }, "a.trc");
    auto r = parseTrc(valid, "a.trc");
    ASSERT_TRUE(r.ok());
    checkMutations(valid, parseTrc, "trc", {r->firstDataLine + 1, 2 + 3 * 2 + 1, '\t', 1, 2});
    EXPECT_TRUE(r->isMissing(3, 1));
    EXPECT_NEAR(r->at(1, 2).z(), 1.02, 1e-12);
    // Comma-separated after a spreadsheet round trip.
    std::string comma = valid;
    for (char& c : comma) {
        if (c == '\t') {
            c = ',';
        }
    }
    auto c = parseTrc(comma, "a.trc");
    ASSERT_TRUE(c.ok()) << c.error().str();
    EXPECT_EQ(c->frameCount(), 5u);
}

TEST(ReaderFaults, KinframeKinectCsv) {
    const std::string valid = writeAndRead(
        [](const std::string& p) { return writeKinectCsv(makeKinect(4), p); }, "k.csv");
    auto r = parseKinectCsv(valid, "k.csv");
    ASSERT_TRUE(r.ok());
    // Frame 3, joint 7 (HandLeft), y.
    checkMutations(valid, parseKinectCsv, "csv",
                   {r->firstDataLine + 3, 1 + 4 * 7 + 1, ',', 3, 7, false});
    EXPECT_EQ(r->sensor, "kinect1");
    EXPECT_EQ(r->labelCount(), 25u);
    EXPECT_NEAR(r->times[1], 0.5 + 1.0 / 30.0, 1e-6);
    std::string badState = valid;
    badState.replace(badState.rfind(",2"), 2, ",7");
    auto e = parseKinectCsv(badState, "k.csv");
    ASSERT_FALSE(e.ok());
    EXPECT_NE(e.error().str().find("tracking state"), std::string::npos);
}

TEST(ReaderFaults, NtuSkeleton) {
    // Frame 0, joint 4: the 5th joint line after the frame count, body count, body line and
    // joint count; field 1 (y).
    checkMutations(ntuText(),
                   [](std::string_view t, const std::string& n) { return parseNtuSkeleton(t, n); },
                   "skeleton", {4 + 5, 1, 0, 0, 4, false, true});
    std::string lying = ntuText();
    lying.replace(0, 1, "5");
    auto r = parseNtuSkeleton(lying, "a.skeleton");
    ASSERT_TRUE(r.ok()) << r.error().str();
    EXPECT_EQ(r->frameCount(), 2u);
    EXPECT_FALSE(r->warnings.empty());
}

TEST(ReaderFaults, KinectReaderCsv) {
    // Frame 2, joint 24, x.
    checkMutations(kinectReaderText(), parseKinectReaderCsv, "csv",
                   {3, 1 + 4 * 24, ',', 2, 24, false});
    auto r = parseKinectReaderCsv(kinectReaderText(), "l.csv");
    ASSERT_TRUE(r.ok());
    EXPECT_NEAR(r->times[1], 0.0333333, 1e-9);
}

namespace {

std::string num(double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.4f", v);
    return b;
}

// Rows of n × (x y z, 4 orientation numbers) as KERAAL writes them; quaternion (qa qb qc qd).
std::string poseRows(size_t n, int rows, double scale, const char* quaternion) {
    std::string s;
    for (int k = 0; k < rows; ++k) {
        for (size_t j = 0; j < n; ++j) {
            s += (j ? " " : "") + num(scale * (0.1 + 0.01 * static_cast<double>(j) + 0.001 * k)) +
                 " " + num(scale * 0.2) + " " + num(scale * 2.0) + " " + quaternion;
        }
        s += "\n";
    }
    return s;
}

std::string sdkText() {
    std::string s;
    for (int k = 0; k < 3; ++k) {
        s += std::to_string(k) + " " + std::to_string(50 + 33 * k);
        for (int j = 0; j < 25; ++j) {
            s += " 2 " + num(0.1 + 0.01 * j) + " " + num(0.2 + 0.001 * k) + " 2.0000 0 0 0 1";
        }
        s += "\r\n";
    }
    return s;
}

std::string qtm6dText() {
    std::string s = "NO_OF_FRAMES\t3\nFREQUENCY\t100\nDATA_INCLUDED\t6D\nBODY_NAMES\tA\tB\n"
                    " X\t Y\t Z\t Yaw\t Pitch\t Roll\t Residual\t Rot[0]\t Rot[1]\t Rot[2]\t "
                    "Rot[3]\t Rot[4]\t Rot[5]\t Rot[6]\t Rot[7]\t Rot[8]\n";
    for (int k = 0; k < 3; ++k) {
        for (int b = 0; b < 2; ++b) {
            s += num(100.0 + b + k) + "\t" + num(200.0) + "\t" + num(300.0) +
                 "\t0\t0\t0\t0.5\t1\t0\t0\t0\t1\t0\t0\t0\t1\t\t"; // an empty column after each body
        }
        s += "\n";
    }
    return s;
}

} // namespace

TEST(ReaderFaults, KeraalKinect) {
    // Frame 1 (line 2), joint 3, x: field 21 of 175.
    checkMutations(poseRows(25, 3, 1.0, "1 0 0 0"), parseKeraalKinect, "txt",
                   {2, 21, 0, 1, 3, false, true});
}

TEST(ReaderFaults, KeraalVicon) {
    // Frame 2 (line 3), target 5, y: field 36 of 119.
    checkMutations(poseRows(17, 3, 1000.0, "0 0 0 1"), parseKeraalVicon, "txt",
                   {3, 36, 0, 2, 5, false, true});
}

TEST(ReaderFaults, KinectSdkText) {
    // Frame 1 (line 2), joint 4, z: after frame and time, 8 fields per joint, z the 4th.
    checkMutations(sdkText(), parseKinectSdkText, "txt", {2, 2 + 8 * 4 + 3, 0, 1, 4, false, true});
}

TEST(ReaderFaults, Qtm6d) {
    // Frame 1 (line 7), body B, Y: field 17 + 1.
    checkMutations(qtm6dText(), parseQtmTsv, "tsv", {7, 18, '\t', 1, 1, true});
    auto r = parseQtmTsv(qtm6dText(), "b.tsv");
    ASSERT_TRUE(r.ok()) << r.error().str();
    EXPECT_EQ(r->format, "qtm-6d");
    ASSERT_EQ(r->rotations.size(), 6u);
    EXPECT_EQ(r->rotations[0], Mat3::Identity());
}

TEST(ReaderFaults, C3dTruncatedAndCorrupted) {
    const std::string path = std::string(KINFRAME_REAL_SAMPLES_DIR) + "/c3d/btk_Eb015pi.c3d";
    if (!std::filesystem::exists(path)) {
        GTEST_SKIP() << "real sample not found: " << path;
    }
    const std::string bytes = *util::readWholeFile(path);
    auto full = parseC3d(bytes, "e.c3d");
    ASSERT_TRUE(full.ok());
    for (size_t cut = 0; cut < bytes.size(); cut += 997) {
        auto r = parseC3d(std::string_view(bytes).substr(0, cut), "e.c3d");
        if (r.ok()) {
            EXPECT_LE(r->frameCount(), full->frameCount());
            if (r->frameCount() < full->frameCount()) {
                EXPECT_FALSE(r->warnings.empty()) << "cut " << cut;
            }
        } else {
            EXPECT_NE(r.error().str().find("e.c3d"), std::string::npos);
        }
    }
    // Corrupt every byte of the header and parameter section in turn.
    for (size_t i = 0; i < 1536; i += 3) {
        std::string c = bytes;
        c[i] = static_cast<char>(c[i] ^ 0xA5);
        auto r = parseC3d(c, "e.c3d");
        if (r.ok()) {
            EXPECT_EQ(r->samples.size(), r->frameCount() * r->labelCount());
        }
    }
    EXPECT_FALSE(parseC3d("", "e.c3d").ok());
}

namespace {
// UI-PRMD rows: n comma-separated decimals a row, no header.
std::string uiPrmdRows(size_t n, int rows, double scale) {
    std::string s;
    for (int k = 0; k < rows; ++k) {
        for (size_t i = 0; i < n; ++i) {
            s += (i ? "," : "") + num(scale * (0.5 + 0.01 * static_cast<double>(i) + 0.001 * k));
        }
        s += "\n";
    }
    return s;
}
} // namespace

TEST(ReaderFaults, UiPrmdVicon) {
    // Frame 1 (line 2), marker 4, y: field 13 of 117.
    checkMutations(uiPrmdRows(117, 3, 1000.0), parseUiPrmdVicon, "txt",
                   {2, 13, ',', 1, 4, false, false});
}

// The Kinect pair: the positions mutated as every reader's input is (cut anywhere, garbage
// bytes, line ends), each value replaced by what is not a finite number (an error at its line
// and column, in the positions or in the angles), and rows that do not pair up.
TEST(ReaderFaults, UiPrmdKinectPair) {
    // SpineMid's offset along y, as the files have it: the positions' first-row check.
    std::string positions = uiPrmdRows(66, 3, 10.0);
    std::string angles = uiPrmdRows(66, 3, 20.0);
    auto spineMidAlongY = [](std::string& text) {
        std::string out;
        std::stringstream lines(text);
        for (std::string l; std::getline(lines, l);) {
            std::vector<std::string> f;
            std::stringstream fields(l);
            for (std::string x; std::getline(fields, x, ',');) {
                f.push_back(x);
            }
            f[3] = "0.000000";
            f[5] = "0.000000";
            for (size_t i = 0; i < f.size(); ++i) {
                out += (i ? "," : "") + f[i];
            }
            out += "\n";
        }
        text = out;
    };
    spineMidAlongY(positions);
    const std::string name = "pair.txt";
    auto ok = parseUiPrmdKinect(positions, angles, name);
    ASSERT_TRUE(ok.ok()) << ok.error().str();
    EXPECT_EQ(ok->frameCount(), 3u);
    auto expectSane = [&](const std::string& p, const std::string& a, const std::string& what) {
        auto r = parseUiPrmdKinect(p, a, name);
        if (!r.ok()) {
            EXPECT_NE(r.error().str().find(name), std::string::npos)
                << what << ": " << r.error().str();
        } else {
            EXPECT_EQ(r->samples.size(), r->frameCount() * r->labelCount()) << what;
            EXPECT_EQ(r->orientations.size(), r->samples.size()) << what;
        }
    };
    expectSane("", angles, "empty positions");
    expectSane(positions, "", "empty angles");
    for (size_t cut = 1; cut < positions.size(); cut += 37) {
        expectSane(positions.substr(0, cut), angles, "positions cut at " + std::to_string(cut));
        expectSane(positions, angles.substr(0, cut), "angles cut at " + std::to_string(cut));
    }
    std::string garbage = positions;
    for (size_t i = 7; i < garbage.size(); i += 53) {
        garbage[i] = static_cast<char>(0x80 + (i % 90));
    }
    expectSane(garbage, angles, "garbage bytes");
    for (const bool inAngles : {false, true}) {
        for (const char* bad : {"nan", "1e999", "abc", ""}) {
            Spot spot{2, 20, ',', 1, 0, false, false};
            int column = 0;
            const std::string p = inAngles ? positions : replaceField(positions, spot, bad, column);
            const std::string a = inAngles ? replaceField(angles, spot, bad, column) : angles;
            auto r = parseUiPrmdKinect(p, a, name);
            ASSERT_FALSE(r.ok()) << bad << " accepted";
            EXPECT_EQ(r.error().line, 2) << r.error().str();
            EXPECT_EQ(r.error().column, column) << r.error().str();
            EXPECT_NE(r.error().str().find(inAngles ? "angle" : "coordinate"), std::string::npos)
                << r.error().str();
            // The error names the file it is in: the angles partner's own name when given,
            // else the one name of the input (never a name made up from it).
            EXPECT_EQ(r.error().file, name) << r.error().str();
            auto named = parseUiPrmdKinect(p, a, name, "pair_angles.txt");
            ASSERT_FALSE(named.ok());
            EXPECT_EQ(named.error().file, inAngles ? "pair_angles.txt" : name)
                << named.error().str();
        }
    }
    // Rows that do not pair up, and an angles file given as the positions.
    auto fewer = parseUiPrmdKinect(positions, uiPrmdRows(66, 2, 20.0), name);
    ASSERT_FALSE(fewer.ok());
    EXPECT_NE(fewer.error().str().find("as many rows"), std::string::npos) << fewer.error().str();
    auto swapped = parseUiPrmdKinect(angles, angles, name);
    ASSERT_FALSE(swapped.ok());
    EXPECT_NE(swapped.error().str().find("positions row"), std::string::npos)
        << swapped.error().str();
}

// The joint CSV (Azure Kinect, MediaPipe, any recorder's named joint columns): every mutation
// of the files KinFrame's writers make is a recording or an error at the cell's line and column.
TEST(ReaderFaults, JointCsvAzureAndMediaPipeLayouts) {
    const Parser parse = [](std::string_view t, const std::string& n) {
        return parseJointCsv(t, n);
    };
    Recording mp = makeMarkers(6, 4); // metres: read as metres (median |value| below 10)
    const std::string mediapipe =
        writeAndRead([&](const std::string& p) { return writeMediaPipeCsv(mp, p); }, "mp.csv");
    auto m = parseJointCsv(mediapipe, "mp.csv");
    ASSERT_TRUE(m.ok()) << m.error().str();
    EXPECT_EQ(m->labels, mp.labels);
    EXPECT_TRUE(m->isMissing(3, 1));
    // Frame 1 (data line 3), joint 2's y: fields frame, time_s, then 4 per joint.
    checkMutations(mediapipe, parse, "csv", {3, 2 + 4 * 2 + 1, ',', 1, 2});
    const std::string dir = std::string(KINFRAME_TEST_TEMP) + "/faults";
    std::filesystem::create_directories(dir);
    Recording az = makeMarkers(6, 4);
    ASSERT_TRUE(
        writeAzureKinectCsv(az, dir + "/az_positions.csv", dir + "/az_orientations.csv").ok());
    const std::string azure = *util::readWholeFile(dir + "/az_positions.csv");
    // Data line 2 (frame 0): timestamp, body_idx, then (c) x y z per joint: joint 2's x.
    checkMutations(azure, parse, "csv", {2, 2 + 4 * 2 + 1, ';', 0, 2});
    // Read through its path, the orientations partner comes with it.
    auto pair = readJointCsv(dir + "/az_positions.csv");
    ASSERT_TRUE(pair.ok()) << pair.error().str();
    EXPECT_TRUE(pair->hasOrientations());
    EXPECT_NEAR(pair->at(2, 2).x(), 0.2 + 0.002, 1e-9); // mm back to m
}
