// A session from the UI-PRMD folder layout (README "A real cohort"): Kinect/Positions,
// Kinect/Angles and Vicon/Positions hold mMM_sSS_eEE_{positions,angles}.txt.gz, one file per
// repetition and system.

#include "kinframe/io/uiprmd_import.h"

#include <algorithm>
#include <filesystem>
#include <map>
#include <regex>
#include <tuple>

namespace kinframe::io {

namespace fs = std::filesystem;

std::vector<MovementDef> getUiPrmdMovements() {
    struct Row {
        const char* id;
        const char* name;
        bool upper;
        int axis; // 0 ξ, 1 ζ, 2 η
        const char* kinectJoint;
        const char* mbCluster;
    };
    // The representative points follow the side that moves (the right, in the unilateral
    // movements): the thigh for the squats, lunges, hurdle step and sit to stand, the shank for
    // the straight-leg raise, the forearm for the shoulder movements.
    static const Row rows[] = {
        {"m01", "deep squat", false, 0, "RK", "RTH"},
        {"m02", "hurdle step", false, 0, "RK", "RTH"},
        {"m03", "inline lunge", false, 0, "RK", "RTH"},
        {"m04", "side lunge", false, 0, "RK", "RTH"},
        {"m05", "sit to stand", false, 0, "RK", "RTH"},
        {"m06", "standing active straight leg raise", false, 0, "RA", "RSK"},
        {"m07", "standing shoulder abduction", true, 2, "RW", "RFA"},
        {"m08", "standing shoulder extension", true, 0, "RW", "RFA"},
        {"m09", "standing shoulder internal-external rotation", true, 1, "RW", "RFA"},
        {"m10", "standing shoulder scaption", true, 0, "RW", "RFA"},
    };
    std::vector<MovementDef> out;
    for (const Row& r : rows) {
        MovementDef m;
        m.id = r.id;
        m.name = r.name;
        m.joints = r.upper
                       ? std::vector<std::string>{"R_shoulder", "L_shoulder", "R_elbow", "L_elbow"}
                       : std::vector<std::string>{"R_hip", "L_hip", "R_knee", "L_knee"};
        m.joint = m.joints.front();
        m.primaryAxis = r.axis;
        m.kinectJoint = r.kinectJoint;
        m.mbCluster = r.mbCluster;
        out.push_back(m);
    }
    return out;
}

Result<Session> makeUiPrmdSession(const std::string& dir, const std::string& outDir,
                                  std::vector<std::string>* notes) {
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) {
        return makeError("not a folder", dir);
    }
    const std::regex name(R"(m(\d\d)_s(\d\d)_e(\d\d)_(positions|angles)\.txt(\.gz)?)");
    struct Files {
        std::string kinect, kinectAngles, vicon;
    };
    // (subject, movement, repetition) → its files.
    std::map<std::tuple<std::string, std::string, int>, Files> trials;
    auto scan = [&](const std::string& sub, const std::string& kind, std::string Files::*slot) {
        const fs::path folder = fs::path(dir) / sub;
        std::vector<fs::path> files;
        for (const auto& e : fs::directory_iterator(folder, ec)) {
            files.push_back(e.path());
        }
        std::sort(files.begin(), files.end());
        for (const auto& p : files) {
            std::smatch m;
            const std::string file = p.filename().string();
            if (!std::regex_match(file, m, name) || m[4] != kind) {
                continue;
            }
            Files& f = trials[{"s" + m[2].str(), "m" + m[1].str(), std::stoi(m[3].str())}];
            f.*slot = fs::absolute(p).lexically_normal().string();
        }
    };
    scan("Kinect/Positions", "positions", &Files::kinect);
    scan("Kinect/Angles", "angles", &Files::kinectAngles);
    scan("Vicon/Positions", "positions", &Files::vicon);
    Session s;
    s.folder = normaliseSessionFolder(outDir);
    s.name = fs::path(s.folder).filename().string();
    s.model = "plugin_gait";
    s.ratesHz = {{"mb", 100.0}, {"kinect", 30.0}};
    s.segmented = true;
    s.referenceAnchor = "repetition_start";
    const std::vector<MovementDef> movements = getUiPrmdMovements();
    std::map<std::string, size_t> subjectIndex;
    std::vector<std::string> used;
    for (const auto& [key, f] : trials) {
        const auto& [subject, movement, repetition] = key;
        char label[32];
        std::snprintf(label, sizeof label, "%s_%s_e%02d", movement.c_str(), subject.c_str(),
                      repetition);
        std::string missing;
        for (const auto& [path, what] :
             {std::pair{f.kinect, "Kinect positions"}, std::pair{f.kinectAngles, "Kinect angles"},
              std::pair{f.vicon, "Vicon positions"}}) {
            if (path.empty()) {
                missing += (missing.empty() ? "" : ", ") + std::string(what);
            }
        }
        const std::string& id = movement; // (a structured binding cannot be captured)
        const bool known = std::any_of(movements.begin(), movements.end(),
                                       [&id](const MovementDef& m) { return m.id == id; });
        if (!missing.empty() || !known) {
            if (notes != nullptr) {
                notes->push_back(std::string(label) + ": " +
                                 (known ? "no " + missing : "not a UI-PRMD movement (m01-m10)") +
                                 "; left out");
            }
            continue;
        }
        auto it = subjectIndex.find(subject);
        if (it == subjectIndex.end()) {
            it = subjectIndex.emplace(subject, s.subjects.size()).first;
            s.subjects.push_back(SubjectRef{subject, "", {}, {}});
        }
        TrialRef t;
        t.movement = movement;
        t.repetition = repetition;
        t.mb = f.vicon;
        t.kinect = {f.kinect};
        s.subjects[it->second].trials.push_back(t);
        if (std::find(used.begin(), used.end(), movement) == used.end()) {
            used.push_back(movement);
        }
    }
    if (s.subjects.empty()) {
        return makeError("no UI-PRMD repetition (Kinect/Positions, Kinect/Angles and "
                         "Vicon/Positions files mMM_sSS_eEE_…txt.gz)",
                         dir);
    }
    for (const MovementDef& m : movements) {
        if (std::find(used.begin(), used.end(), m.id) != used.end()) {
            s.movements.push_back(m);
        }
    }
    return s;
}

} // namespace kinframe::io
