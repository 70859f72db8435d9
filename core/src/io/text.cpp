#include "kinframe/io/text.h"

#include <charconv>
#include <cmath>

namespace kinframe::io {

namespace {
constexpr size_t kBlock = 1 << 20;
}

Result<LineReader> LineReader::open(const std::string& path) {
    std::FILE* f = std::fopen(path.c_str(), "rb");
    if (f == nullptr) {
        return makeError("cannot open file", path);
    }
    LineReader r;
    r.m_file = std::shared_ptr<std::FILE>(f, [](std::FILE* p) { std::fclose(p); });
    r.m_name = path;
    return r;
}

LineReader LineReader::fromMemory(std::string_view text, std::string name) {
    LineReader r;
    r.m_memory = text;
    r.m_name = std::move(name);
    r.m_eof = true;
    return r;
}

bool LineReader::fill() {
    if (m_eof || !m_file) {
        return false;
    }
    m_buffer.erase(0, m_pos);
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

bool LineReader::next(std::string_view& line) {
    std::string_view data;
    size_t nl = std::string_view::npos;
    if (m_file) {
        while (true) {
            data = std::string_view(m_buffer).substr(m_pos);
            nl = data.find('\n');
            if (nl != std::string_view::npos || m_eof) {
                break;
            }
            fill();
        }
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

std::string quote(std::string_view s) {
    std::string out = "\"";
    for (char c : s.substr(0, 40)) {
        const auto u = static_cast<unsigned char>(c);
        if (u < 0x20 || u == 0x7f) {
            out += '?';
        } else {
            out += c;
        }
    }
    if (s.size() > 40) {
        out += "…";
    }
    return out + "\"";
}

} // namespace kinframe::io
