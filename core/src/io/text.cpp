#include "kinframe/io/text.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#include <zlib.h>

namespace kinframe::io {

namespace {
constexpr size_t kBlock = 1 << 20;
}

bool isGzipFile(const std::string& path) {
    std::FILE* f = std::fopen(path.c_str(), "rb");
    if (f == nullptr) {
        return false;
    }
    unsigned char magic[2] = {0, 0};
    const size_t got = std::fread(magic, 1, 2, f);
    std::fclose(f);
    return got == 2 && magic[0] == 0x1f && magic[1] == 0x8b;
}

namespace {
// Reads up to limit bytes of a file's content through zlib (which reads a plain file as it is).
Result<std::string> readThroughZlib(const std::string& path, size_t limit) {
    gzFile g = gzopen(path.c_str(), "rb");
    if (g == nullptr) {
        return makeError("cannot open file", path);
    }
    std::string out;
    char buf[1 << 16];
    while (out.size() < limit) {
        const int got =
            gzread(g, buf, static_cast<unsigned>(std::min(sizeof buf, limit - out.size())));
        if (got < 0) {
            int code = 0;
            const char* msg = gzerror(g, &code);
            Error e = makeError(std::string("damaged gzip data (") + (msg ? msg : "?") + ")", path);
            gzclose(g);
            return e;
        }
        if (got == 0) {
            break;
        }
        out.append(buf, static_cast<size_t>(got));
    }
    // A gzip stream cut short reads as its end: zlib says so only through gzerror.
    int code = 0;
    gzerror(g, &code);
    gzclose(g);
    if (code != Z_OK && code != Z_STREAM_END) {
        return makeError("damaged or truncated gzip data", path);
    }
    return out;
}
} // namespace

Result<std::string> readMaybeGzip(const std::string& path) {
    return readThroughZlib(path, std::numeric_limits<size_t>::max());
}

std::string readHead(const std::string& path, size_t n) {
    auto r = readThroughZlib(path, n);
    return r ? std::move(*r) : std::string();
}

Result<LineReader> LineReader::open(const std::string& path) {
    if (isGzipFile(path)) {
        auto text = readMaybeGzip(path);
        if (!text) {
            return text.error();
        }
        auto owned = std::make_shared<const std::string>(std::move(*text));
        LineReader r = fromMemory(*owned, path);
        r.m_owned = std::move(owned);
        return r;
    }
    std::FILE* f = std::fopen(path.c_str(), "rb");
    if (f == nullptr) {
        return makeError("cannot open file", path);
    }
    LineReader r;
    r.m_file = std::shared_ptr<std::FILE>(f, [](std::FILE* p) { std::fclose(p); });
    r.m_name = path;
    if (std::fseek(f, 0, SEEK_END) == 0) {
        const long size = std::ftell(f);
        r.m_total = size > 0 ? static_cast<size_t>(size) : 0;
        std::fseek(f, 0, SEEK_SET);
    }
    return r;
}

LineReader LineReader::fromMemory(std::string_view text, std::string name) {
    LineReader r;
    r.m_memory = text;
    r.m_name = std::move(name);
    r.m_eof = true;
    r.m_total = text.size();
    return r;
}

bool LineReader::fill() {
    if (m_eof || !m_file) {
        return false;
    }
    m_buffer.erase(m_buffer.begin(), m_buffer.begin() + static_cast<std::ptrdiff_t>(m_pos));
    m_pos = 0;
    const size_t old = m_buffer.size();
    m_buffer.resize(old + kBlock);
    const size_t got = std::fread(m_buffer.data() + old, 1, kBlock, m_file.get());
    m_buffer.resize(old + got);
    if (got < kBlock) {
        m_eof = true;
    }
    return got > 0;
}

std::string_view LineReader::readAhead(size_t& nl) {
    while (true) {
        const std::string_view data =
            std::string_view(m_buffer.data(), m_buffer.size()).substr(m_pos);
        nl = data.find('\n');
        if (nl != std::string_view::npos || m_eof) {
            return data;
        }
        fill();
    }
}

bool LineReader::next(std::string_view& line) {
    std::string_view data;
    size_t nl = std::string_view::npos;
    if (m_file) {
        data = readAhead(nl);
    } else {
        data = m_memory.substr(m_pos);
        nl = data.find('\n');
    }
    if (data.empty() && nl == std::string_view::npos) {
        return false;
    }
    line = nl == std::string_view::npos ? data : data.substr(0, nl);
    m_pos += nl == std::string_view::npos ? data.size() : nl + 1;
    if (!line.empty() && line.back() == '\r') {
        line.remove_suffix(1);
    }
    if (m_first) {
        m_first = false;
        if (line.size() >= 3 && static_cast<unsigned char>(line[0]) == 0xEF &&
            static_cast<unsigned char>(line[1]) == 0xBB &&
            static_cast<unsigned char>(line[2]) == 0xBF) {
            line.remove_prefix(3);
        }
    }
    ++m_line;
    return true;
}

std::string_view LineReader::peekLines() {
    if (m_first) {
        return {};
    }
    std::string_view data;
    bool atEnd = true;
    if (m_file) {
        size_t nl = 0;
        data = readAhead(nl);
        atEnd = m_eof;
    } else {
        data = m_memory.substr(m_pos);
        if (data.size() > kBlock) {
            // About one block, extended to the end of its last line.
            const size_t nl = data.find('\n', kBlock);
            if (nl != std::string_view::npos && nl + 1 < data.size()) {
                data = data.substr(0, nl + 1);
                atEnd = false;
            }
        }
    }
    if (atEnd) {
        return data; // the rest: whole lines, the last perhaps without its '\n'
    }
    return data.substr(0, data.rfind('\n') + 1);
}

void LineReader::skip(size_t bytes, int lines) {
    m_pos += bytes;
    m_line += lines;
}

Status LineReader::expectNext(std::string_view& line, const std::string& what) {
    if (next(line)) {
        return Ok{};
    }
    Error e;
    e.file = m_name;
    e.line = m_line + 1;
    e.expected = what;
    e.found = "the end of the file";
    return e;
}

Error LineReader::makeErrorAt(int column, std::string expected, std::string found) const {
    Error e;
    e.file = m_name;
    e.line = m_line;
    e.column = column;
    e.expected = std::move(expected);
    e.found = std::move(found);
    return e;
}

void splitFields(std::string_view line, char sep, std::vector<std::string_view>& fields) {
    fields.clear();
    size_t start = 0;
    while (true) {
        const size_t p = line.find(sep, start);
        if (p == std::string_view::npos) {
            fields.push_back(line.substr(start));
            return;
        }
        fields.push_back(line.substr(start, p - start));
        start = p + 1;
    }
}

void splitWhitespace(std::string_view line, std::vector<std::string_view>& fields) {
    fields.clear();
    size_t i = 0;
    while (i < line.size()) {
        while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) {
            ++i;
        }
        const size_t start = i;
        while (i < line.size() && line[i] != ' ' && line[i] != '\t') {
            ++i;
        }
        if (i > start) {
            fields.push_back(line.substr(start, i - start));
        }
    }
}

