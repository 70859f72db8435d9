// The QTM TSV reader's bulk path (blocks of rows in two halves on two threads, numbers by a
// direct decimal conversion) against independent expectations: every value as glibc's strtod
// reads its field, every time, every gap, and errors at the line and column of the bad row,
// whether that row falls inside a block, at the cut between its halves or at a block's end.

#include "kinframe/io/recording.h"
#include "kinframe/io/text.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

using namespace kinframe;
using namespace kinframe::io;

namespace {

// A plain decimal or exponent form that std::from_chars accepts whole.
std::string randomNumber(std::mt19937_64& rng) {
    std::uniform_int_distribution<int> digit(0, 9);
    std::uniform_int_distribution<int> count(0, 18);
    std::string s;
    if (rng() % 2 == 0) {
        s += '-';
    }
    const int whole = count(rng);
    const int fraction = rng() % 4 == 0 ? 0 : count(rng);
    for (int i = 0; i < whole; ++i) {
        s += static_cast<char>('0' + digit(rng));
    }
    if (fraction > 0 || rng() % 3 == 0) {
        s += '.';
        for (int i = 0; i < fraction; ++i) {
            s += static_cast<char>('0' + digit(rng));
        }
    }
    if (whole + fraction == 0) {
        s += '7';
    }
    if (rng() % 10 == 0) {
        s += 'e' + std::to_string(static_cast<int>(rng() % 41) - 20);
    }
    return s;
}

bool strtodWhole(const std::string& s, double& out) {
    char* end = nullptr;
    out = std::strtod(s.c_str(), &end);
    return end == s.c_str() + s.size();
}

TEST(ReaderBulk, NumbersAreReadExactlyAsStrtodReadsThem) {
    std::mt19937_64 rng(20261215);
    size_t fast = 0;
    for (int i = 0; i < 300000; ++i) {
        const std::string s = randomNumber(rng);
        double expected = 0;
        ASSERT_TRUE(strtodWhole(s, expected)) << s;
        double got = 0;
        ASSERT_TRUE(parseNumber(s.data(), s.data() + s.size(), got)) << s;
        // Bit for bit (the sign of zero included).
        ASSERT_EQ(std::memcmp(&got, &expected, sizeof got), 0)
            << s << ": " << got << " instead of " << expected;
        fast += s.size() <= 16 && s.find('e') == std::string::npos ? 1 : 0;
    }
    EXPECT_GT(fast, 50000u); // the direct conversion was exercised, not only the fallback
    // What is not a whole number is refused, as by std::from_chars.
    for (const char* bad : {"", "-", ".", "-.", "1.2.3", "12x", "1-2", "--1", " 1", "1 ", "+1"}) {
        double v = 0;
        EXPECT_FALSE(parseNumber(bad, bad + std::strlen(bad), v)) << '"' << bad << '"';
    }
}

struct Expected {
    int firstFrame = 1; // Recording's default when the file has no frame column
    std::vector<double> times;
    std::vector<double> values; // frames × markers × 3, metres; NaN where missing
    std::vector<unsigned char> missing;
};

struct Options {
    size_t frames = 12000;
    size_t markers = 20;
    bool frameTime = true;
    bool crlf = false;
    size_t blankEvery = 0; // a blank line before every n-th row
};

// A 3D TSV written here (not by KinFrame's writer) and what reading it must give: each field
// as strtod reads it, × 1e-3; empty fields and 0, 0, 0 as gaps.
std::string makeTsv(const Options& o, Expected& e, unsigned seed) {
    std::mt19937_64 rng(seed);
    const char* nl = o.crlf ? "\r\n" : "\n";
    std::string s = "NO_OF_FRAMES\t" + std::to_string(o.frames) + nl + "NO_OF_CAMERAS\t8" + nl +
                    "NO_OF_MARKERS\t" + std::to_string(o.markers) + nl + "FREQUENCY\t100" + nl +
                    "DATA_INCLUDED\t3D" + nl + "MARKER_NAMES";
    for (size_t j = 0; j < o.markers; ++j) {
        s += "\tM" + std::to_string(j);
    }
    s += nl;
    if (o.frameTime) {
        s += "Frame\tTime";
        for (size_t j = 0; j < o.markers; ++j) {
            s += "\tM" + std::to_string(j) + " X\tM" + std::to_string(j) + " Y\tM" +
                 std::to_string(j) + " Z";
        }
        s += nl;
    }
    char buf[64];
    if (o.frameTime) {
        e.firstFrame = 101; // a recording cut out of a longer capture
    }
    for (size_t k = 0; k < o.frames; ++k) {
        if (o.blankEvery > 0 && k > 0 && k % o.blankEvery == 0) {
            s += nl;
        }
        if (o.frameTime) {
            std::snprintf(buf, sizeof buf, "%zu\t%.5f", k + 101, static_cast<double>(k) / 100.0);
            s += buf;
            double t = 0;
            strtodWhole(std::strchr(buf, '\t') + 1, t);
            e.times.push_back(t);
        } else {
            e.times.push_back(static_cast<double>(k) / 100.0);
        }
        for (size_t j = 0; j < o.markers; ++j) {
            const int kind = static_cast<int>(rng() % 50);
            if (j > 0 || o.frameTime) {
                s += '\t';
            }
            if (kind == 0) {
                s += "\t\t"; // a gap: three empty fields
                e.missing.push_back(1);
                e.values.insert(e.values.end(), 3, NAN);
                continue;
            }
            if (kind == 1) {
                s += "0.000\t0.000\t0.000"; // QTM's other way of writing a gap
                e.missing.push_back(1);
                e.values.insert(e.values.end(), 3, NAN);
                continue;
            }
            e.missing.push_back(0);
            for (int c = 0; c < 3; ++c) {
                std::string field;
                if (kind == 2 && c == 1) {
                    field = randomNumber(rng); // any form, long mantissas and exponents too
                } else {
                    std::snprintf(buf, sizeof buf, kind == 3 ? "%.6f" : "%.3f",
                                  std::uniform_real_distribution<double>(-3000, 3000)(rng));
                    field = buf;
                }
                if (c > 0) {
                    s += '\t';
                }
                s += field;
                double v = 0;
                strtodWhole(field, v);
                e.values.push_back(v * 1e-3);
            }
        }
        s += nl;
    }
    return s;
}

void expectEqual(const Recording& r, const Expected& e, size_t markers) {
    EXPECT_EQ(r.firstFrame, e.firstFrame);
    ASSERT_EQ(r.frameCount(), e.times.size());
    ASSERT_EQ(r.samples.size(), e.times.size() * markers);
    for (size_t k = 0; k < e.times.size(); ++k) {
        ASSERT_EQ(r.times[k], e.times[k]) << "frame " << k;
        for (size_t j = 0; j < markers; ++j) {
            const size_t i = k * markers + j;
            ASSERT_EQ(r.missing[i], e.missing[i]) << "frame " << k << " marker " << j;
            for (int c = 0; c < 3; ++c) {
                const double want = e.values[3 * i + c];
                if (std::isnan(want)) {
                    ASSERT_TRUE(std::isnan(r.samples[i][c])) << "frame " << k;
                } else {
                    ASSERT_EQ(r.samples[i][c], want) << "frame " << k << " marker " << j;
                }
            }
        }
    }
}

std::string writeFile(const std::string& text, const std::string& name) {
    const std::string dir = std::string(KINFRAME_TEST_TEMP) + "/bulk";
    std::filesystem::create_directories(dir);
    const std::string path = dir + "/" + name;
    std::ofstream(path, std::ios::binary) << text;
    return path;
}

// Both ways in: from a file (read in blocks) and from memory.
void expectBothReads(const std::string& text, const Expected& e, size_t markers,
                     const std::string& name) {
    auto fromMemory = parseQtmTsv(text, name);
    ASSERT_TRUE(fromMemory.ok()) << fromMemory.error().str();
    expectEqual(*fromMemory, e, markers);
    auto fromFile = readQtmTsv(writeFile(text, name));
    ASSERT_TRUE(fromFile.ok()) << fromFile.error().str();
    expectEqual(*fromFile, e, markers);
    EXPECT_TRUE(fromFile->warnings.empty());
}

TEST(ReaderBulk, PlainRowsAreReadAsStrtodReadsEachField) {
    // parsePlainRow on its own: rows of many fields of every shape (0 to 18 digits before and
    // after the point, exponents, "nan", "-inf", empty) and of broken ones, against strtod field
    // by field, with the next line's bytes after the row as in a file's block.
    std::mt19937_64 rng(20261221);
    const std::vector<std::string> broken = {"-",   ".",  "-.",  "1.2.3", "--1",  "1-2",
                                             "12a", "a",  "+5",  " 5",    "5 ",   "0x1p3",
                                             ".-5", "1e", "-e5", "12..5", "7.7.", "1,5"};
    size_t rowsRead = 0, rowsRefused = 0;
    for (int line = 0; line < 3000; ++line) {
        const size_t count = 1 + rng() % 30;
        std::vector<std::string> fields;
        bool expectOk = true;
        for (size_t i = 0; i < count; ++i) {
            const unsigned pick = static_cast<unsigned>(rng() % 100);
            if (pick < 2) {
                fields.emplace_back(); // empty: taken, marked
            } else if (pick < 2 + (line % 4 == 0 ? 6 : 0)) {
                fields.push_back(broken[rng() % broken.size()]);
                expectOk = false;
            } else if (pick < 12) {
                fields.emplace_back(rng() % 2 == 0 ? "nan" : "-inf");
            } else {
                fields.push_back(randomNumber(rng));
            }
        }
        std::string text;
        for (size_t i = 0; i < count; ++i) {
            text += (i > 0 ? "\t" : "") + fields[i];
        }
        text += "\n2\t3\t4\n"; // the next line's bytes after this one, as in a file's block
        const std::string_view row(text.data(), text.find('\n'));
        std::vector<double> values(count, -1.0);
        std::vector<unsigned char> empty(count, 9);
        const bool ok = parsePlainRow(row, '\t', count, values.data(), empty.data(), nullptr);
        ASSERT_EQ(ok, expectOk) << "row \"" << row << "\"";
        if (!ok) {
            ++rowsRefused;
            continue;
        }
        ++rowsRead;
        for (size_t i = 0; i < count; ++i) {
            if (fields[i].empty()) {
                EXPECT_EQ(empty[i], 1) << i;
                EXPECT_TRUE(std::isnan(values[i]));
                continue;
            }
            double want = 0;
            ASSERT_TRUE(strtodWhole(fields[i], want)) << fields[i];
            EXPECT_EQ(empty[i], 0) << i;
            if (std::isnan(want)) {
                EXPECT_TRUE(std::isnan(values[i])) << fields[i];
            } else {
                EXPECT_EQ(std::memcmp(&want, &values[i], sizeof want), 0)
                    << "\"" << fields[i] << "\" read as " << values[i];
            }
        }
    }
    EXPECT_GT(rowsRead, 2000u);
    EXPECT_GT(rowsRefused, 300u);
}

TEST(ReaderBulk, ALargeFileReadsAsEveryFieldSays) {
    Options o; // about 4 MB: several blocks, each cut in two
    Expected e;
    const std::string text = makeTsv(o, e, 1);
    ASSERT_GT(text.size(), size_t{3} << 20);
    expectBothReads(text, e, o.markers, "large.tsv");
}

TEST(ReaderBulk, CrlfBlankLinesAndNoTimeColumns) {
    Options o;
    o.crlf = true;
    o.blankEvery = 997;
    Expected e;
    expectBothReads(makeTsv(o, e, 2), e, o.markers, "crlf.tsv");
    Options plain;
    plain.frameTime = false;
    plain.blankEvery = 3001;
    Expected p;
    expectBothReads(makeTsv(plain, p, 3), p, plain.markers, "plain.tsv");
}

// The line number (1-based) of data row k (0-based) after headerLines lines.
int lineOfRow(size_t k, size_t headerLines) {
    return static_cast<int>(headerLines + k + 1);
}

// The data row (0-based) where the bulk path cuts the block it reads from memory after the
// first row (the line after the first '\n' past half of what remains).
size_t rowAtCut(const std::string& text, size_t headerLines) {
    size_t pos = 0;
    for (size_t l = 0; l < headerLines + 1; ++l) {
        pos = text.find('\n', pos) + 1;
    }
    const std::string_view rest = std::string_view(text).substr(pos);
    const size_t cut = rest.find('\n', rest.size() / 2) + 1;
    return 1 + static_cast<size_t>(std::count(rest.begin(), rest.begin() + cut, '\n'));
}

TEST(ReaderBulk, ABadRowAnywhereIsReportedAtItsLine) {
    Options o;
    o.frames = 3000; // under one block in memory: one cut, at a row computed below
    o.markers = 10;
    Expected e;
    const std::string valid = makeTsv(o, e, 4);
    const size_t header = 7; // six header lines and the Frame/Time line
    const size_t cut = rowAtCut(valid, header);
    ASSERT_GT(cut, 100u);
    for (const size_t k : {size_t{1}, size_t{2}, cut - 1, cut, cut + 1, o.frames - 1}) {
        // Row k's time equal to row k−1's: "a time after …" at row k's line, field 2.
        std::string text = valid;
        size_t at = 0;
        for (size_t l = 0; l < header + k; ++l) {
            at = text.find('\n', at) + 1;
        }
        const size_t tab = text.find('\t', at);
        const size_t tab2 = text.find('\t', tab + 1);
        char buf[32];
        std::snprintf(buf, sizeof buf, "%.5f", static_cast<double>(k - 1) / 100.0);
        text.replace(tab + 1, tab2 - tab - 1, buf);
        auto r = parseQtmTsv(text, "t.tsv");
        ASSERT_FALSE(r.ok()) << "row " << k;
        EXPECT_EQ(r.error().line, lineOfRow(k, header)) << r.error().str();
        EXPECT_EQ(r.error().column, static_cast<int>(tab - at + 2)) << r.error().str();
        EXPECT_NE(r.error().str().find("a time after"), std::string::npos) << r.error().str();
        // A bad coordinate in the same row: named with its marker.
        std::string bad = valid;
        const size_t field = bad.find('\t', bad.find('\t', at) + 1) + 1; // first coordinate
        const size_t fieldEnd = bad.find('\t', field);
        bad.replace(field, fieldEnd - field, "12x");
        auto b = parseQtmTsv(bad, "b.tsv");
        ASSERT_FALSE(b.ok()) << "row " << k;
        EXPECT_EQ(b.error().line, lineOfRow(k, header)) << b.error().str();
        EXPECT_EQ(b.error().column, static_cast<int>(field - at + 1)) << b.error().str();
        EXPECT_NE(b.error().str().find("found \"12x\""), std::string::npos) << b.error().str();
        // A frame number written as a decimal ("101.0"): not a frame number on any path.
        std::string dec = valid;
        dec.insert(dec.find('\t', at), ".0");
        auto d = parseQtmTsv(dec, "d.tsv");
        ASSERT_FALSE(d.ok()) << "row " << k;
        EXPECT_EQ(d.error().line, lineOfRow(k, header)) << d.error().str();
        EXPECT_EQ(d.error().column, 1) << d.error().str();
        EXPECT_NE(d.error().str().find("a frame number"), std::string::npos) << d.error().str();
    }
    // The first row's frame number too (read line by line, before the bulk path starts).
    std::string dec = valid;
    size_t at = 0;
    for (size_t l = 0; l < header; ++l) {
        at = dec.find('\n', at) + 1;
    }
    dec.insert(dec.find('\t', at), ".0");
    auto d = parseQtmTsv(dec, "d0.tsv");
    ASSERT_FALSE(d.ok());
    EXPECT_EQ(d.error().line, lineOfRow(0, header)) << d.error().str();
    EXPECT_NE(d.error().str().find("a frame number"), std::string::npos) << d.error().str();
}

TEST(ReaderBulk, RowsBeyondNoOfFramesAreAnErrorAndFewerAWarning) {
    Options o;
    o.frames = 20000;
    o.markers = 6;
    Expected e;
    const std::string valid = makeTsv(o, e, 5);
    std::string fewer = valid;
    fewer.replace(0, fewer.find('\n'), "NO_OF_FRAMES\t15000");
    auto r = readQtmTsv(writeFile(fewer, "fewer.tsv"));
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().line, 7 + 15000 + 1) << r.error().str();
    EXPECT_NE(r.error().str().find("NO_OF_FRAMES (15000)"), std::string::npos) << r.error().str();
    std::string more = valid;
    more.replace(0, more.find('\n'), "NO_OF_FRAMES\t25000");
    auto w = readQtmTsv(writeFile(more, "more.tsv"));
    ASSERT_TRUE(w.ok()) << w.error().str();
    EXPECT_EQ(w->frameCount(), 20000u);
    ASSERT_EQ(w->warnings.size(), 1u);
}

} // namespace

