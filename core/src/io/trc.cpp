// OpenSim / Motion Analysis TRC (FORMATS.md): 5 header lines, tab- (or comma-) separated.

#include "kinframe/io/atomic_file.h"
#include "kinframe/io/recording.h"
#include "kinframe/io/text.h"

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
    std::vector<std::string> keys;
    splitFields(line, sep, f);
    for (auto k : f) {
        keys.emplace_back(trim(k));
    }
    if (auto s = expectLine("the header value line"); !s) {
        return s.error();
    }
    splitFields(line, sep, f);
    double rate = 0;
    long long frames = -1;
    long long markers = -1;
    std::string units = "mm";
    for (size_t i = 0; i < keys.size() && i < f.size(); ++i) {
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
    if (static_cast<long long>(r.labels.size()) < markers) {
        // Some exporters name only part of the markers: keep NumMarkers, name the rest.
        r.warnings.push_back("the marker-name line names " + std::to_string(r.labels.size()) +
                             " of " + std::to_string(markers) +
                             " markers; the others are called M<n>");
        for (long long i = static_cast<long long>(r.labels.size()); i < markers; ++i) {
            r.labels.push_back("M" + std::to_string(i + 1));
        }
    }
    if (auto s = expectLine("the X1 Y1 Z1 line"); !s) {
        return s.error();
    }
    const size_t m = r.labels.size();
    bool first = true;
    size_t rowsTooLong = 0;
    while (in.next(line)) {
        if (trim(line).empty()) {
            continue;
        }
        if (first) {
            r.firstDataLine = in.lineNumber();
        }
        splitFields(line, sep, f);
        size_t n = f.size();
        while (n > 2 + 3 * m && trim(f[n - 1]).empty()) {
            --n; // trailing separators
        }
        // Rows may stop early when the last markers are all gaps: pad with empty fields.
        if (n < 2) {
            return in.makeErrorAt(columnOf(line, f, n), "a frame number and a time",
                                  std::to_string(n) + " fields");
        }
        if (n > 2 + 3 * m) {
            ++rowsTooLong;
            n = 2 + 3 * m;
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
    return parse(*in);
}

Result<Recording> parseTrc(std::string_view text, const std::string& name) {
    LineReader in = LineReader::fromMemory(text, name);
    return parse(in);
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
    return writeFileAtomically(path, out);
}

} // namespace kinframe::io
