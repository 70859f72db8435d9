// libFuzzer target over the table of readers (io::getReaders): KINFRAME_FUZZ_READER names the
// entry (its fuzzName), whose in-memory reader must return a recording or an error for any
// bytes (fuzz_check.h). KINFRAME_FUZZ_READER=list prints the fuzzable entries and exits, so
// scripts/fuzz.sh runs every reader the table has.

#include "fuzz_check.h"
#include "kinframe/io/readers.h"

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

namespace {
const kinframe::io::ReaderEntry* g_reader = nullptr;
}

extern "C" int LLVMFuzzerInitialize(int* /*argc*/, char*** /*argv*/) {
    const char* name = std::getenv("KINFRAME_FUZZ_READER");
    if (name == nullptr) {
        std::fprintf(stderr,
                     "set KINFRAME_FUZZ_READER to a reader (list: KINFRAME_FUZZ_READER=list)\n");
        std::exit(2);
    }
    if (std::string(name) == "list") {
        for (const auto& e : kinframe::io::getReaders()) {
            if (!e.fuzzName.empty()) {
                std::printf("%s\n", e.fuzzName.c_str());
            }
        }
        std::exit(0);
    }
    g_reader = kinframe::io::findFuzzReader(name);
    if (g_reader == nullptr) {
        std::fprintf(stderr, "no reader called %s\n", name);
        std::exit(2);
    }
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string_view bytes(reinterpret_cast<const char*>(data), size);
    kinframe::fuzz::check(*g_reader, bytes);
    return 0;
}
