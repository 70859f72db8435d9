// C3D (c3d.org's "C3D file format" manual): header, parameter section, 3D point data.
// Intel, DEC (VAX F-float) and MIPS (big-endian) processor types; int16 and float data.

#include "kinframe/io/recording.h"
#include "kinframe/util/files.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <map>

namespace kinframe::io {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
enum class Proc { Intel = 84, Dec = 85, Mips = 86 };

struct Bytes {
    std::string_view d;
    Proc proc = Proc::Intel;
    std::string name;

    bool has(size_t at, size_t n) const { return at <= d.size() && n <= d.size() - at; }
    uint16_t u16(size_t at) const {
        const auto* p = reinterpret_cast<const unsigned char*>(d.data() + at);
        return proc == Proc::Mips ? static_cast<uint16_t>((p[0] << 8) | p[1])
                                  : static_cast<uint16_t>(p[0] | (p[1] << 8));
    }
    int16_t i16(size_t at) const { return static_cast<int16_t>(u16(at)); }
    float f32(size_t at) const {
        const auto* p = reinterpret_cast<const unsigned char*>(d.data() + at);
        uint32_t bits = 0;
        if (proc == Proc::Mips) {
            bits = (uint32_t(p[0]) << 24) | (uint32_t(p[1]) << 16) | (uint32_t(p[2]) << 8) | p[3];
        } else if (proc == Proc::Dec) {
            // VAX F-float: the 16-bit halves swapped, then IEEE with the exponent off by 2.
            bits = (uint32_t(p[2]) << 0) | (uint32_t(p[3]) << 8) | (uint32_t(p[0]) << 16) |
                   (uint32_t(p[1]) << 24);
            float f = 0;
            std::memcpy(&f, &bits, 4);
            return f / 4.0f;
        } else {
            bits = uint32_t(p[0]) | (uint32_t(p[1]) << 8) | (uint32_t(p[2]) << 16) |
                   (uint32_t(p[3]) << 24);
        }
        float f = 0;
        std::memcpy(&f, &bits, 4);
        return f;
    }
};

struct Param {
    int type = 0; // −1 char, 1 byte, 2 int16, 4 float
    std::vector<int> dims;
    size_t dataAt = 0;
    size_t dataLen = 0;
};

Error c3dError(const std::string& file, size_t offset, std::string expected, std::string found) {
    Error e;
    e.file = file;
    e.expected = std::move(expected);
    e.found = std::move(found);
    e.message = "at byte " + std::to_string(offset);
    return e;
}

std::string upper(std::string s) {
    for (char& c : s) {
        c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    }
    return s;
}

std::string trimRight(std::string s) {
    while (!s.empty() && (s.back() == ' ' || s.back() == '\0')) {
        s.pop_back();
    }
    size_t i = 0;
    while (i < s.size() && s[i] == ' ') {
        ++i;
    }
    return s.substr(i);
}

} // namespace

