#include "kinframe/model/movements.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <fstream>

namespace kinframe {

std::string getDefaultMovementsPath() {
    return std::string(KINFRAME_RESOURCES_DIR) + "/movements.json";
}

namespace {

// One movement entry; errors name the entry (the caller adds the file).
Result<MovementDef> parseMovement(const nlohmann::json& m) {
    MovementDef d;
    d.id = m.at("id").get<std::string>();
    d.name = m.value("name", d.id);
    if (m.contains("joints")) {
        for (const auto& j : m.at("joints")) {
            d.joints.push_back(j.get<std::string>());
        }
        if (d.joints.empty()) {
            return makeError("movement " + d.id + ": joints is an empty list");
        }
        d.joint = d.joints.front();
        if (m.contains("joint") && m.at("joint").get<std::string>() != d.joint) {
            return makeError("movement " + d.id + ": joint must be the first of joints");
        }
    } else {
        d.joint = m.at("joint").get<std::string>();
        d.joints = {d.joint};
    }
    const std::string axis = m.at("primary_axis").get<std::string>();
    d.primaryAxis = -1;
    for (int a = 0; a < 3; ++a) {
        if (axis == kAxisNames[a]) {
            d.primaryAxis = a;
        }
    }
    if (d.primaryAxis < 0) {
        return makeError("movement " + d.id + ": primary_axis must be xi, zeta or eta");
    }
    d.kinectJoint = m.at("kinect_joint").get<std::string>();
    d.mbCluster = m.at("mb_cluster").get<std::string>();
    return d;
}

} // namespace

Result<std::vector<MovementDef>> parseMovements(const std::string& jsonText,
                                                const std::string& source) {
    std::vector<MovementDef> out;
    try {
        const auto j = nlohmann::json::parse(jsonText);
        const auto& list = j.is_array() ? j : j.at("movements");
        for (const auto& m : list) {
            auto d = parseMovement(m);
            if (!d) {
                Error e = d.error();
                e.file = source;
                return e;
            }
            for (const auto& other : out) {
                if (other.id == d->id) {
                    return makeError("movement " + d->id + " is defined twice", source);
                }
            }
            out.push_back(std::move(*d));
        }
    } catch (const std::exception& e) {
        return makeError(std::string("malformed movement definitions: ") + e.what(), source);
    }
    return out;
}

Result<std::vector<MovementDef>> loadMovements(const std::string& path) {
    std::ifstream f(path, std::ios::binary);
    if (!f) {
        return makeError("cannot open file", path);
    }
    const std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    return parseMovements(text, path);
}

std::optional<MovementDef> findMovement(const std::vector<MovementDef>& all,
                                        const std::string& id) {
    for (const auto& m : all) {
        if (m.id == id) {
            return m;
        }
    }
    return std::nullopt;
}

bool MovementDef::analyses(const std::string& jointName) const {
    return std::find(joints.begin(), joints.end(), jointName) != joints.end();
}

} // namespace kinframe
