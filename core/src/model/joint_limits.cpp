#include "kinframe/model/joint_limits.h"

#include "kinframe/util/files.h"
#include "kinframe/util/hash.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <mutex>

namespace kinframe {

namespace {
// The angle in (−180°, 180°].
double wrapDeg(double v) {
    const double w = std::remainder(v, 360.0);
    return w <= -180.0 ? w + 360.0 : w;
}
} // namespace

AxisLimit JointLimits::getBounds(const std::string& joint, int axis) const {
    const auto it = joints.find(joint);
    if (it == joints.end() || axis < 0 || axis > 2) {
        return {};
    }
    const AxisLimit& l = it->second[static_cast<size_t>(axis)];
    return {l.min - toleranceDeg, l.max + toleranceDeg};
}

int JointLimits::countOutside(const std::string& joint, int axis,
                              std::span<const double> degrees) const {
    const AxisLimit b = getBounds(joint, axis);
    int n = 0;
    for (double v : degrees) {
        const double w = wrapDeg(v);
        n += std::isfinite(v) && (w < b.min || w > b.max) ? 1 : 0;
    }
    return n;
}

void JointLimits::clamp(const std::string& joint, int axis, std::span<double> degrees) const {
    const AxisLimit b = getBounds(joint, axis);
    for (double& v : degrees) {
        if (std::isfinite(v)) {
            const double w = wrapDeg(v);
            if (w < b.min || w > b.max) {
                v = std::clamp(w, b.min, b.max);
            }
        }
    }
}

Result<std::shared_ptr<const JointLimits>> loadJointLimits(const std::string& path) {
    using nlohmann::json;
    auto text = util::readWholeFile(path);
    if (!text) {
        return text.error();
    }
    auto out = std::make_shared<JointLimits>();
    try {
        const json j = json::parse(*text);
        out->source = j.at("source").get<std::string>();
        out->toleranceDeg = j.value("tolerance_deg", 0.0);
        if (out->source.empty() || !(out->toleranceDeg >= 0.0)) {
            return makeError("joint limits: a source and a tolerance_deg ≥ 0 expected", path);
        }
        for (const auto& [name, axes] : j.at("joints").items()) {
            std::array<AxisLimit, 3> limits{};
            static const char* keys[3] = {"xi", "zeta", "eta"};
            for (size_t a = 0; a < 3; ++a) {
                if (!axes.contains(keys[a])) {
                    continue;
                }
                const auto v = axes.at(keys[a]).get<std::vector<double>>();
                if (v.size() != 2 || !(v[0] < v[1])) {
                    return makeError("joints." + name + "." + keys[a] +
                                         ": expected [min, max] with min < max",
                                     path);
                }
                limits[a] = {v[0], v[1]};
            }
            out->joints[name] = limits;
        }
    } catch (const json::exception& e) {
        return makeError(std::string("not a valid joint limits file: ") + e.what(), path);
    }
    out->signature = util::hashBytes(*text);
    return std::shared_ptr<const JointLimits>(std::move(out));
}

std::shared_ptr<const JointLimits> getDefaultJointLimits(std::string* error) {
    static std::once_flag once;
    static std::shared_ptr<const JointLimits> limits;
    static std::string failure;
    std::call_once(once, [] {
        auto l = loadJointLimits(std::string(KINFRAME_RESOURCES_DIR) + "/joint_limits.json");
        if (l) {
            limits = *l;
        } else {
            failure = l.error().str();
        }
    });
    if (error != nullptr) {
        *error = failure;
    }
    return limits;
}

} // namespace kinframe
