#include "kinframe/io/angle_map.h"

#include "resource_folder.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>

namespace kinframe::io {

namespace {

using nlohmann::json;

Result<AngleMap> parseAngleMap(const json& j, const std::string& path) {
    if (j.value("format", "") != "kinframe-angle-map") {
        return makeError("\"format\" must be \"kinframe-angle-map\"", path);
    }
    AngleMap m;
    m.id = j.at("id").get<std::string>();
    m.about = j.value("about", "");
    m.recognise = j.at("recognise").get<std::vector<std::string>>();
    const json entries = j.at("coordinates");
    for (const json& e : entries) {
        AngleMapEntry a;
        a.joint = e.at("joint").get<std::string>();
        const std::string axis = e.at("axis").get<std::string>();
        a.axis = axis == "xi" ? 0 : axis == "zeta" ? 1 : axis == "eta" ? 2 : -1;
        if (a.axis < 0) {
            return makeError("coordinates: axis \"" + axis + "\" is not xi, zeta or eta", path);
        }
        a.column = e.at("column").get<std::string>();
        a.sign = e.value("sign", 1.0);
        a.offsetDeg = e.value("offset_deg", 0.0);
        if (a.sign != 1.0 && a.sign != -1.0) {
            return makeError("coordinates: sign must be 1 or -1", path);
        }
        m.entries.push_back(a);
    }
    return m;
}

Result<AngleMap> loadAngleMap(const std::string& path) {
    return detail::loadJsonFile(path, "angle map", parseAngleMap);
}

} // namespace

Result<const std::vector<AngleMap>*> getAngleMaps() {
    return detail::getResourceFolder<AngleMap>(std::string(KINFRAME_RESOURCES_DIR) + "/angles",
                                               loadAngleMap);
}

Result<const AngleMap*> findAngleMapFor(const MotionTable& table) {
    auto maps = getAngleMaps();
    if (!maps) {
        return maps.error();
    }
    std::string tried;
    for (const AngleMap& m : **maps) {
        const bool all =
            std::all_of(m.recognise.begin(), m.recognise.end(),
                        [&](const std::string& c) { return table.findColumn(c) >= 0; });
        if (all) {
            return &m;
        }
        tried += (tried.empty() ? "" : ", ") + m.id;
    }
    Error e;
    e.file = table.file;
    e.expected = "the coordinates of a known angle map (resources/angles: " + tried + ")";
    e.found = std::to_string(table.columns.size()) + " other columns";
    return e;
}

double getMappedAngle(const MotionTable& table, const AngleMapEntry& e, size_t row) {
    const int c = table.findColumn(e.column);
    if (c < 0 || row >= table.rowCount()) {
        return NAN;
    }
    const double v = table.at(row, static_cast<size_t>(c));
    const double deg = table.inDegrees ? v : v * 180.0 / M_PI;
    return e.sign * deg + e.offsetDeg;
}

} // namespace kinframe::io
