// Kinect v2 text recordings (FORMATS.md): KinFrame Kinect CSV (read and write), NTU RGB+D
// .skeleton, Microsoft KinectReader CSV. Joints always in SDK JointType order.

#include "kinframe/io/recording.h"
#include "kinframe/io/text.h"
#include "kinframe/util/files.h"
#include "read_text.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>

namespace kinframe::io {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr size_t kJoints = 25;

void pushJoint(Recording& r, double x, double y, double z, int state) {
    detail::pushPosition(r, Vec3(x, y, z), state == 0);
    r.states.push_back(state);
}

Recording makeKinectRecording(const std::string& format, const std::string& file) {
    Recording r;
    r.format = format;
    r.file = file;
    r.labels = getKinectJointNames();
    r.rateHz = 30.0;
    return r;
}

Result<Recording> parseKinframe(LineReader& in) {
    Recording r = makeKinectRecording("kinframe-kinect", in.name());
    std::string_view line;
    std::vector<std::string_view> f;
    // Header comments, then the column line.
    std::vector<int> colX(kJoints, -1), colY(kJoints, -1), colZ(kJoints, -1), colState(kJoints, -1);
    // Optional SDK orientation columns Joint.qw/.qx/.qy/.qz (all four, or none).
    std::vector<std::array<int, 4>> colQ(kJoints, {-1, -1, -1, -1});
    int colTime = -1;
    size_t columns = 0;
    bool sawMagic = false;
    while (in.next(line)) {
        if (line.empty()) {
            continue;
        }
        if (line[0] == '#') {
            if (line.find("kinframe-kinect") != std::string_view::npos) {
                sawMagic = true;
            }
            const auto p = line.find("sensor:");
            if (p != std::string_view::npos) {
                r.sensor = std::string(trim(line.substr(p + 7)));
            }
            continue;
        }
        splitFields(line, ',', f);
        columns = f.size();
        while (columns > 0 && trim(f[columns - 1]).empty()) {
            --columns;
        }
        for (size_t i = 0; i < columns; ++i) {
            const std::string_view name = trim(f[i]);
            if (name == "time_s") {
                colTime = static_cast<int>(i);
                continue;
            }
            const auto dot = name.rfind('.');
            if (dot == std::string_view::npos) {
                return in.makeErrorAt(columnOf(line, f, i), "a column Joint.x/.y/.z/.state",
                                      quote(name));
            }
            const std::string joint(name.substr(0, dot));
            const std::string_view comp = name.substr(dot + 1);
            for (size_t j = 0; j < kJoints; ++j) {
                if (r.labels[j] == joint) {
                    int* slot = comp == "x"       ? &colX[j]
                                : comp == "y"     ? &colY[j]
                                : comp == "z"     ? &colZ[j]
                                : comp == "state" ? &colState[j]
                                : comp == "qw"    ? &colQ[j][0]
                                : comp == "qx"    ? &colQ[j][1]
                                : comp == "qy"    ? &colQ[j][2]
                                : comp == "qz"    ? &colQ[j][3]
                                                  : nullptr;
                    if (slot != nullptr) {
                        if (*slot >= 0) {
                            return in.makeErrorAt(columnOf(line, f, i),
                                                  "one column " + std::string(name),
                                                  "a second one");
                        }
                        *slot = static_cast<int>(i);
                    }
                }
            }
        }
        break;
    }
    if (!sawMagic && colTime < 0) {
        return makeError(
            "not a KinFrame Kinect CSV (no \"# kinframe-kinect\" line or time_s column)",
            in.name());
    }
    if (colTime < 0) {
        return in.makeErrorAt(1, "a time_s column", quote(line));
    }
    for (size_t j = 0; j < kJoints; ++j) {
        const int* cols[4] = {&colX[j], &colY[j], &colZ[j], &colState[j]};
        const char* comps[4] = {".x", ".y", ".z", ".state"};
        for (size_t c = 0; c < 4; ++c) {
            if (*cols[c] < 0) {
                return in.makeErrorAt(static_cast<int>(line.size()) + 1,
                                      "a column " + r.labels[j] + comps[c], "none");
            }
        }
    }
    bool anyQ = false;
    for (size_t j = 0; j < kJoints; ++j) {
        const int present = static_cast<int>(
            std::count_if(colQ[j].begin(), colQ[j].end(), [](int c) { return c >= 0; }));
        if (present != 0 && present != 4) {
            return in.makeErrorAt(static_cast<int>(line.size()) + 1,
                                  "all four columns " + r.labels[j] + ".qw .qx .qy .qz",
                                  std::to_string(present) + " of them");
        }
        anyQ = anyQ || present == 4;
    }
    // Every field of a row as a number (a state as 0, 1 or 2), from the plain path or the
    // careful one, then stored from there.
    std::vector<double> values(columns, kNaN);
    std::vector<unsigned char> isState(columns, 0);
    for (size_t j = 0; j < kJoints; ++j) {
        isState[static_cast<size_t>(colState[j])] = 1;
    }
    // The plain row's numbers as the careful path would take them: a finite time, no infinite
    // coordinate or orientation number, states 0, 1 or 2.
    auto plainRowIsValid = [&] {
        if (!std::isfinite(values[static_cast<size_t>(colTime)])) {
            return false;
        }
        for (size_t j = 0; j < kJoints; ++j) {
            for (int c :
                 {colX[j], colY[j], colZ[j], colQ[j][0], colQ[j][1], colQ[j][2], colQ[j][3]}) {
                if (c >= 0 && std::isinf(values[static_cast<size_t>(c)])) {
                    return false;
                }
            }
            const double st = values[static_cast<size_t>(colState[j])];
            if (!(st == 0.0 || st == 1.0 || st == 2.0)) {
                return false;
            }
        }
        return true;
    };
    // The careful path: every field split out, checked in the row's order with its error.
    auto parseCarefully = [&]() -> Status {
        splitFields(line, ',', f);
        size_t n = f.size();
        if (n == columns + 1 && trim(f[n - 1]).empty()) {
            --n;
        }
        if (n != columns) {
            return in.makeErrorAt(columnOf(line, f, std::min(n, columns)),
                                  std::to_string(columns) + " fields", std::to_string(n));
        }
        const auto ct = static_cast<size_t>(colTime);
        if (!parseDouble(f[ct], values[ct]) || !std::isfinite(values[ct])) {
            return in.makeErrorAt(columnOf(line, f, ct), "a time in seconds", quote(f[ct]));
        }
        for (size_t j = 0; j < kJoints; ++j) {
            long long st = 0;
            const size_t cs = static_cast<size_t>(colState[j]);
            if (!parseInt(f[cs], st) || st < 0 || st > 2) {
                return in.makeErrorAt(columnOf(line, f, cs), "a tracking state 0, 1 or 2",
                                      quote(f[cs]));
            }
            values[cs] = static_cast<double>(st);
            for (int c : {colX[j], colY[j], colZ[j]}) {
                const auto cc = static_cast<size_t>(c);
                // Empty coordinates: a joint the skeleton does not have (state 0 only).
                if (st == 0 && trim(f[cc]).empty()) {
                    values[cc] = std::numeric_limits<double>::quiet_NaN();
                    continue;
                }
                if (!parseDouble(f[cc], values[cc]) || std::isinf(values[cc])) {
                    return in.makeErrorAt(columnOf(line, f, cc),
                                          st == 0 ? "a coordinate in metres, or empty"
                                                  : "a coordinate in metres",
                                          quote(f[cc]));
                }
            }
            if (!anyQ || colQ[j][0] < 0) {
                continue;
            }
            for (int c : colQ[j]) {
                const auto cq = static_cast<size_t>(c);
                // nan: the sensor gave no orientation there; infinity and text are errors.
                if (!parseDouble(f[cq], values[cq]) || std::isinf(values[cq])) {
                    return in.makeErrorAt(columnOf(line, f, cq), "an orientation number",
                                          quote(f[cq]));
                }
            }
        }
        return Ok{};
    };
    std::vector<int> lines;
    bool first = true;
    while (in.next(line)) {
        if (trim(line).empty()) {
            continue;
        }
        if (first) {
            r.firstDataLine = in.lineNumber();
            first = false;
        }
        if (!parsePlainRow(line, ',', columns, values.data(), nullptr, isState.data()) ||
            !plainRowIsValid()) {
            if (auto st = parseCarefully(); !st) {
                return st.error();
            }
        }
        r.times.push_back(values[static_cast<size_t>(colTime)]);
        lines.push_back(in.lineNumber());
        for (size_t j = 0; j < kJoints; ++j) {
            pushJoint(r, values[static_cast<size_t>(colX[j])], values[static_cast<size_t>(colY[j])],
                      values[static_cast<size_t>(colZ[j])],
                      static_cast<int>(values[static_cast<size_t>(colState[j])]));
            if (!anyQ) {
                continue;
            }
            Eigen::Vector4d q = Eigen::Vector4d::Constant(kNaN);
            if (colQ[j][0] >= 0) {
                for (size_t c = 0; c < 4; ++c) {
                    q[static_cast<long>(c)] = values[static_cast<size_t>(colQ[j][c])];
                }
                if (!(q.norm() > 0.5)) {
                    q = Eigen::Vector4d::Constant(kNaN); // zeros: no orientation (leaf joints)
                }
            }
            // Kept as a unit quaternion (Recording's contract; the fuzzers check it).
            r.orientations.push_back(q.allFinite() ? Eigen::Vector4d(q.normalized()) : q);
        }
    }
    if (r.times.empty()) {
        return makeError("no data rows", in.name());
    }
    if (auto st = dropWildTimestamps(r, lines); !st) {
        return st.error();
    }
    return r;
}

Result<Recording> parseNtu(LineReader& in, int body) {
    Recording r = makeKinectRecording("ntu-skeleton", in.name());
    std::string_view line;
    std::vector<std::string_view> f;
    auto nextInt = [&](const char* what, long long& v) -> Status {
        if (auto st = in.expectNext(line, what); !st) {
            return st;
        }
        splitWhitespace(line, f);
        if (f.empty() || !parseInt(f[0], v) || v < 0) {
            return in.makeErrorAt(1, what, quote(line));
        }
        return Ok{};
    };
    long long frames = 0;
    if (auto s = nextInt("a frame count", frames); !s) {
        return s.error();
    }
    // Bodies by ID: each frame's joints per body; the body tracked longest is kept.
    struct BodyTrack {
        std::string id;
        std::vector<Vec3> joints;
        std::vector<int> states;
        std::vector<Eigen::Vector4d> orientations; // (w, x, y, z) as the file stores them
        std::vector<size_t> frames;
    };
    std::vector<BodyTrack> bodies;
    for (long long k = 0; k < frames; ++k) {
        long long count = 0;
        if (auto s = nextInt("a body count", count); !s) {
            if (k > 0 && s.error().found == "the end of the file") {
                r.warnings.push_back("the header says " + std::to_string(frames) +
                                     " frames, the file has " + std::to_string(k));
                frames = k;
                break;
            }
            return s.error();
        }
        if (count > 6) {
            return in.makeErrorAt(1, "at most 6 bodies", std::to_string(count));
        }
        for (long long b = 0; b < count; ++b) {
            if (!in.next(line)) {
                return makeError("truncated body header", in.name());
            }
            splitWhitespace(line, f);
            if (f.size() != 10) {
                return in.makeErrorAt(1, "a body line of 10 fields", std::to_string(f.size()));
            }
            const std::string id(f[0]);
            long long jc = 0;
            if (auto s = nextInt("a joint count of 25", jc); !s) {
                return s.error();
            }
            if (jc != 25) {
                return in.makeErrorAt(1, "a joint count of 25", std::to_string(jc));
            }
            BodyTrack* track = nullptr;
            for (auto& t : bodies) {
                if (t.id == id) {
                    track = &t;
                }
            }
            if (track == nullptr) {
                bodies.push_back({id, {}, {}, {}, {}});
                track = &bodies.back();
            }
            track->frames.push_back(static_cast<size_t>(k));
            for (size_t j = 0; j < kJoints; ++j) {
                if (!in.next(line)) {
                    return makeError("truncated joint list", in.name());
                }
                splitWhitespace(line, f);
                if (f.size() != 12) {
                    return in.makeErrorAt(1, "a joint line of 12 fields", std::to_string(f.size()));
                }
                double v[3];
                for (size_t c = 0; c < 3; ++c) {
                    if (!parseDouble(f[c], v[c]) || std::isinf(v[c])) {
                        return in.makeErrorAt(columnOf(line, f, c), "a coordinate in metres",
                                              quote(f[c]));
                    }
                }
                long long st = 0;
                if (!parseInt(f[11], st) || st < 0 || st > 2) {
                    return in.makeErrorAt(columnOf(line, f, 11), "a tracking state 0, 1 or 2",
                                          quote(f[11]));
                }
                // Fields 7-10: the joint orientation, w x y z (checked on a real file: its
                // y axis lies along the bone from the parent joint).
                double q[4];
                for (size_t c = 0; c < 4; ++c) {
                    if (!parseDouble(f[7 + c], q[c])) {
                        q[c] = kNaN; // an orientation it cannot read is none, not an error
                    }
                }
                track->orientations.push_back(
                    detail::toQuaternion(q, detail::QuaternionOrder::Wxyz));
                track->joints.push_back(Vec3(v[0], v[1], v[2]));
                track->states.push_back(static_cast<int>(st));
            }
        }
    }
    if (bodies.empty()) {
        return makeError("no body in any frame", in.name());
    }
    size_t pick = 0;
    if (body >= 0) {
        if (static_cast<size_t>(body) >= bodies.size()) {
            return makeError("body " + std::to_string(body) + " asked for, the file has " +
                                 std::to_string(bodies.size()),
                             in.name());
        }
        pick = static_cast<size_t>(body);
    } else {
        for (size_t b = 1; b < bodies.size(); ++b) {
            if (bodies[b].frames.size() > bodies[pick].frames.size()) {
                pick = b;
            }
        }
        if (bodies.size() > 1) {
            r.warnings.push_back(std::to_string(bodies.size()) +
                                 " bodies; kept the one tracked longest (" + bodies[pick].id + ")");
        }
    }
    const BodyTrack& t = bodies[pick];
    size_t next = 0;
    for (long long k = 0; k < frames; ++k) {
        r.times.push_back(static_cast<double>(k) / 30.0);
        const bool present = next < t.frames.size() && t.frames[next] == static_cast<size_t>(k);
        for (size_t j = 0; j < kJoints; ++j) {
            if (present) {
                const Vec3& p = t.joints[next * kJoints + j];
                pushJoint(r, p.x(), p.y(), p.z(), t.states[next * kJoints + j]);
                r.orientations.push_back(r.missing.back() != 0
                                             ? Eigen::Vector4d(Eigen::Vector4d::Constant(kNaN))
                                             : t.orientations[next * kJoints + j]);
            } else {
                pushJoint(r, kNaN, kNaN, kNaN, 0);
                r.orientations.push_back(Eigen::Vector4d::Constant(kNaN));
            }
        }
        next += present ? 1 : 0;
    }
    return r;
}

Result<Recording> parseKinectReader(LineReader& in) {
    Recording r = makeKinectRecording("kinectreader-csv", in.name());
    std::string_view line;
    std::vector<std::string_view> f;
    long long t0 = 0;
    bool first = true;
    std::vector<int> lines;
    while (in.next(line)) {
        if (trim(line).empty()) {
            continue;
        }
        splitFields(line, ',', f);
        size_t n = f.size();
        if (n > 0 && trim(f[n - 1]).empty()) {
            --n;
        }
        if (n != 1 + 4 * kJoints) {
            return in.makeErrorAt(columnOf(line, f, std::min(n, 1 + 4 * kJoints)),
                                  "101 fields (ticks, 25 × x y z state)", std::to_string(n));
        }
        long long ticks = 0;
        if (!parseInt(f[0], ticks)) {
            return in.makeErrorAt(1, "a timestamp in 100 ns ticks", quote(f[0]));
        }
        if (first) {
            t0 = ticks;
            r.firstDataLine = in.lineNumber();
            first = false;
        }
        // Exact when the difference fits 64 bits; two tick counts farther apart than that
        // (a crafted file) are subtracted as doubles rather than overflowing.
        long long dTicks = 0;
        const double t = __builtin_sub_overflow(ticks, t0, &dTicks)
                             ? (static_cast<double>(ticks) - static_cast<double>(t0)) * 1e-7
                             : static_cast<double>(dTicks) * 1e-7;
        r.times.push_back(t);
        lines.push_back(in.lineNumber());
        for (size_t j = 0; j < kJoints; ++j) {
            double v[3];
            for (size_t c = 0; c < 3; ++c) {
                const size_t idx = 1 + 4 * j + c;
                if (!parseDouble(f[idx], v[c]) || std::isinf(v[c])) {
                    return in.makeErrorAt(columnOf(line, f, idx), "a coordinate in metres",
                                          quote(f[idx]));
                }
            }
            long long st = 0;
            const size_t idx = 1 + 4 * j + 3;
            if (!parseInt(f[idx], st) || st < 0 || st > 2) {
                return in.makeErrorAt(columnOf(line, f, idx), "a tracking state 0, 1 or 2",
                                      quote(f[idx]));
            }
            pushJoint(r, v[0], v[1], v[2], static_cast<int>(st));
        }
    }
    if (r.times.empty()) {
        return makeError("no data rows", in.name());
    }
    if (auto st = dropWildTimestamps(r, lines); !st) {
        return st.error();
    }
    if (r.times.size() > 1 && r.times.back() > r.times.front()) {
        // The nominal rate from the median frame interval (a dropped sample or a pause of the
        // sensor leaves it alone).
        std::vector<double> steps(r.times.size() - 1);
        for (size_t k = 1; k < r.times.size(); ++k) {
            steps[k - 1] = r.times[k] - r.times[k - 1];
        }
        std::nth_element(steps.begin(), steps.begin() + static_cast<long>(steps.size() / 2),
                         steps.end());
        r.rateHz = std::round(1.0 / steps[steps.size() / 2]);
    }
    return r;
}

} // namespace

