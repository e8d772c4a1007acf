// The DDR2 trace command (`robot-vp ddr2 trace FILE`): the parser and the replay through the
// controller with its default settings. Its answer is an exit code: 0, or 2 for a bad trace.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>

#include "tests/fuzz/fuzz_input.h"
#include "vp/cli/commands.h"
#include "vp/cli/ddr2_trace.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    // The statistics and the error line go to stdout and stderr; one per input would drown
    // libFuzzer's own lines.
    static const bool quiet = [] {
        std::freopen("/dev/null", "w", stdout);
        return true;
    }();
    (void)quiet;
    rvp::cli::Ddr2TraceOptions options;
    options.file = rvp::fuzz::input_file(data, size, "input.trace");
    const int code = rvp::cli::ddr2_trace(options);
    if (code != rvp::cli::Pass && code != rvp::cli::BadInput) std::abort();  // 3 needs an output file; none given
    return 0;
}
