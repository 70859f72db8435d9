// A session from a folder of KERAAL pairs (README "A real recording"): the Kinect and Vicon
// files of one trial, G<g>-Kinect-<EX>-P<p>T<t>….txt and G<g>-Vicon-<EX>-P<p>T<t>….txt, become
// one trial of subject P<p>, movement <EX>, repetition <t>.

#include "kinframe/io/keraal_import.h"

#include <algorithm>
#include <filesystem>
#include <map>
#include <regex>

namespace kinframe::io {

namespace fs = std::filesystem;

const std::map<std::string, std::string>& getKeraalBodyMap() {
    // The dataset's documented target of each segment of the thesis model (targets 0-16 in
    // doc/readme_files_format.txt); the shoulder, hand and foot targets have no segment.
    static const std::map<std::string, std::string> map = {{"R_forearm", "right_forearm"},
                                                           {"L_forearm", "left_forearm"},
                                                           {"R_arm", "right_arm"},
                                                           {"L_arm", "left_arm"},
                                                           {"chest", "chest"},
                                                           {"abdomen", "hips"},
                                                           {"head", "head"},
                                                           {"R_thigh", "right_thigh"},
                                                           {"L_thigh", "left_thigh"},
                                                           {"R_leg", "right_tibia"},
                                                           {"L_leg", "left_tibia"}};
    return map;
}

Result<Session> makeKeraalSession(const std::string& dir, const std::string& outDir,
                                  std::vector<std::string>* notes) {
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) {
        return makeError("not a folder", dir);
    }
    // G<group>-<Kinect|Vicon>-<exercise>-P<patient>T<trial><rest>.txt
    const std::regex name(R"(G(\d+)-(Kinect|Vicon)-([A-Za-z0-9]+)-P(\d+)T(\d+)(.*)\.txt)");
    struct Pair {
        std::string kinect, vicon;
        std::string exercise, patient;
        int trial = 0;
    };
    std::map<std::string, Pair> pairs; // "G3/ELK/P1T1<rest>"
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(dir, ec)) {
        files.push_back(e.path());
    }
    std::sort(files.begin(), files.end());
    for (const auto& p : files) {
        std::smatch m;
        const std::string file = p.filename().string();
        if (!std::regex_match(file, m, name)) {
            continue;
        }
        const std::string key =
            "G" + m[1].str() + "/" + m[3].str() + "/P" + m[4].str() + "T" + m[5].str() + m[6].str();
        Pair& pair = pairs[key];
        (m[2] == "Kinect" ? pair.kinect : pair.vicon) = fs::absolute(p).lexically_normal().string();
        pair.exercise = m[3].str();
        pair.patient = "P" + m[4].str();
        pair.trial = std::stoi(m[5].str());
    }
    Session s;
    s.folder = normaliseSessionFolder(outDir);
    s.name = fs::path(s.folder).filename().string();
    s.model = "thesis";
    s.ratesHz = {{"mb", 60.0}, {"kinect", 30.0}};
    s.streamsStartedTogether = true;
    s.bodies = getKeraalBodyMap();
    s.referenceAnchor = "rest";
    std::map<std::string, size_t> subjectIndex;
    std::vector<std::string> exercises;
    for (const auto& [key, pair] : pairs) {
        if (pair.kinect.empty() || pair.vicon.empty()) {
            if (notes != nullptr) {
                notes->push_back(key + ": no " + (pair.kinect.empty() ? "Kinect" : "Vicon") +
                                 " file to pair with; left out");
            }
            continue;
        }
        auto it = subjectIndex.find(pair.patient);
        if (it == subjectIndex.end()) {
            it = subjectIndex.emplace(pair.patient, s.subjects.size()).first;
            s.subjects.push_back(SubjectRef{pair.patient, "", {}, {}});
        }
        SubjectRef& sub = s.subjects[it->second];
        for (const TrialRef& t : sub.trials) {
            if (t.movement == pair.exercise && t.repetition == pair.trial) {
                return makeError("two pairs for " + pair.patient + " " + pair.exercise + " T" +
                                     std::to_string(pair.trial) + " (" + key + ")",
                                 dir);
            }
        }
        TrialRef t;
        t.movement = pair.exercise;
        t.repetition = pair.trial;
        t.mb = pair.vicon;
        t.kinect = {pair.kinect};
        sub.trials.push_back(t);
        if (std::find(exercises.begin(), exercises.end(), pair.exercise) == exercises.end()) {
            exercises.push_back(pair.exercise);
        }
    }
    if (s.subjects.empty()) {
        return makeError("no KERAAL pair (G<g>-Kinect-<EX>-P<p>T<t>….txt with its Vicon file)",
                         dir);
    }
    for (const std::string& ex : exercises) {
        MovementDef m;
        m.id = ex;
        m.name = "KERAAL exercise " + ex;
        m.joints = {"R_elbow", "L_elbow", "R_shoulder", "L_shoulder"};
        m.joint = m.joints.front();
        m.primaryAxis = 0;
        m.kinectJoint = "RW";
        m.mbCluster = "RFA";
        s.movements.push_back(m);
    }
    return s;
}

} // namespace kinframe::io
