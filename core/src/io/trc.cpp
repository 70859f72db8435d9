// OpenSim / Motion Analysis TRC (FORMATS.md): 5 header lines, tab- (or comma-) separated.

#include "kinframe/io/recording.h"
#include "kinframe/io/text.h"
#include "kinframe/util/files.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace kinframe::io {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

Result<Recording> parse(LineReader& in) {
    Recording r;
    r.format = "trc";
    r.file = in.name();
    std::string_view line;
    std::vector<std::string_view> f;
    auto expectLine = [&](const char* what) { return in.expectNext(line, what); };
    if (auto s = expectLine("the PathFileType line"); !s) {
        return s.error();
    }
    if (line.substr(0, 12) != "PathFileType") {
        return in.makeErrorAt(1, "\"PathFileType\"", quote(line));
    }
    if (auto s = expectLine("the header key line"); !s) {
        return s.error();
    }
    const char sep = line.find('\t') != std::string_view::npos ? '\t' : ',';
    std::vector<std::string> keyFields; // copied: the next line may move the reader's buffer
    splitFields(line, sep, f);
    for (auto k : f) {
        keyFields.emplace_back(trim(k));
    }
    if (auto st = expectLine("the header value line"); !st) {
        return st.error();
    }
    splitFields(line, sep, f);
    // Keys and values pair by column; where the counts differ (values padded with doubled
    // separators, as some exporters write them), the non-empty keys pair with the non-empty
    // values in order.
    std::vector<std::string> keys;
    std::vector<std::string_view> values;
    auto countNonEmpty = [](const auto& v) {
        size_t n = 0;
        for (const auto& x : v) {
            n += trim(x).empty() ? 0 : 1;
        }
        return n;
    };
    if (keyFields.size() == f.size() || countNonEmpty(keyFields) != countNonEmpty(f)) {
        for (size_t i = 0; i < keyFields.size() && i < f.size(); ++i) {
            keys.push_back(keyFields[i]);
            values.push_back(f[i]);
        }
    } else {
        size_t v = 0;
        for (const auto& k : keyFields) {
            if (k.empty()) {
                continue;
            }
            while (v < f.size() && trim(f[v]).empty()) {
                ++v;
            }
            keys.push_back(k);
            values.push_back(f[v++]);
        }
    }
    f = values;
    double rate = 0;
    long long frames = -1;
    long long markers = -1;
    std::string units = "mm";
    for (size_t i = 0; i < keys.size(); ++i) {
        if (keys[i] == "DataRate") {
            if (!parseDouble(f[i], rate) || !(rate > 0) || !std::isfinite(rate)) {
                return in.makeErrorAt(columnOf(line, f, i), "a positive DataRate", quote(f[i]));
            }
        } else if (keys[i] == "NumFrames") {
            if (!parseInt(f[i], frames) || frames < 0) {
                return in.makeErrorAt(columnOf(line, f, i), "a frame count", quote(f[i]));
            }
        } else if (keys[i] == "NumMarkers") {
            if (!parseInt(f[i], markers) || markers < 0) {
                return in.makeErrorAt(columnOf(line, f, i), "a marker count", quote(f[i]));
            }
        } else if (keys[i] == "Units") {
            units = std::string(trim(f[i]));
        }
    }
    if (!(rate > 0) || markers < 0) {
        return in.makeErrorAt(1, "DataRate and NumMarkers values", quote(line));
    }
    const double scale = units == "m" ? 1.0 : units == "cm" ? 0.01 : units == "mm" ? 0.001 : kNaN;
    if (std::isnan(scale)) {
        return in.makeErrorAt(1, "Units mm, cm or m", quote(units));
    }
    r.rateHz = rate;
    if (auto s = expectLine("the Frame# Time marker-name line"); !s) {
        return s.error();
    }
    splitFields(line, sep, f);
    if (f.size() < 2 || trim(f[0]) != "Frame#") {
        return in.makeErrorAt(1, "\"Frame#\"", quote(line));
    }
    for (size_t i = 2; i < f.size(); i += 3) {
        if (!trim(f[i]).empty()) {
            r.labels.emplace_back(trim(f[i]));
        }
    }
    if (static_cast<long long>(r.labels.size()) > markers) {
        return in.makeErrorAt(1,
                              "at most NumMarkers (" + std::to_string(markers) + ") marker names",
                              std::to_string(r.labels.size()));
    }
    if (auto st = expectLine("the X1 Y1 Z1 line"); !st) {
        return st.error();
    }
    // Some exporters name only part of the markers (NumMarkers says more): the unnamed ones are
    // called M<n> and take the columns the coordinate line and the data rows actually have, up
    // to NumMarkers. NumMarkers alone never sizes anything.
    const size_t named = r.labels.size();
    const auto claimed = static_cast<size_t>(markers);
    splitFields(line, sep, f);
    size_t m = std::min(claimed, std::max(named, countNonEmpty(f) / 3));
    auto nameUpTo = [&](size_t count) {
        for (size_t i = r.labels.size(); i < count; ++i) {
            r.labels.push_back("M" + std::to_string(i + 1));
        }
    };
    nameUpTo(m);
    // Samples (frames × markers) beyond what the file's bytes could carry: short rows padded
    // past any sense (a few bytes of rows against a header of millions of markers).
    const size_t sampleBudget = in.totalBytes() / 2 + 1000000;
    bool first = true;
    size_t rowsTooLong = 0;
    while (in.next(line)) {
        if (line.find_first_not_of(" \t,") == std::string_view::npos) {
            continue; // blank, or only separators (a spreadsheet's empty row)
        }
        if (first) {
            r.firstDataLine = in.lineNumber();
        }
        splitFields(line, sep, f);
        size_t n = f.size();
        while (n > 2 && trim(f[n - 1]).empty()) {
            --n; // trailing separators, and trailing gaps
        }
        // Rows may stop early when the last markers are all gaps: pad with empty fields.
        if (n < 2) {
            return in.makeErrorAt(columnOf(line, f, n), "a frame number and a time",
                                  std::to_string(n) + " fields");
        }
        const size_t rowMarkers = (n - 2 + 2) / 3;
        if (rowMarkers > m && m < claimed) {
            // A wider row: widen every frame read so far (unnamed markers, rare).
            const size_t wider = std::min(rowMarkers, claimed);
            const size_t frames = r.times.size();
            std::vector<Vec3> samples(frames * wider, Vec3::Constant(kNaN));
            std::vector<unsigned char> missing(frames * wider, 1);
            for (size_t k = 0; k < frames; ++k) {
                std::copy_n(r.samples.begin() + static_cast<long>(k * m), m,
                            samples.begin() + static_cast<long>(k * wider));
                std::copy_n(r.missing.begin() + static_cast<long>(k * m), m,
                            missing.begin() + static_cast<long>(k * wider));
            }
            r.samples = std::move(samples);
            r.missing = std::move(missing);
            m = wider;
            nameUpTo(m);
        }
        if (n > 2 + 3 * m) {
            ++rowsTooLong;
            n = 2 + 3 * m;
        }
        if ((r.times.size() + 1) * m > sampleBudget) {
            return in.makeErrorAt(
                1, "data rows the file's " + std::to_string(in.totalBytes()) + " bytes can hold",
                std::to_string(r.times.size() + 1) + " rows of " + std::to_string(m) + " markers");
        }
        long long frameNo = 0;
        double t = 0;
        if (!parseInt(f[0], frameNo)) {
            return in.makeErrorAt(columnOf(line, f, 0), "a frame number", quote(f[0]));
        }
        if (!parseDouble(f[1], t) || !std::isfinite(t)) {
            return in.makeErrorAt(columnOf(line, f, 1), "a time in seconds", quote(f[1]));
        }
        if (first) {
            r.firstFrame =
                static_cast<int>(std::clamp<long long>(frameNo, -(1LL << 30), 1LL << 30));
        }
        if (!r.times.empty() && !(t > r.times.back())) {
            return in.makeErrorAt(columnOf(line, f, 1),
                                  "a time after " + std::to_string(r.times.back()),
                                  std::to_string(t));
        }
        r.times.push_back(t);
        for (size_t j = 0; j < m; ++j) {
            double v[3] = {kNaN, kNaN, kNaN};
            bool empty = false;
            for (size_t c = 0; c < 3; ++c) {
                const size_t idx = 2 + 3 * j + c;
                if (idx >= n || trim(f[idx]).empty()) {
                    empty = true;
                } else if (!parseDouble(f[idx], v[c]) || std::isinf(v[c])) {
                    return in.makeErrorAt(columnOf(line, f, idx), "a coordinate for " + r.labels[j],
                                          quote(f[idx]));
                }
            }
            const bool miss = empty || std::isnan(v[0]) || std::isnan(v[1]) || std::isnan(v[2]);
            r.missing.push_back(miss ? 1 : 0);
            r.samples.push_back(miss ? Vec3(Vec3::Constant(kNaN))
                                     : Vec3(Vec3(v[0], v[1], v[2]) * scale));
        }
        first = false;
    }
    if (r.times.empty()) {
        return makeError("no data rows", in.name());
    }
    if (named < claimed) {
        r.warnings.push_back(
            "the marker-name line names " + std::to_string(named) + " of " +
            std::to_string(claimed) + " markers" +
            (m > named ? "; the others are called M<n>" : "") +
            (m < claimed ? "; the rows have columns for " + std::to_string(m) : ""));
    }
    if (rowsTooLong > 0) {
        r.warnings.push_back(std::to_string(rowsTooLong) +
                             " data rows have values past NumMarkers (" + std::to_string(m) +
                             "); they were ignored");
    }
    if (frames >= 0 && static_cast<long long>(r.times.size()) != frames) {
        if (static_cast<long long>(r.times.size()) > frames) {
            Error e;
            e.file = in.name();
            e.expected = "NumFrames (" + std::to_string(frames) + ") data rows";
            e.found = std::to_string(r.times.size());
            return e;
        }
        r.warnings.push_back("NumFrames says " + std::to_string(frames) + " but the file has " +
                             std::to_string(r.times.size()) + " data rows");
    }
    return r;
}

} // namespace

