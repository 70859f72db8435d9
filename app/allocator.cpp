#include "allocator.h"

#ifdef KINFRAME_WITH_JEMALLOC
#include <jemalloc/jemalloc.h>
#endif

// Address and thread sanitizers replace malloc whatever the build links (GCC and clang spell it
// differently).
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define KINFRAME_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define KINFRAME_SANITIZED 1
#endif
#endif
#ifndef KINFRAME_SANITIZED
#define KINFRAME_SANITIZED 0
#endif

#ifdef KINFRAME_WITH_JEMALLOC
// jemalloc reads this before the first allocation; MALLOC_CONF in the environment is read
// after it and overrides it. thp:always advises every extent to transparent huge pages (the
// kernel's default mode here is "madvise"): a cohort's open touches about a gigabyte of fresh
// heap, and at 4 KiB a page that is a quarter of a million page faults. background_thread
// returns freed pages to the system from jemalloc's own thread: without it the thread that
// happens to free or allocate pays for the purge, and every other method change in the
// window took two to four times as long.
extern "C" {
// NOLINTNEXTLINE: the name and type jemalloc looks for.
const char* malloc_conf = "thp:always,metadata_thp:always,background_thread:true";
}
#endif

namespace kinframe::app {

std::string describeAllocator() {
#ifdef KINFRAME_WITH_JEMALLOC
    const char* version = nullptr;
    size_t size = sizeof version;
    if (mallctl("version", static_cast<void*>(&version), &size, nullptr, 0) != 0) {
        return "jemalloc (version unknown)";
    }
    const char* thp = nullptr;
    size = sizeof thp;
    std::string out = std::string("jemalloc ") + version;
    if (mallctl("opt.thp", static_cast<void*>(&thp), &size, nullptr, 0) == 0) {
        out += std::string(" (transparent huge pages: ") + thp;
        bool background = false;
        size = sizeof background;
        if (mallctl("background_thread", static_cast<void*>(&background), &size, nullptr, 0) == 0 &&
            background) {
            out += ", purging in a background thread";
        }
        out += ")";
    }
    return out;
#elif KINFRAME_SANITIZED
    return "the sanitizer's allocator";
#else
    return "glibc malloc";
#endif
}

} // namespace kinframe::app
