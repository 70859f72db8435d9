#pragma once
// Line-by-line reading of text files in blocks (memory ≈ one block, not the whole text), with
// line numbers for errors; LF or CRLF, a UTF-8 BOM, locale-free number parsing.

#include "kinframe/util/result.h"
#include "kinframe/util/uninit.h"

#include <charconv>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace kinframe::io {

/// Whether a file starts with the gzip magic bytes (1f 8b).
bool isGzipFile(const std::string& path);
/// The whole content of a file, decompressed when it is gzip; an error names the file and what
/// is wrong (cannot open, damaged or truncated gzip data).
Result<std::string> readMaybeGzip(const std::string& path);
/// Up to n bytes from the start of a file's content (decompressed when gzip): "" on failure.
std::string readHead(const std::string& path, size_t n);

/// Reads lines from a file (in blocks) or from memory.
class LineReader {
  public:
    /// Opens path; an error when it cannot be opened. A gzip file (its magic bytes, whatever
    /// its name) is decompressed whole into memory first (zlib): every text reader reads `.gz`.
    static Result<LineReader> open(const std::string& path);
    /// Reads from text in memory (must outlive the reader); name is used in errors.
    static LineReader fromMemory(std::string_view text, std::string name);

    /// The next line without its CR/LF (a BOM stripped from the first); false at the end.
    bool next(std::string_view& line);
    /// The next line, or an error "expected <what>, found the end of the file".
    Status expectNext(std::string_view& line, const std::string& what);
    /// 1-based number of the line last returned.
    [[nodiscard]] int lineNumber() const { return m_line; }
    [[nodiscard]] const std::string& name() const { return m_name; }
    /// Size in bytes of the whole text (file or memory): the bound for any count a header claims.
    [[nodiscard]] size_t totalBytes() const { return m_total; }
    /// An error at column (1-based) of the current line.
    [[nodiscard]] Error makeErrorAt(int column, std::string expected, std::string found) const;

    /// For readers that parse rows in bulk: the whole lines already read ahead (about one block,
    /// at least one line unless at the end), each ending in '\n' except perhaps the text's last;
    /// empty at the end, or before the first line has been read by next(). Nothing is consumed.
    std::string_view peekLines();
    /// Consumes the first `bytes` of what peekLines() returned, `lines` whole lines.
    void skip(size_t bytes, int lines);

  private:
    bool fill();
    /// File mode: the unread text, read ahead until it holds a line end (its first at nl) or the
    /// file's end.
    std::string_view readAhead(size_t& nl);
    std::shared_ptr<std::FILE> m_file;
    std::string m_name;
    // File mode: the current block plus a carried partial line (read into, never zeroed).
    UninitVector<char> m_buffer;
    std::string_view m_memory;                  // memory mode
    std::shared_ptr<const std::string> m_owned; // memory mode: decompressed gzip text
    size_t m_pos = 0;
    bool m_eof = false;
    bool m_first = true;
    int m_line = 0;
    size_t m_total = 0;
};

/// Splits line on sep into fields (views into line); an empty line gives one empty field.
void splitFields(std::string_view line, char sep, std::vector<std::string_view>& fields);

/// Splits on runs of spaces and tabs (whitespace-separated formats).
void splitWhitespace(std::string_view line, std::vector<std::string_view>& fields);

/// Parses a whole field as a double (surrounding spaces allowed); false when it is not one.
bool parseDouble(std::string_view field, double& out);

/// Parses a whole field as an integer (surrounding spaces allowed).
bool parseInt(std::string_view field, long long& out);

/// Column (1-based) of field i of line split on sep.
int columnOf(std::string_view line, const std::vector<std::string_view>& fields, size_t i);

/// Quoted excerpt of a field for error messages (at most 40 characters).
std::string quote(std::string_view s);

/// True when s is well-formed UTF-8 (no overlong forms, surrogates or code points past U+10FFFF).
bool isValidUtf8(std::string_view s);

/// s as UTF-8: unchanged when it already is; otherwise decoded as Windows-1252 (the usual
/// encoding of labels written on Windows), bytes that code page leaves undefined as U+FFFD.
std::string toUtf8(std::string_view s);

/// A count claimed by a header, clamped to what `available` bytes can hold at `bytesPerItem`
/// each (at least 1 byte per item): no allocation is ever sized by a header field alone.
size_t clampCount(long long claimed, size_t available, size_t bytesPerItem);

/// The plain decimal at p ("-812.345": an optional '-', digits, optionally '.' and digits; at
/// most 15 digits in all) converted directly, p then just past it: its digits as an integer
/// below 2^53 divided by a power of ten up to 1e15, both exact doubles, so the one rounding of
/// the division gives the correctly rounded value (Clinger's fast path). False (p anywhere)
/// when there is no such decimal there; what follows it is the caller's to check.
inline bool parsePlainDecimal(const char*& p, const char* last, double& out) {
    static constexpr double kPow10[] = {1e0, 1e1, 1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                                        1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15};
    const bool negative = p != last && *p == '-';
    p += negative ? 1 : 0;
    uint64_t mantissa = 0;
    const char* digits = p;
    while (p != last && static_cast<unsigned>(*p - '0') < 10U) {
        mantissa = mantissa * 10 + static_cast<unsigned>(*p - '0');
        ++p;
    }
    long count = p - digits;
    long fraction = 0;
    if (p != last && *p == '.') {
        ++p;
        const char* f = p;
        while (p != last && static_cast<unsigned>(*p - '0') < 10U) {
            mantissa = mantissa * 10 + static_cast<unsigned>(*p - '0');
            ++p;
        }
        fraction = p - f;
        count += fraction;
    }
    if (count <= 0 || count > 15) {
        return false;
    }
    const double v = static_cast<double>(mantissa) / kPow10[fraction];
    out = negative ? -v : v;
    return true;
}

/// [first, last) as a double exactly as std::from_chars reads it, the whole range and in range:
/// a plain decimal (parsePlainDecimal) directly, anything else (exponents, longer mantissas,
/// "nan", a leading '+') by std::from_chars.
inline bool parseNumber(const char* first, const char* last, double& out) {
    const char* p = first;
    if (parsePlainDecimal(p, last, out) && p == last) {
        return true;
    }
    const auto [q, ec] = std::from_chars(first, last, out);
    return ec == std::errc() && q == last;
}

/// A data row of plain numbers parsed without splitting it: exactly `count` fields separated by
/// sep (an optional trailing sep), each a number parseNumber takes. An empty field is taken only
/// where `empty` is given (marked there, NaN in values); a field marked in `isInteger` (when
/// given) must be an integer's digits (an optional '-'). Anything else (spaces, a '+', text,
/// another count) returns false: the reader's careful path then reads the row and reports what
/// is wrong.
bool parsePlainRow(std::string_view line, char sep, size_t count, double* values,
                   unsigned char* empty, const unsigned char* isInteger = nullptr);

/// Trims spaces and tabs.
std::string_view trim(std::string_view s);

} // namespace kinframe::io
