// Qualisys QTM 3D TSV export (FORMATS.md): header keys, optional Frame/Time line, mm → m.

#include "kinframe/io/recording.h"
#include "kinframe/io/text.h"
#include "kinframe/util/allocator.h"

#include <tbb/parallel_invoke.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

namespace kinframe::io {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

bool looksNumeric(std::string_view s) {
    s = trim(s);
    return !s.empty() && (std::isdigit(static_cast<unsigned char>(s[0])) || s[0] == '-' ||
                          s[0] == '+' || s[0] == '.');
}

// A 6D file's rows: per body X Y Z (mm), three angles, Residual and Rot[0]..Rot[8], an empty
// column between bodies (2010 layout), optionally after Frame and Time columns. Rot[0..8] hold
// the body → lab rotation column by column: with that reading the matrix is R_z(yaw) R_y(pitch)
// R_x(roll) of the same row's angles (right-handed, degrees), which tests/unit/
// test_io_orientations.cpp checks on the real export. Missing bodies (empty, NaN or all zero)
// are NaN.
Result<Recording> parse6d(LineReader& in, Recording r, const std::vector<std::string>& bodies,
                          const std::vector<std::string>& columns, std::string_view firstLine,
                          long long claimedFrames) {
    r.format = "qtm-6d";
    r.labels = bodies;
    const size_t nb = bodies.size();
    const bool frameTime = !columns.empty() && columns[0] == "Frame";
    // Each body's first column (X) and, relative to it, Residual and Rot[0].
    std::vector<size_t> xAt;
    size_t rotOff = 7;
    for (size_t i = 0; i < columns.size(); ++i) {
        const std::string& c = columns[i];
        if (c == "X" || (c.size() > 2 && c.compare(c.size() - 2, 2, " X") == 0)) {
            xAt.push_back(i);
        }
        if (c == "Rot[0]" && !xAt.empty() && xAt.size() == 1) {
            rotOff = i - xAt[0];
        }
    }
    if (xAt.size() != nb) {
        // The 2010 layout names the columns once: bodies follow each other 17 columns apart.
        const size_t first = frameTime ? 2 : 0;
        xAt.clear();
        for (size_t b = 0; b < nb; ++b) {
            xAt.push_back(first + 17 * b);
        }
    }
    if (r.rateHz <= 0) {
        return makeError("no FREQUENCY line in the header", in.name());
    }
    if (claimedFrames > 0) {
        const size_t cap = clampCount(claimedFrames, in.totalBytes(), 16 * nb);
        r.times.reserve(cap);
    }
    std::vector<std::string_view> f;
    std::string_view line = firstLine;
    bool pending = !firstLine.empty();
    while (pending || in.next(line)) {
        pending = false;
        if (trim(line).empty()) {
            continue;
        }
        if (r.times.empty() && r.firstDataLine == 0) {
            r.firstDataLine = in.lineNumber();
        }
        splitFields(line, '\t', f);
        const size_t need = xAt.back() + rotOff + 9;
        if (f.size() < need) {
            return in.makeErrorAt(columnOf(line, f, f.size() - 1),
                                  std::to_string(need) + " tab-separated fields for " +
                                      std::to_string(nb) + " bodies",
                                  std::to_string(f.size()));
        }
        double t = static_cast<double>(r.times.size()) / r.rateHz;
        if (frameTime && (!parseDouble(f[1], t) || !std::isfinite(t))) {
            return in.makeErrorAt(columnOf(line, f, 1), "a time in seconds", quote(f[1]));
        }
        if (!r.times.empty() && !(t > r.times.back())) {
            return in.makeErrorAt(columnOf(line, f, frameTime ? 1 : 0),
                                  "a time after " + std::to_string(r.times.back()),
                                  std::to_string(t));
        }
        r.times.push_back(t);
        for (size_t b = 0; b < nb; ++b) {
            double v[12];
            bool empty = false;
            const size_t at[12] = {xAt[b],
                                   xAt[b] + 1,
                                   xAt[b] + 2,
                                   xAt[b] + rotOff,
                                   xAt[b] + rotOff + 1,
                                   xAt[b] + rotOff + 2,
                                   xAt[b] + rotOff + 3,
                                   xAt[b] + rotOff + 4,
                                   xAt[b] + rotOff + 5,
                                   xAt[b] + rotOff + 6,
                                   xAt[b] + rotOff + 7,
                                   xAt[b] + rotOff + 8};
            for (size_t c = 0; c < 12; ++c) {
                if (trim(f[at[c]]).empty()) {
                    empty = true;
                    v[c] = kNaN;
                } else if (!parseDouble(f[at[c]], v[c]) || std::isinf(v[c])) {
                    return in.makeErrorAt(columnOf(line, f, at[c]),
                                          std::string(c < 3 ? "a coordinate in mm" : "a number") +
                                              " for body " + bodies[b],
                                          quote(f[at[c]]));
                }
            }
            Mat3 R;
            R << v[3], v[6], v[9], v[4], v[7], v[10], v[5], v[8], v[11]; // column by column
            const bool miss = empty || !R.allFinite() || !Vec3(v[0], v[1], v[2]).allFinite() ||
                              (v[0] == 0 && v[1] == 0 && v[2] == 0) ||
                              std::abs(R.determinant() - 1.0) > 0.01;
            r.missing.push_back(miss ? 1 : 0);
            r.samples.push_back(miss ? Vec3(Vec3::Constant(kNaN))
                                     : Vec3(Vec3(v[0], v[1], v[2]) * 1e-3));
            r.rotations.push_back(miss ? Mat3(Mat3::Constant(kNaN)) : R);
        }
    }
    if (r.times.empty()) {
        return makeError("no data rows", in.name());
    }
    if (claimedFrames >= 0 && static_cast<long long>(r.times.size()) != claimedFrames) {
        r.warnings.push_back("NO_OF_FRAMES says " + std::to_string(claimedFrames) +
                             " but the file has " + std::to_string(r.times.size()) + " data rows");
    }
    return r;
}

// What a 3D file's data rows look like once the header and the first row have been read.
struct RowLayout {
    size_t markers = 0;
    size_t cols = 0;        // fields in a row
    bool frameTime = false; // Frame and Time columns first
    double rateHz = 0;
};

// What parseRows accepted of its text: whole lines only.
struct Accepted {
    size_t rows = 0;
    size_t bytes = 0;
    int lines = 0;      // rows and blank lines
    bool whole = false; // every line of the text
};

// How many more rows NO_OF_FRAMES allows after `stored` (no limit without it).
size_t rowsLeft(long long claimedFrames, size_t stored) {
    return claimedFrames < 0 ? std::numeric_limits<size_t>::max()
                             : static_cast<size_t>(std::max<long long>(
                                   0, claimedFrames - static_cast<long long>(stored)));
}

// One non-blank data row (without its line end) parsed without splitting and stored as row
// `row` (the frame index when the file has no time column) into *time, samples[0 … markers)
// and missing[0 … markers); values and empty are the caller's scratch of layout.cols fields
// (values[0] is then the frame number). False, storing nothing, when the careful path must read
// the row: fields it cannot take plainly, an empty or fractional frame number, a time not after
// previousTime, an infinite coordinate.
bool storeRow(std::string_view line, const RowLayout& layout, size_t row, double previousTime,
              double* values, unsigned char* empty, double* time, Vec3* samples,
              unsigned char* missing) {
    if (!parsePlainRow(line, '\t', layout.cols, values, empty)) {
        return false;
    }
    const size_t c0 = layout.frameTime ? 2 : 0;
    const double t = layout.frameTime ? values[1] : static_cast<double>(row) / layout.rateHz;
    // The frame number as the careful path reads it (an integer: "12", not "12.0" or "1e1"),
    // so that a row reads the same whichever path takes it.
    long long frameNo = 0;
    if (layout.frameTime &&
        (empty[1] || !std::isfinite(t) || !parseInt(line.substr(0, line.find('\t')), frameNo))) {
        return false;
    }
    if (!(t > previousTime)) {
        return false;
    }
    for (size_t c = c0; c < layout.cols; ++c) {
        if (!empty[c] && std::isinf(values[c])) {
            return false;
        }
    }
    *time = t;
    for (size_t j = 0; j < layout.markers; ++j) {
        const double* v = &values[c0 + 3 * j];
        const unsigned char* e = &empty[c0 + 3 * j];
        const bool gone = e[0] || e[1] || e[2] || std::isnan(v[0]) || std::isnan(v[1]) ||
                          std::isnan(v[2]) || (v[0] == 0.0 && v[1] == 0.0 && v[2] == 0.0);
        missing[j] = gone ? 1 : 0;
        samples[j] = gone ? Vec3(Vec3::Constant(kNaN)) : Vec3(Vec3(v[0], v[1], v[2]) * 1e-3);
    }
    return true;
}

// The rows of `text` that storeRow accepts, stored from row `row0` until the first it does not
// or `maxRows` rows (NO_OF_FRAMES); blank lines are skipped. `previousTime` is the row before's,
// or −∞ when the caller checks the first row's time itself.
Accepted parseRows(std::string_view text, const RowLayout& layout, size_t row0, double previousTime,
                   size_t maxRows, double* times, Vec3* samples, unsigned char* missing) {
    Accepted out;
    std::vector<double> values(layout.cols);
    std::vector<unsigned char> empty(layout.cols);
    double last = previousTime;
    size_t pos = 0;
    while (pos < text.size()) {
        const size_t nl = text.find('\n', pos);
        const size_t next = nl == std::string_view::npos ? text.size() : nl + 1;
        std::string_view line = text.substr(pos, (nl == std::string_view::npos ? next : nl) - pos);
        if (!line.empty() && line.back() == '\r') {
            line.remove_suffix(1);
        }
        if (!trim(line).empty()) {
            if (out.rows == maxRows ||
                !storeRow(line, layout, row0 + out.rows, last, values.data(), empty.data(),
                          times + out.rows, samples + out.rows * layout.markers,
                          missing + out.rows * layout.markers)) {
                return out;
            }
            last = times[out.rows];
            ++out.rows;
        }
        ++out.lines;
        out.bytes = next;
        pos = next;
    }
    out.whole = true;
    return out;
}

size_t countLines(std::string_view text) {
    const auto n = static_cast<size_t>(std::count(text.begin(), text.end(), '\n'));
    return n + (!text.empty() && text.back() != '\n' ? 1 : 0);
}

// Reads rows block by block while parseRows accepts them, each block in two halves on two
// threads; returns at the first row it does not accept (the line-by-line path then reads it and
// says what is wrong) or at the end. The result equals reading row by row.
void parseBulk(LineReader& in, Recording& r, const RowLayout& layout, long long claimedFrames) {
    constexpr size_t kSplitBytes = 64 * 1024; // smaller blocks are not worth a second thread
    const size_t m = layout.markers;
    while (true) {
        const std::string_view block = in.peekLines();
        const size_t base = r.times.size();
        const size_t maxRows = rowsLeft(claimedFrames, base);
        if (block.empty() || base == 0 || maxRows == 0) {
            return;
        }
        size_t cut = block.size();
        if (block.size() >= kSplitBytes) {
            const size_t nl = block.find('\n', block.size() / 2);
            if (nl != std::string_view::npos && nl + 1 < block.size()) {
                cut = nl + 1;
            }
        }
        const std::string_view part[2] = {block.substr(0, cut), block.substr(cut)};
        const size_t lines0 = countLines(part[0]);
        const size_t lines = lines0 + countLines(part[1]);
        r.times.resize(base + lines);
        r.samples.resize((base + lines) * m); // Vec3's constructor leaves the memory untouched
        r.missing.resize((base + lines) * m);
        Accepted got[2];
        auto parse = [&](int i) {
            const size_t row0 = base + (i == 0 ? 0 : lines0);
            const size_t room = i == 0 ? maxRows : (maxRows > lines0 ? maxRows - lines0 : 0);
            const double previous =
                i == 0 ? r.times[base - 1] : -std::numeric_limits<double>::infinity();
            got[i] = parseRows(part[i], layout, row0, previous, room, r.times.data() + row0,
                               r.samples.data() + row0 * m, r.missing.data() + row0 * m);
        };
        if (part[1].empty()) {
            parse(0);
        } else {
            tbb::parallel_invoke([&] { parse(0); }, [&] { parse(1); });
        }
        size_t rows = got[0].rows;
        size_t bytes = got[0].bytes;
        int accepted = got[0].lines;
        bool whole = got[0].whole && part[1].empty();
        // The second half counts when the first was whole without blank lines (so its rows start
        // where they were stored) and its first time follows the first half's last.
        if (got[0].whole && !part[1].empty() && got[0].rows == lines0 &&
            (got[1].rows == 0 || r.times[base + lines0] > r.times[base + lines0 - 1])) {
            rows += got[1].rows;
            bytes += got[1].bytes;
            accepted += got[1].lines;
            whole = got[1].whole;
        }
        r.times.resize(base + rows);
        r.samples.resize((base + rows) * m);
        r.missing.resize((base + rows) * m);
        in.skip(bytes, accepted);
        if (!whole) {
            return;
        }
    }
}

Result<Recording> parseQtm(LineReader& in) {
    Recording r;
    r.format = "qtm-tsv";
    r.file = in.name();
    long long claimedFrames = -1;
    long long claimedMarkers = -1;
    bool haveFrameTimeHeader = false;
    std::vector<std::string_view> f;
    std::string_view line;
    bool pendingData = false;
    std::vector<std::string> bodyNames;
    std::vector<std::string> columnNames; // a 6D file's column line (" X", " Y", … or Frame …)
    while (in.next(line)) {
        if (trim(line).empty()) {
            continue;
        }
        splitFields(line, '\t', f);
        const std::string_view key = trim(f[0]);
        if (looksNumeric(key)) {
            pendingData = true;
            break;
        }
        auto intValue = [&](long long& out) -> Status {
            if (f.size() < 2 || !parseInt(f[1], out) || out < 0) {
                return in.makeErrorAt(columnOf(line, f, 1),
                                      "a non-negative integer after " + std::string(key),
                                      f.size() < 2 ? "nothing" : quote(f[1]));
            }
            return Ok{};
        };
        if (key == "NO_OF_FRAMES") {
            if (auto s = intValue(claimedFrames); !s) {
                return s.error();
            }
        } else if (key == "NO_OF_MARKERS") {
            if (auto s = intValue(claimedMarkers); !s) {
                return s.error();
            }
        } else if (key == "FREQUENCY") {
            if (f.size() < 2 || !parseDouble(f[1], r.rateHz) || !(r.rateHz > 0) ||
                !std::isfinite(r.rateHz)) {
                return in.makeErrorAt(columnOf(line, f, 1), "a positive FREQUENCY",
                                      f.size() < 2 ? "nothing" : quote(f[1]));
            }
        } else if (key == "MARKER_NAMES") {
            r.labels.clear();
            for (size_t i = 1; i < f.size(); ++i) {
                if (i + 1 == f.size() && trim(f[i]).empty()) {
                    break; // trailing separator
                }
                r.labels.emplace_back(trim(f[i]));
            }
        } else if (key == "BODY_NAMES") {
            for (size_t i = 1; i < f.size(); ++i) {
                if (i + 1 == f.size() && trim(f[i]).empty()) {
                    break;
                }
                bodyNames.emplace_back(trim(f[i]));
            }
        } else if (!bodyNames.empty() && (key == "X" || key == "Frame")) {
            // A 6D file's column line: once per file (2010 layout) or with Frame/Time and
            // each body's name (current layout).
            for (const auto& c : f) {
                columnNames.emplace_back(trim(c));
            }
            if (key == "Frame") {
                r.firstDataLine = in.lineNumber() + 1;
                break;
            }
        } else if (key == "EVENT") {
            // EVENT <name> <frame> <time>
            long long frame = 0;
            double t = 0;
            if (f.size() < 4 || !parseInt(f[2], frame) || !parseDouble(f[3], t)) {
                return in.makeErrorAt(columnOf(line, f, 1), "EVENT name, frame and time",
                                      quote(line));
            }
            r.events.push_back({std::string(trim(f[1])), t});
        } else if (key == "Frame") {
            haveFrameTimeHeader = true;
            r.firstDataLine = in.lineNumber() + 1;
            break;
        }
        // Other keys (NO_OF_CAMERAS, DESCRIPTION, TIME_STAMP, DATA_INCLUDED, TRAJECTORY_TYPES,
        // FILE_VERSION, ANALOG…) carry nothing KinFrame needs.
    }
    if (r.labels.empty() && !bodyNames.empty()) {
        return parse6d(in, std::move(r), bodyNames, columnNames, pendingData ? line : "",
                       claimedFrames);
    }
    if (r.labels.empty()) {
        Error e;
        e.file = in.name();
        e.line = in.lineNumber();
        e.expected = "a MARKER_NAMES (3D) or BODY_NAMES (6D) line before the data";
        e.found = pendingData || haveFrameTimeHeader ? "data" : "the end of the file";
        return e;
    }
    if (claimedMarkers >= 0 && static_cast<size_t>(claimedMarkers) != r.labels.size()) {
        Error e;
        e.file = in.name();
        e.expected = "NO_OF_MARKERS (" + std::to_string(claimedMarkers) + ") names in MARKER_NAMES";
        e.found = std::to_string(r.labels.size());
        return e;
    }
    if (!(r.rateHz > 0)) {
        return makeError("no FREQUENCY line in the header", in.name());
    }
    const size_t m = r.labels.size();
    const size_t coords = 3 * m;
    if (claimedFrames > 0) {
        // A row holds at least one byte per coordinate (its separator): the file's size bounds
        // the frames, whatever NO_OF_FRAMES claims.
        const size_t cap = clampCount(claimedFrames, in.totalBytes(), std::max<size_t>(1, coords));
        r.times.reserve(cap);
        r.samples.reserve(cap * m);
        r.missing.reserve(cap * m);
        adviseHugePages(r.samples.data(), r.samples.capacity() * sizeof(Vec3));
    }
    int withFrameTime = haveFrameTimeHeader ? 1 : -1; // −1: decided by the first data row
    bool first = true;
    std::vector<double> fastValues;
    std::vector<unsigned char> fastEmpty;
    auto layout = [&]() -> RowLayout {
        return {m, coords + (withFrameTime == 1 ? 2U : 0U), withFrameTime == 1, r.rateHz};
    };
    while (true) {
        if (!pendingData) {
            if (!first && withFrameTime >= 0) {
                parseBulk(in, r, layout(), claimedFrames);
            }
            if (!in.next(line)) {
                break;
            }
        }
        pendingData = false;
        if (trim(line).empty()) {
            continue;
        }
        if (first && r.firstDataLine == 0) {
            r.firstDataLine = in.lineNumber();
        }
        // The row as the bulk path takes it when it can (the first row, and a row the bulk path
        // left to this loop); otherwise the careful path below, which says what is wrong.
        if (const size_t row = r.times.size();
            withFrameTime >= 0 && rowsLeft(claimedFrames, row) > 0) {
            const RowLayout l = layout();
            fastValues.resize(l.cols);
            fastEmpty.resize(l.cols);
            r.times.resize(row + 1);
            r.samples.resize((row + 1) * m);
            r.missing.resize((row + 1) * m);
            if (storeRow(line, l, row,
                         row == 0 ? -std::numeric_limits<double>::infinity() : r.times[row - 1],
                         fastValues.data(), fastEmpty.data(), &r.times[row], &r.samples[row * m],
                         &r.missing[row * m])) {
                if (first && l.frameTime) {
                    r.firstFrame =
                        static_cast<int>(std::clamp(fastValues[0], -1073741824.0, 1073741824.0));
                }
                first = false;
                continue;
            }
            r.times.resize(row);
            r.samples.resize(row * m);
            r.missing.resize(row * m);
        }
        splitFields(line, '\t', f);
        size_t n = f.size();
        if (n > 0 && trim(f[n - 1]).empty() && (n == coords + 1 || n == coords + 3)) {
            --n; // trailing separator
        }
        if (withFrameTime < 0) {
            withFrameTime = n == coords + 2 ? 1 : 0;
        }
        const size_t expectCols = coords + (withFrameTime ? 2 : 0);
        if (n != expectCols) {
            return in.makeErrorAt(columnOf(line, f, std::min(n, expectCols)),
                                  std::to_string(expectCols) + " tab-separated fields",
                                  std::to_string(n));
        }
        const size_t frameIndex = r.times.size();
        if (claimedFrames >= 0 && static_cast<long long>(frameIndex) >= claimedFrames) {
            return in.makeErrorAt(
                1, "no more than NO_OF_FRAMES (" + std::to_string(claimedFrames) + ") data rows",
                "another row");
        }
        double t = static_cast<double>(frameIndex) / r.rateHz;
        size_t c0 = 0;
        if (withFrameTime) {
            long long frameNo = 0;
            if (!parseInt(f[0], frameNo)) {
                return in.makeErrorAt(columnOf(line, f, 0), "a frame number", quote(f[0]));
            }
            if (first) {
                r.firstFrame =
                    static_cast<int>(std::clamp<long long>(frameNo, -(1LL << 30), 1LL << 30));
            }
            if (!parseDouble(f[1], t) || !std::isfinite(t)) {
                return in.makeErrorAt(columnOf(line, f, 1), "a time in seconds", quote(f[1]));
            }
            c0 = 2;
        }
        if (!r.times.empty() && !(t > r.times.back())) {
            return in.makeErrorAt(columnOf(line, f, c0 == 2 ? 1 : 0),
                                  "a time after " + std::to_string(r.times.back()),
                                  std::to_string(t));
        }
        r.times.push_back(t);
        for (size_t j = 0; j < m; ++j) {
            double v[3];
            bool empty = false;
            for (size_t c = 0; c < 3; ++c) {
                const std::string_view field = f[c0 + 3 * j + c];
                if (trim(field).empty()) {
                    empty = true;
                    v[c] = kNaN;
                } else if (!parseDouble(field, v[c])) {
                    return in.makeErrorAt(columnOf(line, f, c0 + 3 * j + c),
                                          "a coordinate in mm for " + r.labels[j], quote(field));
                }
            }
            const bool miss = empty || std::isnan(v[0]) || std::isnan(v[1]) || std::isnan(v[2]) ||
                              (v[0] == 0.0 && v[1] == 0.0 && v[2] == 0.0);
            if (!miss && (!std::isfinite(v[0]) || !std::isfinite(v[1]) || !std::isfinite(v[2]))) {
                return in.makeErrorAt(columnOf(line, f, c0 + 3 * j), "a finite coordinate",
                                      "infinity");
            }
            r.missing.push_back(miss ? 1 : 0);
            r.samples.push_back(miss ? Vec3(Vec3::Constant(kNaN))
                                     : Vec3(Vec3(v[0], v[1], v[2]) * 1e-3));
        }
        first = false;
    }
    if (r.times.empty()) {
        return makeError("no data rows", in.name());
    }
    if (claimedFrames >= 0 && static_cast<long long>(r.times.size()) < claimedFrames) {
        r.warnings.push_back("NO_OF_FRAMES says " + std::to_string(claimedFrames) +
                             " but the file has " + std::to_string(r.times.size()) + " data rows");
    }
    return r;
}

} // namespace

Result<Recording> readQtmTsv(const std::string& path) {
    auto in = LineReader::open(path);
    if (!in) {
        return in.error();
    }
    return finishRead(parseQtm(*in));
}

Result<Recording> parseQtmTsv(std::string_view text, const std::string& name) {
    LineReader in = LineReader::fromMemory(text, name);
    return finishRead(parseQtm(in));
}

size_t Recording::countMissing(size_t label) const {
    size_t n = 0;
    for (size_t k = 0; k < times.size(); ++k) {
        n += missing[k * labels.size() + label] ? 1 : 0;
    }
    return n;
}

} // namespace kinframe::io
