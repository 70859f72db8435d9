#pragma once
// Atomic file replacement: a temporary file in the same folder, flushed and fsynced, then
// renamed over the target, so a reader sees the old or the new complete file, never a part.

#include "kinframe/util/result.h"

#include <string>
#include <string_view>
#include <vector>

namespace kinframe::util {

/// A file written piece by piece and put in place atomically by commit(), with the guarantees
/// of writeFileAtomically: until then the target keeps its old content, and a writer destroyed
/// without commit() removes its temporary file. For exports too large to build in memory.
class AtomicFileWriter {
  public:
    /// Creates the temporary file beside path.
    static Result<AtomicFileWriter> open(const std::string& path);
    AtomicFileWriter(AtomicFileWriter&& o) noexcept;
    AtomicFileWriter& operator=(AtomicFileWriter&&) = delete;
    AtomicFileWriter(const AtomicFileWriter&) = delete;
    AtomicFileWriter& operator=(const AtomicFileWriter&) = delete;
    ~AtomicFileWriter();

    /// Appends bytes; after an error the writer only fails.
    Status append(std::string_view bytes);
    /// Flushes (and with durable, fsyncs the file and its folder), then renames over the target.
    Status commit(bool durable = true);

  private:
    AtomicFileWriter() = default;
    Status fail(const std::string& what);
    std::string m_path;
    std::string m_tmp;
    int m_fd = -1;
};

/// Writes content to path atomically; the temporary file is removed on failure. durable
/// fsyncs the file and its folder before and after the rename (files a user edits); without
/// it the rename is still atomic but may not survive a power cut (caches).
Status writeFileAtomically(const std::string& path, std::string_view content, bool durable = true);

/// Reads a whole file (for small files: manifests, edits, binary C3D).
Result<std::string> readWholeFile(const std::string& path);

/// Reads a whole file into buffer, replacing its content: one read of the file's size into
/// memory the buffer already has when it is large enough (many files read in a row, such as
/// a cohort's prepared-trial cache, reuse one buffer and its pages).
Status readWholeFileInto(const std::string& path, std::string& buffer);

/// Tells the system that the files will be read soon (POSIX_FADV_WILLNEED): those not in
/// memory are read ahead in the background while other work goes on. Files that cannot be
/// opened are passed over (their reader reports them).
void adviseWillNeed(const std::vector<std::string>& paths);

} // namespace kinframe::util