// The KinFrame Kinect CSV reader takes plain rows without splitting them (numbers by the direct
// conversion) and every other row by the careful path: both must give every value as strtod
// reads its field, and a bad field the careful path's error, whichever path the row first met.
TEST(ReaderKinectCsv, RowsAreReadAsStrtodReadsThemOnEitherPath) {
    std::mt19937_64 rng(20261220);
    const std::vector<std::string> names = getKinectJointNames();
    const std::vector<size_t> withQ = {1, 5, 9, 20};
    std::string text = "# kinframe-kinect 1\n# sensor: kinect1\ntime_s";
    for (size_t j = 0; j < 25; ++j) {
        for (const char* c : {".x", ".y", ".z", ".state"}) {
            text += ',';
            text += names[j] + c;
        }
        if (std::find(withQ.begin(), withQ.end(), j) != withQ.end()) {
            for (const char* c : {".qw", ".qx", ".qy", ".qz"}) {
                text += ',';
                text += names[j] + c;
            }
        }
    }
    text += "\n";
    struct Row {
        std::string time;
        std::vector<std::string> xyz; // 25 × 3
        std::vector<int> state;
        std::vector<std::string> q; // withQ × 4
    };
    std::vector<Row> rows;
    for (int k = 0; k < 400; ++k) {
        Row row;
        char t[32];
        std::snprintf(t, sizeof t, "%.6f", 0.0333 * k + 1e-4 * static_cast<double>(rng() % 10));
        row.time = t;
        for (size_t i = 0; i < 75; ++i) {
            row.xyz.push_back(rng() % 23 == 0 ? "nan" : randomNumber(rng));
        }
        for (size_t j = 0; j < 25; ++j) {
            row.state.push_back(static_cast<int>(rng() % 3));
        }
        for (size_t i = 0; i < 4 * withQ.size(); ++i) {
            row.q.push_back(rng() % 19 == 0 ? "nan" : randomNumber(rng));
        }
        // A fifth of the rows take the careful path: spaces round a field, a '+' sign, a
        // trailing comma with a space after it.
        std::string line = row.time;
        size_t qi = 0;
        for (size_t j = 0; j < 25; ++j) {
            for (size_t c = 0; c < 3; ++c) {
                std::string v = row.xyz[3 * j + c];
                if (k % 5 == 1 && j == 7 && c == 1) {
                    v.insert(0, "  ");
                    v += ' ';
                }
                if (k % 5 == 2 && j == 3 && c == 0 && v[0] != '-' && v != "nan") {
                    v.insert(0, 1, '+');
                }
                line += ',';
                line += v;
            }
            line += ',';
            line += static_cast<char>('0' + row.state[j]);
            if (std::find(withQ.begin(), withQ.end(), j) != withQ.end()) {
                for (size_t c = 0; c < 4; ++c) {
                    line += ',';
                    line += row.q[qi++];
                }
            }
        }
        if (k % 5 == 3) {
            line += ", ";
        }
        text += line + (k % 7 == 0 ? "\r\n" : "\n");
        rows.push_back(row);
    }
    auto rec = parseKinectCsv(text, "rows.csv");
    ASSERT_TRUE(rec) << rec.error().str();
    ASSERT_EQ(rec->times.size(), rows.size());
    auto same = [](double a, double b) {
        return std::memcmp(&a, &b, sizeof a) == 0 || (std::isnan(a) && std::isnan(b));
    };
    size_t checked = 0;
    for (size_t k = 0; k < rows.size(); ++k) {
        double t = 0;
        ASSERT_TRUE(strtodWhole(rows[k].time, t));
        EXPECT_TRUE(same(rec->times[k], t)) << "row " << k;
        size_t qi = 0;
        for (size_t j = 0; j < 25; ++j) {
            double v[3];
            for (size_t c = 0; c < 3; ++c) {
                ASSERT_TRUE(strtodWhole(rows[k].xyz[3 * j + c], v[c])) << rows[k].xyz[3 * j + c];
            }
            const bool gone = rows[k].state[j] == 0 || std::isnan(v[0]) || std::isnan(v[1]) ||
                              std::isnan(v[2]) || (v[0] == 0 && v[1] == 0 && v[2] == 0);
            EXPECT_EQ(rec->states[k * 25 + j], rows[k].state[j]) << "row " << k;
            EXPECT_EQ(rec->missing[k * 25 + j], gone ? 1 : 0) << "row " << k << " joint " << j;
            for (size_t c = 0; c < 3; ++c) {
                const double want = gone ? std::numeric_limits<double>::quiet_NaN() : v[c];
                EXPECT_TRUE(same(rec->samples[k * 25 + j][static_cast<long>(c)], want))
                    << "row " << k << " joint " << j << ": " << rows[k].xyz[3 * j + c];
                ++checked;
            }
            if (std::find(withQ.begin(), withQ.end(), j) == withQ.end()) {
                EXPECT_TRUE(rec->orientations[k * 25 + j].array().isNaN().all());
                continue;
            }
            double q[4];
            for (double& x : q) {
                ASSERT_TRUE(strtodWhole(rows[k].q[qi++], x));
            }
            const double norm = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
            const Eigen::Vector4d& got = rec->orientations[k * 25 + j];
            if (!(norm > 0.5) || !std::isfinite(norm)) {
                EXPECT_TRUE(got.array().isNaN().all()) << "row " << k << " joint " << j;
                continue;
            }
            for (size_t c = 0; c < 4; ++c) {
                EXPECT_NEAR(got[static_cast<long>(c)], q[c] / norm,
                            1e-15 * std::abs(q[c] / norm) + 1e-300)
                    << "row " << k << " joint " << j;
            }
        }
    }
    EXPECT_EQ(checked, rows.size() * 75);
    // A bad field is the careful path's error at its line and column, on a plain row or not.
    for (const std::string bad : {"1.0", "3", "x"}) {
        std::string broken = text;
        size_t at = 0;
        for (int line = 0; line < 3 + 10; ++line) {
            at = broken.find('\n', at) + 1; // the start of data row 10 (line 14)
        }
        // SpineBase.state is the row's fifth field.
        size_t field = at;
        for (int i = 0; i < 4; ++i) {
            field = broken.find(',', field) + 1;
        }
        const size_t fieldEnd = broken.find(',', field);
        broken.replace(field, fieldEnd - field, bad);
        auto r = parseKinectCsv(broken, "rows.csv");
        ASSERT_FALSE(r) << bad;
        EXPECT_EQ(r.error().line, 14) << bad;
        EXPECT_EQ(r.error().column, static_cast<int>(field - at) + 1) << bad;
        EXPECT_EQ(r.error().expected, "a tracking state 0, 1 or 2") << bad;
    }
}
