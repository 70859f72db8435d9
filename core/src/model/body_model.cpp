#include "kinframe/model/body_model.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <limits>

namespace kinframe {

namespace {

using nlohmann::json;

Result<json> readJson(const std::string& path) {
    std::ifstream f(path, std::ios::binary);
    if (!f) {
        return makeError("cannot open file", path);
    }
    try {
        return json::parse(f);
    } catch (const json::parse_error& e) {
        Error err;
        err.file = path;
        err.message = std::string("not valid JSON: ") + e.what();
        return err;
    }
}

// Looks a label up or fails with the JSON context named.
struct Resolver {
    const BodyModel& model;
    const std::string& file;
    std::string error;

    int mb(const std::string& label, const std::string& where) {
        if (auto i = model.findMbIndex(label)) {
            return *i;
        }
        if (error.empty()) {
            error = where + ": unknown marker-based point \"" + label + "\"";
        }
        return 0;
    }
    int kinect(const std::string& label, const std::string& where) {
        if (auto i = model.findKinectIndex(label)) {
            return *i;
        }
        if (error.empty()) {
            error = where + ": unknown Kinect joint \"" + label + "\"";
        }
        return 0;
    }
};

template <class F> PointDiff readDiff(const json& j, F&& resolve) {
    if (!j.is_array() || j.size() != 2) {
        throw std::invalid_argument("expected a pair of labels [A, B]");
    }
    return PointDiff{resolve(j.at(0).get<std::string>()), resolve(j.at(1).get<std::string>())};
}

template <class F> ThreePointDef readThreePoint(const json& j, F&& resolve) {
    ThreePointDef d;
    const PointDiff ends = readDiff(j.at("ends"), resolve);
    d.ends = {ends.from, ends.to};
    d.zeta = readDiff(j.at("zeta"), resolve);
    d.a = readDiff(j.at("a"), resolve);
    const std::string kind = j.at("kind").get<std::string>();
    if (kind != "eta" && kind != "xi") {
        throw std::invalid_argument("kind must be \"eta\" or \"xi\", found \"" + kind + "\"");
    }
    d.kind = kind == "eta" ? ThreePointKind::Eta : ThreePointKind::Xi;
    d.s = j.at("s").get<double>();
    if (d.s != 1.0 && d.s != -1.0) {
        throw std::invalid_argument("s must be 1 or -1");
    }
    return d;
}

} // namespace

std::optional<int> BodyModel::findMbIndex(const std::string& label) const {
    for (size_t i = 0; i < mbLabels.size(); ++i) {
        if (mbLabels[i] == label) {
            return static_cast<int>(i);
        }
    }
    return std::nullopt;
}

std::optional<int> BodyModel::findKinectIndex(const std::string& label) const {
    for (size_t i = 0; i < kinectLabels.size(); ++i) {
        if (kinectLabels[i] == label || kinectSdkNames[i] == label) {
            return static_cast<int>(i);
        }
    }
    return std::nullopt;
}

namespace {
template <class T>
std::optional<int> findByName(const std::vector<T>& items, const std::string& n) {
    for (size_t i = 0; i < items.size(); ++i) {
        if (items[i].name == n) {
            return static_cast<int>(i);
        }
    }
    return std::nullopt;
}
} // namespace

std::optional<int> BodyModel::findSegment(const std::string& n) const {
    return findByName(segments, n);
}
std::optional<int> BodyModel::findJoint(const std::string& n) const {
    return findByName(joints, n);
}
std::optional<int> BodyModel::findCluster(const std::string& n) const {
    return findByName(clusters, n);
}

std::string getDefaultModelsDir() {
    return std::string(KINFRAME_RESOURCES_DIR) + "/models";
}

Result<BodyModel> loadBodyModel(const std::string& modelsDir, const std::string& preset) {
    const std::string bodyPath = modelsDir + "/body.json";
    const std::string presetPath = modelsDir + "/" + preset + ".json";
    auto body = readJson(bodyPath);
    if (!body) {
        return body.error();
    }
    if (!std::filesystem::is_regular_file(presetPath)) {
        // Name the presets there are (every .json of the folder but body.json).
        std::vector<std::string> names;
        std::error_code ec;
        for (const auto& e : std::filesystem::directory_iterator(modelsDir, ec)) {
            const auto p = e.path();
            if (p.extension() == ".json" && p.stem() != "body" && p.stem() != "marker_synonyms") {
                names.push_back(p.stem().string());
            }
        }
        std::sort(names.begin(), names.end());
        std::string list;
        for (const auto& n : names) {
            list += (list.empty() ? "" : ", ") + n;
        }
        Error e;
        e.file = presetPath;
        e.expected = "a model preset: one of " + list;
        e.found = "\"" + preset + "\"";
        return e;
    }
    auto pre = readJson(presetPath);
    if (!pre) {
        return pre.error();
    }
    BodyModel m;
    std::string file = bodyPath;
    try {
        const json& b = *body;
        // The marker set: the preset's own when it lists "markers", else body.json's.
        const bool own = pre->contains("markers");
        const json& ms = own ? *pre : b;
        const std::string msPath = own ? presetPath : bodyPath;
        file = msPath;
        for (const auto& l : ms.at(own ? "markers" : "anatomical_markers")) {
            m.mbLabels.push_back(l.get<std::string>());
        }
        m.anatomicalCount = static_cast<int>(m.mbLabels.size());
        const json clusters = ms.value("clusters", json::object());
        for (const auto& [name, markers] : clusters.items()) {
            ClusterDef c;
            c.name = name;
            if (markers.size() != 4) {
                return makeError("cluster " + name + ": expected 4 markers", msPath);
            }
            for (size_t i = 0; i < 4; ++i) {
                // A cluster may group markers of the set (a representative point) or bring its
                // own labels.
                const std::string label = markers.at(i).get<std::string>();
                if (auto at = m.findMbIndex(label); at && *at < m.anatomicalCount) {
                    c.markers[i] = *at;
                    continue;
                }
                c.markers[i] = static_cast<int>(m.mbLabels.size());
                m.mbLabels.push_back(label);
            }
            m.clusters.push_back(c);
        }
        m.measuredCount = static_cast<int>(m.mbLabels.size());
        const json derived = ms.value("derived", json::array());
        for (const auto& d : derived) {
            m.mbLabels.push_back(d.at("name").get<std::string>());
        }
        for (const auto& kj : b.at("kinect_joints")) {
            m.kinectLabels.push_back(kj.at(0).get<std::string>());
            m.kinectSdkNames.push_back(kj.at(1).get<std::string>());
        }
        if (m.kinectLabels.size() != 25) {
            return makeError("expected 25 Kinect joints", bodyPath);
        }
        Resolver res{m, file, {}};
        bool bell = false;
        size_t derivedIndex = static_cast<size_t>(m.measuredCount);
        for (const auto& d : derived) {
            DerivedPoint dp;
            dp.index = static_cast<int>(derivedIndex++);
            const std::string name = d.at("name").get<std::string>();
            const std::string where = "derived " + name;
            // Inputs by label, each defined before this point.
            auto inputs = [&](const json& list, size_t count) -> Status {
                if (!list.is_array() || (count > 0 && list.size() != count)) {
                    return makeError(where + ": expected " +
                                         (count > 0 ? std::to_string(count) + " labels"
                                                    : std::string("a list of labels")),
                                     msPath);
                }
                for (const auto& in : list) {
                    const int idx = res.mb(in.get<std::string>(), where);
                    if (idx >= dp.index) {
                        return makeError(where + " uses a point defined after it", msPath);
                    }
                    dp.inputs.push_back(idx);
                }
                return Ok{};
            };
            auto distance = [&]() -> Status {
                if (!d.contains("distance_m") || !d.at("distance_m").is_number()) {
                    return makeError(where + ": expected \"distance_m\" (metres)", msPath);
                }
                dp.distance = d.at("distance_m").get<double>();
                return Ok{};
            };
            Status st = Ok{};
            if (d.contains("mean")) {
                dp.kind = DerivedPoint::Kind::Mean;
                st = inputs(d.at("mean"), 0);
            } else if (d.contains("bell")) {
                const std::string side = d.at("bell").get<std::string>();
                if (side != "right" && side != "left") {
                    return makeError(where + ": bell must be \"right\" or \"left\"", msPath);
                }
                dp.kind =
                    side == "right" ? DerivedPoint::Kind::BellRight : DerivedPoint::Kind::BellLeft;
                bell = true;
            } else if (d.contains("chord")) {
                dp.kind = DerivedPoint::Kind::Chord;
                st = inputs(d.at("chord"), 3);
                const std::string side = d.value("side", "");
                if (side != "toward" && side != "away") {
                    return makeError(where + ": expected \"side\": \"toward\" or \"away\"", msPath);
                }
                dp.side = side == "toward" ? 1.0 : -1.0;
                if (st) {
                    st = distance();
                }
            } else if (d.contains("offset")) {
                dp.kind = DerivedPoint::Kind::Offset;
                st = inputs(d.at("offset"), 3);
                if (st) {
                    st = distance();
                }
            } else if (d.contains("normal")) {
                dp.kind = DerivedPoint::Kind::Normal;
                st = inputs(d.at("normal"), 5);
                if (st) {
                    st = distance();
                }
            } else {
                return makeError(where + ": expected \"mean\", \"bell\", \"chord\", "
                                         "\"offset\" or \"normal\"",
                                 msPath);
            }
            if (!st) {
                return st.error();
            }
            m.derived.push_back(dp);
        }
        if (bell) {
            const char* pelvisLabels[4] = {"RASI", "LASI", "RPSI", "LPSI"};
            for (size_t i = 0; i < 4; ++i) {
                m.pelvis[i] = res.mb(pelvisLabels[i], "pelvis (Bell's hip joint centres)");
            }
        }
        const json registration = ms.value("registration", json::array());
        const json sticks = ms.value("sticks", json::array());
        for (const auto& pr : registration) {
            m.registration.push_back({res.kinect(pr.at(0).get<std::string>(), "registration"),
                                      res.mb(pr.at(1).get<std::string>(), "registration")});
        }
        for (const auto& st : sticks) {
            m.mbSticks.push_back({res.mb(st.at(0).get<std::string>(), "sticks"),
                                  res.mb(st.at(1).get<std::string>(), "sticks")});
        }
        if (!res.error.empty()) {
            return makeError(res.error, msPath);
        }

        file = presetPath;
        const json& p = *pre;
        if (p.value("format", "") != "kinframe-model") {
            return makeError("expected \"format\": \"kinframe-model\"", presetPath);
        }
        m.name = p.at("name").get<std::string>();
        for (const auto& s : p.at("segments")) {
            SegmentDef seg;
            seg.name = s.at("name").get<std::string>();
            const std::string where = "segment " + seg.name;
            auto mbResolve = [&](const std::string& l) { return res.mb(l, where); };
            auto kResolve = [&](const std::string& l) { return res.kinect(l, where); };
            seg.mb = readThreePoint(s.at("mb"), mbResolve);
            seg.kinect = readThreePoint(s.at("kinect"), kResolve);
            seg.kinectN = readDiff(s.at("kinect").at("n"), kResolve);
            if (s.at("kinect").contains("ks")) {
                const json& ks = s.at("kinect").at("ks");
                seg.ksJoint = kResolve(ks.at("joint").get<std::string>());
                const json& axes = ks.at("axes");
                if (!axes.is_array() || axes.size() != 3) {
                    return makeError(where + ": ks.axes must list three signed axes", presetPath);
                }
                for (int c = 0; c < 3; ++c) {
                    const std::string a = axes.at(static_cast<size_t>(c)).get<std::string>();
                    const bool neg = !a.empty() && a[0] == '-';
                    const std::string name = neg ? a.substr(1) : a;
                    if (name != "x" && name != "y" && name != "z") {
                        return makeError(where + ": ks.axes entry \"" + a +
                                             "\" is not x, y or z with an optional sign",
                                         presetPath);
                    }
                    seg.ksAxes.col(c) = Vec3::Zero();
                    seg.ksAxes(name[0] - 'x', c) = neg ? -1.0 : 1.0;
                }
                if (std::abs(seg.ksAxes.determinant() - 1.0) > 1e-9) {
                    return makeError(where + ": ks.axes must form a right-handed frame",
                                     presetPath);
                }
            }
            if (s.contains("cluster")) {
                const auto c = m.findCluster(s.at("cluster").get<std::string>());
                if (!c) {
                    return makeError(where + ": unknown cluster", presetPath);
                }
                seg.cluster = *c;
            }
            const json landmarks = s.value("landmarks", json::array());
            for (const auto& l : landmarks) {
                seg.landmarks.push_back(mbResolve(l.get<std::string>()));
            }
            m.segments.push_back(seg);
        }
        if (!res.error.empty()) {
            return makeError(res.error, presetPath);
        }
        file = bodyPath;
        for (const auto& j : b.at("joints")) {
            JointDef jd;
            jd.name = j.at("name").get<std::string>();
            const auto parent = m.findSegment(j.at("parent").get<std::string>());
            const auto child = m.findSegment(j.at("child").get<std::string>());
            if (!parent || !child) {
                return makeError("joint " + jd.name +
                                     ": parent or child is not a segment of preset " + m.name,
                                 bodyPath);
            }
            jd.parent = *parent;
            jd.child = *child;
            m.joints.push_back(jd);
        }
    } catch (const std::exception& e) {
        return makeError(std::string("malformed model: ") + e.what(), file);
    }
    return m;
}

std::array<Vec3, 2> calcBellHipJointCentres(const Vec3& rasi, const Vec3& lasi, const Vec3& rpsi,
                                            const Vec3& lpsi) {
    // METHODS.md §3, seed appendix B eqs 54-63.
    const Vec3 nan = Vec3::Constant(std::numeric_limits<double>::quiet_NaN());
    const auto xi = findUnit(rasi - lasi);
    const Vec3 midPsi = 0.5 * (rpsi + lpsi);
    const Vec3 v3 = (rasi - midPsi).cross(lasi - midPsi);
    if (!xi) {
        return {nan, nan};
    }
    const auto eta = findUnit(v3.cross(*xi));
    if (!eta) {
        return {nan, nan};
    }
    const Vec3 zeta = xi->cross(*eta);
    Mat3 Rp;
    Rp.col(0) = *eta;
    Rp.col(1) = zeta;
    Rp.col(2) = *xi;
    const Vec3 origin = 0.5 * (rasi + lasi);
    const double pw = (rasi - lasi).norm();
    return {Rp * Vec3(-0.19 * pw, -0.30 * pw, 0.36 * pw) + origin,
            Rp * Vec3(-0.19 * pw, -0.30 * pw, -0.36 * pw) + origin};
}

Vec3 calcChordPoint(const Vec3& a, const Vec3& b, const Vec3& c, double d, double side) {
    const Vec3 nan = Vec3::Constant(std::numeric_limits<double>::quiet_NaN());
    const Vec3 ab = a - b;
    const double len = ab.norm();
    if (!(len > d) || !(d > 0.0)) {
        return nan;
    }
    const Vec3 u = ab / len;
    // The in-plane direction perpendicular to ab, toward c.
    const auto v = findUnit((c - b) - (c - b).dot(u) * u);
    if (!v) {
        return nan;
    }
    // J = b + d (cos φ u + sin φ v) with cos φ = d / |ab| (Thales: the angle at J is right).
    const double cosPhi = d / len;
    const double sinPhi = std::sqrt(1.0 - cosPhi * cosPhi);
    return b + d * (cosPhi * u + side * sinPhi * *v);
}

void calcDerivedPoints(const BodyModel& model, std::span<Vec3> p) {
    const Vec3 nan = Vec3::Constant(std::numeric_limits<double>::quiet_NaN());
    bool bellDone = false;
    std::array<Vec3, 2> hjc{};
    auto in = [&](const DerivedPoint& d, size_t i) -> const Vec3& {
        return p[static_cast<size_t>(d.inputs[i])];
    };
    for (const DerivedPoint& d : model.derived) {
        Vec3& out = p[static_cast<size_t>(d.index)];
        if (d.kind == DerivedPoint::Kind::Mean) {
            Vec3 sum = Vec3::Zero();
            for (int i : d.inputs) {
                sum += p[static_cast<size_t>(i)];
            }
            out = sum / static_cast<double>(d.inputs.size());
        } else if (d.kind == DerivedPoint::Kind::Chord) {
            out = calcChordPoint(in(d, 0), in(d, 1), in(d, 2), d.distance, d.side);
        } else if (d.kind == DerivedPoint::Kind::Offset) {
            const auto dir = findUnit(in(d, 1) - in(d, 2));
            out = dir ? Vec3(in(d, 0) + d.distance * *dir) : nan;
        } else if (d.kind == DerivedPoint::Kind::Normal) {
            const auto dir = findUnit((in(d, 1) - in(d, 2)).cross(in(d, 3) - in(d, 4)));
            out = dir ? Vec3(in(d, 0) + d.distance * *dir) : nan;
        } else {
            if (!bellDone) {
                const auto& pv = model.pelvis;
                hjc = calcBellHipJointCentres(
                    p[static_cast<size_t>(pv[0])], p[static_cast<size_t>(pv[1])],
                    p[static_cast<size_t>(pv[2])], p[static_cast<size_t>(pv[3])]);
                bellDone = true;
            }
            out = d.kind == DerivedPoint::Kind::BellRight ? hjc[0] : hjc[1];
        }
    }
}

Frame calcThreePointFrame(const ThreePointDef& def, std::span<const Vec3> points, unsigned& flags) {
    const ThreePointFrame tp =
        calcThreePoint(def.zeta.calc(points), def.a.calc(points), def.kind, def.s);
    Frame f;
    if (!tp.valid) {
        flags |= kFlagInvalid;
        return makeInvalidFrame();
    }
    if (tp.conditioning < kIllConditioned) {
        flags |= kFlagIllConditioned;
    }
    f.R = tp.R;
    f.origin =
        0.5 * (points[static_cast<size_t>(def.ends[0])] + points[static_cast<size_t>(def.ends[1])]);
    return f;
}

Vec3 calcTwoPointDirection(const SegmentDef& seg, std::span<const Vec3> kinectPoints) {
    const auto n = findUnit(seg.kinectN.calc(kinectPoints));
    return n ? *n : Vec3::Constant(std::numeric_limits<double>::quiet_NaN());
}

} // namespace kinframe