namespace {
Result<Recording> parseC3dBytes(std::string_view data, const std::string& name) {
    Bytes b{data, Proc::Intel, name};
    if (!b.has(0, 512)) {
        return c3dError(name, 0, "a 512-byte C3D header", std::to_string(data.size()) + " bytes");
    }
    const auto paramBlock = static_cast<unsigned char>(data[0]);
    if (static_cast<unsigned char>(data[1]) != 0x50) {
        return c3dError(name, 1, "the C3D key 0x50 in the header's second byte",
                        std::to_string(static_cast<unsigned char>(data[1])));
    }
    if (paramBlock < 2) {
        return c3dError(name, 0, "a parameter block number of at least 2",
                        std::to_string(paramBlock));
    }
    const size_t pStart = (static_cast<size_t>(paramBlock) - 1) * 512;
    if (!b.has(pStart, 4)) {
        return c3dError(name, pStart, "a parameter section", "the end of the file");
    }
    const int procByte = static_cast<unsigned char>(data[pStart + 3]);
    if (procByte != 84 && procByte != 85 && procByte != 86) {
        return c3dError(name, pStart + 3, "processor type 84, 85 or 86", std::to_string(procByte));
    }
    b.proc = static_cast<Proc>(procByte);

    // Header words (1-based word n at byte 2(n−1)).
    const int hPoints = b.u16(2);
    const int hAnalogPerFrame = b.u16(4);
    const int hFirst = b.u16(6);
    const int hLast = b.u16(8);
    const float hScale = b.f32(12);
    const int hDataStart = b.u16(16);
    const float hRate = b.f32(20);

    // Parameters: groups by id, parameters by "GROUP:NAME".
    std::map<int, std::string> groups;
    std::map<std::string, Param> params;
    std::vector<std::pair<int, std::pair<std::string, Param>>> pending;
    size_t at = pStart + 4;
    const size_t pEnd =
        std::min(data.size(),
                 pStart + 512 * std::max<size_t>(1, static_cast<unsigned char>(data[pStart + 2])));
    for (int guard = 0; guard < 100000; ++guard) {
        if (!b.has(at, 2)) {
            break;
        }
        const int nameLen = std::abs(static_cast<int>(static_cast<signed char>(data[at])));
        const int id = static_cast<signed char>(data[at + 1]);
        if (nameLen == 0) {
            break;
        }
        if (!b.has(at + 2, static_cast<size_t>(nameLen) + 2)) {
            return c3dError(name, at, "a parameter name and offset", "the end of the file");
        }
        const std::string pname =
            upper(std::string(data.substr(at + 2, static_cast<size_t>(nameLen))));
        const size_t offsetAt = at + 2 + static_cast<size_t>(nameLen);
        const int next = b.i16(offsetAt);
        if (id < 0) {
            groups[-id] = pname;
        } else {
            size_t q = offsetAt + 2;
            if (!b.has(q, 2)) {
                return c3dError(name, q, "a parameter type and dimension count",
                                "the end of the file");
            }
            Param p;
            p.type = static_cast<signed char>(data[q]);
            const int nd = static_cast<unsigned char>(data[q + 1]);
            q += 2;
            if (p.type != -1 && p.type != 1 && p.type != 2 && p.type != 4) {
                return c3dError(name, q - 2, "a parameter type of -1, 1, 2 or 4",
                                std::to_string(p.type));
            }
            if (!b.has(q, static_cast<size_t>(nd))) {
                return c3dError(name, q, "parameter dimensions", "the end of the file");
            }
            size_t count = 1;
            for (int i = 0; i < nd; ++i) {
                p.dims.push_back(static_cast<unsigned char>(data[q + static_cast<size_t>(i)]));
                // Saturated: 255 dimensions of 255 would overflow, and the product must never
                // wrap round to something the file seems to hold.
                count = std::min(count * static_cast<size_t>(p.dims.back()), data.size() + 1);
            }
            q += static_cast<size_t>(nd);
            p.dataAt = q;
            p.dataLen = count * static_cast<size_t>(std::abs(p.type));
            if (!b.has(q, p.dataLen)) {
                return c3dError(name, q, "parameter " + pname + "'s data", "the end of the file");
            }
            pending.push_back({id, {pname, p}});
        }
        if (next == 0) {
            break;
        }
        if (next < 0) {
            return c3dError(name, offsetAt, "a positive offset to the next parameter",
                            std::to_string(next));
        }
        at = offsetAt + static_cast<size_t>(next);
        if (at >= pEnd + 512 * 64) {
            break;
        }
    }
    for (auto& [gid, np] : pending) {
        const auto g = groups.find(gid);
        const std::string group = g == groups.end() ? "?" : g->second;
        params[group + ":" + np.first] = np.second;
    }
    auto findParam = [&](const std::string& key) -> const Param* {
        const auto it = params.find(key);
        return it == params.end() ? nullptr : &it->second;
    };
    auto intValue = [&](const std::string& key, int index = 0) -> std::optional<double> {
        const Param* p = findParam(key);
        if (p == nullptr) {
            return std::nullopt;
        }
        const size_t w = static_cast<size_t>(std::abs(p->type));
        if (p->dataLen < w * static_cast<size_t>(index + 1)) {
            return std::nullopt;
        }
        const size_t off = p->dataAt + w * static_cast<size_t>(index);
        switch (p->type) {
        case 1:
            return static_cast<double>(static_cast<signed char>(data[off]));
        case 2:
            return static_cast<double>(b.i16(off));
        case 4:
            return static_cast<double>(b.f32(off));
        default:
            return std::nullopt;
        }
    };
    auto strings = [&](const std::string& key) {
        std::vector<std::string> out;
        const Param* p = findParam(key);
        if (p == nullptr || p->type != -1 || p->dims.empty()) {
            return out;
        }
        const size_t len = static_cast<size_t>(p->dims[0]);
        size_t n = p->dims.size() > 1 ? static_cast<size_t>(p->dims[1]) : 1;
        n = len == 0 ? 0 : std::min(n, p->dataLen / len); // never past the parameter's data
        for (size_t i = 0; i < n; ++i) {
            out.push_back(trimRight(std::string(data.substr(p->dataAt + i * len, len))));
        }
        return out;
    };

    Recording r;
    r.format = "c3d";
    r.file = name;
    // Counts stored as int16 or float parameters: a float is converted only when it is a whole
    // number within range (casting 1e30 or NaN to int is undefined behaviour).
    auto wholeValue = [&](const std::string& key, long long fallback, long long lo,
                          long long hi) -> Result<long long> {
        const auto v = intValue(key);
        if (!v) {
            return fallback;
        }
        if (!std::isfinite(*v) || *v != std::floor(*v) || *v < static_cast<double>(lo) ||
            *v > static_cast<double>(hi)) {
            const Param* p = findParam(key);
            return c3dError(name, p->dataAt,
                            key + " as a whole number from " + std::to_string(lo) + " to " +
                                std::to_string(hi),
                            std::to_string(*v));
        }
        return static_cast<long long>(*v);
    };
    auto usedValue = wholeValue("POINT:USED", hPoints, 0, 65535);
    if (!usedValue) {
        return usedValue.error();
    }
    long long pointsClaimed = *usedValue;
    if (pointsClaimed < 0) {
        pointsClaimed += 65536; // an int16 past 32767
    }
    const int points = static_cast<int>(pointsClaimed);
    const double scale = intValue("POINT:SCALE").value_or(hScale);
    const double rate = intValue("POINT:RATE").value_or(hRate);
    auto startValue = wholeValue("POINT:DATA_START", hDataStart, -32768, 65535);
    if (!startValue) {
        return startValue.error();
    }
    const long long dataStart = *startValue < 0 ? *startValue + 65536 : *startValue;
    if (!(rate > 0) || !std::isfinite(rate)) {
        return c3dError(name, 20, "a positive frame rate", std::to_string(rate));
    }
    r.rateHz = rate;
    r.firstFrame = hFirst;
    long long frames = static_cast<long long>(hLast) - hFirst + 1;
    // Frame counts past 65535: TRIAL:ACTUAL_END_FIELD (two words) or POINT:FRAMES.
    if (const Param* endField = findParam("TRIAL:ACTUAL_END_FIELD");
        endField != nullptr && endField->dataLen >= 4) {
        const long long lo = b.u16(endField->dataAt);
        const long long hi = b.u16(endField->dataAt + 2);
        const long long last = lo + (hi << 16);
        long long start = hFirst;
        if (const Param* sf = findParam("TRIAL:ACTUAL_START_FIELD");
            sf != nullptr && sf->dataLen >= 4) {
            start = b.u16(sf->dataAt) + (static_cast<long long>(b.u16(sf->dataAt + 2)) << 16);
        }
        if (last - start + 1 > frames) {
            frames = last - start + 1;
        }
    } else if (findParam("POINT:FRAMES") != nullptr) {
        auto pf = wholeValue("POINT:FRAMES", frames, -32768, 1LL << 32);
        if (!pf) {
            return pf.error();
        }
        const long long claimed = *pf < 0 ? *pf + 65536 : *pf;
        frames = std::max(frames, claimed);
    }
    if (frames < 0) {
        return c3dError(name, 6, "a last frame after the first",
                        std::to_string(hFirst) + " … " + std::to_string(hLast));
    }
    std::vector<std::string> labels = strings("POINT:LABELS");
    for (int k = 2; static_cast<int>(labels.size()) < points && k < 100; ++k) {
        const auto more = strings("POINT:LABELS" + std::to_string(k));
        if (more.empty()) {
            break;
        }
        labels.insert(labels.end(), more.begin(), more.end());
    }
    // Every point needs 8 bytes (4 int16 words) of a frame: more than the file could hold for
    // even one frame is a lie, refused before anything is sized by it.
    if (static_cast<size_t>(points) * 8 > data.size()) {
        const Param* p = findParam("POINT:USED");
        return c3dError(name, p != nullptr ? p->dataAt : 2,
                        "a point count the file can hold (at most " +
                            std::to_string(data.size() / 8) + ")",
                        std::to_string(points));
    }
    labels.resize(static_cast<size_t>(points));
    for (int i = 0; i < points; ++i) {
        if (labels[static_cast<size_t>(i)].empty()) {
            labels[static_cast<size_t>(i)] = "POINT" + std::to_string(i + 1);
        }
    }
    r.labels = labels;
    const auto units = strings("POINT:UNITS");
    const std::string unit = units.empty() ? "mm" : units.front();
    const double toMetres = unit == "m" ? 1.0 : unit == "cm" ? 0.01 : 0.001;
    if (unit != "mm" && unit != "m" && unit != "cm") {
        r.warnings.push_back("POINT:UNITS \"" + unit + "\" not understood; millimetres assumed");
    }

    const bool isFloat = scale < 0;
    const size_t word = isFloat ? 4 : 2;
    const size_t analogWords = static_cast<size_t>(hAnalogPerFrame);
    const size_t frameBytes = (4 * static_cast<size_t>(points) + analogWords) * word;
    if (dataStart < 1) {
        return c3dError(name, 16, "a data start block of at least 1", std::to_string(dataStart));
    }
    const size_t dStart = (static_cast<size_t>(dataStart) - 1) * 512;
    size_t available = 0;
    if (frameBytes > 0 && dStart < data.size()) {
        available = (data.size() - dStart) / frameBytes;
    }
    // No point and no analog word: a frame holds nothing, and there is nothing to read.
    size_t n = static_cast<size_t>(frames);
    if (available < n) {
        r.warnings.push_back("the header claims " + std::to_string(frames) +
                             " frames, the file holds " + std::to_string(available));
        n = available;
    }
    const double pointScale = std::abs(scale);
    r.times.reserve(n);
    r.samples.reserve(n * static_cast<size_t>(points));
    r.missing.reserve(n * static_cast<size_t>(points));
    for (size_t k = 0; k < n; ++k) {
        r.times.push_back(static_cast<double>(k) / rate);
        const size_t base = dStart + k * frameBytes;
        for (int j = 0; j < points; ++j) {
            const size_t at4 = base + static_cast<size_t>(j) * 4 * word;
            double v[3];
            double residual = 0;
            if (isFloat) {
                for (size_t c = 0; c < 3; ++c) {
                    v[c] = b.f32(at4 + 4 * c);
                }
                residual = b.f32(at4 + 12);
            } else {
                for (size_t c = 0; c < 3; ++c) {
                    v[c] = b.i16(at4 + 2 * c) * pointScale;
                }
                residual = b.i16(at4 + 6);
            }
            const bool miss = residual < 0 || !std::isfinite(v[0]) || !std::isfinite(v[1]) ||
                              !std::isfinite(v[2]) || (v[0] == 0 && v[1] == 0 && v[2] == 0);
            r.missing.push_back(miss ? 1 : 0);
            r.samples.push_back(miss ? Vec3(Vec3::Constant(kNaN))
                                     : Vec3(Vec3(v[0], v[1], v[2]) * toMetres));
        }
    }
    if (r.times.empty() && frames > 0) {
        if (frameBytes == 0) {
            return c3dError(name, 2, "at least one 3D point", "none");
        }
        return c3dError(name, dStart, "point data at block " + std::to_string(dataStart),
                        "the end of the file");
    }
    return r;
}

} // namespace

Result<Recording> parseC3d(std::string_view data, const std::string& name) {
    return finishRead(parseC3dBytes(data, name));
}

Result<Recording> readC3d(const std::string& path) {
    auto bytes = util::readWholeFile(path);
    if (!bytes) {
        return bytes.error();
    }
    return parseC3d(*bytes, path); // parseC3d finishes
}

} // namespace kinframe::io
