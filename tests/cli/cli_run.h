#pragma once
// Runs kinframe-cli (or another command) as a user types it and collects its exit code and
// output.

#include <array>
#include <cstdio>
#include <string>
#include <sys/wait.h>

namespace kinframe::test {

struct CliRun {
    int code = -1;      // the exit code; -1 when the program ended by a signal
    int signal = 0;     // the signal that ended it, if one did
    std::string output; // stdout and stderr
};

/// A command line run by the shell (stdout and stderr collected).
inline CliRun runCommand(const std::string& commandLine) {
    const std::string cmd = commandLine + " 2>&1";
    CliRun r;
    FILE* p = popen(cmd.c_str(), "r");
    if (p == nullptr) {
        return r;
    }
    std::array<char, 4096> buf{};
    size_t n = 0;
    while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) {
        r.output.append(buf.data(), n);
    }
    const int status = pclose(p);
    if (WIFEXITED(status)) {
        r.code = WEXITSTATUS(status);
        // The shell reports a child killed by signal N as exit code 128 + N.
        if (r.code > 128) {
            r.signal = r.code - 128;
            r.code = -1;
        }
    } else if (WIFSIGNALED(status)) {
        r.signal = WTERMSIG(status);
    }
    return r;
}

/// kinframe-cli with these arguments.
inline CliRun runCli(const std::string& args) {
    return runCommand(std::string("\"") + KINFRAME_CLI_EXE + "\" " + args);
}

} // namespace kinframe::test
