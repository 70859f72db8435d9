#include "kinframe/util/hash.h"

#include <cstdio>
#include <cstring>

namespace kinframe::util {

Signature& Signature::add(std::string_view bytes) {
    // Eight bytes at a time (a multiply and a fold per word: the payload checksums and input
    // hashes of a cohort's open are hundreds of megabytes), then the tail byte by byte. From 64
    // bytes on, 32 at a time first: four words in four chains seeded apart, whose multiplies
    // overlap, folded into the one state in their order.
    size_t i = 0;
    if (bytes.size() >= 64) {
        uint64_t h[4] = {m_h, m_h ^ 0x243F6A8885A308D3ull, m_h ^ 0x13198A2E03707344ull,
                         m_h ^ 0xA4093822299F31D0ull};
        for (; i + 32 <= bytes.size(); i += 32) {
            for (size_t k = 0; k < 4; ++k) {
                uint64_t w = 0;
                std::memcpy(&w, bytes.data() + i + 8 * k, 8);
                h[k] = (h[k] ^ w) * 0x9E3779B97F4A7C15ull;
                h[k] ^= h[k] >> 29;
            }
        }
        m_h = h[0];
        for (size_t k = 1; k < 4; ++k) {
            m_h = (m_h ^ h[k]) * 0x9E3779B97F4A7C15ull;
            m_h ^= m_h >> 29;
        }
    }
    for (; i + 8 <= bytes.size(); i += 8) {
        uint64_t w = 0;
        std::memcpy(&w, bytes.data() + i, 8);
        m_h = (m_h ^ w) * 0x9E3779B97F4A7C15ull;
        m_h ^= m_h >> 29;
    }
    for (; i < bytes.size(); ++i) {
        m_h ^= static_cast<unsigned char>(bytes[i]);
        m_h *= 1099511628211ull;
    }
    // Length-delimited, so that ("ab", "c") and ("a", "bc") differ.
    const uint64_t n = bytes.size();
    for (int i = 0; i < 8; ++i) {
        m_h ^= (n >> (8 * i)) & 0xff;
        m_h *= 1099511628211ull;
    }
    return *this;
}

namespace {
// A number's bytes, as a string_view for Signature::add.
template <class T> std::string_view bytesOf(const T& v) {
    return {reinterpret_cast<const char*>(&v), sizeof v};
}
} // namespace

Signature& Signature::add(double v) {
    return add(bytesOf(v));
}

Signature& Signature::add(int64_t v) {
    return add(bytesOf(v));
}

std::string Signature::getHex() const {
    char buf[17];
    std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(m_h));
    return buf;
}

std::string hashBytes(std::string_view bytes) {
    return Signature().add(bytes).getHex();
}

} // namespace kinframe::util
