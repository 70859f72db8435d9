#pragma once
// OpenSim storage files (.mot, .sto): a header ending in "endheader" (nRows, nColumns,
// inDegrees), a row of column names, then rows of numbers — the joint angles of an inverse
// kinematics (OpenCap's walk.mot) that a trial may carry beside its markers and skeleton.

#include "kinframe/util/result.h"

#include <string>
#include <string_view>
#include <vector>

namespace kinframe::io {

struct MotionTable {
    std::string file;
    std::string name;                 // the header's first line ("Coordinates")
    std::vector<std::string> columns; // without "time"
    std::vector<double> times;        // s, increasing
    std::vector<double> values;       // rows × columns, as in the file
    bool inDegrees = true;            // rotations in degrees ("inDegrees=yes"; else radians)
    [[nodiscard]] size_t rowCount() const { return times.size(); }
    [[nodiscard]] double at(size_t row, size_t column) const {
        return values[row * columns.size() + column];
    }
    /// Index of a column by name, or −1.
    [[nodiscard]] int findColumn(const std::string& name) const;
};

Result<MotionTable> readOpenSimStorage(const std::string& path);
Result<MotionTable> parseOpenSimStorage(std::string_view text, const std::string& name);
/// Whether a file's start looks like an OpenSim storage (a header line "endheader" within the
/// first lines, or "version=" / "nRows=" keys).
bool sniffOpenSimStorage(std::string_view head);

/// A UI-PRMD Vicon angles file (the dataset's Plug-in Gait model outputs beside its positions
/// files): comma-separated rows of 117 numbers, no header, no times (nominal 100 Hz). The
/// dataset names no channel, so the columns are angle_0 … angle_116 by their index (the hip
/// and knee flexion channels KinFrame checks its Plug-in Gait preset against are 45, 48, 57
/// and 60: README "A real cohort").
Result<MotionTable> readUiPrmdViconAngles(const std::string& path);
Result<MotionTable> parseUiPrmdViconAngles(std::string_view text, const std::string& name);

} // namespace kinframe::io
