#include "kinframe/util/ticks.h"

#include <cmath>
#include <vector>

namespace kinframe {

NiceTicks calcNiceTicks(double lo, double hi, int maxTicks, bool degrees) {
    NiceTicks t;
    if (!std::isfinite(lo) || !std::isfinite(hi) || maxTicks < 1) {
        return t;
    }
    if (hi < lo) {
        const double s = lo;
        lo = hi;
        hi = s;
    }
    if (hi - lo < 1e-12) {
        lo -= 0.5;
        hi += 0.5;
    }
    const double raw = (hi - lo) / maxTicks;
    // Candidate steps in increasing order: 1, 2, 2.5, 5 × 10^k around raw; for degrees, from 5°
    // on, 5, 10, 15, 30, 45, 90, 180, 360 instead.
    std::vector<double> steps;
    const double mag = std::pow(10.0, std::floor(std::log10(raw)));
    for (double m : {1.0, 2.0, 2.5, 5.0, 10.0, 20.0, 25.0, 50.0, 100.0}) {
        if (!degrees || m * mag < 5.0) {
            steps.push_back(m * mag);
        }
    }
    if (degrees) {
        for (double s : {5.0, 10.0, 15.0, 30.0, 45.0, 90.0, 180.0, 360.0, 720.0, 1440.0}) {
            steps.push_back(s);
        }
    }
    for (double step : steps) {
        if (step < raw * (1 - 1e-12)) {
            continue;
        }
        t.step = step;
        t.lo = std::floor(lo / step + 1e-9) * step;
        t.hi = std::ceil(hi / step - 1e-9) * step;
        // Widening to whole steps can add an interval at each end: the next step if it must.
        if ((t.hi - t.lo) / step <= maxTicks + 1e-9) {
            return t;
        }
    }
    // Beyond the candidates (huge ranges): powers of ten.
    double step = std::pow(10.0, std::ceil(std::log10(hi - lo)));
    t.step = step;
    t.lo = std::floor(lo / step) * step;
    t.hi = std::ceil(hi / step) * step;
    return t;
}

} // namespace kinframe
