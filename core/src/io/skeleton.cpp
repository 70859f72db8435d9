#include "kinframe/io/skeleton.h"

#include "resource_folder.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <filesystem>

namespace kinframe::io {

namespace {

using nlohmann::json;

// Lower case, without separators and a "Subject:" prefix: "LEFT_SHOULDER", "left shoulder" and
// "Sub01:LEFT_SHOULDER" compare equal; "LShoulder" does not (aliases cover such spellings), nor
// does a marker such as "L.Shoulder".
std::string normaliseLabel(const std::string& label) {
    std::string_view v = label;
    if (const auto colon = v.rfind(':'); colon != std::string_view::npos) {
        v.remove_prefix(colon + 1);
    }
    std::string out;
    out.reserve(v.size());
    for (char c : v) {
        if (c == '_' || c == ' ' || c == '-') {
            continue;
        }
        out += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    }
    return out;
}

Result<Mat3> readAxes(const json& axes, const std::string& where, const std::string& path) {
    if (!axes.is_array() || axes.size() != 3) {
        return makeError(where + ": axes must list three signed axes", path);
    }
    Mat3 A = Mat3::Zero();
    for (size_t c = 0; c < 3; ++c) {
        if (!axes[c].is_string()) {
            return makeError(where + ": axes entries are strings such as \"-x\"", path);
        }
        const std::string a = axes[c].get<std::string>();
        const bool neg = !a.empty() && a[0] == '-';
        const std::string n = neg ? a.substr(1) : a;
        if (n != "x" && n != "y" && n != "z") {
            return makeError(where + ": axes entry \"" + a + "\" is not x, y or z with a sign",
                             path);
        }
        A(n[0] - 'x', static_cast<long>(c)) = neg ? -1.0 : 1.0;
    }
    if (std::abs(A.determinant() - 1.0) > 1e-9) {
        return makeError(where + ": axes must form a right-handed frame", path);
    }
    return A;
}

Result<Skeleton> parseSkeleton(const json& j, const std::string& path) {
    Skeleton s;
    if (j.value("format", "") != "kinframe-skeleton") {
        return makeError("\"format\" must be \"kinframe-skeleton\"", path);
    }
    s.id = j.at("id").get<std::string>();
    s.name = j.at("name").get<std::string>();
    s.about = j.value("about", "");
    s.orientations = j.value("orientations", false);
    s.boneAxis = j.value("bone_axis", "");
    if (j.contains("devices")) {
        s.devices = j.at("devices").get<std::vector<std::string>>();
    }
    const json& joints = j.at("joints");
    std::vector<std::string> parentNames;
    for (const json& e : joints) {
        if (!e.is_array() || e.size() != 2) {
            return makeError("joints: each entry is [name, parent] (\"\" for a root)", path);
        }
        s.joints.push_back(e[0].get<std::string>());
        parentNames.push_back(e[1].get<std::string>());
    }
    s.aliases.resize(s.joints.size());
    for (size_t i = 0; i < s.joints.size(); ++i) {
        if (std::count(s.joints.begin(), s.joints.end(), s.joints[i]) > 1) {
            return makeError("joints: \"" + s.joints[i] + "\" is listed twice", path);
        }
    }
    auto indexOf = [&](const std::string& n) -> int {
        const auto it = std::find(s.joints.begin(), s.joints.end(), n);
        return it == s.joints.end() ? -1 : static_cast<int>(it - s.joints.begin());
    };
    for (const std::string& p : parentNames) {
        const int i = p.empty() ? -1 : indexOf(p);
        if (!p.empty() && i < 0) {
            return makeError("joints: unknown parent \"" + p + "\"", path);
        }
        s.parents.push_back(i);
    }
    if (j.contains("aliases")) {
        for (const auto& [name, list] : j.at("aliases").items()) {
            const int i = indexOf(name);
            if (i < 0) {
                return makeError("aliases: unknown joint \"" + name + "\"", path);
            }
            s.aliases[static_cast<size_t>(i)] = list.get<std::vector<std::string>>();
        }
    }
    for (size_t i = 0; i < s.joints.size(); ++i) {
        s.keys.emplace_back(1, normaliseLabel(s.joints[i]));
        for (const std::string& alias : s.aliases[i]) {
            s.keys.back().push_back(normaliseLabel(alias));
        }
    }
    const std::vector<std::string>& v2 = getKinectJointNames();
    const json map = j.at("kinect_v2");
    for (const auto& [name, src] : map.items()) {
        const auto it = std::find(v2.begin(), v2.end(), name);
        if (it == v2.end()) {
            return makeError("kinect_v2: \"" + name + "\" is not a Kinect v2 joint", path);
        }
        KinectV2Source& k = s.kinect[static_cast<size_t>(it - v2.begin())];
        const std::string where = "kinect_v2." + name;
        if (src.contains("joint")) {
            k.kind = KinectV2Source::Kind::Joint;
            k.inputs = {indexOf(src.at("joint").get<std::string>())};
        } else if (src.contains("mean")) {
            k.kind = KinectV2Source::Kind::Mean;
            for (const json& in : src.at("mean")) {
                k.inputs.push_back(indexOf(in.get<std::string>()));
            }
            if (k.inputs.size() < 2) {
                return makeError(where + ": a mean needs two joints or more", path);
            }
        } else if (src.contains("absent")) {
            k.reason = src.at("absent").get<std::string>();
        } else {
            return makeError(where + ": expected \"joint\", \"mean\" or \"absent\"", path);
        }
        if (std::count(k.inputs.begin(), k.inputs.end(), -1) > 0) {
            return makeError(where + ": names a joint the skeleton does not list", path);
        }
        k.note = src.value("note", "");
        if (src.contains("orientation")) {
            if (!s.orientations) {
                return makeError(where + ": an orientation on a tracker without orientations",
                                 path);
            }
            const json& o = src.at("orientation");
            k.orientation = indexOf(o.at("joint").get<std::string>());
            if (k.orientation < 0) {
                return makeError(where + ".orientation: unknown joint", path);
            }
            auto A = readAxes(o.at("axes"), where + ".orientation", path);
            if (!A) {
                return A.error();
            }
            k.axes = *A;
        }
    }
    // The identity skeleton (the Kinect v2 itself) lists no map: every joint is its own.
    if (map.empty()) {
        for (size_t i = 0; i < 25; ++i) {
            const int own = indexOf(v2[i]);
            if (own < 0) {
                return makeError("kinect_v2 is empty, so the joints must be the Kinect v2's", path);
            }
            s.kinect[i].kind = KinectV2Source::Kind::Joint;
            s.kinect[i].inputs = {own};
            s.kinect[i].orientation = s.orientations ? own : -1;
        }
    }
    for (auto& k : s.kinect) {
        if (k.kind == KinectV2Source::Kind::Absent && k.reason.empty()) {
            k.reason = s.name + " has no such joint";
        }
    }
    return s;
}

} // namespace

std::optional<int> Skeleton::findJoint(const std::string& label) const {
    const std::string n = normaliseLabel(label);
    for (size_t i = 0; i < keys.size(); ++i) {
        if (std::find(keys[i].begin(), keys[i].end(), n) != keys[i].end()) {
            return static_cast<int>(i);
        }
    }
    return std::nullopt;
}

Result<Skeleton> loadSkeleton(const std::string& path) {
    return detail::loadJsonFile(path, "skeleton file", parseSkeleton);
}

std::string getDefaultSkeletonsDir() {
    return std::string(KINFRAME_RESOURCES_DIR) + "/skeletons";
}

Result<const std::vector<Skeleton>*> getSkeletons() {
    return detail::getResourceFolder<Skeleton>(getDefaultSkeletonsDir(), loadSkeleton);
}

Result<const Skeleton*> findSkeleton(const std::string& id) {
    auto all = getSkeletons();
    if (!all) {
        return all.error();
    }
    std::string known;
    for (const Skeleton& s : **all) {
        if (s.id == id) {
            return &s;
        }
        known += (known.empty() ? "" : ", ") + s.id;
    }
    Error e;
    e.expected = "a tracker id (" + known + ")";
    e.found = "\"" + id + "\"";
    return e;
}

std::string TrackerMatch::describe() const {
    std::string s =
        id + " (" + std::to_string(matched) + " of its " + std::to_string(joints) + " joints";
    if (!alsoMatches.empty()) {
        s += "; as many labels match ";
        for (size_t i = 0; i < alsoMatches.size(); ++i) {
            s += (i > 0 ? ", " : "") + alsoMatches[i];
        }
        s += ": the most specific set wins, a session's \"tracker\" decides";
    }
    return s + ")";
}

std::optional<TrackerMatch> recogniseTracker(const std::vector<std::string>& labels) {
    auto all = getSkeletons();
    if (!all) {
        return std::nullopt;
    }
    std::vector<TrackerMatch> candidates;
    for (const Skeleton& s : **all) {
        std::vector<bool> seen(s.joints.size(), false);
        for (const std::string& l : labels) {
            if (const auto i = s.findJoint(l)) {
                seen[static_cast<size_t>(*i)] = true;
            }
        }
        const auto matched = static_cast<size_t>(std::count(seen.begin(), seen.end(), true));
        if (matched >= 6 && 4 * matched >= 3 * s.joints.size()) {
            candidates.push_back({s.id, matched, s.joints.size(), {}});
        }
    }
    if (candidates.empty()) {
        return std::nullopt;
    }
    std::sort(candidates.begin(), candidates.end(), [](const auto& a, const auto& b) {
        return a.matched != b.matched ? a.matched > b.matched : a.joints < b.joints;
    });
    TrackerMatch best = candidates.front();
    for (size_t i = 1; i < candidates.size(); ++i) {
        if (candidates[i].matched == best.matched) {
            best.alsoMatches.push_back(candidates[i].id);
        }
    }
    return best;
}

Result<Recording> mapToKinectV2(const Recording& r, const Skeleton& s) {
    // Where each of the skeleton's joints is among the recording's labels.
    std::vector<int> column(s.joints.size(), -1);
    for (size_t l = 0; l < r.labels.size(); ++l) {
        if (const auto i = s.findJoint(r.labels[l]); i && column[static_cast<size_t>(*i)] < 0) {
            column[static_cast<size_t>(*i)] = static_cast<int>(l);
        }
    }
    Recording out;
    out.format = r.format;
    out.file = r.file;
    out.labels = getKinectJointNames();
    out.rateHz = r.rateHz;
    out.firstFrame = r.firstFrame;
    out.times = r.times;
    out.events = r.events;
    out.warnings = r.warnings;
    out.sensor = r.sensor;
    out.nominalTimes = r.nominalTimes;
    out.firstDataLine = r.firstDataLine;
    out.tracker = s.id;
    out.trackerMatch = r.trackerMatch;
    out.trackerNotes = r.trackerNotes;
    const size_t n = r.frameCount();
    const size_t m = r.labelCount();
    out.samples.assign(n * 25, Vec3::Constant(NAN));
    out.missing.assign(n * 25, 1);
    const bool states = !r.states.empty();
    if (states) {
        out.states.assign(n * 25, 0);
    }
    const bool orient = s.orientations && r.hasOrientations();
    if (orient) {
        out.orientations.assign(n * 25, Eigen::Vector4d::Constant(NAN));
    }
    const std::vector<std::string>& v2 = getKinectJointNames();
    std::string absent;
    size_t found = 0;
    for (size_t j = 0; j < 25; ++j) {
        const KinectV2Source& src = s.kinect[j];
        std::vector<int> cols;
        for (int in : src.inputs) {
            cols.push_back(column[static_cast<size_t>(in)]);
        }
        const bool have = src.kind != KinectV2Source::Kind::Absent && !cols.empty() &&
                          std::count(cols.begin(), cols.end(), -1) == 0;
        if (!have) {
            if (src.kind == KinectV2Source::Kind::Absent) {
                absent += (absent.empty() ? "" : "; ") + v2[j] + " (" + src.reason + ")";
            } else {
                absent += (absent.empty() ? "" : "; ") + v2[j] + " (not in the file)";
            }
            continue;
        }
        ++found;
        if (!src.note.empty()) {
            out.trackerNotes.push_back(s.name + " skeleton: " + v2[j] + " is " + src.note);
        }
        for (size_t k = 0; k < n; ++k) {
            Vec3 sum = Vec3::Zero();
            bool miss = false;
            int state = 2;
            for (int c : cols) {
                const size_t at = k * m + static_cast<size_t>(c);
                miss = miss || r.missing[at] != 0 || !r.samples[at].allFinite();
                sum += r.samples[at];
                if (states) {
                    state = std::min(state, r.states[at]);
                }
            }
            const size_t to = k * 25 + j;
            if (!miss) {
                out.samples[to] = sum / static_cast<double>(cols.size());
                out.missing[to] = 0;
            }
            if (states) {
                out.states[to] = miss ? 0 : state;
            }
        }
        const int oc = src.orientation < 0 ? -1 : column[static_cast<size_t>(src.orientation)];
        if (orient && oc >= 0) {
            for (size_t k = 0; k < n; ++k) {
                const Eigen::Vector4d& q = r.orientations[k * m + static_cast<size_t>(oc)];
                if (!q.allFinite() || q.norm() < 1e-9) {
                    continue;
                }
                const Mat3 R =
                    Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix() *
                    src.axes;
                const Eigen::Quaterniond e(R);
                out.orientations[k * 25 + j] = Eigen::Vector4d(e.w(), e.x(), e.y(), e.z());
            }
        }
    }
    if (found == 0) {
        Error e;
        e.file = r.file;
        e.expected = "joints of the " + s.name + " skeleton (" + s.id + ")";
        e.found = "none of them among " + std::to_string(m) + " labels";
        return e;
    }
    if (!absent.empty()) {
        out.trackerNotes.push_back(s.name + " skeleton: absent " + absent);
    }
    return out;
}

} // namespace kinframe::io

