#pragma once
// Helpers to read the committed golden fixtures (tests/fixtures/*.json).

#include "kinframe/geometry/frame.h"

#include <nlohmann/json.hpp>

#include <fstream>
#include <stdexcept>
#include <string>

namespace kinframe::test {

inline nlohmann::json loadFixture(const std::string& name) {
    const std::string path = std::string(KINFRAME_FIXTURES_DIR) + "/" + name;
    std::ifstream f(path);
    if (!f) {
        throw std::runtime_error("missing fixture " + path);
    }
    return nlohmann::json::parse(f);
}

inline Vec3 toVec3(const nlohmann::json& j) {
    return Vec3(j.at(0).get<double>(), j.at(1).get<double>(), j.at(2).get<double>());
}

/// A 3×3 matrix written row-major (numpy's flatten()).
inline Mat3 toMat3(const nlohmann::json& j) {
    Mat3 m;
    for (int i = 0; i < 3; ++i) {
        for (int k = 0; k < 3; ++k) {
            m(i, k) = j.at(static_cast<size_t>(3 * i + k)).get<double>();
        }
    }
    return m;
}

inline double maxAbsDiff(const Mat3& a, const Mat3& b) {
    return (a - b).cwiseAbs().maxCoeff();
}
inline double maxAbsDiff(const Vec3& a, const Vec3& b) {
    return (a - b).cwiseAbs().maxCoeff();
}

} // namespace kinframe::test
