// libFuzzer target: the UI-PRMD Vicon reader must return a recording or an error for any bytes.

#include "fuzz_check.h"
#include "kinframe/io/recording.h"

#include <cstddef>
#include <cstdint>
#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string_view bytes(reinterpret_cast<const char*>(data), size);
    auto r = kinframe::io::parseUiPrmdVicon(bytes, "fuzz");
    kinframe::fuzz::check(r);
    return 0;
}
