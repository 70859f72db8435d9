#include "cli_common.h"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>

namespace kinframe::cli {

// "1280x720" → width, height; false when malformed.
bool parseSize(const std::string& s, int& w, int& h) {
    const auto x = s.find('x');
    if (x == std::string::npos) {
        return false;
    }
    try {
        size_t used = 0;
        w = std::stoi(s.substr(0, x), &used);
        if (used != x) {
            return false;
        }
        const std::string hs = s.substr(x + 1);
        h = std::stoi(hs, &used);
        return used == hs.size();
    } catch (const std::exception&) {
        return false;
    }
}

// A session and its edits, or nullopt after printing what is wrong ("kinframe-cli COMMAND: …").
std::optional<std::pair<kinframe::io::Session, kinframe::io::Edits>>
loadSessionAndEdits(const std::string& folder, const std::string& command) {
    auto session = kinframe::io::loadSession(folder);
    if (!session) {
        std::cerr << "kinframe-cli " << command << ": " << session.error().str() << '\n';
        return std::nullopt;
    }
    auto edits = kinframe::io::loadEdits(session->getEditsPath());
    if (!edits) {
        std::cerr << "kinframe-cli " << command << ": " << edits.error().str() << '\n';
        return std::nullopt;
    }
    return std::make_pair(std::move(*session), std::move(*edits));
}

// Progress on a terminal as a bar, otherwise as plain lines.
kinframe::pipeline::ProgressFn makeProgress(bool quiet) {
    if (quiet) {
        return {};
    }
    const bool tty = ::isatty(STDERR_FILENO) != 0;
    return [tty](size_t done, size_t total, const std::string& what) {
        if (tty) {
            const int width = 40;
            const int filled = static_cast<int>(width * done / std::max<size_t>(total, 1));
            std::fprintf(stderr, "\r[%s%s] %zu/%zu %-40.40s",
                         std::string(static_cast<size_t>(filled), '#').c_str(),
                         std::string(static_cast<size_t>(width - filled), '.').c_str(), done, total,
                         what.c_str());
            if (done == total) {
                std::fprintf(stderr, "\n");
            }
        } else {
            std::fprintf(stderr, "processed %zu/%zu %s\n", done, total, what.c_str());
        }
    };
}

double peakRssMb() {
    std::ifstream f("/proc/self/status");
    std::string line;
    while (std::getline(f, line)) {
        if (line.rfind("VmHWM:", 0) == 0) {
            return std::stod(line.substr(6)) / 1024.0;
        }
    }
    return 0.0;
}

double secondsSince(std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

// For a picture's or a document's --out: the name must say what the file will hold (a .jpg
// given PNG bytes is a lie a user finds later), in any case.
CLI::Validator makeExtensionCheck(std::vector<std::string> extensions) {
    std::string list;
    for (const auto& e : extensions) {
        list += (list.empty() ? "" : " or ") + e;
    }
    return CLI::Validator(
        [extensions, list](std::string& value) -> std::string {
            std::string lower = value;
            std::transform(lower.begin(), lower.end(), lower.begin(),
                           [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
            for (const auto& e : extensions) {
                if (lower.size() > e.size() &&
                    lower.compare(lower.size() - e.size(), e.size(), e) == 0) {
                    return "";
                }
            }
            return "expected a " + list + " file name, found \"" + value + "\"";
        },
        list);
}

#ifdef KINFRAME_RENDER_HELPER
// plot, report, video and snapshot draw with Qt and VTK, which this executable does not load
// (loading their libraries would add a quarter of a second to every command): once their
// options are parsed, the command line is handed whole to kinframe-cli-render beside it, which
// draws. Returns only when it cannot be started.
int runRenderHelper(char** argv) {
    std::error_code ec;
    const auto self = std::filesystem::read_symlink("/proc/self/exe", ec);
    const std::string helper =
        ((ec ? std::filesystem::path(argv[0]) : self).parent_path() / KINFRAME_RENDER_HELPER)
            .string();
    std::cout.flush();
    ::execv(helper.c_str(), argv);
    std::cerr << "kinframe-cli: cannot start " << helper << ": " << std::strerror(errno) << '\n';
    return 1;
}
#endif

} // namespace kinframe::cli
