#include "kinframe/model/marker_match.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>

namespace kinframe {

std::string getDefaultMarkerSynonymsPath() {
    return std::string(KINFRAME_RESOURCES_DIR) + "/models/marker_synonyms.json";
}

Result<MarkerSynonyms> loadMarkerSynonyms(const std::string& path) {
    std::ifstream f(path);
    if (!f) {
        return makeError("cannot open the marker synonyms", path);
    }
    std::stringstream ss;
    ss << f.rdbuf();
    MarkerSynonyms s;
    try {
        const auto j = nlohmann::json::parse(ss.str());
        if (j.value("format", "") != "kinframe-marker-synonyms") {
            Error e;
            e.file = path;
            e.expected = "\"format\": \"kinframe-marker-synonyms\"";
            e.found = j.value("format", "no format");
            return e;
        }
        auto table = [&](const char* key, std::map<std::string, std::vector<std::string>>& out) {
            for (const auto& [k, v] : j.at(key).items()) {
                out[k] = v.get<std::vector<std::string>>();
            }
        };
        table("sided", s.sided);
        table("sideless", s.sideless);
        table("clusters", s.clusters);
    } catch (const nlohmann::json::exception& e) {
        return makeError(std::string("malformed marker synonyms: ") + e.what(), path);
    }
    return s;
}

namespace {

std::string lower(std::string s) {
    for (char& c : s) {
        c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    }
    return s;
}

} // namespace

std::string_view stripSubjectPrefix(std::string_view label) {
    const auto colon = label.find_last_of(':');
    return colon == std::string_view::npos ? label : label.substr(colon + 1);
}

std::vector<std::string> splitNameWords(const std::string& label) {
    std::vector<std::string> words;
    std::string cur;
    for (size_t i = 0; i < label.size(); ++i) {
        const auto c = static_cast<unsigned char>(label[i]);
        if (!std::isalnum(c)) {
            if (!cur.empty()) {
                words.push_back(lower(cur));
                cur.clear();
            }
            continue;
        }
        if (!cur.empty() && std::isupper(c) &&
            std::islower(static_cast<unsigned char>(cur.back()))) {
            words.push_back(lower(cur));
            cur.clear();
        }
        cur += static_cast<char>(c);
    }
    if (!cur.empty()) {
        words.push_back(lower(cur));
    }
    return words;
}

namespace {

std::string join(const std::vector<std::string>& w, size_t from, size_t to) {
    std::string s;
    for (size_t i = from; i < to; ++i) {
        s += w[i];
    }
    return s;
}

std::string findKey(const std::map<std::string, std::vector<std::string>>& table,
                    const std::string& name) {
    for (const auto& [key, names] : table) {
        if (std::find(names.begin(), names.end(), name) != names.end()) {
            return key;
        }
    }
    return "";
}

// The side-less marker a name (without its side) gives: a sided key or a cluster marker.
std::string matchSided(const std::string& name, const MarkerSynonyms& s) {
    if (name.empty()) {
        return "";
    }
    if (auto k = findKey(s.sided, name); !k.empty()) {
        return k;
    }
    const char last = name.back();
    if (last >= '1' && last <= '4') {
        if (auto k = findKey(s.clusters, name.substr(0, name.size() - 1)); !k.empty()) {
            return k + last;
        }
    }
    return "";
}

} // namespace

std::string matchMarkerLabel(const std::string& label, const MarkerSynonyms& synonyms) {
    const std::vector<std::string> w = splitNameWords(std::string(stripSubjectPrefix(label)));
    if (w.empty()) {
        return "";
    }
    const std::string all = join(w, 0, w.size());
    if (auto k = findKey(synonyms.sideless, all); !k.empty()) {
        return k;
    }
    auto sideOf = [](const std::string& word) -> char {
        if (word == "r" || word == "right") {
            return 'R';
        }
        if (word == "l" || word == "left") {
            return 'L';
        }
        return 0;
    };
    // The side as a word of its own (first or last), then glued to the front ("RightASI",
    // "RASI", "rightasis").
    struct Reading {
        char side;
        std::string rest;
    };
    std::vector<Reading> readings;
    if (w.size() > 1 && sideOf(w.front()) != 0) {
        readings.push_back({sideOf(w.front()), join(w, 1, w.size())});
    }
    if (w.size() > 1 && sideOf(w.back()) != 0) {
        readings.push_back({sideOf(w.back()), join(w, 0, w.size() - 1)});
    }
    for (const char* word : {"right", "left"}) {
        const std::string p = word;
        if (all.size() > p.size() && all.compare(0, p.size(), p) == 0) {
            readings.push_back({sideOf(p), all.substr(p.size())});
        }
    }
    if (all.size() > 1 && (all[0] == 'r' || all[0] == 'l')) {
        readings.push_back({all[0] == 'r' ? 'R' : 'L', all.substr(1)});
    }
    for (const Reading& r : readings) {
        if (auto k = matchSided(r.rest, synonyms); !k.empty()) {
            return std::string(1, r.side) + k;
        }
    }
    return "";
}

std::map<std::string, std::string> MarkerMapProposal::getMarkerMap() const {
    std::map<std::string, std::string> out;
    for (const auto& [marker, label] : matched) {
        // A subject prefix is not stored: it differs between subjects, and the readers' labels
        // are found behind it (prepareMb).
        if (const std::string_view name = stripSubjectPrefix(label); marker != name) {
            out[marker] = std::string(name);
        }
    }
    return out;
}

MarkerMapProposal proposeMarkerMap(const BodyModel& model, const std::vector<std::string>& labels,
                                   const MarkerSynonyms& synonyms) {
    MarkerMapProposal p;
    const auto measured = static_cast<size_t>(model.measuredCount);
    const std::vector<std::string> markers(model.mbLabels.begin(),
                                           model.mbLabels.begin() + static_cast<long>(measured));
    auto isMarker = [&](const std::string& m) {
        return std::find(markers.begin(), markers.end(), m) != markers.end();
    };
    std::vector<bool> used(labels.size(), false);
    // Exact names first, so that a lab's own "RKNE" never loses RKNEL to a synonym.
    for (size_t i = 0; i < labels.size(); ++i) {
        if (isMarker(labels[i]) && p.matched.count(labels[i]) == 0) {
            p.matched[labels[i]] = labels[i];
            used[i] = true;
        }
    }
    for (size_t i = 0; i < labels.size(); ++i) {
        if (used[i]) {
            continue;
        }
        const std::string m = matchMarkerLabel(labels[i], synonyms);
        if (m.empty() || !isMarker(m)) {
            p.unusedLabels.push_back(labels[i]);
            continue;
        }
        if (p.matched.count(m) != 0) {
            p.duplicates.push_back(labels[i] + " (also " + m + ")");
            continue;
        }
        p.matched[m] = labels[i];
    }
    for (const auto& m : markers) {
        if (p.matched.count(m) == 0) {
            p.unmatchedMarkers.push_back(m);
        }
    }
    return p;
}

std::vector<int> getSegmentMarkers(const BodyModel& model, const SegmentDef& segment,
                                   bool fromCluster) {
    std::set<int> points;
    if (segment.cluster >= 0) {
        for (int m : model.clusters[static_cast<size_t>(segment.cluster)].markers) {
            points.insert(m);
        }
        if (fromCluster) {
            return {points.begin(), points.end()};
        }
    }
    // The measured markers a point needs: itself, or a derived point's inputs.
    std::function<void(int)> need = [&](int point) {
        if (point < 0) {
            return;
        }
        if (point < model.measuredCount) {
            points.insert(point);
            return;
        }
        for (const DerivedPoint& d : model.derived) {
            if (d.index != point) {
                continue;
            }
            const bool bell =
                d.kind == DerivedPoint::Kind::BellRight || d.kind == DerivedPoint::Kind::BellLeft;
            for (int i :
                 bell ? std::vector<int>(model.pelvis.begin(), model.pelvis.end()) : d.inputs) {
                need(i);
            }
        }
    };
    const ThreePointDef& d = segment.mb;
    for (int p : {d.ends[0], d.ends[1], d.zeta.from, d.zeta.to, d.a.from, d.a.to}) {
        need(p);
    }
    return {points.begin(), points.end()};
}

std::string describeMissingMarkers(const BodyModel& model, const std::vector<int>& markers,
                                   const std::vector<bool>& present) {
    std::string missing;
    for (int p : markers) {
        if (static_cast<size_t>(p) >= present.size() || !present[static_cast<size_t>(p)]) {
            missing += (missing.empty() ? "" : ", ") + model.mbLabels[static_cast<size_t>(p)];
        }
    }
    return missing.empty() ? "" : "no " + missing;
}

std::map<std::string, std::string> findUnavailableSegments(const BodyModel& model,
                                                           const std::vector<bool>& present) {
    std::map<std::string, std::string> out;
    for (const SegmentDef& s : model.segments) {
        if (auto why = describeMissingMarkers(model, getSegmentMarkers(model, s, false), present);
            !why.empty()) {
            out[s.name] = why;
        }
    }
    return out;
}

} // namespace kinframe
