#pragma once
// How every text reader opens its file: a LineReader over the path, the parser, finishRead.

#include "kinframe/io/recording.h"
#include "kinframe/io/text.h"

#include <string>

namespace kinframe::io::detail {

template <class F> Result<Recording> readTextFile(const std::string& path, F&& parse) {
    auto in = LineReader::open(path);
    if (!in) {
        return in.error();
    }
    return finishRead(parse(*in));
}

} // namespace kinframe::io::detail
