// C3D writer (c3d.org's "C3D file format" manual): a 512-byte header, a parameter section with
// the POINT, ANALOG and TRIAL groups, and 3D point data as int16 or float, in Intel, DEC or MIPS
// byte order.

#include "kinframe/io/recording.h"
#include "kinframe/util/files.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

namespace kinframe::io {

namespace {

class Encoder {
  public:
    explicit Encoder(C3dProcessor p) : m_proc(p) {}

    void u16(std::string& out, uint16_t v) const {
        if (m_proc == C3dProcessor::Mips) {
            out += static_cast<char>(v >> 8);
            out += static_cast<char>(v & 0xff);
        } else {
            out += static_cast<char>(v & 0xff);
            out += static_cast<char>(v >> 8);
        }
    }
    void i16(std::string& out, int16_t v) const { u16(out, static_cast<uint16_t>(v)); }
    void f32(std::string& out, float v) const {
        uint32_t bits = 0;
        if (m_proc == C3dProcessor::Dec) {
            // VAX F-float: IEEE bits of 4·v (the exponent bias is 2 higher), 16-bit halves
            // swapped. Zero stays zero; values past FLT_MAX / 4 are not written by KinFrame.
            const float scaled = v * 4.0f;
            std::memcpy(&bits, &scaled, 4);
            out += static_cast<char>((bits >> 16) & 0xff);
            out += static_cast<char>((bits >> 24) & 0xff);
            out += static_cast<char>(bits & 0xff);
            out += static_cast<char>((bits >> 8) & 0xff);
            return;
        }
        std::memcpy(&bits, &v, 4);
        if (m_proc == C3dProcessor::Mips) {
            for (int shift = 24; shift >= 0; shift -= 8) {
                out += static_cast<char>((bits >> shift) & 0xff);
            }
        } else {
            for (int shift = 0; shift <= 24; shift += 8) {
                out += static_cast<char>((bits >> shift) & 0xff);
            }
        }
    }
    [[nodiscard]] char processorByte() const {
        return m_proc == C3dProcessor::Intel ? 84 : m_proc == C3dProcessor::Dec ? 85 : 86;
    }

  private:
    C3dProcessor m_proc;
};

// The parameter section: groups and parameters with their next-item offsets.
class Parameters {
  public:
    explicit Parameters(const Encoder& e) : m_e(e) {}

    void group(int id, const std::string& name) { item(-id, name, ""); }
    void i16(int group, const std::string& name, int16_t v) {
        std::string body{2, '\0'}; // type 2, no dimension
        m_e.i16(body, v);
        item(group, name, body);
    }
    void f32(int group, const std::string& name, float v) {
        std::string body{4, '\0'};
        m_e.f32(body, v);
        item(group, name, body);
    }
    void u16Pair(int group, const std::string& name, uint32_t v) {
        std::string body{2, 1, 2}; // type 2, one dimension of 2
        m_e.u16(body, static_cast<uint16_t>(v & 0xffff));
        m_e.u16(body, static_cast<uint16_t>(v >> 16));
        item(group, name, body);
    }
    void strings(int group, const std::string& name, const std::vector<std::string>& v) {
        size_t len = 1;
        for (const auto& s : v) {
            len = std::max(len, s.size());
        }
        std::string body;
        body += static_cast<char>(-1);
        body += static_cast<char>(2);
        body += static_cast<char>(len);
        body += static_cast<char>(v.size());
        for (const auto& s : v) {
            body += s + std::string(len - s.size(), ' ');
        }
        item(group, name, body);
    }
    [[nodiscard]] std::string finish() const { return m_out + std::string(2, '\0'); }

  private:
    void item(int id, const std::string& name, const std::string& body) {
        m_out += static_cast<char>(name.size());
        m_out += static_cast<char>(static_cast<int8_t>(id));
        m_out += name;
        const std::string rest = body + '\0'; // no description
        m_e.i16(m_out, static_cast<int16_t>(2 + rest.size()));
        m_out += rest;
    }

