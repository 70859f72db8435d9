#pragma once
// What the end-to-end tests share: simulated sessions, processing, and curve comparisons.

#include "kinframe/io/session.h"
#include "kinframe/pipeline/analysis.h"
#include "kinframe/pipeline/session_data.h"
#include "kinframe/sim/simulator.h"
#include "simulated.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace kinframe::test {

inline const std::string kTemp = std::string(KINFRAME_TEST_TEMP) + "/pipeline";

// Generates a session once per test run.
inline std::string makeSession(const std::string& name, const std::string& preset, bool ideal,
                               int subjects = 0, const std::string& tracker = "kinect_v2") {
    const std::string dir = kTemp + "/" + name;
    auto o = sim::makePreset(preset);
    EXPECT_TRUE(o.ok());
    o->ideal = ideal;
    o->tracker = tracker;
    if (subjects > 0) {
        o->subjects = subjects;
    }
    EXPECT_TRUE(test::simulateOnce(*o, dir)) << dir;
    return dir;
}

struct Processed {
    std::shared_ptr<const pipeline::SessionData> data;
    std::unique_ptr<pipeline::Analysis> analysis;
};

inline Processed process(const std::string& dir, io::Edits edits = {},
                         std::optional<pipeline::ProcessingOptions> options = std::nullopt) {
    auto session = io::loadSession(dir);
    EXPECT_TRUE(session.ok()) << session.error().str();
    auto data = pipeline::prepareSession(*session, edits,
                                         options.value_or(pipeline::makeProcessingOptions(edits)));
    EXPECT_TRUE(data.ok()) << data.error().str();
    Processed p;
    p.data = std::make_shared<const pipeline::SessionData>(std::move(*data));
    p.analysis = std::make_unique<pipeline::Analysis>(p.data);
    p.analysis->recompute(pipeline::makeAnalysisSettings(p.data->model, edits));
    return p;
}

inline std::vector<double> slice(const std::vector<double>& angles, size_t joint, int axis) {
    const size_t off = (joint * 3 + static_cast<size_t>(axis)) * 101;
    return std::vector<double>(angles.begin() + static_cast<long>(off),
                               angles.begin() + static_cast<long>(off + 101));
}

inline double maxAbsDiff(const std::vector<double>& a, const std::vector<double>& b) {
    double m = 0;
    for (size_t i = 0; i < a.size(); ++i) {
        m = std::max(m, std::abs(a[i] - b[i]));
    }
    return m;
}

inline double rmseWithoutOffset(const std::vector<double>& a, const std::vector<double>& b) {
    double mean = 0;
    for (size_t i = 0; i < a.size(); ++i) {
        mean += (a[i] - b[i]) / static_cast<double>(a.size());
    }
    double ss = 0;
    for (size_t i = 0; i < a.size(); ++i) {
        ss += std::pow(a[i] - b[i] - mean, 2);
    }
    return std::sqrt(ss / static_cast<double>(a.size()));
}

} // namespace kinframe::test
