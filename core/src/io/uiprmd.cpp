// UI-PRMD (University of Idaho Physical Rehabilitation Movements Data), README "A real cohort".
// Every file: comma-separated decimals, no header, no time column, often gzip-compressed.
// - Kinect positions (66 numbers a row): the SpineBase in cm, then each of the other 21 joints'
//   offset from its parent in the parent's local frame (a BVH-like skeleton);
// - Kinect angles (66): each joint's local rotation in degrees, columns (x, y, z), composed as
//   R = Rz·Rx·Ry; the root's is its global orientation;
// - Vicon positions (117): the 39 Plug-in Gait markers, mm.
// Forward kinematics: R_j = R_parent·R_local, P_j = P_parent + R_parent·offset_j. The world of
// the file is the Kinect camera space turned 180° about y: camera = diag(−1, 1, −1) · file.
// All of this was checked on the files (tests/unit/test_io_uiprmd.cpp).

#include "kinframe/io/recording.h"

#include "kinframe/io/motion.h"
#include "kinframe/io/text.h"
#include "read_text.h"

#include <Eigen/Geometry>

#include <array>
#include <cmath>
#include <filesystem>
#include <limits>

namespace kinframe::io {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr size_t kUiJoints = 22;
constexpr size_t kKinectFields = 3 * kUiJoints; // 66
constexpr size_t kViconMarkers = 39;
constexpr size_t kViconFields = 3 * kViconMarkers; // 117

// The dataset's 22 points: parent (0-based, −1 for the root) and the SDK joint each is (−1 for
// the three points the SDK does not have: below SpineShoulder and the two collars).
struct UiJoint {
    int parent;
    int sdk;
};
constexpr std::array<UiJoint, kUiJoints> kUiSkeleton = {{
    {-1, 0},  // 1 SpineBase
    {0, 1},   // 2 SpineMid
    {1, -1},  // 3 a point just below SpineShoulder
    {2, 20},  // 4 SpineShoulder
    {3, 2},   // 5 Neck
    {4, 3},   // 6 Head
    {3, -1},  // 7 left collar
    {6, 4},   // 8 ShoulderLeft
    {7, 5},   // 9 ElbowLeft
    {8, 6},   // 10 WristLeft
    {3, -1},  // 11 right collar
    {10, 8},  // 12 ShoulderRight
    {11, 9},  // 13 ElbowRight
    {12, 10}, // 14 WristRight
    {0, 12},  // 15 HipLeft
    {14, 13}, // 16 KneeLeft
    {15, 14}, // 17 AnkleLeft
    {16, 15}, // 18 FootLeft
    {0, 16},  // 19 HipRight
    {18, 17}, // 20 KneeRight
    {19, 18}, // 21 AnkleRight
    {20, 19}, // 22 FootRight
}};

const std::vector<std::string>& getViconLabels() {
    static const std::vector<std::string> labels = {
        "LFHD", "RFHD", "LBHD", "RBHD", "C7",   "T10",  "CLAV", "STRN", "RBAK", "LSHO",
        "LUPA", "LELB", "LFRM", "LWRA", "LWRB", "LFIN", "RSHO", "RUPA", "RELB", "RFRM",
        "RWRA", "RWRB", "RFIN", "LASI", "RASI", "LPSI", "RPSI", "LTHI", "LKNE", "LTIB",
        "LANK", "LHEE", "LTOE", "RTHI", "RKNE", "RTIB", "RANK", "RHEE", "RTOE"};
    return labels;
}

// The file world to camera space: 180° about y.
const Mat3& getFileToCamera() {
    static const Mat3 c = Vec3(-1.0, 1.0, -1.0).asDiagonal();
    return c;
}

// The local rotation of angles (x, y, z) in degrees: Rz·Rx·Ry.
Mat3 makeLocalRotation(const double* deg) {
    const double k = M_PI / 180.0;
    return (Eigen::AngleAxisd(deg[2] * k, Vec3::UnitZ()) *
            Eigen::AngleAxisd(deg[0] * k, Vec3::UnitX()) *
            Eigen::AngleAxisd(deg[1] * k, Vec3::UnitY()))
        .toRotationMatrix();
}

// One row of exactly n numbers (NaN only where allowNan: a marker's gap), or an error at the
// field that is not one.
Status parseRow(const LineReader& in, std::string_view line, std::vector<std::string_view>& f,
                size_t n, double* out, const std::string& what, const char* field, bool allowNan) {
    splitFields(line, ',', f);
    if (f.size() != n) {
        return in.makeErrorAt(columnOf(line, f, f.size() > n ? n : f.size() - 1),
                              std::to_string(n) + " comma-separated numbers (" + what + ")",
                              std::to_string(f.size()) + " fields");
    }
    for (size_t i = 0; i < n; ++i) {
        if (!parseDouble(f[i], out[i]) || std::isinf(out[i]) || (!allowNan && std::isnan(out[i]))) {
            return in.makeErrorAt(columnOf(line, f, i), field, quote(f[i]));
        }
    }
    return Ok{};
}

// Every data row of a file (blank lines skipped) as n numbers each.
Result<std::vector<double>> readRows(LineReader& in, size_t n, const std::string& what,
                                     const char* field, bool allowNan, int* firstLine) {
    std::vector<double> values;
    std::vector<std::string_view> f;
    std::string_view line;
    std::vector<double> row(n);
    while (in.next(line)) {
        if (trim(line).empty()) {
            continue;
        }
        if (values.empty() && firstLine != nullptr) {
            *firstLine = in.lineNumber();
        }
        if (auto st = parseRow(in, line, f, n, row.data(), what, field, allowNan); !st) {
            return st.error();
        }
        values.insert(values.end(), row.begin(), row.end());
    }
    if (values.empty()) {
        return makeError("no data rows", in.name());
    }
    return values;
}

bool endsWith(const std::string& s, const std::string& tail) {
    return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

// The file name's stem kind: "positions" or "angles" (before .txt[.gz]), "" otherwise.
std::string kindOf(const std::string& path) {
    const std::string name = std::filesystem::path(path).filename().string();
    for (const char* kind : {"positions", "angles"}) {
        for (const char* ext : {".txt.gz", ".txt", ".gz"}) {
            if (endsWith(name, std::string("_") + kind + ext)) {
                return kind;
            }
        }
    }
    return "";
}

// Whether a first row is the positions file of a Kinect pair: joint 2's offset (SpineMid from
// SpineBase) runs along the local y axis (x and z zero to the file's precision).
bool looksLikeKinectPositions(const double* row) {
    return std::abs(row[3]) < 0.01 && std::abs(row[5]) < 0.01 && std::abs(row[4]) > 1.0;
}

Result<std::string> readText(const std::string& path) {
    return readMaybeGzip(path);
}

} // namespace

std::string sniffUiPrmd(std::string_view firstRow) {
    if (!firstRow.empty() && firstRow.back() == '\r') {
        firstRow.remove_suffix(1);
    }
    std::vector<std::string_view> f;
    splitFields(firstRow, ',', f);
    if (f.size() != kKinectFields && f.size() != kViconFields) {
        return "";
    }
    std::vector<double> v(f.size());
    for (size_t i = 0; i < f.size(); ++i) {
        // Every field a decimal with a point: what tells these rows from KinectReader's, whose
        // first field is an integer tick count.
        if (f[i].find('.') == std::string_view::npos || !parseDouble(f[i], v[i])) {
            return "";
        }
    }
    if (f.size() == kKinectFields) {
        return "uiprmd-kinect";
    }
    double largest = 0.0;
    for (double x : v) {
        largest = std::max(largest, std::abs(x));
    }
    // Marker coordinates in mm reach beyond a metre; the angles file's degrees stay within 360.
    return largest > 400.0 ? "uiprmd-vicon" : "uiprmd-vicon-angles";
}

std::string findUiPrmdPartner(const std::string& path) {
    namespace fs = std::filesystem;
    const std::string kind = kindOf(path);
    if (kind.empty()) {
        return "";
    }
    const std::string other = kind == "positions" ? "angles" : "positions";
    const fs::path p(path);
    std::string name = p.filename().string();
    name.replace(name.rfind("_" + kind), kind.size() + 1, "_" + other);
    // …/Positions/x_positions.txt.gz ↔ …/Angles/x_angles.txt.gz, or side by side.
    const std::string dir = p.parent_path().filename().string();
    const std::string otherDir = other == "angles" ? "Angles" : "Positions";
    std::vector<fs::path> candidates;
    if (dir == "Positions" || dir == "Angles") {
        candidates.push_back(p.parent_path().parent_path() / otherDir / name);
    }
    candidates.push_back(p.parent_path() / name);
    for (const auto& c : candidates) {
        std::error_code ec;
        if (fs::is_regular_file(c, ec)) {
            return c.string();
        }
    }
    return "";
}

namespace {
Result<Recording> parseKinectPair(std::string_view positions, std::string_view angles,
                                  const std::string& name, const std::string& anglesName) {
    LineReader pin = LineReader::fromMemory(positions, name);
    int firstLine = 0;
    // A Kinect offset or angle cannot be missing: a NaN would cut every joint after it.
    auto pos = readRows(pin, kKinectFields, "22 joints × x y z", "a coordinate (an offset in cm)",
                        false, &firstLine);
    if (!pos) {
        return pos.error();
    }
    LineReader ain = LineReader::fromMemory(angles, anglesName.empty() ? name : anglesName);
    auto ang =
        readRows(ain, kKinectFields, "22 joints × 3 angles", "an angle in degrees", false, nullptr);
    if (!ang) {
        return ang.error();
    }
    const size_t frames = pos->size() / kKinectFields;
    if (ang->size() / kKinectFields != frames) {
        Error e;
        e.file = name;
        e.expected =
            "an angles partner with as many rows as the positions (" + std::to_string(frames) + ")";
        e.found = std::to_string(ang->size() / kKinectFields) + " rows";
        return e;
    }
    if (!looksLikeKinectPositions(pos->data())) {
        Error e;
        e.file = name;
        e.line = firstLine;
        e.expected = "a UI-PRMD Kinect positions row (SpineMid's offset along its parent's y)";
        e.found = "another row of 66 numbers (an angles file given as positions?)";
        return e;
    }
    Recording r;
    r.format = "uiprmd-kinect";
    r.file = name;
    r.labels = getKinectJointNames();
    r.rateHz = 30.0;
    r.firstDataLine = firstLine;
    const size_t J = r.labels.size();
    r.samples.assign(frames * J, Vec3::Constant(kNaN));
    r.missing.assign(frames * J, 1);
    r.orientations.assign(frames * J, Eigen::Vector4d::Constant(kNaN));
    const Mat3& C = getFileToCamera();
    std::array<Mat3, kUiJoints> R;
    std::array<Vec3, kUiJoints> P;
    for (size_t k = 0; k < frames; ++k) {
        const double* pk = pos->data() + k * kKinectFields;
        const double* ak = ang->data() + k * kKinectFields;
        r.times.push_back(static_cast<double>(k) / r.rateHz);
        for (size_t j = 0; j < kUiJoints; ++j) {
            const int parent = kUiSkeleton[j].parent;
            const Vec3 offset(pk[3 * j], pk[3 * j + 1], pk[3 * j + 2]);
            const Mat3 local = makeLocalRotation(ak + 3 * j);
            if (parent < 0) {
                P[j] = offset;
                R[j] = local;
            } else {
                const auto u = static_cast<size_t>(parent);
                P[j] = P[u] + R[u] * offset;
                R[j] = R[u] * local;
            }
            const int sdk = kUiSkeleton[j].sdk;
            if (sdk < 0) {
                continue;
            }
            const size_t at = k * J + static_cast<size_t>(sdk);
            r.samples[at] = C * P[j] * 0.01; // cm → m, camera space
            r.missing[at] = 0;
            // The SDK's orientation of joint j is that of the bone ending at j: the frame its
            // offset is given in, its parent's (the root's own for the SpineBase).
            const Mat3 bone = C * (parent < 0 ? R[j] : R[static_cast<size_t>(parent)]);
            const Eigen::Quaterniond q(bone);
            r.orientations[at] = Eigen::Vector4d(q.w(), q.x(), q.y(), q.z());
        }
    }
    r.nominalTimes = true;
    r.warnings.push_back("the hands, hand tips and thumbs are not in UI-PRMD files: absent");
    return r;
}
} // namespace

Result<Recording> parseUiPrmdKinect(std::string_view positions, std::string_view angles,
                                    const std::string& name, const std::string& anglesName) {
    return finishRead(parseKinectPair(positions, angles, name, anglesName));
}

Result<Recording> readUiPrmdKinect(const std::string& path) {
    std::string positionsPath = path, anglesPath;
    const std::string partner = findUiPrmdPartner(path);
    if (kindOf(path) == "angles") {
        positionsPath = partner;
        anglesPath = path;
    } else {
        anglesPath = partner;
    }
    if (partner.empty()) {
        Error e;
        e.file = path;
        e.expected = std::string("its UI-PRMD ") +
                     (kindOf(path) == "angles" ? "positions" : "angles") +
                     " partner (…/Positions/NAME_positions.txt.gz with …/Angles/"
                     "NAME_angles.txt.gz, or both side by side)";
        e.found = kindOf(path).empty() ? "a name without _positions or _angles" : "none";
        return e;
    }
    auto positions = readText(positionsPath);
    if (!positions) {
        return positions.error();
    }
    auto angles = readText(anglesPath);
    if (!angles) {
        return angles.error();
    }
    return parseUiPrmdKinect(*positions, *angles, positionsPath, anglesPath);
}

Result<Recording> parseUiPrmdVicon(std::string_view text, const std::string& name) {
    LineReader in = LineReader::fromMemory(text, name);
    int firstLine = 0;
    auto rows = readRows(in, kViconFields, "39 markers × x y z", "a coordinate in mm (nan: a gap)",
                         true, &firstLine);
    if (!rows) {
        return rows.error();
    }
    Recording r;
    r.format = "uiprmd-vicon";
    r.file = name;
    r.labels = getViconLabels();
    r.rateHz = 100.0;
    r.firstDataLine = firstLine;
    const size_t frames = rows->size() / kViconFields;
    for (size_t k = 0; k < frames; ++k) {
        r.times.push_back(static_cast<double>(k) / r.rateHz);
        const double* v = rows->data() + k * kViconFields;
        for (size_t m = 0; m < kViconMarkers; ++m) {
            detail::pushPosition(r, Vec3(v[3 * m], v[3 * m + 1], v[3 * m + 2]) * 1e-3, false);
        }
    }
    r.nominalTimes = true;
    return finishRead(std::move(r));
}

Result<MotionTable> parseUiPrmdViconAngles(std::string_view text, const std::string& name) {
    LineReader in = LineReader::fromMemory(text, name);
    auto rows = readRows(in, kViconFields, "117 Plug-in Gait angle channels",
                         "an angle in degrees (nan: not computed)", true, nullptr);
    if (!rows) {
        return rows.error();
    }
    MotionTable t;
    t.file = name;
    t.name = "UI-PRMD Vicon angles";
    t.inDegrees = true;
    for (size_t c = 0; c < kViconFields; ++c) {
        t.columns.push_back("angle_" + std::to_string(c));
    }
    const size_t frames = rows->size() / kViconFields;
    for (size_t k = 0; k < frames; ++k) {
        t.times.push_back(static_cast<double>(k) / 100.0);
    }
    t.values = std::move(*rows);
    if (t.times.empty()) {
        return makeError("no rows of angles", name);
    }
    return t;
}

Result<MotionTable> readUiPrmdViconAngles(const std::string& path) {
    auto text = readText(path);
    if (!text) {
        return text.error();
    }
    return parseUiPrmdViconAngles(*text, path);
}

Result<Recording> readUiPrmdVicon(const std::string& path) {
    auto text = readText(path);
    if (!text) {
        return text.error();
    }
    return parseUiPrmdVicon(*text, path);
}

} // namespace kinframe::io
