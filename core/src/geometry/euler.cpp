#include "kinframe/geometry/euler.h"

#include <cctype>
#include <cmath>

namespace kinframe {

namespace {
// Parity of the distinct axes (i, j, k): +1 for a cyclic order of (x, y, z), −1 otherwise.
double parity(int i, int j) {
    return ((j - i + 3) % 3) == 1 ? 1.0 : -1.0;
}
} // namespace

std::string EulerSequence::name() const {
    std::string s;
    for (int a : axes) {
        s += static_cast<char>('X' + a);
    }
    return s;
}

std::optional<EulerSequence> findEulerSequence(std::string_view s) {
    if (s.size() != 3) {
        return std::nullopt;
    }
    EulerSequence seq;
    for (size_t i = 0; i < 3; ++i) {
        const char c = static_cast<char>(std::toupper(static_cast<unsigned char>(s[i])));
        if (c < 'X' || c > 'Z') {
            return std::nullopt;
        }
        seq.axes[i] = c - 'X';
    }
    if (seq.axes[0] == seq.axes[1] || seq.axes[1] == seq.axes[2]) {
        return std::nullopt;
    }
    return seq;
}

std::array<EulerSequence, 12> makeAllEulerSequences() {
    std::array<EulerSequence, 12> all{};
    size_t n = 0;
    for (int a = 0; a < 3; ++a) {
        for (int b = 0; b < 3; ++b) {
            for (int c = 0; c < 3; ++c) {
                if (a != b && b != c) {
                    all[n++].axes = {a, b, c};
                }
            }
        }
    }
    return all;
}

EulerAngles decomposeEuler(const Mat3& R, const EulerSequence& seq) {
    // |cos β| (Cardan) or |sin β| (proper Euler) below sin 15°: within 15° of the singularity.
    static const double kSinZone = std::sin(kGimbalZoneDeg * M_PI / 180.0);
    EulerAngles out;
    const int i = seq.axes[0];
    const int j = seq.axes[1];
    if (!seq.isProperEuler()) {
        // R = R_i(a) R_j(b) R_k(c); column k = e·sin b e_i + cos b (cos a e_k − e sin a e_j),
        // row i = e·sin b e_k + cos b (cos c e_i − e sin c e_j).
        const int k = seq.axes[2];
        const double e = parity(i, j);
        const double sb = std::clamp(e * R(i, k), -1.0, 1.0);
        const double cb = std::hypot(R(i, i), R(i, j));
        out.angles[1] = std::atan2(sb, cb);
        out.nearGimbal = cb < kSinZone;
        if (cb < kGimbalThreshold) {
            // c = 0: R e_j = cos a e_j + e sin a e_k.
            out.gimbal = true;
            out.angles[0] = std::atan2(e * R(k, j), R(j, j));
            out.angles[2] = 0.0;
        } else {
            out.angles[0] = std::atan2(-e * R(j, k), R(k, k));
            out.angles[2] = std::atan2(-e * R(i, j), R(i, i));
        }
    } else {
        // R = R_i(a) R_j(b) R_i(c), k the remaining axis.
        const int k = 3 - i - j;
        const double e = parity(i, j);
        const double sb = std::hypot(R(i, j), R(i, k));
        out.angles[1] = std::atan2(sb, std::clamp(R(i, i), -1.0, 1.0));
        out.nearGimbal = sb < kSinZone;
        if (sb < kGimbalThreshold) {
            out.gimbal = true;
            out.angles[0] = std::atan2(e * R(k, j), R(j, j));
            out.angles[2] = 0.0;
        } else {
            out.angles[0] = std::atan2(R(j, i), -e * R(k, i));
            out.angles[2] = std::atan2(R(i, j), e * R(i, k));
        }
    }
    return out;
}

Mat3 composeEuler(const std::array<double, 3>& angles, const EulerSequence& seq) {
    return makeAxisRotation(seq.axes[0], angles[0]) * makeAxisRotation(seq.axes[1], angles[1]) *
           makeAxisRotation(seq.axes[2], angles[2]);
}

std::array<double, 3> reportPerAxis(const EulerAngles& e, const EulerSequence& seq) {
    if (seq.isProperEuler()) {
        return e.angles;
    }
    std::array<double, 3> perAxis{}; // about ξ (z), ζ (y), η (x)
    for (size_t n = 0; n < 3; ++n) {
        const int axis = seq.axes[n];
        perAxis[static_cast<size_t>(2 - axis)] = e.angles[n];
    }
    return perAxis;
}

void unwrapInPlace(std::span<double> p) {
    // numpy.unwrap(p) with discont = π, period = 2π.
    double correction = 0.0;
    for (size_t k = 1; k < p.size(); ++k) {
        const double dd = p[k] - (p[k - 1] - correction);
        if (std::isfinite(dd) && std::abs(dd) >= M_PI) {
            double ddmod = std::fmod(dd + M_PI, 2.0 * M_PI);
            if (ddmod < 0.0) {
                ddmod += 2.0 * M_PI;
            }
            ddmod -= M_PI;
            if (ddmod == -M_PI && dd > 0.0) {
                ddmod = M_PI;
            }
            correction += ddmod - dd;
        }
        p[k] += correction;
    }
}

} // namespace kinframe