    const Encoder& m_e;
    std::string m_out;
};

// A C3D label: printable ASCII without spaces, at most 255 bytes.
std::string c3dLabel(const std::string& s) {
    std::string out;
    for (const char c : s) {
        const auto u = static_cast<unsigned char>(c);
        out += (u > 32 && u < 127) ? c : '_';
    }
    return out.substr(0, 255);
}

} // namespace

Result<std::string> formatC3d(const Recording& r, const C3dWriteOptions& o) {
    const size_t points = r.labels.size();
    const size_t frames = r.times.size();
    if (points == 0 || points > 65535) {
        return makeError("a C3D file holds 1 to 65,535 points, not " + std::to_string(points),
                         r.file);
    }
    if (!(r.rateHz > 0) || !std::isfinite(r.rateHz)) {
        return makeError("a C3D file needs a positive frame rate", r.file);
    }
    if (r.samples.size() != frames * points) {
        return makeError("the recording's samples do not match its times and labels", r.file);
    }
    const Encoder e(o.processor);
    // int16 coordinates: the scale that fits the largest coordinate in ±32,000.
    double largest = 0;
    for (size_t k = 0; k < frames; ++k) {
        for (size_t j = 0; j < points; ++j) {
            if (!r.isMissing(k, j) && r.samples[k * points + j].allFinite()) {
                largest = std::max(largest, r.samples[k * points + j].cwiseAbs().maxCoeff() * 1e3);
            }
        }
    }
    const float scale = o.floatData ? -std::max(float(largest / 32000.0), 1e-4f)
                                    : std::max(float(largest / 32000.0), 1e-4f);

    Parameters p(e);
    p.group(1, "POINT");
    p.i16(1, "USED", static_cast<int16_t>(static_cast<uint16_t>(points)));
    p.f32(1, "SCALE", scale);
    p.f32(1, "RATE", static_cast<float>(r.rateHz));
    std::vector<std::string> labels;
    for (const auto& l : r.labels) {
        labels.push_back(c3dLabel(l));
    }
    for (size_t first = 0, part = 1; first < labels.size(); first += 255, ++part) {
        const std::vector<std::string> chunk(
            labels.begin() + static_cast<long>(first),
            labels.begin() + static_cast<long>(std::min(labels.size(), first + 255)));
        p.strings(1, part == 1 ? "LABELS" : "LABELS" + std::to_string(part), chunk);
    }
    p.strings(1, "UNITS", {"mm"});
    p.group(2, "ANALOG");
    p.i16(2, "USED", 0);
    p.group(3, "TRIAL");
    p.u16Pair(3, "ACTUAL_START_FIELD", 1);
    p.u16Pair(3, "ACTUAL_END_FIELD", static_cast<uint32_t>(std::max<size_t>(frames, 1)));
    // DATA_START goes last: its value depends on the section's length, which it cannot change.
    std::string section = p.finish();
    section.resize(section.size() - 2); // the end mark comes after DATA_START
    const auto dataStartItem = [&](size_t block) {
        Parameters tail(e);
        tail.i16(1, "DATA_START", static_cast<int16_t>(static_cast<uint16_t>(block)));
        return tail.finish();
    };
    const size_t paramBlocks = (4 + section.size() + dataStartItem(0).size() + 511) / 512;
    const size_t dataStart = 2 + paramBlocks;
    if (paramBlocks > 255 || dataStart > 65535) {
        return makeError("too many labels for a C3D parameter section", r.file);
    }
    section += dataStartItem(dataStart);

    std::string out(512, '\0');
    out[0] = 2;
    out[1] = 0x50;
    std::string h;
    e.u16(h, static_cast<uint16_t>(points));
    e.u16(h, 0); // analog measurements per frame
    e.u16(h, 1); // first frame
    e.u16(h, static_cast<uint16_t>(std::min<size_t>(std::max<size_t>(frames, 1), 65535)));
    e.u16(h, 10); // maximum interpolation gap
    e.f32(h, scale);
    e.u16(h, static_cast<uint16_t>(dataStart));
    e.u16(h, 0); // analog samples per frame
    e.f32(h, static_cast<float>(r.rateHz));
    out.replace(2, h.size(), h);
    // Word 150: 0x3039 when the file has the 4-character event labels (none here).
    std::string params;
    params += '\x01'; // reserved
    params += '\x50';
    params += static_cast<char>(paramBlocks);
    params += e.processorByte();
    params += section;
    params.resize(paramBlocks * 512, '\0');
    out += params;
    out.reserve(out.size() + frames * points * (o.floatData ? 16 : 8));
    for (size_t k = 0; k < frames; ++k) {
        for (size_t j = 0; j < points; ++j) {
            const size_t i = k * points + j;
            const bool miss = r.isMissing(k, j) || !r.samples[i].allFinite();
            const Vec3 mm = miss ? Vec3::Zero() : Vec3(r.samples[i] * 1000.0);
            if (o.floatData) {
                for (int c = 0; c < 3; ++c) {
                    e.f32(out, static_cast<float>(mm[c]));
                }
                e.f32(out, miss ? -1.0f : 0.0f);
            } else {
                for (int c = 0; c < 3; ++c) {
                    e.i16(out, static_cast<int16_t>(std::lround(mm[c] / scale)));
                }
                e.i16(out, static_cast<int16_t>(miss ? -1 : 0));
            }
        }
    }
    // The data section ends on a block boundary.
    out.resize((out.size() + 511) / 512 * 512, '\0');
    return out;
}

Status writeC3d(const Recording& r, const std::string& path, const C3dWriteOptions& o) {
    auto bytes = formatC3d(r, o);
    if (!bytes) {
        return bytes.error();
    }
    return util::writeFileAtomically(path, *bytes);
}

} // namespace kinframe::io
