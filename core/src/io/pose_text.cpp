// Whitespace-separated pose text with orientations (FORMATS.md, Additions; README "Readers"):
// - KERAAL Kinect: per line 25 joints × (x y z in m, 4 orientation numbers), no time column;
// - KERAAL Vicon: per line 17 rigid targets × (x y z in mm, 4 orientation numbers), no time;
// - a Kinect v2 SDK text dump: frame index, time in ms, then 25 joints × (state, x y z in m,
//   4 orientation numbers), the states absent on lines recorded with no body tracked.
// The order of the 4 numbers was established from the files themselves (tests/unit/
// test_io_orientations.cpp): KERAAL Kinect w x y z (its documentation says x y z w), KERAAL
// Vicon x y z w, the SDK dump x y z w. Orientations are kept as (w, x, y, z) in memory.

#include "kinframe/io/recording.h"
#include "kinframe/io/text.h"
#include "read_text.h"

#include <Eigen/Geometry>

#include <cmath>
#include <limits>

namespace kinframe::io {

namespace {

using detail::QuaternionOrder;
using detail::toQuaternion;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr size_t kJoints = 25;
constexpr size_t kTargets = 17;

// Parses `count` numbers of fields from `first`; an error at the first that is not one.
Status parseNumbers(const LineReader& in, std::string_view line,
                    const std::vector<std::string_view>& f, size_t first, size_t count, double* out,
                    const char* what) {
    for (size_t i = 0; i < count; ++i) {
        // NaN is a value the formats use for "not tracked"; infinity and text are errors.
        if (!parseDouble(f[first + i], out[i]) || std::isinf(out[i])) {
            return in.makeErrorAt(columnOf(line, f, first + i), what, quote(f[first + i]));
        }
    }
    return Ok{};
}

// Rows of n × 7 numbers (position, 4 orientation numbers), no time column.
Result<Recording> parseFixedRows(LineReader& in, const std::string& format, size_t n,
                                 double toMetres, QuaternionOrder order, double nominalHz,
                                 const std::vector<std::string>& labels, bool asBodies) {
    Recording r;
    r.format = format;
    r.file = in.name();
    r.labels = labels;
    r.rateHz = nominalHz;
    std::string_view line;
    std::vector<std::string_view> f;
    while (in.next(line)) {
        if (trim(line).empty()) {
            continue;
        }
        splitWhitespace(line, f);
        if (f.size() != 7 * n) {
            return in.makeErrorAt(columnOf(line, f, std::min(f.size(), 7 * n)),
                                  std::to_string(7 * n) + " numbers (" + std::to_string(n) +
                                      " × x y z and 4 orientation numbers)",
                                  std::to_string(f.size()) + " fields");
        }
        if (r.times.empty()) {
            r.firstDataLine = in.lineNumber();
        }
        r.times.push_back(static_cast<double>(r.times.size()) / nominalHz);
        for (size_t j = 0; j < n; ++j) {
            double v[7];
            if (auto st = parseNumbers(in, line, f, 7 * j, 3, v, "a coordinate"); !st) {
                return st.error();
            }
            if (auto st = parseNumbers(in, line, f, 7 * j + 3, 4, v + 3, "an orientation number");
                !st) {
                return st.error();
            }
            const Vec3 p = Vec3(v[0], v[1], v[2]) * toMetres;
            const Eigen::Vector4d q = toQuaternion(v + 3, order);
            detail::pushPosition(r, p, false);
            if (asBodies) {
                const bool ok = q.allFinite() && r.missing.back() == 0;
                r.rotations.push_back(
                    ok ? Mat3(Eigen::Quaterniond(q[0], q[1], q[2], q[3]).toRotationMatrix())
                       : Mat3(Mat3::Constant(kNaN)));
            } else {
                r.orientations.push_back(q);
            }
        }
    }
    if (r.times.empty()) {
        return makeError("no data rows", in.name());
    }
    r.nominalTimes = true;
    return r;
}

// The SDK dump: "frame time_ms" then 25 × (state x y z qx qy qz qw), or 25 × 7 numbers without
// the states on lines recorded with no body tracked.
Result<Recording> parseSdkText(LineReader& in) {
    Recording r;
    r.format = "kinect-sdk-text";
    r.file = in.name();
    r.labels = getKinectJointNames();
    r.rateHz = 30.0;
    std::string_view line;
    std::vector<std::string_view> f;
    std::vector<int> lines;
    std::vector<std::string> skipped;
    size_t skippedCount = 0;
    double t0 = kNaN;
    while (in.next(line)) {
        if (trim(line).empty()) {
            continue;
        }
        splitWhitespace(line, f);
        const bool withStates = f.size() == 2 + 8 * kJoints;
        const bool withoutStates = f.size() == 2 + 7 * kJoints;
        if (!withStates && !withoutStates) {
            // A line of another length that holds no joint data (a recorder glitch writes
            // several frame numbers and times in a row, then zeros) is left out and named in a
            // warning; any other line of the wrong length is an error.
            bool noJointData = f.size() > 2;
            for (size_t i = 0; i < f.size() && noJointData; ++i) {
                long long v = 0;
                noJointData = parseInt(f[i], v) && (i < 10 || v == 0);
            }
            if (!noJointData) {
                return in.makeErrorAt(columnOf(line, f, std::min(f.size(), 2 + 7 * kJoints)),
                                      std::to_string(2 + 8 * kJoints) + " or " +
                                          std::to_string(2 + 7 * kJoints) +
                                          " fields (frame, ms, 25 joints)",
                                      std::to_string(f.size()));
            }
            ++skippedCount;
            if (skipped.size() < 5) {
                skipped.push_back("line " + std::to_string(in.lineNumber()) + " (" +
                                  std::to_string(f.size()) + " fields)");
            }
            continue;
        }
        double head[2];
        if (auto st = parseNumbers(in, line, f, 0, 2, head, "a frame number and a time in ms");
            !st) {
            return st.error();
        }
        if (std::isnan(t0)) {
            t0 = head[1];
            r.firstDataLine = in.lineNumber();
        }
        r.times.push_back((head[1] - t0) / 1000.0);
        lines.push_back(in.lineNumber());
        const size_t stride = withStates ? 8 : 7;
        for (size_t j = 0; j < kJoints; ++j) {
            const size_t at = 2 + stride * j;
            int state = 0;
            if (withStates) {
                long long s = 0;
                if (!parseInt(f[at], s) || s < 0 || s > 2) {
                    return in.makeErrorAt(columnOf(line, f, at), "a tracking state 0, 1 or 2",
                                          quote(f[at]));
                }
                state = static_cast<int>(s);
            }
            double v[7];
            const size_t p0 = at + (withStates ? 1 : 0);
            if (auto st = parseNumbers(in, line, f, p0, 3, v, "a coordinate in metres"); !st) {
                return st.error();
            }
            if (auto st = parseNumbers(in, line, f, p0 + 3, 4, v + 3, "an orientation number");
                !st) {
                return st.error();
            }
            detail::pushPosition(r, Vec3(v[0], v[1], v[2]), state == 0);
            r.states.push_back(state);
            r.orientations.push_back(state == 0 ? Eigen::Vector4d(Eigen::Vector4d::Constant(kNaN))
                                                : toQuaternion(v + 3, QuaternionOrder::Xyzw));
        }
    }
    if (r.times.empty()) {
        return makeError("no data rows", in.name());
    }
    if (skippedCount > 0) {
        std::string w = "left out " + std::to_string(skippedCount) + " line(s) of neither " +
                        std::to_string(2 + 8 * kJoints) + " nor " +
                        std::to_string(2 + 7 * kJoints) + " fields: ";
        for (size_t i = 0; i < skipped.size(); ++i) {
            w += (i ? ", " : "") + skipped[i];
        }
        r.warnings.push_back(w);
    }
    if (auto st = dropWildTimestamps(r, lines); !st) {
        return st.error();
    }
    return r;
}

const std::vector<std::string>& keraalTargetNames() {
    // The dataset's documented order (doc/readme_files_format.txt of its repository).
    static const std::vector<std::string> names = {
        "right_forearm", "left_forearm", "right_arm",      "left_arm",      "chest",
        "right_thigh",   "left_thigh",   "right_shoulder", "left_shoulder", "right_hand",
        "left_hand",     "right_foot",   "left_foot",      "hips",          "head",
        "right_tibia",   "left_tibia"};
    return names;
}

Result<Recording> parseKeraalKinectIn(LineReader& in) {
    return parseFixedRows(in, "keraal-kinect", kJoints, 1.0, QuaternionOrder::Wxyz, 30.0,
                          getKinectJointNames(), false);
}
Result<Recording> parseKeraalViconIn(LineReader& in) {
    return parseFixedRows(in, "keraal-vicon", kTargets, 0.001, QuaternionOrder::Xyzw, 60.0,
                          keraalTargetNames(), true);
}

} // namespace

Result<Recording> readKeraalKinect(const std::string& path) {
    return detail::readTextFile(path, parseKeraalKinectIn);
}
Result<Recording> parseKeraalKinect(std::string_view text, const std::string& name) {
    LineReader in = LineReader::fromMemory(text, name);
    return finishRead(parseKeraalKinectIn(in));
}
Result<Recording> readKeraalVicon(const std::string& path) {
    return detail::readTextFile(path, parseKeraalViconIn);
}
Result<Recording> parseKeraalVicon(std::string_view text, const std::string& name) {
    LineReader in = LineReader::fromMemory(text, name);
    return finishRead(parseKeraalViconIn(in));
}
Result<Recording> readKinectSdkText(const std::string& path) {
    return detail::readTextFile(path, parseSdkText);
}
Result<Recording> parseKinectSdkText(std::string_view text, const std::string& name) {
    LineReader in = LineReader::fromMemory(text, name);
    return finishRead(parseSdkText(in));
}

} // namespace kinframe::io
