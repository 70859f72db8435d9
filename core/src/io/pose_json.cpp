// Markerless skeletons in JSON (FORMATS: "Azure Kinect JSON", "MediaPipe JSON"):
// - the Azure Kinect Body Tracking SDK's offline_processor output: "joint_names", then
//   "frames": [{"timestamp_usec", "bodies": [{"body_id", "joint_positions": [[x, y, z] mm × 32],
//   "joint_orientations": [[w, x, y, z] × 32]}]}], camera frame;
// - MediaPipe Pose world landmarks as KinFrame defines the file (MediaPipe writes none):
//   {"frames": [{"time_s", "world_landmarks": [{"x", "y", "z", "visibility"} × 33]}]}, metres;
// - OpenPose's per-image JSON (2D keypoints in pixels: named, never processed).

#include "kinframe/io/recording.h"
#include "kinframe/io/skeleton.h"
#include "kinframe/io/text.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>

namespace kinframe::io {

namespace {

using nlohmann::json;

// The joints of a tracker in its own index order: its skeleton file's (resources/skeletons).
Result<std::vector<std::string>> trackerJoints(const std::string& id, const std::string& name) {
    auto s = findSkeleton(id);
    if (!s) {
        Error e = s.error();
        e.file = name;
        return e;
    }
    return (*s)->joints;
}

// The 1-based line and column of a byte offset.
Error errorAt(std::string_view text, size_t offset, const std::string& name, std::string expected,
              std::string found) {
    Error e;
    e.file = name;
    e.line = 1;
    e.column = 1;
    for (size_t i = 0; i < std::min(offset, text.size()); ++i) {
        if (text[i] == '\n') {
            ++e.line;
            e.column = 1;
        } else {
            ++e.column;
        }
    }
    e.expected = std::move(expected);
    e.found = std::move(found);
    return e;
}

Result<json> parseJson(std::string_view text, const std::string& name) {
    try {
        return json::parse(text.begin(), text.end());
    } catch (const json::parse_error& e) {
        return errorAt(text, e.byte > 0 ? e.byte - 1 : 0, name, "valid JSON",
                       std::string(e.what()).substr(0, 160));
    } catch (const json::exception& e) { // a number out of range
        return errorAt(text, 0, name, "valid JSON numbers", std::string(e.what()).substr(0, 160));
    }
}

// A finite number at a JSON value, or an error naming what it is.
bool number(const json& v, double& out) {
    if (!v.is_number()) {
        return false;
    }
    out = v.get<double>();
    return std::isfinite(out);
}

Error badField(const std::string& name, const std::string& where, const std::string& expected) {
    Error e;
    e.file = name;
    e.expected = where + ": " + expected;
    e.found = "something else";
    return e;
}

void finishTimes(Recording& r, std::vector<double>& t, const std::string& name, Status& st) {
    for (size_t k = 1; k < t.size(); ++k) {
        if (!(t[k] > t[k - 1])) {
            st = badField(name, "frame " + std::to_string(k), "a time after the previous frame's");
            return;
        }
    }
    r.times = std::move(t);
    if (r.times.size() > 1) {
        r.rateHz = static_cast<double>(r.times.size() - 1) / (r.times.back() - r.times.front());
    }
}

Result<Recording> parseAzure(const json& j, const std::string& name) {
    Recording r;
    r.format = "azure-kinect-json";
    r.file = name;
    auto joints = trackerJoints("azure_kinect", name);
    if (!joints) {
        return joints.error();
    }
    r.labels = std::move(*joints);
    if (j.contains("joint_names")) {
        const json& names = j.at("joint_names");
        if (!names.is_array() || names.size() != r.labels.size()) {
            return badField(name, "joint_names",
                            "the " + std::to_string(r.labels.size()) + " Azure Kinect joint names");
        }
        for (size_t i = 0; i < r.labels.size(); ++i) {
            if (!names[i].is_string()) {
                return badField(name, "joint_names", "strings");
            }
            r.labels[i] = names[i].get<std::string>();
        }
    }
    const json& frames = j.at("frames");
    if (!frames.is_array()) {
        return badField(name, "frames", "an array of frames");
    }
    const size_t J = r.labels.size();
    std::vector<double> times;
    long long bodyId = -1;
    size_t otherBodies = 0;
    for (size_t k = 0; k < frames.size(); ++k) {
        const json& f = frames[k];
        const std::string where = "frames[" + std::to_string(k) + "]";
        double t = 0;
        if (!f.is_object() || !f.contains("timestamp_usec") || !number(f["timestamp_usec"], t)) {
            return badField(name, where, "an object with a numeric timestamp_usec");
        }
        const json empty = json::array();
        const json& bodies = f.contains("bodies") ? f["bodies"] : empty;
        if (!bodies.is_array()) {
            return badField(name, where + ".bodies", "an array");
        }
        const json* body = nullptr;
        for (const json& b : bodies) {
            if (!b.is_object()) {
                return badField(name, where + ".bodies", "objects");
            }
            const long long id = b.contains("body_id") && b["body_id"].is_number_integer()
                                     ? b["body_id"].get<long long>()
                                     : 0;
            if (bodyId < 0) {
                bodyId = id;
            }
            if (id == bodyId && body == nullptr) {
                body = &b;
            } else {
                ++otherBodies;
            }
        }
        times.push_back(t * 1e-6);
        for (size_t i = 0; i < J; ++i) {
            Vec3 p = Vec3::Constant(NAN);
            Eigen::Vector4d q = Eigen::Vector4d::Constant(NAN);
            if (body != nullptr) {
                const json& pos =
                    body->contains("joint_positions") ? (*body)["joint_positions"] : empty;
                if (!pos.is_array() || pos.size() != J) {
                    return badField(name, where + ".joint_positions",
                                    std::to_string(J) + " [x, y, z] triples");
                }
                const json& v = pos[i];
                if (!v.is_array() || v.size() != 3 || !number(v[0], p.x()) ||
                    !number(v[1], p.y()) || !number(v[2], p.z())) {
                    return badField(name, where + ".joint_positions", "[x, y, z] numbers (mm)");
                }
                p *= 1e-3;
                if (body->contains("joint_orientations")) {
                    const json& ori = (*body)["joint_orientations"];
                    if (!ori.is_array() || ori.size() != J || !ori[i].is_array() ||
                        ori[i].size() != 4) {
                        return badField(name, where + ".joint_orientations",
                                        std::to_string(J) + " [w, x, y, z] quaternions");
                    }
                    for (int c = 0; c < 4; ++c) {
                        if (!number(ori[i][static_cast<size_t>(c)], q[c])) {
                            return badField(name, where + ".joint_orientations", "numbers");
                        }
                    }
                    q = q.norm() > 0.5 && q.norm() < 1.5 ? Eigen::Vector4d(q.normalized())
                                                         : Eigen::Vector4d::Constant(NAN);
                }
            }
            r.samples.push_back(p);
            r.missing.push_back(p.allFinite() ? 0 : 1);
            r.orientations.push_back(q);
        }
    }
    if (times.empty()) {
        return badField(name, "frames", "at least one frame");
    }
    if (otherBodies > 0) {
        r.warnings.push_back(std::to_string(otherBodies) +
                             " other bodies' skeletons dropped (body_id " + std::to_string(bodyId) +
                             " kept)");
    }
    Status st = Ok{};
    finishTimes(r, times, name, st);
    if (!st) {
        return st.error();
    }
    bool anyOrientation = false;
    for (const auto& q : r.orientations) {
        anyOrientation = anyOrientation || q.allFinite();
    }
    if (!anyOrientation) {
        r.orientations.clear();
    }
    r.tracker = "azure_kinect";
    return r;
}

Result<Recording> parseMediaPipe(const json& j, const std::string& name) {
    Recording r;
    r.format = "mediapipe-json";
    r.file = name;
    auto joints = trackerJoints("blazepose33", name);
    if (!joints) {
        return joints.error();
    }
    r.labels = std::move(*joints);
    const size_t J = r.labels.size();
    const json& frames = j.at("frames");
    if (!frames.is_array()) {
        return badField(name, "frames", "an array of frames");
    }
    std::vector<double> times;
    for (size_t k = 0; k < frames.size(); ++k) {
        const json& f = frames[k];
        const std::string where = "frames[" + std::to_string(k) + "]";
        double t = 0;
        if (!f.is_object() || !f.contains("time_s") || !number(f["time_s"], t)) {
            return badField(name, where, "an object with a numeric time_s");
        }
        times.push_back(t);
        const json none = json::array();
        const json& lm = f.contains("world_landmarks") ? f["world_landmarks"] : none;
        if (!lm.is_array() || (!lm.empty() && lm.size() != J)) {
            return badField(name, where + ".world_landmarks",
                            std::to_string(J) + " landmarks (or none where no body was found)");
        }
        for (size_t i = 0; i < J; ++i) {
            Vec3 p = Vec3::Constant(NAN);
            int state = 0;
            if (!lm.empty()) {
                const json& l = lm[i];
                if (!l.is_object() || !l.contains("x") || !l.contains("y") || !l.contains("z") ||
                    !number(l["x"], p.x()) || !number(l["y"], p.y()) || !number(l["z"], p.z())) {
                    return badField(name, where + ".world_landmarks[" + std::to_string(i) + "]",
                                    "numeric x, y and z (m)");
                }
                double vis = 1.0;
                if (l.contains("visibility") && !number(l["visibility"], vis)) {
                    return badField(name, where + ".world_landmarks[" + std::to_string(i) + "]",
                                    "a numeric visibility");
                }
                state = vis >= 0.5 ? 2 : (vis > 0 ? 1 : 0);
            }
            r.samples.push_back(p);
            r.missing.push_back(p.allFinite() ? 0 : 1);
            r.states.push_back(state);
        }
    }
    if (times.empty()) {
        return badField(name, "frames", "at least one frame");
    }
    Status st = Ok{};
    finishTimes(r, times, name, st);
    if (!st) {
        return st.error();
    }
    r.tracker = "blazepose33";
    return r;
}

} // namespace

// OpenPose's per-image JSON: 2D pixel keypoints of each person. Read so that `info` names it;
// a session refuses it (imagePlane): KinFrame needs 3D keypoints (Pose2Sim's TRC).
Result<Recording> parseOpenPose(const json& j, const std::string& name) {
    Recording r;
    r.format = "openpose-json";
    r.file = name;
    r.imagePlane = true;
    const json& people = j.at("people");
    if (!people.is_array()) {
        return badField(name, "people", "an array of people");
    }
    size_t count = 0;
    for (const json& p : people) {
        if (!p.is_object() || !p.contains("pose_keypoints_2d") ||
            !p["pose_keypoints_2d"].is_array() || p["pose_keypoints_2d"].size() % 3 != 0) {
            return badField(name, "people[].pose_keypoints_2d", "x, y, confidence triples");
        }
        count = std::max(count, p["pose_keypoints_2d"].size() / 3);
    }
    auto body25b = trackerJoints("body25b", name);
    if (!body25b) {
        return body25b.error();
    }
    if (count == body25b->size()) {
        // BODY_25B order (Pose2Sim's; OpenPose's default BODY_25 has as many keypoints).
        r.labels = std::move(*body25b);
        r.tracker = "body25b";
        r.trackerMatch = "body25b (25 keypoints in BODY_25B order, as Pose2Sim writes them; "
                         "OpenPose's BODY_25 has as many: a session's \"tracker\" decides)";
    } else {
        for (size_t i = 0; i < count; ++i) {
            r.labels.push_back("keypoint" + std::to_string(i));
        }
    }
    r.times = {0.0};
    r.rateHz = 0.0;
    r.nominalTimes = true;
    // The first person with the most keypoints detected (confidence > 0).
    const json* best = nullptr;
    size_t bestSeen = 0;
    for (const json& p : people) {
        const json& k = p["pose_keypoints_2d"];
        size_t seen = 0;
        for (size_t i = 2; i < k.size(); i += 3) {
            double c = 0;
            seen += number(k[i], c) && c > 0 ? 1 : 0;
        }
        if (best == nullptr || seen > bestSeen) {
            best = &p;
            bestSeen = seen;
        }
    }
    for (size_t i = 0; i < count; ++i) {
        Vec3 p = Vec3::Constant(NAN);
        if (best != nullptr && 3 * i + 2 < (*best)["pose_keypoints_2d"].size()) {
            const json& k = (*best)["pose_keypoints_2d"];
            double c = 0;
            if (number(k[3 * i], p.x()) && number(k[3 * i + 1], p.y()) && number(k[3 * i + 2], c) &&
                c > 0) {
                p.z() = 0.0;
            } else {
                p = Vec3::Constant(NAN);
            }
        }
        r.samples.push_back(p);
        r.missing.push_back(p.allFinite() ? 0 : 1);
    }
    r.warnings.push_back(std::to_string(people.size()) +
                         " people in the image, the most "
                         "complete kept; 2D image keypoints in pixels, not 3D: triangulate "
                         "the cameras (Pose2Sim) and give KinFrame the TRC");
    return r;
}

std::string sniffPoseJson(std::string_view head) {
    const auto start = head.find_first_not_of(" \t\r\n");
    if (start == std::string_view::npos || head[start] != '{') {
        return "";
    }
    if (head.find("\"pose_keypoints_2d\"") != std::string_view::npos) {
        return "openpose-json";
    }
    if (head.find("\"world_landmarks\"") != std::string_view::npos) {
        return "mediapipe-json";
    }
    if (head.find("\"joint_positions\"") != std::string_view::npos ||
        head.find("\"k4abt_sdk_version\"") != std::string_view::npos ||
        head.find("\"timestamp_usec\"") != std::string_view::npos) {
        return "azure-kinect-json";
    }
    return "";
}

Result<Recording> parsePoseJson(std::string_view text, const std::string& name) {
    auto j = parseJson(text, name);
    if (!j) {
        return finishRead(j.error());
    }
    if (j->is_object() && j->contains("people")) {
        return finishRead(parseOpenPose(*j, name));
    }
    if (!j->is_object() || !j->contains("frames")) {
        return finishRead(errorAt(text, 0, name, "a JSON object with \"frames\"",
                                  j->is_object() ? "no \"frames\"" : "another JSON value"));
    }
    const json& frames = j->at("frames");
    bool mediapipe = false;
    if (frames.is_array() && !frames.empty() && frames[0].is_object()) {
        mediapipe = frames[0].contains("world_landmarks") || frames[0].contains("time_s");
    }
    return finishRead(mediapipe ? parseMediaPipe(*j, name) : parseAzure(*j, name));
}

Result<Recording> readPoseJson(const std::string& path) {
    auto text = readMaybeGzip(path);
    if (!text) {
        return text.error();
    }
    return parsePoseJson(*text, path);
}

} // namespace kinframe::io
