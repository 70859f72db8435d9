#pragma once
// A small C3D byte builder for reader tests: Intel byte order, the header, one parameter
// section with groups and parameters of any type and value (lying ones included), and raw
// data blocks. Independent of the reader under test.

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

namespace kinframe::test {

class C3dBuilder {
  public:
    struct Header {
        uint16_t points = 0;
        uint16_t analogPerFrame = 0;
        uint16_t firstFrame = 1;
        uint16_t lastFrame = 1;
        float scale = -1.0f;
        uint16_t dataStart = 3;
        float rate = 100.0f;
    };

    void group(int id, const std::string& name) { m_entries.push_back({-id, name, 0, {}, {}}); }
    void paramI16(int group, const std::string& name, int16_t v) {
        std::string d(2, '\0');
        std::memcpy(d.data(), &v, 2);
        m_entries.push_back({group, name, 2, {}, d});
    }
    void paramF32(int group, const std::string& name, float v) {
        std::string d(4, '\0');
        std::memcpy(d.data(), &v, 4);
        m_entries.push_back({group, name, 4, {}, d});
    }
    void paramI16Array(int group, const std::string& name, const std::vector<int16_t>& v) {
        std::string d(2 * v.size(), '\0');
        std::memcpy(d.data(), v.data(), d.size());
        m_entries.push_back({group, name, 2, {static_cast<uint8_t>(v.size())}, d});
    }
    /// A char array of n strings padded to the longest.
    void paramStrings(int group, const std::string& name, const std::vector<std::string>& v) {
        size_t len = 1;
        for (const auto& s : v) {
            len = std::max(len, s.size());
        }
        std::string d;
        for (const auto& s : v) {
            d += s + std::string(len - s.size(), ' ');
        }
        m_entries.push_back(
            {group, name, -1, {static_cast<uint8_t>(len), static_cast<uint8_t>(v.size())}, d});
    }

    /// Header, parameters (block 2 on), data from header.dataStart (raw bytes).
    [[nodiscard]] std::string build(const Header& h, const std::string& data) const {
        std::string params;
        for (const auto& e : m_entries) {
            std::string body;
            if (e.group > 0) {
                body += static_cast<char>(e.type);
                body += static_cast<char>(e.dims.size());
                for (auto d : e.dims) {
                    body += static_cast<char>(d);
                }
                body += e.data;
            }
            body += '\0'; // description length
            params += static_cast<char>(e.name.size());
            params += static_cast<char>(static_cast<int8_t>(e.group));
            params += e.name;
            const auto next = static_cast<int16_t>(2 + body.size());
            params.append(reinterpret_cast<const char*>(&next), 2);
            params += body;
        }
        params += std::string(2, '\0'); // a zero name length ends the section
        const size_t paramBlocks = (4 + params.size() + 511) / 512;
        std::string out(512, '\0');
        out[0] = 2;
        out[1] = 0x50;
        auto put16 = [&](size_t at, uint16_t v) { std::memcpy(out.data() + at, &v, 2); };
        auto putF = [&](size_t at, float v) { std::memcpy(out.data() + at, &v, 4); };
        put16(2, h.points);
        put16(4, h.analogPerFrame);
        put16(6, h.firstFrame);
        put16(8, h.lastFrame);
        putF(12, h.scale);
        put16(16, h.dataStart);
        putF(20, h.rate);
        std::string section(4, '\0');
        section[0] = 1;
        section[1] = 0x50;
        section[2] = static_cast<char>(paramBlocks);
        section[3] = 84; // Intel
        section += params;
        section.resize(paramBlocks * 512, '\0');
        out += section;
        out.resize(std::max<size_t>(out.size(), (static_cast<size_t>(h.dataStart) - 1) * 512),
                   '\0');
        out += data;
        return out;
    }

  private:
    struct Entry {
        int group; // negative: a group with id −group
        std::string name;
        int type;
        std::vector<uint8_t> dims;
        std::string data;
    };
    std::vector<Entry> m_entries;
};

/// n frames of float point data for `points` points: x = 100·j + k mm, y = 2, z = 3, residual 0.
inline std::string floatPointData(size_t frames, size_t points) {
    std::string d;
    for (size_t k = 0; k < frames; ++k) {
        for (size_t j = 0; j < points; ++j) {
            const float v[4] = {static_cast<float>(100 * j + k), 2.0f, 3.0f, 0.0f};
            d.append(reinterpret_cast<const char*>(v), 16);
        }
    }
    return d;
}

} // namespace kinframe::test
