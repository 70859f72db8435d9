#include "kinframe/io/session_init.h"

#include "kinframe/io/readers.h"
#include "kinframe/io/recording.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <regex>
#include <set>
#include <sstream>

namespace kinframe::io {

namespace fs = std::filesystem;

const std::vector<std::string>& getDefaultInitPatterns() {
    static const std::vector<std::string> patterns = {
        // Pose2Sim's names: S = its session, P = the participant, T = the trial.
        "S{session}_{subject}_T{repetition}_{movement}", // S00_P00_T01_BalancingTrial_0-100.trc
        "{subject}/{movement}/{repetition}/{device}",    // S01/knee_flexion/3/mb.tsv
        "{subject}/{movement}/{device}",                 // S01/static/kinect1.csv
        "{subject}/{movement}_{repetition}_{device}",    // subject01/knee_flexion_03_kinect1.csv
        "{subject}/{movement}_{device}",                 // subject01/static_kinect1.csv
        "{subject}/{movement}_{repetition}",             // subject01/knee_flexion_03.tsv
        "{subject}/{movement}",                          // subject01/static.tsv
        "{subject}_{movement}_{repetition}_{device}",    // S01_knee_flexion_03_mb.tsv
        "{subject}_{movement}_{device}",                 // S01_static_mb.tsv
        "{subject}_{movement}_{repetition}",             // S01_knee_flexion_03.tsv
        // A session (visit, day) folder between the subject's and the files.
        "{subject}/{session}/{movement}_{repetition}_{device}", // P01/Session1/ElbowFlex_01_K1.csv
        "{subject}/{session}/{movement}_{repetition}",          // P01/Session1/ElbowFlex_01.tsv
        "{subject}/{session}/{movement}_{device}",              // P01/Session1/static_K1.csv
        "{subject}/{session}/{movement}",                       // P01/Session1/static.tsv
    };
    return patterns;
}

size_t InitResult::countUnplaced() const {
    return static_cast<size_t>(std::count_if(files.begin(), files.end(), [](const FoundFile& f) {
        return !f.device.empty() && !f.placed;
    }));
}

size_t InitResult::countTrials() const {
    return static_cast<size_t>(std::count_if(trials.begin(), trials.end(), [](const FoundTrial& t) {
        return !t.isStatic && !t.excluded;
    }));
}

namespace {

std::string joinWords(const std::vector<std::string>& w) {
    std::string s;
    for (const auto& x : w) {
        s += x;
    }
    return s;
}

bool isStaticName(const std::string& joined) {
    static const std::set<std::string> names = {"static",      "statictrial", "staticpose",
                                                "standing",    "stand",       "calib",
                                                "calibration", "neutral",     "staticcalib"};
    return names.count(joined) != 0;
}

// Can s be cut into non-empty prefixes of words[i…], in order?
bool abbreviates(const std::string& s, size_t pos, const std::vector<std::string>& words,
                 size_t i) {
    if (i == words.size()) {
        return pos == s.size();
    }
    const std::string& w = words[i];
    for (size_t l = std::min(w.size(), s.size() - pos); l >= 1; --l) {
        if (s.compare(pos, l, w, 0, l) == 0 && abbreviates(s, pos + l, words, i + 1)) {
            return true;
        }
    }
    return false;
}

struct Device {
    std::string kind; // "mb", "kinect", "" when the text names no device
    int index = 0;
};

Device parseDevice(const std::string& raw) {
    const std::string d = joinWords(splitNameWords(raw));
    static const std::regex kinect("^(kinect|kin|k|kv2|kinectv2|kinect2v|azure|azurekinect|femto|"
                                   "orbbec|opencap|pose2sim|openpose|mediapipe|markerless|video|"
                                   "cam|camera)([12]?)(positions|pos|joints|keypoints|landmarks|"
                                   "skeleton)?$");
    static const std::regex mb("^(mb|qtm|mocap|marker|markers|vicon|optical|optitrack|c3d|trc)$");
    static const std::regex angles("^(ik|angles|mot|sto|opensim|kinematics|ikangles)$");
    std::smatch m;
    if (std::regex_match(d, angles)) {
        return {"angles", 0};
    }
    if (std::regex_match(d, m, kinect)) {
        return {"kinect", m[2].length() == 0 ? 1 : std::stoi(m[2].str())};
    }
    if (std::regex_match(d, mb)) {
        return {"mb", 0};
    }
    return {};
}

// The device a file's content says, and its tracker: a TRC or a joint CSV is the markerless
// side when its labels are a tracker's joints (Pose2Sim, OpenCap, Azure Kinect), else markers.
std::pair<std::string, std::string> getContentDevice(const std::string& format,
                                                     const std::string& path) {
    const ReaderEntry* reader = findReader(format);
    if (reader == nullptr) {
        return {"", ""};
    }
    if (reader->side == "content") {
        auto rec = readRecording(path);
        if (!rec) {
            return {"", ""};
        }
        return rec->tracker.empty() ? std::make_pair(std::string("mb"), std::string())
                                    : std::make_pair(std::string("kinect"), rec->tracker);
    }
    // "mb", "kinect" (with its tracker), "angles" (the method row IK) or "" (not placed).
    return {reader->side, reader->defaultTracker};
}

struct CompiledPattern {
    std::regex re;
    std::vector<std::string> groups; // placeholder of each capture group
};

Result<CompiledPattern> compilePattern(const std::string& pattern, bool anyLeadingFolders) {
    CompiledPattern c;
    std::string re = anyLeadingFolders ? "(?:.*/)?" : "";
    int optional = 0; // open '[' parts
    for (size_t i = 0; i < pattern.size(); ++i) {
        const char ch = pattern[i];
        if (ch == '{') {
            const auto close = pattern.find('}', i);
            if (close == std::string::npos) {
                return makeError("pattern " + pattern + ": '{' without '}'");
            }
            const std::string name = pattern.substr(i + 1, close - i - 1);
            if (name != "subject" && name != "movement" && name != "repetition" &&
                name != "device" && name != "session") {
                return makeError("pattern " + pattern + ": unknown placeholder {" + name +
                                 "} (expected {subject}, {session}, {movement}, {repetition} or "
                                 "{device})");
            }
            if (std::find(c.groups.begin(), c.groups.end(), name) != c.groups.end()) {
                return makeError("pattern " + pattern + ": {" + name + "} appears twice");
            }
            c.groups.push_back(name);
            re += name == "repetition" ? "(\\d+)" : "([^/]+?)";
            i = close;
        } else if (ch == '*') {
            re += "[^/]*";
        } else if (ch == '[') {
            re += "(?:"; // an optional part: "{movement} {repetition}[_{device}]"
            ++optional;
        } else if (ch == ']') {
            if (optional == 0) {
                return makeError("pattern " + pattern + ": ']' without '['");
            }
            re += ")?";
            --optional;
        } else if (ch == '_' || ch == ' ') {
            re += "[_ \\-]"; // any separator: "knee flexion 1", "KneeFlex_01", "knee-flexion-1"
        } else if (std::isalnum(static_cast<unsigned char>(ch)) != 0 || ch == '/') {
            re += ch;
        } else {
            re += '\\';
            re += ch;
        }
    }
    if (optional != 0) {
        return makeError("pattern " + pattern + ": '[' without ']'");
    }
    for (const char* needed : {"subject", "movement"}) {
        if (std::find(c.groups.begin(), c.groups.end(), needed) == c.groups.end()) {
            return makeError("pattern " + pattern + ": {" + std::string(needed) + "} is needed");
        }
    }
    c.re = std::regex(re, std::regex::ECMAScript | std::regex::icase);
    return c;
}

struct Reading {
    std::string subject, movementRaw, movement, device;
    int repetition = 0;
    Device named;
    int score = -1;
    std::string problem;              // why this reading cannot place the file
    bool subjectFromFileName = false; // the subject is named in the file's name, not a folder
};

// How much a folder or file name looks like a subject's ("P01", "S01", "subject01", "sub-01":
// +3) or a session's ("Session1", "ses-01", "visit2", "day1": −3), else 0.
int scoreSubjectName(const std::string& raw) {
    const std::string d = joinWords(splitNameWords(raw));
    static const std::regex subject("^(s|p|sub|subj|subject|participant|patient|pt|id)\\d+$");
    static const std::regex session("^(session|ses|sess|visit|day|v|t|time|trial)\\d+$");
    if (std::regex_match(d, subject)) {
        return 3;
    }
    return std::regex_match(d, session) ? -3 : 0;
}

Reading readPath(const std::string& stem, const std::vector<CompiledPattern>& patterns,
                 const std::string& contentDevice, const std::vector<MovementDef>& movements) {
    Reading best;
    const auto lastSlash = stem.rfind('/');
    for (const CompiledPattern& p : patterns) {
        std::smatch m;
        if (!std::regex_match(stem, m, p.re)) {
            continue;
        }
        Reading r;
        bool badSession = false;
        for (size_t g = 0; g < p.groups.size(); ++g) {
            const auto& sub = m[static_cast<int>(g) + 1];
            if (!sub.matched) {
                continue; // an optional part the name leaves out
            }
            const std::string v = sub.str();
            if (p.groups[g] == "subject") {
                r.subject = v;
                r.subjectFromFileName =
                    lastSlash == std::string::npos ||
                    static_cast<size_t>(m.position(static_cast<int>(g) + 1)) > lastSlash;
            } else if (p.groups[g] == "movement") {
                r.movementRaw = v;
            } else if (p.groups[g] == "repetition") {
                r.repetition = std::stoi(v);
            } else if (p.groups[g] == "session") {
                badSession = scoreSubjectName(v) > 0; // a subject's folder is no session
            } else {
                r.device = v;
            }
        }
        if (badSession) {
            continue;
        }
        r.score = 0;
        if (!r.device.empty()) {
            r.named = parseDevice(r.device);
            if (r.named.kind.empty()) {
                continue; // not a device name: another reading of the path
            }
            r.score += 1;
            if (r.named.kind != contentDevice) {
                r.problem = "named " + r.device + " but holds " +
                            (contentDevice == "mb"       ? "an MB recording"
                             : contentDevice == "angles" ? "joint angles"
                                                         : "a Kinect recording");
                r.score -= 8;
            }
        }
        r.movement = matchMovementName(r.movementRaw, movements);
        r.score += r.movement.empty() ? 0 : 4;
        r.score += r.repetition > 0 ? 2 : 0;
        r.score += scoreSubjectName(r.subject);
        if (r.score > best.score) {
            best = r;
        }
    }
    return best;
}

// Mean distance of each label from its mean position, averaged over labels (metres).
double calcMotion(const Recording& r) {
    double sum = 0;
    size_t used = 0;
    for (size_t l = 0; l < r.labelCount(); ++l) {
        Vec3 mean = Vec3::Zero();
        size_t n = 0;
        for (size_t k = 0; k < r.frameCount(); ++k) {
            if (!r.isMissing(k, l) && r.at(k, l).allFinite()) {
                mean += r.at(k, l);
                ++n;
            }
        }
        if (n < 2) {
            continue;
        }
        mean /= static_cast<double>(n);
        double d = 0;
        for (size_t k = 0; k < r.frameCount(); ++k) {
            if (!r.isMissing(k, l) && r.at(k, l).allFinite()) {
                d += (r.at(k, l) - mean).norm();
            }
        }
        sum += d / static_cast<double>(n);
        ++used;
    }
    return used == 0 ? INFINITY : sum / static_cast<double>(used);
}

// The segments a map (model marker → label, "" for none) leaves without their markers.
std::map<std::string, std::string>
findMatchedUnavailable(const BodyModel& model, const std::map<std::string, std::string>& matched) {
    std::vector<bool> present(static_cast<size_t>(model.measuredCount), false);
    for (size_t i = 0; i < present.size(); ++i) {
        const auto it = matched.find(model.mbLabels[i]);
        present[i] = it != matched.end() && !it->second.empty();
    }
    return findUnavailableSegments(model, present);
}

// The marker map proposed from r's labels for a model, and the segments it leaves unavailable.
void proposeInitMarkers(InitResult& r, const std::string& modelName, const BodyModel& model,
                        const MarkerSynonyms& synonyms) {
    r.model = modelName;
    r.markers = proposeMarkerMap(model, r.staticLabels, synonyms);
    r.unavailableSegments = findMatchedUnavailable(model, r.markers.matched);
}

std::string trialName(const std::string& subject, const std::string& movement, int rep) {
    return subject + "/" + movement + (movement == "static" ? "" : "/" + std::to_string(rep));
}

} // namespace

std::string matchMovementName(const std::string& name, const std::vector<MovementDef>& movements,
                              std::vector<std::string>* candidates) {
    for (const MovementDef& m : movements) {
        if (m.id == name) {
            return m.id;
        }
    }
    const std::string s = joinWords(splitNameWords(name));
    if (s.empty()) {
        return "";
    }
    if (isStaticName(s)) {
        return "static";
    }
    std::vector<std::string> found;
    for (const MovementDef& m : movements) {
        std::vector<std::string> words;
        std::stringstream ss(m.id);
        for (std::string w; std::getline(ss, w, '_');) {
            if (!w.empty()) {
                words.push_back(w);
            }
        }
        if (abbreviates(s, 0, words, 0) || s == joinWords(splitNameWords(m.name))) {
            found.push_back(m.id);
        }
    }
    if (candidates != nullptr) {
        *candidates = found;
    }
    return found.size() == 1 ? found.front() : "";
}

Result<InitResult> scanRecordingsFolder(const std::string& folder, const InitOptions& options) {
    std::error_code ec;
    if (!fs::is_directory(folder, ec)) {
        return makeError("not a folder", folder);
    }
    InitResult out;
    out.folder = normaliseSessionFolder(folder);
    out.model = options.model;
    std::vector<MovementDef> movements = options.movements;
    if (movements.empty()) {
        auto m = loadMovements(getDefaultMovementsPath());
        if (!m) {
            return m.error();
        }
        movements = *m;
    }
    auto model = loadBodyModel(getDefaultModelsDir(), options.model);
    if (!model) {
        return model.error();
    }
    auto synonyms = loadMarkerSynonyms(getDefaultMarkerSynonymsPath());
    if (!synonyms) {
        return synonyms.error();
    }
    std::vector<CompiledPattern> patterns;
    const std::vector<std::string> texts = options.pattern.empty()
                                               ? getDefaultInitPatterns()
                                               : std::vector<std::string>{options.pattern};
    for (const auto& t : texts) {
        auto c = compilePattern(t, options.pattern.empty());
        if (!c) {
            return c.error();
        }
        patterns.push_back(std::move(*c));
    }

    // Every file, by content.
    std::vector<std::string> paths;
    for (auto it = fs::recursive_directory_iterator(folder, ec);
         !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
        const std::string name = it->path().filename().string();
        if (it->is_directory() && !name.empty() && name[0] == '.') {
            it.disable_recursion_pending(); // .kinframe-cache and the like
            continue;
        }
        if (!it->is_regular_file() || name == "session.json" || name == "kinframe.json" ||
            (!name.empty() && name[0] == '.')) {
            continue;
        }
        paths.push_back(fs::relative(it->path(), folder).generic_string());
    }
    if (ec) {
        return makeError("cannot read the folder: " + ec.message(), folder);
    }
    std::sort(paths.begin(), paths.end());

    // Where each file goes: (subject, movement, repetition) → the files.
    struct Group {
        std::vector<size_t> mb;
        std::map<int, std::vector<size_t>> kinect; // by index
        std::vector<size_t> angles;                // .mot files
    };
    std::map<std::tuple<std::string, std::string, int>, Group> groups;
    std::vector<bool> unknownMovement; // per file
    // Subjects named in file names, by folder: a folder read as a subject ("subject01") whose
    // files name one subject of the same number ("S01_…") is that subject, by the files' name.
    auto stemOf = [](const std::string& rel) {
        const auto dot = rel.find_last_of('.');
        const auto slash = rel.find_last_of('/');
        return dot != std::string::npos && (slash == std::string::npos || dot > slash)
                   ? rel.substr(0, dot)
                   : rel;
    };
    auto folderOf = [](const std::string& rel) {
        const auto slash = rel.find_last_of('/');
        return slash == std::string::npos ? std::string() : rel.substr(0, slash);
    };
    auto numberOf = [](const std::string& name) -> long {
        std::string digits;
        for (char c : name) {
            if (std::isdigit(static_cast<unsigned char>(c)) != 0) {
                digits += c;
            }
        }
        return digits.empty() || digits.size() > 9 ? -1 : std::stol(digits);
    };
    std::map<std::string, std::set<std::string>> fileNamedSubjects; // folder → subjects
    for (const auto& rel : paths) {
        // Either device (the content is read once, below): the better reading.
        const Reading asMb = readPath(stemOf(rel), patterns, "mb", movements);
        const Reading asKinect = readPath(stemOf(rel), patterns, "kinect", movements);
        const Reading& r = asKinect.score > asMb.score ? asKinect : asMb;
        if (r.score >= 0 && r.subjectFromFileName && !r.subject.empty()) {
            fileNamedSubjects[folderOf(rel)].insert(r.subject);
        }
    }
    std::set<std::string> reconciled;
    for (const auto& rel : paths) {
        FoundFile f;
        f.path = rel;
        f.format = sniffFormat(out.folder + "/" + rel);
        // The orientations half of an Azure Kinect CSV pair is read with its positions file.
        if (f.format == "joint-csv" && rel.find("orientations") != std::string::npos) {
            std::string partner = rel;
            partner.replace(partner.rfind("orientations"), 12, "positions");
            if (std::find(paths.begin(), paths.end(), partner) != paths.end()) {
                f.reason = "the orientations partner of " + partner + " (read with it)";
                out.files.push_back(f);
                unknownMovement.push_back(false);
                continue;
            }
        }
        std::tie(f.device, f.tracker) = getContentDevice(f.format, out.folder + "/" + rel);
        if (f.device.empty()) {
            f.reason = f.format == "openpose-json"
                           ? "2D image keypoints (triangulate them first, e.g. with Pose2Sim)"
                       : f.format == "opensim-storage"
                           ? "joint angles (OpenSim): not a recording of points"
                           : "not a recording KinFrame reads";
            out.files.push_back(f);
            unknownMovement.push_back(false);
            continue;
        }
        const auto dot = rel.find_last_of('.');
        const auto slash = rel.find_last_of('/');
        const std::string stem =
            dot != std::string::npos && (slash == std::string::npos || dot > slash)
                ? rel.substr(0, dot)
                : rel;
        Reading r = readPath(stem, patterns, f.device, movements);
        if (!r.subjectFromFileName && !r.subject.empty()) {
            const auto named = fileNamedSubjects.find(folderOf(rel));
            if (named != fileNamedSubjects.end() && named->second.count(r.subject) == 0) {
                const std::string& other = *named->second.begin();
                if (named->second.size() == 1 && numberOf(other) >= 0 &&
                    numberOf(other) == numberOf(r.subject)) {
                    if (reconciled.insert(r.subject + "→" + other).second) {
                        out.notes.push_back("subject " + r.subject + " (folder) and " + other +
                                            " (its files' names) are one subject: " + other);
                    }
                    r.subject = other;
                } else if (reconciled.insert(r.subject + "≠").second) {
                    std::string list;
                    for (const auto& n : named->second) {
                        list += (list.empty() ? "" : ", ") + n;
                    }
                    out.notes.push_back("folder " + folderOf(rel) + " is read as subject " +
                                        r.subject + " but its files name " + list +
                                        ": check the layout (--pattern)");
                }
            }
        }
        f.subject = r.subject;
        f.repetition = r.repetition;
        f.kinectIndex = f.device == "kinect" ? std::max(1, r.named.index) : 0;
        // A movement no id matches (not an ambiguous one): a candidate for a static trial.
        bool unknown = false;
        if (r.score < 0) {
            f.reason = options.pattern.empty()
                           ? "the path gives no subject and movement in any known layout"
                           : "the path does not match the pattern " + options.pattern;
        } else if (!r.problem.empty()) {
            f.reason = r.problem;
        } else if (r.movement.empty()) {
            std::vector<std::string> cand;
            matchMovementName(r.movementRaw, movements, &cand);
            f.movement = r.movementRaw;
            unknown = cand.size() <= 1;
            f.reason = cand.size() > 1 ? "movement '" + r.movementRaw + "' could be any of " +
                                             [&] {
                                                 std::string s;
                                                 for (const auto& c : cand) {
                                                     s += (s.empty() ? "" : ", ") + c;
                                                 }
                                                 return s;
                                             }()
                                       : "unknown movement '" + r.movementRaw +
                                             "' (subject read as " + r.subject + ")";
        } else {
            f.movement = r.movement;
            f.isStatic = r.movement == "static";
        }
        unknownMovement.push_back(unknown);
        out.files.push_back(f);
    }
    // Unknown movements: groups of their own, candidates for a subject's static by least motion.
    std::map<std::tuple<std::string, std::string, int>, Group> unknown;
    // Repetitions not given: numbered in path order per subject, movement, device and sensor.
    std::map<std::tuple<std::string, std::string, std::string, int>, int> counters;
    std::set<size_t> numbered;
    for (size_t i = 0; i < out.files.size(); ++i) {
        FoundFile& f = out.files[i];
        const bool isUnknown = unknownMovement[i];
        if (f.device.empty() || (!f.reason.empty() && !isUnknown)) {
            continue;
        }
        if (f.isStatic) {
            f.repetition = 1;
        } else if (f.repetition == 0) {
            f.repetition = ++counters[{f.subject, f.movement, f.device, f.kinectIndex}];
            numbered.insert(i);
        }
        auto& g = (isUnknown ? unknown : groups)[{f.subject, f.movement, f.repetition}];
        if (f.device == "mb") {
            g.mb.push_back(i);
        } else if (f.device == "angles") {
            g.angles.push_back(i);
        } else {
            g.kinect[f.kinectIndex].push_back(i);
        }
    }
    // Subjects without a static trial by name: the unknown-movement MB file with least motion.
    std::set<std::string> subjects, withStatic;
    for (const auto& [key, g] : groups) {
        subjects.insert(std::get<0>(key));
        if (std::get<1>(key) == "static" && !g.mb.empty()) {
            withStatic.insert(std::get<0>(key));
        }
    }
    for (const auto& s : subjects) {
        if (withStatic.count(s) != 0) {
            continue;
        }
        double bestMotion = INFINITY;
        const Group* best = nullptr;
        for (const auto& [key, g] : unknown) {
            if (std::get<0>(key) != s || g.mb.size() != 1) {
                continue;
            }
            auto rec = readRecording(out.folder + "/" + out.files[g.mb.front()].path);
            const double motion = rec ? calcMotion(*rec) : INFINITY;
            if (motion < bestMotion) {
                bestMotion = motion;
                best = &g;
            }
        }
        if (best == nullptr) {
            out.notes.push_back("subject " + s +
                                " has no static trial (none named static, standing or calib)");
            continue;
        }
        Group& g = groups[{s, "static", 1}];
        g = *best;
        for (size_t i : g.mb) {
            out.files[i].reason.clear();
            out.files[i].isStatic = true;
        }
        for (auto& [k, list] : g.kinect) {
            for (size_t i : list) {
                out.files[i].reason.clear();
                out.files[i].isStatic = true;
            }
        }
        char buf[64];
        std::snprintf(buf, sizeof buf, "%.1f mm", bestMotion * 1000.0);
        out.notes.push_back("subject " + s + ": " + out.files[g.mb.front()].path +
                            " taken as the static trial (least motion, " + buf + ")");
    }

    // Pair each group's files into a trial.
    for (auto& [key, g] : groups) {
        const auto& [subject, movement, rep] = key;
        const std::string name = trialName(subject, movement, rep);
        for (auto& [k, list] : g.kinect) {
            for (size_t j = 1; j < list.size(); ++j) {
                out.files[list[j]].reason = "a second kinect" + std::to_string(k) + " file for " +
                                            name + " (first: " + out.files[list[0]].path + ")";
            }
            list.resize(std::min<size_t>(list.size(), 1));
        }
        for (size_t j = 1; j < g.mb.size(); ++j) {
            out.files[g.mb[j]].reason =
                "a second MB file for " + name + " (first: " + out.files[g.mb[0]].path + ")";
        }
        for (size_t j = 0; j < g.angles.size(); ++j) {
            out.files[g.angles[j]].reason = j == 0 ? "angles file without its trial (" + name + ")"
                                                   : "a second angles file for " + name +
                                                         " (first: " + out.files[g.angles[0]].path +
                                                         ")";
        }
        if (g.mb.empty()) {
            for (auto& [k, list] : g.kinect) {
                for (size_t i : list) {
                    out.files[i].reason = "Kinect file without its MB partner (" + name + ")";
                }
            }
            continue;
        }
        if (g.kinect.empty() && movement != "static") {
            out.files[g.mb[0]].reason = "MB file without a Kinect partner (" + name + ")";
            continue;
        }
        FoundTrial t;
        t.subject = subject;
        t.movement = movement;
        t.repetition = rep;
        t.isStatic = movement == "static";
        t.mb = out.files[g.mb[0]].path;
        out.files[g.mb[0]].placed = true;
        for (const auto& [k, list] : g.kinect) {
            t.kinect.push_back(out.files[list[0]].path);
            out.files[list[0]].placed = true;
        }
        if (!g.angles.empty() && !t.isStatic) {
            t.angles = out.files[g.angles[0]].path;
            out.files[g.angles[0]].placed = true;
            out.files[g.angles[0]].reason.clear();
        }
        if (numbered.count(g.mb[0]) != 0) {
            t.note = "repetition from file order";
        }
        if (t.isStatic && out.files[g.mb[0]].movement != "static") {
            t.note = "static by least motion"; // the file keeps the name its path gives
        }
        out.trials.push_back(t);
    }
    // Statics first, then the movements in their catalogue's order.
    auto order = [&](const FoundTrial& t) {
        if (t.isStatic) {
            return -1;
        }
        for (size_t m = 0; m < movements.size(); ++m) {
            if (movements[m].id == t.movement) {
                return static_cast<int>(m);
            }
        }
        return static_cast<int>(movements.size());
    };
    std::stable_sort(out.trials.begin(), out.trials.end(),
                     [&](const FoundTrial& a, const FoundTrial& b) {
                         return std::make_tuple(a.subject, order(a), a.repetition) <
                                std::make_tuple(b.subject, order(b), b.repetition);
                     });

    // The marker map, from the static trials' labels (else the first trial's).
    std::vector<std::string> sources;
    for (const FoundTrial& t : out.trials) {
        if (t.isStatic) {
            sources.push_back(t.mb);
        }
    }
    if (sources.empty() && !out.trials.empty()) {
        sources.push_back(out.trials.front().mb);
    }
    for (const auto& src : sources) {
        auto rec = readRecording(out.folder + "/" + src);
        if (!rec) {
            out.notes.push_back(src + ": " + rec.error().str());
            continue;
        }
        if (out.staticLabels.empty() && rec->frameCount() > 0) {
            size_t best = 0, bestCount = 0;
            for (size_t k = 0; k < rec->frameCount(); ++k) {
                size_t c = 0;
                for (size_t l = 0; l < rec->labelCount(); ++l) {
                    c += !rec->isMissing(k, l) && rec->at(k, l).allFinite() ? 1 : 0;
                }
                if (c > bestCount) {
                    best = k;
                    bestCount = c;
                }
            }
            for (size_t l = 0; l < rec->labelCount(); ++l) {
                out.staticPositions.push_back(rec->isMissing(best, l) ? Vec3::Constant(NAN)
                                                                      : rec->at(best, l));
            }
        }
        for (const auto& l : rec->labels) {
            if (std::find(out.staticLabels.begin(), out.staticLabels.end(), l) ==
                out.staticLabels.end()) {
                out.staticLabels.push_back(l);
            }
        }
    }
    out.staticPositions.resize(out.staticLabels.size(), Vec3::Constant(NAN));
    // The session's tracker: that of the Kinect-side files, the most common where they differ.
    std::map<std::string, size_t> trackers;
    for (const FoundFile& f : out.files) {
        if (f.device == "kinect" && f.placed && !f.tracker.empty()) {
            ++trackers[f.tracker];
        }
    }
    size_t most = 0;
    for (const auto& [id, count] : trackers) {
        if (count > most) {
            out.tracker = id;
            most = count;
        }
    }
    if (trackers.size() > 1) {
        out.notes.push_back("Kinect-side files of " + std::to_string(trackers.size()) +
                            " trackers: the session's tracker is " + out.tracker);
    }
    proposeInitMarkers(out, options.model, *model, *synonyms);
    if (options.proposeModel && !out.staticLabels.empty()) {
        const size_t given = out.unavailableSegments.size();
        InitResult best = out;
        for (const std::string& name : getModelPresets()) {
            if (name == options.model) {
                continue;
            }
            auto other = loadBodyModel(getDefaultModelsDir(), name);
            if (!other) {
                return other.error();
            }
            InitResult trial = out;
            proposeInitMarkers(trial, name, *other, *synonyms);
            if (trial.unavailableSegments.size() < best.unavailableSegments.size()) {
                best = std::move(trial);
            }
        }
        if (best.model != out.model) {
            best.notes.push_back("model " + best.model + " proposed from the labels (" +
                                 options.model + " would leave " + std::to_string(given) + " of " +
                                 std::to_string(model->segments.size()) +
                                 " segments unavailable; --model chooses)");
            out = std::move(best);
        }
    }
    return out;
}

const std::vector<std::string>& getModelPresets() {
    static const std::vector<std::string> presets = {"thesis", "isb", "plugin_gait"};
    return presets;
}

Result<std::map<std::string, std::string>>
findInitUnavailableSegments(const std::string& modelName,
                            const std::map<std::string, std::string>& matched) {
    auto model = loadBodyModel(getDefaultModelsDir(), modelName);
    if (!model) {
        return model.error();
    }
    return findMatchedUnavailable(*model, matched);
}

Status updateInitModel(InitResult& r, const std::string& modelName) {
    auto model = loadBodyModel(getDefaultModelsDir(), modelName);
    if (!model) {
        return model.error();
    }
    auto synonyms = loadMarkerSynonyms(getDefaultMarkerSynonymsPath());
    if (!synonyms) {
        return synonyms.error();
    }
    proposeInitMarkers(r, modelName, *model, *synonyms);
    return Ok{};
}

std::map<std::string, std::string>
makeInitMarkerMap(const InitResult& r, const std::map<std::string, std::string>& edited) {
    MarkerMapProposal p;
    std::map<std::string, std::string> none;
    for (const auto& [marker, label] : edited) {
        if (!label.empty()) {
            p.matched[marker] = label;
            continue;
        }
        for (const auto& l : r.staticLabels) {
            if (stripSubjectPrefix(l) == marker) {
                none[marker] = "";
            }
        }
    }
    auto out = p.getMarkerMap();
    out.insert(none.begin(), none.end());
    return out;
}

Session makeInitSession(const InitResult& r, const std::string& sessionFolder,
                        const std::map<std::string, std::string>& markerMap) {
    Session s;
    s.folder = sessionFolder;
    s.name = fs::path(r.folder).filename().string();
    s.model = r.model;
    s.tracker = r.tracker;
    s.markerMap = markerMap;
    for (const FoundTrial& t : r.trials) {
        if (t.excluded) {
            continue;
        }
        auto it = std::find_if(s.subjects.begin(), s.subjects.end(),
                               [&](const SubjectRef& x) { return x.id == t.subject; });
        if (it == s.subjects.end()) {
            s.subjects.push_back({});
            s.subjects.back().id = t.subject;
            it = std::prev(s.subjects.end());
        }
        std::vector<std::string> kinect;
        for (const auto& k : t.kinect) {
            kinect.push_back(r.folder + "/" + k);
        }
        if (t.isStatic) {
            it->staticMb = r.folder + "/" + t.mb;
            it->staticKinect = kinect;
        } else {
            TrialRef tr;
            tr.movement = t.movement;
            tr.repetition = t.repetition;
            tr.mb = r.folder + "/" + t.mb;
            tr.kinect = kinect;
            tr.angles = t.angles.empty() ? std::string() : r.folder + "/" + t.angles;
            it->trials.push_back(tr);
        }
    }
    // A subject with only a static trial has nothing to analyse.
    s.subjects.erase(std::remove_if(s.subjects.begin(), s.subjects.end(),
                                    [](const SubjectRef& x) { return x.trials.empty(); }),
                     s.subjects.end());
    return s;
}

Status assignInitFile(InitResult& r, size_t fileIndex, const std::string& subject,
                      const std::string& movement, int repetition,
                      const std::vector<MovementDef>& movements) {
    if (fileIndex >= r.files.size()) {
        return makeError("no such file");
    }
    FoundFile& f = r.files[fileIndex];
    if (f.device.empty()) {
        return makeError("not a recording KinFrame reads: " + f.reason, f.path);
    }
    if (f.placed) {
        return makeError("already placed", f.path);
    }
    if (subject.empty()) {
        return makeError("a trial needs a subject", f.path);
    }
    const bool isStatic = movement == "static";
    if (!isStatic && !findMovement(movements, movement)) {
        return makeError("\"" + movement + "\" is not a movement id", f.path);
    }
    if (!isStatic && repetition < 1) {
        return makeError("the repetition must be a number from 1", f.path);
    }
    auto it = std::find_if(r.trials.begin(), r.trials.end(), [&](const FoundTrial& t) {
        return t.subject == subject && t.movement == movement &&
               (isStatic || t.repetition == repetition);
    });
    FoundTrial fresh;
    FoundTrial& t = it != r.trials.end() ? *it : fresh;
    if (f.device == "mb" && !t.mb.empty()) {
        return makeError("the trial already has the MB file " + t.mb, f.path);
    }
    if (f.device == "kinect" && t.kinect.size() >= 2) {
        return makeError("the trial already has two Kinect files", f.path);
    }
    if (f.device == "angles" && (isStatic || !t.angles.empty())) {
        return makeError(isStatic ? "a static trial takes no angles file"
                                  : "the trial already has the angles file " + t.angles,
                         f.path);
    }
    if (f.device == "mb") {
        t.mb = f.path;
    } else if (f.device == "angles") {
        t.angles = f.path;
    } else {
        t.kinect.push_back(f.path);
    }
    t.note += (t.note.empty() ? "" : "; ") + f.path + " placed by hand";
    if (it == r.trials.end()) {
        t.subject = subject;
        t.movement = movement;
        t.isStatic = isStatic;
        t.repetition = isStatic ? 1 : repetition;
        r.trials.push_back(std::move(t));
    }
    f.placed = true;
    f.subject = subject;
    f.movement = movement;
    f.repetition = isStatic ? 0 : repetition;
    f.isStatic = isStatic;
    f.reason = "placed by hand";
    return Ok{};
}

std::string formatInitReport(const InitResult& r) {
    std::ostringstream o;
    size_t recordings = 0, mb = 0, angles = 0, other = 0;
    for (const FoundFile& f : r.files) {
        recordings += f.device.empty() ? 0 : 1;
        mb += f.device == "mb" ? 1 : 0;
        angles += f.device == "angles" ? 1 : 0;
        other += f.device.empty() ? 1 : 0;
    }
    o << "Found in " << r.folder << ": " << recordings << " recording(s) (" << mb << " MB, "
      << recordings - mb - angles << " Kinect"
      << (r.tracker != "kinect_v2" ? " side, tracker " + r.tracker : std::string())
      << (angles > 0 ? ", " + std::to_string(angles) + " angles" : std::string()) << "), " << other
      << " other file(s) ignored\n\n";
    auto pad = [](std::string s, size_t w) {
        if (s.size() < w) {
            s.resize(w, ' ');
        }
        return s + "  ";
    };
    size_t ws = 7, wm = 8, wp = 2;
    for (const FoundTrial& t : r.trials) {
        ws = std::max(ws, t.subject.size());
        wm = std::max(wm, t.movement.size());
        wp = std::max(wp, t.mb.size());
    }
    o << pad("subject", ws) << pad("movement", wm) << pad("rep", 3) << pad("MB", wp) << "Kinect\n";
    for (const FoundTrial& t : r.trials) {
        std::string kin;
        for (const auto& k : t.kinect) {
            kin += (kin.empty() ? "" : ", ") + k;
        }
        o << pad(t.subject, ws) << pad(t.movement, wm)
          << pad(t.isStatic ? "-" : std::to_string(t.repetition), 3) << pad(t.mb, wp)
          << (kin.empty() ? "-" : kin) << (t.excluded ? "  (excluded)" : "")
          << (t.note.empty() ? "" : "  (" + t.note + ")") << '\n';
    }
    o << '\n'
      << r.countTrials() << " trial(s) and "
      << std::count_if(r.trials.begin(), r.trials.end(),
                       [](const FoundTrial& t) { return t.isStatic; })
      << " static trial(s) placed\n";
    const size_t unplaced = r.countUnplaced();
    if (unplaced > 0) {
        o << "\nNot placed (" << unplaced << "):\n";
        for (const FoundFile& f : r.files) {
            if (!f.device.empty() && !f.placed) {
                o << "  " << f.path << ": " << f.reason << '\n';
            }
        }
    }
    for (const auto& n : r.notes) {
        o << "note: " << n << '\n';
    }
    if (r.staticLabels.empty()) {
        o << "\nMarker map: no MB trial placed, no labels to match\n";
        return o.str();
    }
    o << "\nMarker map (model " << r.model << ", from " << r.staticLabels.size()
      << " labels): " << r.markers.matched.size() << " marker(s) matched, "
      << r.markers.unmatchedMarkers.size() << " unmatched\n";
    for (const auto& [marker, label] : r.markers.matched) {
        if (marker != label) {
            o << "  " << marker << " <- " << label << '\n';
        }
    }
    if (!r.markers.unmatchedMarkers.empty()) {
        o << "  unmatched model markers:";
        for (const auto& m : r.markers.unmatchedMarkers) {
            o << ' ' << m;
        }
        o << '\n';
    }
    for (const auto& d : r.markers.duplicates) {
        o << "  not used: " << d << '\n';
    }
    for (const auto& [segment, why] : r.unavailableSegments) {
        o << "  segment " << segment << " unavailable: " << why << '\n';
    }
    return o.str();
}

} // namespace kinframe::io
