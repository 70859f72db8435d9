#pragma once
// The memory allocator of KinFrame's executables: jemalloc with transparent huge pages when
// built with it (KINFRAME_USE_JEMALLOC), else the C library's malloc.

#include <string>

namespace kinframe::app {

/// What allocates the executable's memory, as the allocator itself reports it: "jemalloc 5.3.0
/// (transparent huge pages: always)", "the sanitizer's allocator" or "glibc malloc".
std::string describeAllocator();

} // namespace kinframe::app
