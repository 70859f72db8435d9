#include "kinframe/util/files.h"

#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <sys/stat.h>
#include <unistd.h>
#include <vector>

namespace kinframe::util {

Result<AtomicFileWriter> AtomicFileWriter::open(const std::string& path) {
    namespace fs = std::filesystem;
    const fs::path target(path);
    const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
    fs::path tmplPath = dir;
    tmplPath /= target.filename();
    tmplPath += ".tmp-XXXXXX";
    const std::string tmpl = tmplPath.string();
    std::vector<char> name(tmpl.begin(), tmpl.end());
    name.push_back('\0');
    const int fd = ::mkstemp(name.data());
    if (fd < 0) {
        return makeError(std::string("cannot create a temporary file: ") + std::strerror(errno),
                         path);
    }
    AtomicFileWriter w;
    w.m_path = path;
    w.m_tmp = name.data();
    w.m_fd = fd;
    return w;
}

AtomicFileWriter::AtomicFileWriter(AtomicFileWriter&& o) noexcept
    : m_path(std::move(o.m_path)), m_tmp(std::move(o.m_tmp)), m_fd(o.m_fd) {
    o.m_fd = -1;
    o.m_tmp.clear();
}

AtomicFileWriter::~AtomicFileWriter() {
    if (m_fd >= 0) {
        ::close(m_fd);
    }
    if (!m_tmp.empty()) {
        ::unlink(m_tmp.c_str());
    }
}

Status AtomicFileWriter::fail(const std::string& what) {
    const std::string why = what + ": " + std::strerror(errno);
    if (m_fd >= 0) {
        ::close(m_fd);
        m_fd = -1;
    }
    if (!m_tmp.empty()) {
        ::unlink(m_tmp.c_str());
        m_tmp.clear();
    }
    return makeError(why, m_path);
}

Status AtomicFileWriter::append(std::string_view bytes) {
    if (m_fd < 0) {
        return makeError("write after a failed write", m_path);
    }
    size_t done = 0;
    while (done < bytes.size()) {
        const ssize_t n = ::write(m_fd, bytes.data() + done, bytes.size() - done);
        if (n < 0) {
            if (errno == EINTR) {
                continue;
            }
            return fail("write failed");
        }
        done += static_cast<size_t>(n);
    }
    return Ok{};
}

Status AtomicFileWriter::commit(bool durable) {
    if (m_fd < 0) {
        return makeError("commit after a failed write", m_path);
    }
    ::fchmod(m_fd, 0644);
    const bool synced = !durable || ::fsync(m_fd) == 0;
    const int syncErrno = errno;
    const int fd = m_fd;
    m_fd = -1;
    const bool closed = ::close(fd) == 0;
    if (!synced || !closed) {
        errno = synced ? errno : syncErrno;
        return fail(synced ? "close failed" : "fsync failed");
    }
    if (::rename(m_tmp.c_str(), m_path.c_str()) != 0) {
        return fail("rename failed");
    }
    m_tmp.clear();
    // Make the rename itself durable.
    const std::filesystem::path target(m_path);
    const std::string dir = target.has_parent_path() ? target.parent_path().string() : ".";
    const int dfd = durable ? ::open(dir.c_str(), O_RDONLY | O_DIRECTORY) : -1;
    if (dfd >= 0) {
        ::fsync(dfd);
        ::close(dfd);
    }
    return Ok{};
}

Status writeFileAtomically(const std::string& path, std::string_view content, bool durable) {
    auto w = AtomicFileWriter::open(path);
    if (!w) {
        return w.error();
    }
    if (auto s = w->append(content); !s) {
        return s;
    }
    return w->commit(durable);
}

namespace {

/// Closes a descriptor when it goes out of scope, whatever path leaves the scope.
class FdGuard {
  public:
    explicit FdGuard(int fd) : m_fd(fd) {}
    FdGuard(const FdGuard&) = delete;
    FdGuard& operator=(const FdGuard&) = delete;
    ~FdGuard() {
        if (m_fd >= 0) {
            ::close(m_fd);
        }
    }
    int get() const { return m_fd; }

  private:
    int m_fd;
};

} // namespace

Result<std::string> readWholeFile(const std::string& path) {
    std::string text;
    if (auto s = readWholeFileInto(path, text); !s) {
        return s.error();
    }
    return text;
}

Status readWholeFileInto(const std::string& path, std::string& buffer) {
    const FdGuard fd(::open(path.c_str(), O_RDONLY | O_CLOEXEC));
    if (fd.get() < 0) {
        return makeError(std::string("cannot open file: ") + std::strerror(errno), path);
    }
    struct stat st {};
    if (::fstat(fd.get(), &st) != 0) {
        return makeError(std::string("cannot read file: ") + std::strerror(errno), path);
    }
    // One byte more than the size, to see a file that grew since fstat.
    buffer.resize(static_cast<size_t>(st.st_size) + 1);
    size_t got = 0;
    while (got < buffer.size()) {
        const ssize_t n = ::read(fd.get(), buffer.data() + got, buffer.size() - got);
        if (n < 0 && errno == EINTR) {
            continue;
        }
        if (n < 0) {
            return makeError(std::string("cannot read file: ") + std::strerror(errno), path);
        }
        if (n == 0) {
            break;
        }
        got += static_cast<size_t>(n);
        if (got == buffer.size()) {
            buffer.resize(buffer.size() * 2); // it grew: read on to its end
        }
    }
    buffer.resize(got);
    return Ok{};
}

void adviseWillNeed(const std::vector<std::string>& paths) {
    for (const std::string& path : paths) {
        const FdGuard fd(::open(path.c_str(), O_RDONLY | O_CLOEXEC));
        if (fd.get() >= 0) {
            (void)::posix_fadvise(fd.get(), 0, 0, POSIX_FADV_WILLNEED);
        }
    }
}

} // namespace kinframe::util
