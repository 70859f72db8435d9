#pragma once
// A small logger: core reports through a callback that the GUI forwards to its log panel.

#include <functional>
#include <string>

namespace kinframe::log {

enum class Level { Debug, Info, Warning, Error };

using Sink = std::function<void(Level, const std::string&)>;

/// Replaces the sink (nullptr restores the default, which writes warnings and errors to stderr).
void setSink(Sink sink);

/// Sends one message to the current sink.
void write(Level level, const std::string& message);

inline void info(const std::string& m) {
    write(Level::Info, m);
}
inline void warning(const std::string& m) {
    write(Level::Warning, m);
}
inline void error(const std::string& m) {
    write(Level::Error, m);
}

} // namespace kinframe::log
