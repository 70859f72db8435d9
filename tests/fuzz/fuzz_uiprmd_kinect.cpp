// libFuzzer target: the UI-PRMD Kinect pair reader (positions and angles, forward kinematics)
// must return a recording or an error for any bytes: the input is the two files, split where
// fuzz::splitPair says (a line "#ANGLES#", else the middle).

#include "fuzz_check.h"
#include "kinframe/io/recording.h"

#include <cstddef>
#include <cstdint>
#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string_view bytes(reinterpret_cast<const char*>(data), size);
    const auto [positions, angles] = kinframe::fuzz::splitPair(bytes);
    auto r = kinframe::io::parseUiPrmdKinect(positions, angles, "fuzz");
    kinframe::fuzz::check(r);
    return 0;
}
