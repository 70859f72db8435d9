#pragma once
// A fixed, portable pseudo-random generator (SplitMix64) with uniform and normal draws, so a
// simulated session has the same bytes on every machine (SIMULATOR.md).

#include <cmath>
#include <cstdint>

namespace kinframe::sim {

class Rng {
  public:
    explicit Rng(uint64_t seed) : m_state(seed) {}
    /// Next 64 random bits.
    uint64_t next() {
        uint64_t z = (m_state += 0x9E3779B97F4A7C15ull);
        z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
        z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
        return z ^ (z >> 31);
    }
    /// Uniform in [0, 1).
    double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
    /// Uniform in [a, b).
    double uniform(double a, double b) { return a + (b - a) * uniform(); }
    /// Standard normal (Box–Muller, one value per call).
    double normal() {
        double u1 = uniform();
        while (u1 <= 0.0) {
            u1 = uniform();
        }
        const double u2 = uniform();
        return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * 3.14159265358979323846 * u2);
    }
    /// An independent stream derived from this one and a label.
    Rng fork(uint64_t label) { return Rng(next() ^ (label * 0xD1B54A32D192ED03ull)); }

  private:
    uint64_t m_state;
};

} // namespace kinframe::sim
