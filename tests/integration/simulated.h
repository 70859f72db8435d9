#pragma once
// Sessions simulated once into the build folder and reused by later tests of the same build.

#include "kinframe/sim/simulator.h"
#include "kinframe/util/files.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <filesystem>
#include <string>

namespace kinframe::test {

/// Simulates `options` into `dir` unless this very executable already did: a session left by an
/// earlier build may come from an older simulator, so a stamp (the executable's mtime) decides.
/// ctest runs tests at once: a lock file beside `dir` makes the others wait while one writes.
/// Returns false when the simulation fails.
inline bool simulateOnce(sim::SimulationOptions options, const std::string& dir) {
    namespace fs = std::filesystem;
    std::error_code made;
    fs::create_directories(fs::path(dir).parent_path(), made);
    struct Lock {
        int fd;
        explicit Lock(const std::string& path) : fd(::open(path.c_str(), O_CREAT | O_RDWR, 0644)) {
            if (fd >= 0) {
                ::flock(fd, LOCK_EX);
            }
        }
        ~Lock() {
            if (fd >= 0) {
                ::flock(fd, LOCK_UN);
                ::close(fd);
            }
        }
    } lock(dir + ".lock");
    const std::string stamp =
        std::to_string(fs::last_write_time("/proc/self/exe").time_since_epoch().count());
    if (fs::exists(dir + "/session.json") && fs::exists(dir + "/.stamp")) {
        const auto old = util::readWholeFile(dir + "/.stamp");
        if (old.ok() && *old == stamp) {
            return true;
        }
    }
    std::error_code ec;
    fs::remove_all(dir, ec);
    options.outDir = dir;
    if (!sim::simulateSession(options).ok()) {
        return false;
    }
    return util::writeFileAtomically(dir + "/.stamp", stamp).ok();
}

} // namespace kinframe::test
