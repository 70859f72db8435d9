#pragma once
// The real recordings of ../shared/real_samples in tests (skipped with a message when absent).

#include <filesystem>
#include <string>

namespace kinframe::test {

inline std::string sample(const std::string& rel) {
    return std::string(KINFRAME_REAL_SAMPLES_DIR) + "/" + rel;
}

} // namespace kinframe::test

#define REQUIRE_SAMPLE(path)                                                                       \
    if (!std::filesystem::exists(path)) {                                                          \
        GTEST_SKIP() << "real sample not found: " << (path) << " (set KINFRAME_REAL_SAMPLES_DIR)"; \
    }
