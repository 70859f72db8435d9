#pragma once
// What every reader's result must satisfy, for any bytes: an error naming the input, or a
// recording whose arrays agree in size, whose times are finite and increase and whose texts
// are UTF-8. Used by the libFuzzer targets (a violation traps) and by the ctest replay of
// tests/fuzz/regressions/.

#include "kinframe/io/recording.h"
#include "kinframe/io/text.h"

#include <cmath>
#include <string>
#include <string_view>
#include <utility>

namespace kinframe::fuzz {

/// "" when r is acceptable for an input called name, else what is wrong.
inline std::string problem(const Result<io::Recording>& r, const std::string& name) {
    if (!r.ok()) {
        if (r.error().file != name) {
            return "an error that does not name the input: " + r.error().str();
        }
        if (!io::isValidUtf8(r.error().str())) {
            return "an error message that is not UTF-8";
        }
        return "";
    }
    const io::Recording& rec = *r;
    const size_t cells = rec.frameCount() * rec.labelCount();
    if (rec.samples.size() != cells || rec.missing.size() != cells ||
        (!rec.states.empty() && rec.states.size() != cells)) {
        return "arrays that do not match frames × labels";
    }
    if ((!rec.orientations.empty() && rec.orientations.size() != cells) ||
        (!rec.rotations.empty() && rec.rotations.size() != cells)) {
        return "orientations or rotations that do not match frames × labels";
    }
    for (const auto& q : rec.orientations) {
        if (q.allFinite() ? std::abs(q.norm() - 1.0) > 1e-9 : !q.array().isNaN().all()) {
            return "an orientation neither a unit quaternion nor NaN";
        }
    }
    for (const auto& R : rec.rotations) {
        if (R.allFinite() ? std::abs(R.determinant() - 1.0) > 0.011 : !R.array().isNaN().all()) {
            return "a body rotation neither a rotation nor NaN";
        }
    }
    for (size_t k = 0; k < rec.times.size(); ++k) {
        if (!std::isfinite(rec.times[k]) || (k > 0 && !(rec.times[k] > rec.times[k - 1]))) {
            return "times that are not finite and increasing at frame " + std::to_string(k);
        }
    }
    for (const auto& l : rec.labels) {
        if (!io::isValidUtf8(l)) {
            return "a label that is not UTF-8";
        }
    }
    for (const auto& w : rec.warnings) {
        if (!io::isValidUtf8(w)) {
            return "a warning that is not UTF-8";
        }
    }
    return "";
}

/// A UI-PRMD Kinect pair in one input: the positions, a line "#ANGLES#", the angles; without
/// that line, the two halves.
inline std::pair<std::string_view, std::string_view> splitPair(std::string_view bytes) {
    const std::string_view mark = "#ANGLES#\n";
    const size_t at = bytes.find(mark);
    if (at != std::string_view::npos) {
        return {bytes.substr(0, at), bytes.substr(at + mark.size())};
    }
    return {bytes.substr(0, bytes.size() / 2), bytes.substr(bytes.size() / 2)};
}

inline void check(const Result<io::Recording>& r) {
    if (!problem(r, "fuzz").empty()) {
        __builtin_trap();
    }
}

} // namespace kinframe::fuzz