Result<Recording> readTrc(const std::string& path) {
    auto in = LineReader::open(path);
    if (!in) {
        return in.error();
    }
    return finishRead(parse(*in));
}

Result<Recording> parseTrc(std::string_view text, const std::string& name) {
    LineReader in = LineReader::fromMemory(text, name);
    return finishRead(parse(in));
}

Status writeTrc(const Recording& r, const std::string& path) {
    std::string out;
    const size_t m = r.labels.size();
    char buf[160];
    const std::string fname = path.substr(path.find_last_of('/') + 1);
    out += "PathFileType\t4\t(X/Y/Z)\t" + fname + "\n";
    out += "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tO"
           "rigNumFrames\n";
    std::snprintf(buf, sizeof buf, "%.2f\t%.2f\t%zu\t%zu\tmm\t%.2f\t%d\t%zu\n", r.rateHz, r.rateHz,
                  r.frameCount(), m, r.rateHz, r.firstFrame, r.frameCount());
    out += buf;
    out += "Frame#\tTime";
    for (const auto& l : r.labels) {
        out += "\t" + l + "\t\t";
    }
    out += "\n\t";
    for (size_t j = 0; j < m; ++j) {
        std::snprintf(buf, sizeof buf, "\tX%zu\tY%zu\tZ%zu", j + 1, j + 1, j + 1);
        out += buf;
    }
    out += "\n\n";
    for (size_t k = 0; k < r.frameCount(); ++k) {
        std::snprintf(buf, sizeof buf, "%zu\t%.5f",
                      k + static_cast<size_t>(std::max(r.firstFrame, 0)), r.times[k]);
        out += buf;
        for (size_t j = 0; j < m; ++j) {
            const Vec3& p = r.at(k, j);
            if (r.isMissing(k, j) || !p.allFinite()) {
                out += "\t\t\t";
            } else {
                std::snprintf(buf, sizeof buf, "\t%.3f\t%.3f\t%.3f", p.x() * 1e3, p.y() * 1e3,
                              p.z() * 1e3);
                out += buf;
            }
        }
        out += "\n";
    }
    return util::writeFileAtomically(path, out);
}

} // namespace kinframe::io
