// Choosing the reader by content, and the QTM TSV writer (the simulator's MB output).

#include "kinframe/io/recording.h"

#include "kinframe/io/readers.h"
#include "kinframe/io/skeleton.h"
#include "kinframe/util/files.h"

#include "kinframe/io/text.h"

#include <algorithm>
#include <cstdio>
#include <fstream>

namespace kinframe::io {

std::string describeNominalTimes(const Recording& r) {
    if (!r.nominalTimes) {
        return "";
    }
    char buf[96];
    std::snprintf(buf, sizeof buf,
                  "no time column: nominal %g Hz (a session's rates_hz sets the rate)", r.rateHz);
    return buf;
}

void decodeText(Recording& r) {
    for (auto& l : r.labels) {
        l = toUtf8(l);
    }
    for (auto& e : r.events) {
        e.name = toUtf8(e.name);
    }
    for (auto& w : r.warnings) {
        w = toUtf8(w);
    }
    r.sensor = toUtf8(r.sensor);
    r.file = toUtf8(r.file);
}

Result<Recording> finishRead(Result<Recording> r) {
    if (r.ok()) {
        decodeText(*r);
        return r;
    }
    Error e = r.error();
    e.file = toUtf8(e.file);
    e.expected = toUtf8(e.expected);
    e.found = toUtf8(e.found);
    e.message = toUtf8(e.message);
    return e;
}

Status dropWildTimestamps(Recording& r, const std::vector<int>& lines) {
    const size_t n = r.times.size();
    if (n < 2) {
        return Ok{};
    }
    const size_t m = r.labels.size();
    std::vector<double> steps;
    steps.reserve(n - 1);
    for (size_t k = 1; k < n; ++k) {
        const double d = r.times[k] - r.times[k - 1];
        if (d > 0) {
            steps.push_back(d);
        }
    }
    double typical = r.rateHz > 0 ? 1.0 / r.rateHz : 1.0 / 30.0;
    if (!steps.empty()) {
        std::nth_element(steps.begin(), steps.begin() + static_cast<long>(steps.size() / 2),
                         steps.end());
        typical = steps[steps.size() / 2];
    }
    // A jump this large is no pause of the sensor when the next sample is back on course.
    const double wild = std::max(1.0, 100.0 * typical);
    std::vector<unsigned char> drop(n, 0);
    auto near = [&](double a, double b) { return b > a && b - a <= wild; };
    // The first sample: wild when it is far from the second while the second and third agree.
    if (n >= 3 && !near(r.times[0], r.times[1]) && near(r.times[1], r.times[2])) {
        drop[0] = 1;
    }
    size_t last = drop[0] ? 1 : 0;
    for (size_t k = last + 1; k < n; ++k) {
        const double prev = r.times[last];
        const double t = r.times[k];
        const bool after = t > prev;
        const bool nextOk = k + 1 < n && near(prev, r.times[k + 1]);
        if (!after || (t - prev > wild && nextOk)) {
            drop[k] = 1;
            continue;
        }
        last = k;
    }
    size_t dropped = 0;
    std::vector<std::string> named;
    for (size_t k = 0; k < n; ++k) {
        if (drop[k]) {
            if (dropped == 0 && std::count(drop.begin(), drop.end(), 1) >
                                    std::max<long>(5, static_cast<long>(n / 100))) {
                // Not a few wild stamps but a clock that runs backwards or restarts.
                Error e;
                e.file = r.file;
                e.line = k < lines.size() ? lines[k] : 0;
                e.expected = "timestamps that increase";
                char buf[64];
                std::snprintf(buf, sizeof buf, "%.6g s after %.6g s", r.times[k],
                              r.times[k > 0 ? k - 1 : 0]);
                e.found = buf;
                return e;
            }
            ++dropped;
            if (named.size() < 10) {
                char buf[96];
                std::snprintf(buf, sizeof buf, "line %d (%.6g s)", k < lines.size() ? lines[k] : 0,
                              r.times[k]);
                named.emplace_back(buf);
            }
        }
    }
    if (dropped == 0) {
        return Ok{};
    }
    std::string w =
        "dropped " + std::to_string(dropped) +
        (dropped == 1 ? " sample whose timestamp is" : " samples whose timestamps are") +
        " out of order or far from both neighbours: ";
    for (size_t i = 0; i < named.size(); ++i) {
        w += (i ? ", " : "") + named[i];
    }
    if (dropped > named.size()) {
        w += ", …";
    }
    r.warnings.push_back(w);
    // Keeps the samples not dropped in every per-sample array the recording has.
    const auto compact = [&](auto& v, size_t width) {
        if (v.empty()) {
            return;
        }
        size_t out = 0;
        for (size_t k = 0; k < n; ++k) {
            if (drop[k]) {
                continue;
            }
            for (size_t j = 0; j < width; ++j) {
                v[out * width + j] = v[k * width + j];
            }
            ++out;
        }
        v.resize(out * width);
    };
    compact(r.times, 1);
    compact(r.samples, m);
    compact(r.missing, m);
    compact(r.states, m);
    compact(r.orientations, m);
    compact(r.rotations, m);
    return Ok{};
}

std::string sniffFormat(const std::string& path) {
    const std::string bytes = readHead(path, 16384); // through gzip when it is compressed
    SniffInput in;
    in.raw = bytes;
    in.head = bytes;
    if (in.head.substr(0, 3) == "\xEF\xBB\xBF") {
        in.head.remove_prefix(3);
    }
    in.first = in.head.substr(0, in.head.find('\n'));
    if (!in.first.empty() && in.first.back() == '\r') {
        in.first.remove_suffix(1);
    }
    for (const ReaderEntry& e : getReaders()) {
        if (e.sniff && e.sniff(in)) {
            return e.format;
        }
    }
    return "";
}

static void recogniseTrackerOf(Recording& r) {
    if (!r.tracker.empty()) {
        return;
    }
    if (r.labels == getKinectJointNames()) {
        r.tracker = "kinect_v2";
        return;
    }
    if (const auto m = recogniseTracker(r.labels)) {
        r.tracker = m->id;
        r.trackerMatch = m->describe();
    }
}

Result<Recording> readRecording(const std::string& path) {
    std::string format = sniffFormat(path);
    if (format.empty()) {
        const auto dot = path.find_last_of('.');
        const std::string ext = dot == std::string::npos ? "" : path.substr(dot + 1);
        for (const ReaderEntry& e : getReaders()) {
            if (std::find(e.extensions.begin(), e.extensions.end(), ext) != e.extensions.end()) {
                format = e.format;
                break;
            }
        }
    }
    if (const ReaderEntry* e = findReader(format); e != nullptr) {
        if (!e->read) {
            return makeError("an OpenSim storage of joint angles, not points: a trial names it "
                             "as its \"angles\" file (FORMATS, \"External angles\")",
                             path);
        }
        auto rec = e->read(path);
        if (rec) {
            recogniseTrackerOf(*rec);
        }
        return rec;
    }
    std::ifstream probe(path);
    if (!probe) {
        return makeError("cannot open file", path);
    }
    Error e;
    e.file = path;
    e.line = 1;
    e.expected.clear();
    for (const ReaderEntry& r : getReaders()) {
        if (r.format != "uiprmd-vicon-angles") {
            e.expected += (e.expected.empty() ? "" : ", ") + r.description;
        }
    }
    e.expected = "one of: " + e.expected + " (each may be gzip-compressed)";
    e.found = "content of none of these";
    return e;
}

Status writeQtmTsv(const Recording& r, const std::string& path) {
    const size_t m = r.labels.size();
    std::string out;
    out.reserve(r.frameCount() * (m * 27 + 20) + 1024);
    char buf[160];
    std::snprintf(
        buf, sizeof buf,
        "NO_OF_FRAMES\t%zu\r\nNO_OF_CAMERAS\t10\r\nNO_OF_MARKERS\t%zu\r\nFREQUENCY\t%g\r\n",
        r.frameCount(), m, r.rateHz);
    out += buf;
    out += "NO_OF_ANALOG\t0\r\nANALOG_FREQUENCY\t0\r\nDESCRIPTION\t--\r\nTIME_STAMP\t2026-01-01, "
           "00:00:00.000\t0.0\r\n";
    out += "DATA_INCLUDED\t3D\r\nMARKER_NAMES";
    for (const auto& l : r.labels) {
        out += "\t" + l;
    }
    out += "\r\nTRAJECTORY_TYPES";
    for (size_t j = 0; j < m; ++j) {
        out += "\tMeasured";
    }
    out += "\r\nFrame\tTime";
    for (const auto& l : r.labels) {
        out += "\t" + l + " X\t" + l + " Y\t" + l + " Z";
    }
    out += "\r\n";
    for (size_t k = 0; k < r.frameCount(); ++k) {
        std::snprintf(buf, sizeof buf, "%zu\t%.5f", k + 1, r.times[k]);
        out += buf;
        for (size_t j = 0; j < m; ++j) {
            const Vec3& p = r.at(k, j);
            if (r.isMissing(k, j) || !p.allFinite()) {
                out += "\t0.000\t0.000\t0.000"; // QTM maps gaps to zero
            } else {
                std::snprintf(buf, sizeof buf, "\t%.3f\t%.3f\t%.3f", p.x() * 1e3, p.y() * 1e3,
                              p.z() * 1e3);
                out += buf;
            }
        }
        out += "\r\n";
    }
    return util::writeFileAtomically(path, out);
}

} // namespace kinframe::io
