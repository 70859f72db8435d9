#pragma once
// What every reader's result must satisfy, for any bytes: an error naming the input, or a
// recording whose arrays agree in size, whose times are finite and increase and whose texts
// are UTF-8. Used by the libFuzzer targets (a violation traps) and by the ctest replay of
// tests/fuzz/regressions/.

#include "kinframe/io/readers.h"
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

/// "" when a table of joint angles is acceptable for an input called name, else what is wrong.
inline std::string problem(const Result<io::MotionTable>& r, const std::string& name) {
    if (!r.ok()) {
        if (r.error().file != name) {
            return "an error that does not name the input: " + r.error().str();
        }
        return io::isValidUtf8(r.error().str()) ? "" : "an error message that is not UTF-8";
    }
    const io::MotionTable& t = *r;
    if (t.values.size() != t.times.size() * t.columns.size()) {
        return "values that do not match rows × columns";
    }
    for (size_t k = 0; k < t.times.size(); ++k) {
        if (!std::isfinite(t.times[k]) || (k > 0 && !(t.times[k] > t.times[k - 1]))) {
            return "times that are not finite and increasing at row " + std::to_string(k);
        }
    }
    return "";
}

/// What a registry reader (io::getReaders) gives for bytes: "" when acceptable.
inline std::string problemOf(const io::ReaderEntry& e, std::string_view bytes,
                             const std::string& name) {
    if (e.parseMotion) {
        return problem(e.parseMotion(bytes, name), name);
    }
    return problem(e.parse(bytes, name), name);
}

inline void check(const io::ReaderEntry& e, std::string_view bytes) {
    if (!problemOf(e, bytes, "fuzz").empty()) {
        __builtin_trap();
    }
}

} // namespace kinframe::fuzz