const std::vector<std::string>& getKinectJointNames() {
    static const std::vector<std::string> names = {
        "SpineBase",     "SpineMid",    "Neck",      "Head",          "ShoulderLeft",
        "ElbowLeft",     "WristLeft",   "HandLeft",  "ShoulderRight", "ElbowRight",
        "WristRight",    "HandRight",   "HipLeft",   "KneeLeft",      "AnkleLeft",
        "FootLeft",      "HipRight",    "KneeRight", "AnkleRight",    "FootRight",
        "SpineShoulder", "HandTipLeft", "ThumbLeft", "HandTipRight",  "ThumbRight"};
    return names;
}

Result<Recording> readKinectCsv(const std::string& path) {
    return detail::readTextFile(path, [](LineReader& in) { return parseKinframe(in); });
}
Result<Recording> parseKinectCsv(std::string_view text, const std::string& name) {
    LineReader in = LineReader::fromMemory(text, name);
    return finishRead(parseKinframe(in));
}
Result<Recording> readNtuSkeleton(const std::string& path, int body) {
    return detail::readTextFile(path, [body](LineReader& in) { return parseNtu(in, body); });
}
Result<Recording> parseNtuSkeleton(std::string_view text, const std::string& name, int body) {
    LineReader in = LineReader::fromMemory(text, name);
    return finishRead(parseNtu(in, body));
}
Result<Recording> readKinectReaderCsv(const std::string& path) {
    return detail::readTextFile(path, [](LineReader& in) { return parseKinectReader(in); });
}
Result<Recording> parseKinectReaderCsv(std::string_view text, const std::string& name) {
    LineReader in = LineReader::fromMemory(text, name);
    return finishRead(parseKinectReader(in));
}

