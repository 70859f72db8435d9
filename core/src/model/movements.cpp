#include "kinframe/model/movements.h"

#include <nlohmann/json.hpp>

#include <fstream>

namespace kinframe {

std::string getDefaultMovementsPath() {
    return std::string(KINFRAME_RESOURCES_DIR) + "/movements.json";
}

Result<std::vector<MovementDef>> loadMovements(const std::string& path) {
    std::ifstream f(path, std::ios::binary);
    if (!f) {
        return makeError("cannot open file", path);
    }
    std::vector<MovementDef> out;
    try {
        const auto j = nlohmann::json::parse(f);
        for (const auto& m : j.at("movements")) {
            MovementDef d;
            d.id = m.at("id").get<std::string>();
            d.name = m.at("name").get<std::string>();
            d.joint = m.at("joint").get<std::string>();
            const std::string axis = m.at("primary_axis").get<std::string>();
            d.primaryAxis = -1;
            for (int a = 0; a < 3; ++a) {
                if (axis == kAxisNames[a]) {
                    d.primaryAxis = a;
                }
            }
            if (d.primaryAxis < 0) {
                return makeError("movement " + d.id + ": primary_axis must be xi, zeta or eta",
                                 path);
            }
            d.kinectJoint = m.at("kinect_joint").get<std::string>();
            d.mbCluster = m.at("mb_cluster").get<std::string>();
            out.push_back(d);
        }
    } catch (const std::exception& e) {
        return makeError(std::string("malformed movements file: ") + e.what(), path);
    }
    return out;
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

} // namespace kinframe