std::string_view trim(std::string_view s) {
    while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) {
        s.remove_prefix(1);
    }
    while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) {
        s.remove_suffix(1);
    }
    return s;
}

bool parsePlainRow(std::string_view line, char sep, size_t count, double* values,
                   unsigned char* empty, const unsigned char* isInteger) {
    const char* p = line.data();
    const char* end = line.data() + line.size();
    for (size_t i = 0; i < count; ++i) {
        const bool integer = isInteger != nullptr && isInteger[i] != 0;
        // The common field, a plain decimal right up to the separator, in one pass; any other
        // field found by its separator first.
        const char* q = p;
        const char* fieldEnd = nullptr;
        if (parsePlainDecimal(q, end, values[i]) && (q == end || *q == sep)) {
            fieldEnd = q;
            if (empty != nullptr) {
                empty[i] = 0;
            }
            if (integer && std::memchr(p, '.', static_cast<size_t>(q - p)) != nullptr) {
                return false;
            }
        } else {
            const void* at = std::memchr(p, sep, static_cast<size_t>(end - p));
            fieldEnd = at != nullptr ? static_cast<const char*>(at) : end;
            if (fieldEnd == p) {
                if (empty == nullptr) {
                    return false;
                }
                empty[i] = 1;
                values[i] = std::numeric_limits<double>::quiet_NaN();
            } else {
                if (empty != nullptr) {
                    empty[i] = 0;
                }
                if (integer) {
                    for (const char* c = *p == '-' ? p + 1 : p; c != fieldEnd; ++c) {
                        if (static_cast<unsigned>(*c - '0') >= 10U) {
                            return false;
                        }
                    }
                }
                if (!parseNumber(p, fieldEnd, values[i])) {
                    return false;
                }
            }
        }
        if (i + 1 < count) {
            if (fieldEnd == end) {
                return false;
            }
            p = fieldEnd + 1;
        } else if (fieldEnd != end && fieldEnd + 1 != end) {
            return false; // more fields than expected
        }
    }
    return true;
}

bool parseDouble(std::string_view field, double& out) {
    field = trim(field);
    if (field.empty()) {
        return false;
    }
    if (field.front() == '+') {
        field.remove_prefix(1);
    }
    const auto [p, ec] = std::from_chars(field.data(), field.data() + field.size(), out);
    if (ec == std::errc::result_out_of_range) {
        return false;
    }
    return ec == std::errc() && p == field.data() + field.size();
}

