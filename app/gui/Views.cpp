#include "Views.h"

namespace kinframe::app {

widgets::AngleSource makeAngleSource(const SessionController& c) {
    widgets::AngleSource s;
    s.mb = [&c](size_t trial) -> const std::vector<double>* {
        const auto& a = c.getSnapshot().mbAngles;
        return trial < a.size() ? a[trial].get() : nullptr;
    };
    s.kinect = [&c](size_t trial, const std::string& row, int joint) -> const std::vector<double>* {
        return joint < 0 ? nullptr
                         : c.getSnapshot().getJointSeries(trial, row, static_cast<size_t>(joint));
    };
    if (c.getData() != nullptr) {
        for (const auto& seg : c.getData()->model.segments) {
            s.selected.emplace_back(toString(c.getEdits().getSegmentSettings(seg.name).method));
        }
    }
    return s;
}

} // namespace kinframe::app
