// The calibration loader: an OpenCV FileStorage YAML file with M1 D1 M2 D2 R T (replay's and
// the cameras' calibration, robot-vp calibrate's output).
#include <cstddef>
#include <cstdint>

#include "core/input_error.h"
#include "rtl/stereo/ref/calibration.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string path = rvp::fuzz::input_file(data, size, "calibration.yml");
    try {
        (void)rvp::stereo::read_stereo_calibration({path});
    } catch (const rvp::InputError&) {
        // The documented answer to a bad calibration file (exit 2).
    }
    return 0;
}