bool parseInt(std::string_view field, long long& out) {
    field = trim(field);
    if (field.empty()) {
        return false;
    }
    const auto [p, ec] = std::from_chars(field.data(), field.data() + field.size(), out);
    return ec == std::errc() && p == field.data() + field.size();
}

int columnOf(std::string_view line, const std::vector<std::string_view>& fields, size_t i) {
    if (i >= fields.size()) {
        return static_cast<int>(line.size()) + 1;
    }
    return static_cast<int>(fields[i].data() - line.data()) + 1;
}

bool isValidUtf8(std::string_view s) {
    size_t i = 0;
    const size_t n = s.size();
    while (i < n) {
        const auto c = static_cast<unsigned char>(s[i]);
        if (c < 0x80) {
            ++i;
            continue;
        }
        size_t len = 0;
        uint32_t cp = 0;
        if (c >= 0xC2 && c <= 0xDF) {
            len = 2;
            cp = c & 0x1Fu;
        } else if (c >= 0xE0 && c <= 0xEF) {
            len = 3;
            cp = c & 0x0Fu;
        } else if (c >= 0xF0 && c <= 0xF4) {
            len = 4;
            cp = c & 0x07u;
        } else {
            return false;
        }
        if (i + len > n) {
            return false;
        }
        for (size_t k = 1; k < len; ++k) {
            const auto cc = static_cast<unsigned char>(s[i + k]);
            if ((cc & 0xC0u) != 0x80u) {
                return false;
            }
            cp = (cp << 6) | (cc & 0x3Fu);
        }
        if ((len == 3 && cp < 0x800) || (len == 4 && (cp < 0x10000 || cp > 0x10FFFF)) ||
            (cp >= 0xD800 && cp <= 0xDFFF)) {
            return false;
        }
        i += len;
    }
    return true;
}

namespace {
void appendUtf8(std::string& out, uint32_t cp) {
    if (cp < 0x80) {
        out += static_cast<char>(cp);
    } else if (cp < 0x800) {
        out += static_cast<char>(0xC0 | (cp >> 6));
        out += static_cast<char>(0x80 | (cp & 0x3F));
    } else {
        out += static_cast<char>(0xE0 | (cp >> 12));
        out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
        out += static_cast<char>(0x80 | (cp & 0x3F));
    }
}

// Windows-1252's 0x80-0x9F (0 where the code page leaves the byte undefined).
constexpr uint16_t kCp1252High[32] = {
    0x20AC, 0,      0x201A, 0x0192, 0x201E, 0x2026, 0x2020, 0x2021, 0x02C6, 0x2030, 0x0160,
    0x2039, 0x0152, 0,      0x017D, 0,      0,      0x2018, 0x2019, 0x201C, 0x201D, 0x2022,
    0x2013, 0x2014, 0x02DC, 0x2122, 0x0161, 0x203A, 0x0153, 0,      0x017E, 0x0178};
} // namespace

std::string toUtf8(std::string_view s) {
    if (isValidUtf8(s)) {
        return std::string(s);
    }
    std::string out;
    out.reserve(s.size() * 2);
    for (char ch : s) {
        const auto c = static_cast<unsigned char>(ch);
        if (c < 0x80) {
            out += ch;
        } else if (c < 0xA0) {
            const uint16_t cp = kCp1252High[c - 0x80];
            appendUtf8(out, cp != 0 ? cp : 0xFFFD);
        } else {
            appendUtf8(out, c); // Latin-1 range: the code point is the byte
        }
    }
    return out;
}

size_t clampCount(long long claimed, size_t available, size_t bytesPerItem) {
    if (claimed <= 0) {
        return 0;
    }
    const size_t cap = available / std::max<size_t>(1, bytesPerItem) + 1;
    return std::min(static_cast<size_t>(claimed), cap);
}

std::string quote(std::string_view raw) {
    size_t cut = std::min<size_t>(raw.size(), 200);
    while (cut > 0 && cut < raw.size() && (static_cast<unsigned char>(raw[cut]) & 0xC0u) == 0x80u) {
        --cut; // never cut a UTF-8 sequence in two
    }
    const std::string decoded = toUtf8(raw.substr(0, cut));
    std::string out = "\"";
    size_t codePoints = 0;
    size_t i = 0;
    for (; i < decoded.size() && codePoints < 40; ++i) {
        const auto u = static_cast<unsigned char>(decoded[i]);
        if ((u & 0xC0u) != 0x80u) {
            ++codePoints; // a lead byte or ASCII starts a code point
        }
        if (u < 0x20 || u == 0x7f) {
            out += '?';
        } else {
            out += decoded[i];
        }
    }
    while (i < decoded.size() && (static_cast<unsigned char>(decoded[i]) & 0xC0u) == 0x80u) {
        out += decoded[i++]; // finish the last code point
    }
    if (i < decoded.size() || cut < raw.size()) {
        out += "…";
    }
    return out + "\"";
}

} // namespace kinframe::io
