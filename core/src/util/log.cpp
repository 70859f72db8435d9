#include "kinframe/util/log.h"

#include <iostream>
#include <mutex>

namespace kinframe::log {
namespace {
std::mutex& sinkMutex() {
    static std::mutex m;
    return m;
}
Sink& currentSink() {
    static Sink s;
    return s;
}
} // namespace

void setSink(Sink sink) {
    std::lock_guard lock(sinkMutex());
    currentSink() = std::move(sink);
}

void write(Level level, const std::string& message) {
    std::lock_guard lock(sinkMutex());
    if (currentSink()) {
        currentSink()(level, message);
        return;
    }
    if (level == Level::Warning || level == Level::Error) {
        std::cerr << (level == Level::Error ? "error: " : "warning: ") << message << '\n';
    }
}

} // namespace kinframe::log
