#pragma once
// Line-by-line reading of text files in blocks (memory ≈ one block, not the whole text), with
// line numbers for errors; LF or CRLF, a UTF-8 BOM, locale-free number parsing.

#include "kinframe/util/result.h"

#include <cstdio>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace kinframe::io {

/// Reads lines from a file (in blocks) or from memory.
class LineReader {
  public:
    /// Opens path; an error when it cannot be opened.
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

  private:
    bool fill();
    std::shared_ptr<std::FILE> m_file;
    std::string m_name;
    std::string m_buffer;      // file mode: the current block plus a carried partial line
    std::string_view m_memory; // memory mode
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

/// Trims spaces and tabs.
std::string_view trim(std::string_view s);

} // namespace kinframe::io