Status writeKinectCsv(const Recording& r, const std::string& path) {
    if (r.labels.size() != kJoints) {
        return makeError("a Kinect CSV needs the 25 SDK joints", path);
    }
    std::string out = "# kinframe-kinect 1\n";
    if (!r.sensor.empty()) {
        out += "# sensor: " + r.sensor + "\n";
    }
    // Orientation columns (w x y z, 4 decimals) for the joints that have one somewhere.
    std::vector<bool> hasQ(kJoints, false);
    for (size_t k = 0; k < r.frameCount() && r.hasOrientations(); ++k) {
        for (size_t j = 0; j < kJoints; ++j) {
            hasQ[j] = hasQ[j] || r.orientations[k * kJoints + j].allFinite();
        }
    }
    out += "time_s";
    for (size_t j = 0; j < kJoints; ++j) {
        const std::string& l = r.labels[j];
        out += "," + l + ".x," + l + ".y," + l + ".z," + l + ".state";
        if (hasQ[j]) {
            out += "," + l + ".qw," + l + ".qx," + l + ".qy," + l + ".qz";
        }
    }
    out += "\n";
    // A joint missing in every frame is one the skeleton does not have (UI-PRMD's hands): state
    // 0 and empty coordinates; a joint untracked in some frames gets the SDK's zeros there.
    std::vector<bool> absent(kJoints, true);
    for (size_t k = 0; k < r.frameCount(); ++k) {
        for (size_t j = 0; j < kJoints; ++j) {
            absent[j] = absent[j] && (r.isMissing(k, j) || !r.at(k, j).allFinite());
        }
    }
    char buf[96];
    for (size_t k = 0; k < r.frameCount(); ++k) {
        std::snprintf(buf, sizeof buf, "%.6f", r.times[k]);
        out += buf;
        for (size_t j = 0; j < kJoints; ++j) {
            const Vec3& p = r.at(k, j);
            const int state =
                r.states.empty() ? (r.isMissing(k, j) ? 0 : 2) : r.states[k * kJoints + j];
            if (absent[j]) {
                std::snprintf(buf, sizeof buf, ",,,,0");
            } else if (r.isMissing(k, j) || !p.allFinite()) {
                std::snprintf(buf, sizeof buf, ",0.0000,0.0000,0.0000,%d", state);
            } else {
                std::snprintf(buf, sizeof buf, ",%.4f,%.4f,%.4f,%d", p.x(), p.y(), p.z(), state);
            }
            out += buf;
            if (hasQ[j]) {
                const Eigen::Vector4d& q = r.orientations[k * kJoints + j];
                if (q.allFinite()) {
                    std::snprintf(buf, sizeof buf, ",%.4f,%.4f,%.4f,%.4f", q[0], q[1], q[2], q[3]);
                } else {
                    std::snprintf(buf, sizeof buf, ",nan,nan,nan,nan");
                }
                out += buf;
            }
        }
        out += "\n";
    }
    return util::writeFileAtomically(path, out);
}

} // namespace kinframe::io
