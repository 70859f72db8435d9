#include "kinframe/util/result.h"

namespace kinframe {

std::string Error::str() const {
    std::string s;
    if (!file.empty()) {
        s += file;
        if (line > 0) {
            s += ":" + std::to_string(line);
            if (column > 0) {
                s += ":" + std::to_string(column);
            }
        }
        s += ": ";
    }
    if (!expected.empty()) {
        s += "expected " + expected + ", found " + (found.empty() ? std::string("nothing") : found);
        if (!message.empty()) {
            s += " (" + message + ")";
        }
    } else {
        s += message;
    }
    return s;
}

Error makeError(std::string message, std::string file) {
    Error e;
    e.file = std::move(file);
    e.message = std::move(message);
    return e;
}

} // namespace kinframe
