#include "kinframe/io/motion.h"

#include "kinframe/io/text.h"

#include <algorithm>
#include <cctype>
#include <cmath>

namespace kinframe::io {

int MotionTable::findColumn(const std::string& n) const {
    const auto it = std::find(columns.begin(), columns.end(), n);
    return it == columns.end() ? -1 : static_cast<int>(it - columns.begin());
}

bool sniffOpenSimStorage(std::string_view head) {
    size_t lines = 0;
    size_t pos = 0;
    bool keys = false;
    while (pos < head.size() && lines < 40) {
        const auto eol = head.find('\n', pos);
        std::string_view line =
            trim(head.substr(pos, eol == std::string_view::npos ? head.npos : eol - pos));
        if (!line.empty() && line.back() == '\r') {
            line.remove_suffix(1);
        }
        if (line == "endheader") {
            return keys || lines > 0;
        }
        keys = keys || line.rfind("nRows=", 0) == 0 || line.rfind("version=", 0) == 0 ||
               line.rfind("inDegrees=", 0) == 0 || line.rfind("nColumns=", 0) == 0;
        ++lines;
        if (eol == std::string_view::npos) {
            break;
        }
        pos = eol + 1;
    }
    return false;
}

Result<MotionTable> parseOpenSimStorage(std::string_view text, const std::string& name) {
    LineReader in = LineReader::fromMemory(text, name);
    MotionTable t;
    t.file = name;
    std::string_view line;
    long long nRows = -1;
    long long nColumns = -1;
    bool first = true;
    bool ended = false;
    while (in.next(line)) {
        const std::string_view l = trim(line);
        if (first) {
            t.name = std::string(l);
            first = false;
        }
        if (l == "endheader") {
            ended = true;
            break;
        }
        const auto eq = l.find('=');
        if (eq == std::string_view::npos) {
            continue;
        }
        const std::string_view key = trim(l.substr(0, eq));
        const std::string_view value = trim(l.substr(eq + 1));
        if (key == "inDegrees") {
            if (value != "yes" && value != "no") {
                return in.makeErrorAt(static_cast<int>(eq + 2), "inDegrees=yes or no",
                                      quote(value));
            }
            t.inDegrees = value == "yes";
        } else if (key == "nRows" || key == "datarows") {
            if (!parseInt(value, nRows) || nRows < 0) {
                return in.makeErrorAt(static_cast<int>(eq + 2), "a row count", quote(value));
            }
        } else if (key == "nColumns" || key == "datacolumns") {
            if (!parseInt(value, nColumns) || nColumns < 1) {
                return in.makeErrorAt(static_cast<int>(eq + 2), "a column count", quote(value));
            }
        }
    }
    if (!ended) {
        return makeError("no \"endheader\" line: not an OpenSim storage file", name);
    }
    std::vector<std::string_view> f;
    if (auto st = in.expectNext(line, "the row of column names"); !st) {
        return st.error();
    }
    splitWhitespace(line, f);
    if (f.empty() || (f[0] != "time" && f[0] != "Time")) {
        return in.makeErrorAt(1, "a first column called time",
                              f.empty() ? "an empty line" : quote(f[0]));
    }
    if (nColumns > 0 && static_cast<size_t>(nColumns) != f.size()) {
        return in.makeErrorAt(1, "nColumns=" + std::to_string(nColumns) + " names",
                              std::to_string(f.size()));
    }
    for (size_t i = 1; i < f.size(); ++i) {
        t.columns.emplace_back(f[i]);
    }
    const size_t m = t.columns.size();
    while (in.next(line)) {
        if (trim(line).empty()) {
            continue;
        }
        splitWhitespace(line, f);
        if (f.size() != m + 1) {
            return in.makeErrorAt(1, std::to_string(m + 1) + " numbers as in the column names",
                                  std::to_string(f.size()));
        }
        double v = 0;
        for (size_t i = 0; i < f.size(); ++i) {
            if (!parseDouble(f[i], v) || !std::isfinite(v)) {
                return in.makeErrorAt(columnOf(line, f, i), "a number", quote(f[i]));
            }
            if (i == 0) {
                if (!t.times.empty() && !(v > t.times.back())) {
                    return in.makeErrorAt(1, "a time after the previous row's", quote(f[0]));
                }
                t.times.push_back(v);
            } else {
                t.values.push_back(v);
            }
        }
    }
    if (t.times.empty()) {
        return makeError("column names but no rows", name);
    }
    if (nRows >= 0 && static_cast<size_t>(nRows) != t.times.size()) {
        return makeError("nRows=" + std::to_string(nRows) + " in the header, " +
                             std::to_string(t.times.size()) + " rows in the file",
                         name);
    }
    return t;
}

Result<MotionTable> readOpenSimStorage(const std::string& path) {
    auto text = readMaybeGzip(path);
    if (!text) {
        return text.error();
    }
    return parseOpenSimStorage(*text, path);
}

} // namespace kinframe::io
