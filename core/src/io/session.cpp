#include "kinframe/io/session.h"

#include "kinframe/io/skeleton.h"

#include "kinframe/geometry/euler.h"
#include "kinframe/util/files.h"

#include <nlohmann/json.hpp>

#include <filesystem>

namespace kinframe::io {

namespace fs = std::filesystem;
using nlohmann::json;

std::string Session::makeTrialKey(const std::string& subject, const TrialRef& t) {
    return subject + "/" + t.movement + "/" + std::to_string(t.repetition);
}

Session Session::selectTrials(const std::function<bool(const std::string& key)>& keep) const {
    Session out = *this;
    out.subjects.clear();
    for (const auto& s : subjects) {
        SubjectRef r = s;
        r.trials.clear();
        for (const auto& t : s.trials) {
            if (keep(makeTrialKey(s.id, t))) {
                r.trials.push_back(t);
            }
        }
        if (!r.trials.empty()) {
            out.subjects.push_back(std::move(r));
        }
    }
    return out;
}

namespace {

// The object at j[key] as read, or an empty object: the base a known entry is written over,
// so that the keys a newer KinFrame added inside it survive.
json baseOf(const json& j, const std::string& key) {
    if (j.is_object()) {
        const auto it = j.find(key);
        if (it != j.end() && it->is_object()) {
            return *it;
        }
    }
    return json::object();
}

Error manifestError(const std::string& file, const std::string& where, const std::string& what) {
    Error e;
    e.file = file;
    e.message = where + ": " + what;
    return e;
}

// Levenshtein distance of two short keys.
size_t countEdits(std::string_view a, std::string_view b) {
    std::vector<size_t> row(b.size() + 1);
    for (size_t j = 0; j <= b.size(); ++j) {
        row[j] = j;
    }
    for (size_t i = 1; i <= a.size(); ++i) {
        size_t diag = row[0];
        row[0] = i;
        for (size_t j = 1; j <= b.size(); ++j) {
            const size_t up = row[j];
            row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
            diag = up;
        }
    }
    return row[b.size()];
}

// Keys KinFrame does not know survive reading and saving (a user's or a newer KinFrame's
// annotations), but a key one or two edits from a known one is a typo that would otherwise be
// ignored ("rate_hz", "kinect_levl", "kinnect"): an error naming the known key.
std::optional<Error> findMisspeltKey(const json& obj, std::initializer_list<std::string_view> known,
                                     const std::string& file, const std::string& where) {
    if (!obj.is_object()) {
        return std::nullopt;
    }
    for (const auto& [key, value] : obj.items()) {
        static_cast<void>(value);
        if (std::find(known.begin(), known.end(), key) != known.end()) {
            continue;
        }
        for (std::string_view k : known) {
            const size_t edits = countEdits(key, k);
            if (edits > 0 && edits <= (k.size() > 4 ? 2u : 1u)) {
                return manifestError(file, where,
                                     "unknown key \"" + key + "\": expected \"" + std::string(k) +
                                         "\" (a typo?)");
            }
        }
    }
    return std::nullopt;
}

} // namespace

std::string normaliseSessionFolder(const std::string& folder) {
    std::string out = fs::absolute(folder).lexically_normal().string();
    if (!out.empty() && out.back() == '/') {
        out.pop_back();
    }
    return out;
}

Result<Session> loadSession(const std::string& folderOrManifest) {
    fs::path manifest(folderOrManifest);
    if (fs::is_directory(manifest)) {
        manifest /= "session.json";
    }
    const std::string file = manifest.string();
    auto text = util::readWholeFile(file);
    if (!text) {
        return makeError("no session manifest (session.json) here", file);
    }
    json j;
    try {
        j = json::parse(*text);
    } catch (const json::parse_error& e) {
        Error err;
        err.file = file;
        err.message = std::string("not valid JSON: ") + e.what();
        return err;
    }
    Session s;
    s.sourceJson = j.dump();
    s.folder = normaliseSessionFolder(manifest.parent_path().string());
    auto resolve = [&](const std::string& rel, const std::string& where) -> Result<std::string> {
        const fs::path p = fs::path(rel).is_absolute() ? fs::path(rel) : fs::path(s.folder) / rel;
        if (!fs::exists(p)) {
            return manifestError(file, where, "file not found: " + p.string());
        }
        return p.lexically_normal().string(); // no "…/../" in what is shown and named
    };
    try {
        if (j.value("format", "") != "kinframe-session") {
            return manifestError(file, "format", "expected \"kinframe-session\"");
        }
        if (j.value("version", 0) != 1) {
            return manifestError(file, "version",
                                 "expected 1, found " + j.value("version", json(nullptr)).dump());
        }
        if (auto typo =
                findMisspeltKey(j,
                                {"format", "version", "name", "model", "tracker", "marker_map",
                                 "rates_hz", "streams_started_together", "bodies", "segmented",
                                 "reference_anchor", "movements", "subjects"},
                                file, "session.json");
            typo) {
            return *typo;
        }
        s.name = j.value("name", fs::path(s.folder).filename().string());
        s.model = j.value("model", "thesis");
        if (j.contains("tracker")) {
            if (!j.at("tracker").is_string()) {
                return manifestError(file, "tracker",
                                     "expected a tracker id such as \"azure_kinect\", found " +
                                         j.at("tracker").dump());
            }
            s.tracker = j.at("tracker").get<std::string>();
            if (auto sk = findSkeleton(s.tracker); !sk) {
                return manifestError(file, "tracker",
                                     sk.error().expected + ", found " + sk.error().found);
            }
        }
        if (j.contains("marker_map")) {
            for (const auto& [k, v] : j.at("marker_map").items()) {
                s.markerMap[k] = v.get<std::string>();
            }
        }
        if (j.contains("rates_hz")) {
            const auto& rates = j.at("rates_hz");
            if (!rates.is_object()) {
                return manifestError(file, "rates_hz",
                                     "expected an object such as {\"mb\": 60, \"kinect\": 30}");
            }
            for (const auto& [k, v] : rates.items()) {
                if ((k != "mb" && k != "kinect") || !v.is_number() ||
                    !(v.get<double>() > 0 && v.get<double>() < 100000)) {
                    return manifestError(file, "rates_hz",
                                         "expected \"mb\" or \"kinect\" with a positive rate in "
                                         "Hz, found \"" +
                                             k + "\": " + v.dump());
                }
                s.ratesHz[k] = v.get<double>();
            }
        }
        s.streamsStartedTogether = j.value("streams_started_together", false);
        if (j.contains("bodies")) {
            const auto& bodies = j.at("bodies");
            if (!bodies.is_object()) {
                return manifestError(file, "bodies",
                                     "expected an object of segment → body name, such as "
                                     "{\"R_arm\": \"right_arm\"}");
            }
            for (const auto& [k, v] : bodies.items()) {
                if (!v.is_string() && !v.is_number_integer()) {
                    return manifestError(file, "bodies." + k,
                                         "expected a body name or index, found " + v.dump());
                }
                s.bodies[k] = v.is_string() ? v.get<std::string>() : std::to_string(v.get<int>());
            }
        }
        if (j.contains("segmented") && !j.at("segmented").is_boolean()) {
            return manifestError(file, "segmented",
                                 "expected true or false, found " + j.at("segmented").dump());
        }
        s.segmented = j.value("segmented", false);
        if (j.contains("reference_anchor") && !j.at("reference_anchor").is_string()) {
            return manifestError(file, "reference_anchor",
                                 "expected static, rest or repetition_start, found " +
                                     j.at("reference_anchor").dump());
        }
        s.referenceAnchor =
            j.value("reference_anchor", s.segmented ? "repetition_start" : "static");
        if (s.referenceAnchor != "static" && s.referenceAnchor != "rest" &&
            s.referenceAnchor != "repetition_start") {
            return manifestError(file, "reference_anchor",
                                 "expected static, rest or repetition_start, found \"" +
                                     s.referenceAnchor + "\"");
        }
        if (j.contains("movements")) {
            auto mv = parseMovements(j.at("movements").dump(), file);
            if (!mv) {
                return manifestError(file, "movements", mv.error().message);
            }
            s.movements = std::move(*mv);
        }
        if (!j.contains("subjects") || !j.at("subjects").is_array()) {
            // Name a key that looks like a misspelling of it.
            std::string near;
            for (const auto& [key, value] : j.items()) {
                size_t same = 0;
                for (char c : std::string("subjects")) {
                    same += key.find(c) != std::string::npos ? 1 : 0;
                }
                if (key != "subjects" && same >= 6 && key.size() <= 10) {
                    near = key;
                }
            }
            return manifestError(
                file, "subjects",
                "expected a \"subjects\" list" +
                    (near.empty() ? std::string() : " (found \"" + near + "\": misspelt?)"));
        }
        for (const auto& sj : j.at("subjects")) {
            SubjectRef sub;
            if (auto typo = findMisspeltKey(sj, {"id", "static", "trials"}, file, "a subject");
                typo) {
                return *typo;
            }
            sub.id = sj.at("id").get<std::string>();
            const std::string where = "subject " + sub.id;
            if (sj.contains("static")) {
                const auto& st = sj.at("static");
                auto mb = resolve(st.at("mb").get<std::string>(), where + " static mb");
                if (!mb) {
                    return mb.error();
                }
                sub.staticMb = *mb;
                const json staticKinect = st.value("kinect", json::array());
                for (const auto& k : staticKinect) {
                    auto kp = resolve(k.get<std::string>(), where + " static kinect");
                    if (!kp) {
                        return kp.error();
                    }
                    sub.staticKinect.push_back(*kp);
                }
            }
            for (const auto& tj : sj.at("trials")) {
                TrialRef t;
                if (auto typo = findMisspeltKey(
                        tj, {"movement", "repetition", "mb", "kinect", "truth", "angles"}, file,
                        where + ", a trial");
                    typo) {
                    return *typo;
                }
                t.movement = tj.at("movement").get<std::string>();
                t.repetition = tj.at("repetition").get<int>();
                const std::string tw = Session::makeTrialKey(sub.id, t);
                auto mb = resolve(tj.at("mb").get<std::string>(), tw + " mb");
                if (!mb) {
                    return mb.error();
                }
                t.mb = *mb;
                for (const auto& k : tj.at("kinect")) {
                    auto kp = resolve(k.get<std::string>(), tw + " kinect");
                    if (!kp) {
                        return kp.error();
                    }
                    t.kinect.push_back(*kp);
                }
                if (t.kinect.empty() || t.kinect.size() > 2) {
                    return manifestError(file, tw, "expected one or two Kinect files");
                }
                if (tj.contains("truth")) {
                    auto tp = resolve(tj.at("truth").get<std::string>(), tw + " truth");
                    if (!tp) {
                        return tp.error();
                    }
                    t.truth = *tp;
                }
                if (tj.contains("angles")) {
                    if (!tj.at("angles").is_string()) {
                        return manifestError(file, tw + " angles",
                                             "expected the path of an OpenSim .mot/.sto file");
                    }
                    auto ap = resolve(tj.at("angles").get<std::string>(), tw + " angles");
                    if (!ap) {
                        return ap.error();
                    }
                    t.angles = *ap;
                }
                sub.trials.push_back(t);
            }
            s.subjects.push_back(sub);
        }
    } catch (const json::exception& e) {
        return manifestError(file, "manifest", std::string("malformed: ") + e.what());
    }
    if (s.subjects.empty()) {
        return manifestError(file, "subjects", "the session has no subject");
    }
    return s;
}

Status saveSession(const Session& s) {
    auto rel = [&](const std::string& p) { return fs::relative(p, s.folder).generic_string(); };
    json j = s.sourceJson.empty() ? json::object() : json::parse(s.sourceJson, nullptr, false);
    if (!j.is_object()) {
        j = json::object();
    }
    // Subjects as read, by id, and their trials by movement and repetition: the base each one is
    // written over, so that keys KinFrame does not know survive at every depth.
    const json oldSubjects = j.value("subjects", json::array());
    auto findSubject = [&](const std::string& id) {
        for (const auto& sj : oldSubjects) {
            if (sj.is_object() && sj.value("id", json()).is_string() && sj.value("id", "") == id) {
                return sj;
            }
        }
        return json(json::object());
    };
    j["format"] = "kinframe-session";
    j["version"] = 1;
    j["name"] = s.name;
    j["model"] = s.model;
    if (s.tracker != "kinect_v2") {
        j["tracker"] = s.tracker;
    } else {
        j.erase("tracker");
    }
    json subjects = json::array();
    for (const auto& sub : s.subjects) {
        json sj = findSubject(sub.id);
        const json oldTrials = sj.value("trials", json::array());
        sj["id"] = sub.id;
        if (!sub.staticMb.empty()) {
            json kin = json::array();
            for (const auto& k : sub.staticKinect) {
                kin.push_back(rel(k));
            }
            json st = baseOf(sj, "static");
            st["mb"] = rel(sub.staticMb);
            st["kinect"] = kin;
            sj["static"] = st;
        } else {
            sj.erase("static");
        }
        json trials = json::array();
        for (const auto& t : sub.trials) {
            json tj = json::object();
            for (const auto& o : oldTrials) {
                if (o.is_object() && o.value("movement", json()).is_string() &&
                    o.value("movement", "") == t.movement &&
                    o.value("repetition", json()).is_number_integer() &&
                    o.value("repetition", 0) == t.repetition) {
                    tj = o;
                }
            }
            tj["movement"] = t.movement;
            tj["repetition"] = t.repetition;
            tj["mb"] = rel(t.mb);
            tj["kinect"] = json::array();
            for (const auto& k : t.kinect) {
                tj["kinect"].push_back(rel(k));
            }
            if (!t.truth.empty()) {
                tj["truth"] = rel(t.truth);
            } else {
                tj.erase("truth");
            }
            if (!t.angles.empty()) {
                tj["angles"] = rel(t.angles);
            } else {
                tj.erase("angles");
            }
            trials.push_back(tj);
        }
        sj["trials"] = trials;
        subjects.push_back(sj);
    }
    j["subjects"] = subjects;
    if (!s.markerMap.empty()) {
        j["marker_map"] = s.markerMap;
    } else {
        j.erase("marker_map");
    }
    if (!s.ratesHz.empty()) {
        j["rates_hz"] = s.ratesHz;
    } else {
        j.erase("rates_hz");
    }
    if (s.streamsStartedTogether) {
        j["streams_started_together"] = true;
    } else {
        j.erase("streams_started_together");
    }
    if (!s.bodies.empty()) {
        j["bodies"] = s.bodies;
    } else {
        j.erase("bodies");
    }
    if (s.segmented) {
        j["segmented"] = true;
    } else {
        j.erase("segmented");
    }
    if (s.referenceAnchor != (s.segmented ? "repetition_start" : "static")) {
        j["reference_anchor"] = s.referenceAnchor;
    } else {
        j.erase("reference_anchor");
    }
    if (!s.movements.empty() && !j.contains("movements")) {
        json list = json::array();
        for (const MovementDef& m : s.movements) {
            list.push_back({{"id", m.id},
                            {"name", m.name},
                            {"joints", m.joints},
                            {"primary_axis", kAxisNames[m.primaryAxis]},
                            {"kinect_joint", m.kinectJoint},
                            {"mb_cluster", m.mbCluster}});
        }
        j["movements"] = list;
    }
    return util::writeFileAtomically(s.folder + "/session.json", j.dump(2) + "\n");
}

SegmentSettings Edits::getSegmentSettings(const std::string& segment) const {
    if (auto it = methods.find(segment); it != methods.end()) {
        return it->second;
    }
    const auto us = segment.find('_');
    if (us != std::string::npos) {
        if (auto it = methods.find(segment.substr(us + 1)); it != methods.end()) {
            return it->second;
        }
    }
    return {};
}

Status Edits::setMethodAssignment(const std::string& assignment,
                                  const std::vector<std::string>& segments,
                                  const std::string& modelName) {
    const auto eq = assignment.find('=');
    const auto method =
        eq == std::string::npos ? std::nullopt : findMethod(assignment.substr(eq + 1));
    if (!method) {
        return makeError("--method expects SEGMENT=METHOD (" + getMethodNames() + "), found " +
                         assignment);
    }
    // A segment of the model, or a side-less name (thigh) of one.
    const std::string segment = assignment.substr(0, eq);
    bool known = false;
    std::string names;
    for (const std::string& name : segments) {
        const auto us = name.find('_');
        known =
            known || name == segment || (us != std::string::npos && name.substr(us + 1) == segment);
        names += " " + name;
    }
    if (!known) {
        return makeError("--method names an unknown segment \"" + segment + "\" (the " + modelName +
                         " model has" + names + ")");
    }
    SegmentSettings st = getSegmentSettings(segment);
    st.method = *method;
    methods[segment] = st;
    return Ok{};
}

namespace {
Result<EventPair> readPair(const json& j, const std::string& file, const std::string& where) {
    if (!j.is_array() || j.size() != 2 || !j[0].is_number() || !j[1].is_number()) {
        return manifestError(file, where, "expected [start, end] in seconds");
    }
    const EventPair p{j[0].get<double>(), j[1].get<double>()};
    if (!(p.endS > p.startS)) {
        return manifestError(file, where, "the end event must come after the start event");
    }
    return p;
}
} // namespace

Result<Edits> loadEdits(const std::string& path) {
    Edits e;
    if (!fs::exists(path)) {
        return e;
    }
    auto text = util::readWholeFile(path);
    if (!text) {
        return text.error();
    }
    json j;
    try {
        j = json::parse(*text);
    } catch (const json::parse_error& err) {
        return manifestError(path, "kinframe.json", std::string("not valid JSON: ") + err.what());
    }
    try {
        if (!j.is_object() || j.value("format", "") != "kinframe-edits") {
            return manifestError(path, "format", "expected \"kinframe-edits\"");
        }
        const int version = j.value("version", 1);
        if (version > 1) {
            e.readOnlyReason = path + " was written by a newer KinFrame (version " +
                               std::to_string(version) + "); it is read but never overwritten";
        }
        e.preservedJson = j.dump();
        if (auto typo = findMisspeltKey(
                j,
                {"format", "version", "events", "methods", "kinect_choice", "excluded", "settings"},
                path, "kinframe.json");
            typo) {
            return *typo;
        }
        // Named copies: ranging over items() of a temporary would dangle.
        const json events = j.value("events", json::object());
        const json methods = j.value("methods", json::object());
        const json choices = j.value("kinect_choice", json::object());
        for (const auto& [key, ev] : events.items()) {
            TrialEvents te;
            te.source = ev.value("source", "manual");
            if (te.source != "manual" && te.source != "auto") {
                return manifestError(path, "events." + key + ".source",
                                     "expected \"manual\" or \"auto\"");
            }
            for (const char* stream : {"mb", "kinect1", "kinect2"}) {
                if (ev.contains(stream)) {
                    auto p = readPair(ev.at(stream), path, "events." + key + "." + stream);
                    if (!p) {
                        return p.error();
                    }
                    (std::string(stream) == "mb"        ? te.mb
                     : std::string(stream) == "kinect1" ? te.kinect1
                                                        : te.kinect2) = *p;
                }
            }
            e.events[key] = te;
        }
        for (const auto& [seg, m] : methods.items()) {
            SegmentSettings st;
            const std::string where = "methods." + seg;
            const auto method = findMethod(m.value("method", "TP"));
            const auto align = findAlignMode(m.value("align", "off"));
            const auto branch = findBranchMode(m.value("branch", "exact"));
            if (!method) {
                return manifestError(path, where + ".method",
                                     "expected one of " + getMethodNames());
            }
            if (!align) {
                return manifestError(path, where + ".align", "expected off, quadrant or static");
            }
            if (!branch) {
                return manifestError(path, where + ".branch", "expected none, thesis or exact");
            }
            st.method = *method;
            st.align = *align;
            st.branch = *branch;
            e.methods[seg] = st;
        }
        for (const auto& [key, v] : choices.items()) {
            const std::string c = v.get<std::string>();
            if (c != "kinect1" && c != "kinect2") {
                return manifestError(path, "kinect_choice." + key,
                                     "expected \"kinect1\" or \"kinect2\"");
            }
            e.kinectChoice[key] = c;
        }
        if (j.contains("excluded")) {
            e.excludedSubjects = j.at("excluded").value("subjects", std::vector<std::string>{});
            e.excludedTrials = j.at("excluded").value("trials", std::vector<std::string>{});
        }
        if (j.contains("settings")) {
            const auto& s = j.at("settings");
            if (auto typo = findMisspeltKey(
                    s,
                    {"filter", "band", "euler", "ks_twist_repair", "wavelet", "mb_level",
                     "kinect_level", "butterworth_cutoff_hz", "learned_model", "cluster_fit"},
                    path, "settings");
                typo) {
                return *typo;
            }
            e.settings.filter = s.value("filter", "wavelet");
            if (e.settings.filter != "wavelet" && e.settings.filter != "butterworth") {
                return manifestError(path, "settings.filter",
                                     "expected \"wavelet\" or \"butterworth\"");
            }
            const std::string band = s.value("band", "thesis");
            if (band != "thesis" && band != "between") {
                return manifestError(path, "settings.band", "expected \"thesis\" or \"between\"");
            }
            e.settings.band = band == "thesis" ? BandMode::Thesis : BandMode::Between;
            e.settings.euler = s.value("euler", "ZYX");
            if (s.contains("ks_twist_repair") && !s.at("ks_twist_repair").is_boolean()) {
                return manifestError(path, "settings.ks_twist_repair", "expected true or false");
            }
            e.settings.ksTwistRepair = s.value("ks_twist_repair", true);
            if (!findEulerSequence(e.settings.euler)) {
                return manifestError(path, "settings.euler",
                                     "expected one of the 12 Euler sequences, e.g. ZYX");
            }
            e.settings.wavelet = s.value("wavelet", "db4");
            const auto& w = e.settings.wavelet;
            if (w.size() < 3 || w.size() > 4 || w.rfind("db", 0) != 0 ||
                w.find_first_not_of("0123456789", 2) != std::string::npos ||
                std::stoi(w.substr(2)) < 1 || std::stoi(w.substr(2)) > 10) {
                return manifestError(path, "settings.wavelet",
                                     "expected a Daubechies wavelet db1 … db10, found \"" + w +
                                         "\"");
            }
            for (const auto& [key, slot] : {std::pair{"mb_level", &e.settings.mbLevel},
                                            std::pair{"kinect_level", &e.settings.kinectLevel}}) {
                if (!s.contains(key)) {
                    continue;
                }
                const json& v = s.at(key);
                if (!v.is_number_integer() || v.get<int>() < kMinWaveletLevel ||
                    v.get<int>() > kMaxWaveletLevel) {
                    return manifestError(
                        path, std::string("settings.") + key,
                        "expected a wavelet level " + std::to_string(kMinWaveletLevel) + " … " +
                            std::to_string(kMaxWaveletLevel) + ", found " + v.dump());
                }
                *slot = v.get<int>();
            }
            if (s.contains("butterworth_cutoff_hz")) {
                const json& c = s.at("butterworth_cutoff_hz");
                if (c.is_string() && c.get<std::string>() == "auto") {
                    e.settings.butterworthCutoffHz = 0.0;
                } else if (c.is_number() && c.get<double>() > 0 && c.get<double>() < 50) {
                    e.settings.butterworthCutoffHz = c.get<double>();
                } else {
                    return manifestError(path, "settings.butterworth_cutoff_hz",
                                         "expected \"auto\" or a cut-off in Hz below 50, found " +
                                             c.dump());
                }
            }
            if (s.contains("learned_model")) {
                const json& m = s.at("learned_model");
                if (!m.is_string()) {
                    return manifestError(path, "settings.learned_model",
                                         "expected the path of a learned model, found " + m.dump());
                }
                // Kept absolute in memory, written relative to the session's folder again.
                std::filesystem::path mp(m.get<std::string>());
                if (!mp.empty() && mp.is_relative()) {
                    mp = std::filesystem::absolute(std::filesystem::path(path).parent_path() / mp);
                }
                e.settings.learnedModel = mp.lexically_normal().string();
            }
            e.settings.clusterFit = s.value("cluster_fit", "basis3");
            if (e.settings.clusterFit != "basis3" && e.settings.clusterFit != "svd") {
                return manifestError(path, "settings.cluster_fit",
                                     "expected \"basis3\" or \"svd\"");
            }
        }
    } catch (const json::exception& err) {
        return manifestError(path, "kinframe.json", std::string("malformed: ") + err.what());
    }
    return e;
}

Status saveEdits(const Edits& e, const std::string& path) {
    if (!e.readOnlyReason.empty()) {
        return makeError(e.readOnlyReason, path);
    }
    json j = json::parse(e.preservedJson.empty() ? "{}" : e.preservedJson, nullptr, false);
    if (!j.is_object()) {
        j = json::object();
    }
    j["format"] = "kinframe-edits";
    j["version"] = 1;
    const json oldEvents = baseOf(j, "events");
    json events = json::object();
    for (const auto& [key, te] : e.events) {
        json ev = baseOf(oldEvents, key);
        for (const char* stream : {"mb", "kinect1", "kinect2"}) {
            ev.erase(stream);
        }
        if (te.mb) {
            ev["mb"] = {te.mb->startS, te.mb->endS};
        }
        if (te.kinect1) {
            ev["kinect1"] = {te.kinect1->startS, te.kinect1->endS};
        }
        if (te.kinect2) {
            ev["kinect2"] = {te.kinect2->startS, te.kinect2->endS};
        }
        ev["source"] = te.source;
        events[key] = ev;
    }
    j["events"] = events;
    const json oldMethods = baseOf(j, "methods");
    json methods = json::object();
    for (const auto& [seg, st] : e.methods) {
        json m = baseOf(oldMethods, seg);
        m["method"] = std::string(toString(st.method));
        m["align"] = std::string(toString(st.align));
        m["branch"] = std::string(toString(st.branch));
        methods[seg] = m;
    }
    j["methods"] = methods;
    j["kinect_choice"] = e.kinectChoice;
    json excluded = baseOf(j, "excluded");
    excluded["subjects"] = e.excludedSubjects;
    excluded["trials"] = e.excludedTrials;
    j["excluded"] = excluded;
    json settings = baseOf(j, "settings");
    settings["filter"] = e.settings.filter;
    settings["band"] = e.settings.band == BandMode::Thesis ? "thesis" : "between";
    settings["euler"] = e.settings.euler;
    settings["ks_twist_repair"] = e.settings.ksTwistRepair;
    settings["wavelet"] = e.settings.wavelet;
    settings["mb_level"] = e.settings.mbLevel;
    settings["kinect_level"] = e.settings.kinectLevel;
    settings["cluster_fit"] = e.settings.clusterFit;
    settings["butterworth_cutoff_hz"] =
        e.settings.butterworthCutoffHz > 0 ? json(e.settings.butterworthCutoffHz) : json("auto");
    if (e.settings.learnedModel.empty()) {
        settings.erase("learned_model");
    } else {
        const auto folder = std::filesystem::absolute(std::filesystem::path(path).parent_path());
        const auto rel = std::filesystem::path(e.settings.learnedModel).lexically_relative(folder);
        settings["learned_model"] = rel.empty() ? e.settings.learnedModel : rel.generic_string();
    }
    j["settings"] = settings;
    return util::writeFileAtomically(path, j.dump(2) + "\n");
}

} // namespace kinframe::io