namespace kinframe::io {

Status convertToKinectV2(Recording& r, const std::string& sessionTracker) {
    if (r.imagePlane) {
        Error e;
        e.file = r.file;
        e.expected = "3D joints or keypoints";
        e.found = "2D image keypoints in pixels (triangulate the cameras first, e.g. with "
                  "Pose2Sim, and give KinFrame its TRC)";
        return e;
    }
    if (r.labels == getKinectJointNames()) {
        if (r.tracker.empty()) {
            r.tracker = "kinect_v2";
        }
        return Ok{};
    }
    const std::string id =
        !sessionTracker.empty() && sessionTracker != "kinect_v2" ? sessionTracker : r.tracker;
    if (id.empty()) {
        Error e;
        e.file = r.file;
        e.expected = "the joints of a known tracker (resources/skeletons) or the session's "
                     "\"tracker\"";
        e.found = std::to_string(r.labelCount()) + " labels of none (first: " +
                  (r.labels.empty() ? std::string("none") : r.labels.front()) + ")";
        return e;
    }
    auto s = findSkeleton(id);
    if (!s) {
        Error e = s.error();
        e.file = r.file;
        return e;
    }
    auto mapped = mapToKinectV2(r, **s);
    if (!mapped) {
        return mapped.error();
    }
    r = std::move(*mapped);
    return Ok{};
}

} // namespace kinframe::io

namespace kinframe::io {

std::string getTrackerDeviceName(const std::string& trackerId) {
    auto s = findSkeleton(trackerId);
    return s ? (*s)->name : std::string("Kinect");
}

} // namespace kinframe::io
