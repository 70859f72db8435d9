#pragma once
// Reading the simulator's truth.csv (SIMULATOR.md, Ground truth) in tests.

#include "kinframe/signal/spline.h"

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace kinframe::test {

struct Truth {
    std::map<std::string, std::pair<double, double>> events; // 10 %-of-peak crossings per stream
    std::pair<double, double> repetition{NAN, NAN};          // the profile's onset and end (MB)
    std::map<std::string, double> kinectError;               // kinect1/kinect2 → metres
    std::vector<std::string> columns;
    std::vector<double> time;
    std::map<std::string, std::vector<double>> values;

    /// Column values at the 101 normalised times of (start, end).
    [[nodiscard]] std::vector<double> normalised(const std::string& column, double start,
                                                 double end) const {
        auto s = CubicSpline::make(time, values.at(column));
        std::vector<double> out;
        for (int p = 0; p <= 100; ++p) {
            out.push_back(s->eval(start + p / 100.0 * (end - start)));
        }
        return out;
    }
};

inline Truth readTruth(const std::string& path) {
    Truth t;
    std::ifstream f(path);
    std::string line;
    while (std::getline(f, line)) {
        if (line.rfind("# events ", 0) == 0) {
            std::istringstream ss(line.substr(9));
            std::string stream;
            double a = 0, b = 0;
            ss >> stream >> a >> b;
            t.events[stream] = {a, b};
        } else if (line.rfind("# repetition mb ", 0) == 0) {
            std::istringstream ss(line.substr(16));
            ss >> t.repetition.first >> t.repetition.second;
        } else if (line.rfind("# kinect_error_m ", 0) == 0) {
            std::istringstream ss(line.substr(17));
            std::string name;
            double v = 0;
            while (ss >> name >> v) {
                t.kinectError[name] = v;
            }
        } else if (line.rfind("#", 0) == 0) {
            continue;
        } else if (t.columns.empty()) {
            std::stringstream ss(line);
            std::string c;
            while (std::getline(ss, c, ',')) {
                t.columns.push_back(c);
            }
        } else {
            std::stringstream ss(line);
            std::string c;
            size_t i = 0;
            while (std::getline(ss, c, ',')) {
                const double v = std::stod(c);
                if (i == 0) {
                    t.time.push_back(v);
                } else {
                    t.values[t.columns[i]].push_back(v);
                }
                ++i;
            }
        }
    }
    return t;
}

} // namespace kinframe::test
