#include "tests/fuzz/fuzz_input.h"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace rvp::fuzz {

namespace {

const std::filesystem::path& folder() {
    static const std::filesystem::path dir = [] {
        const char* tmp = std::getenv("TMPDIR");
        std::filesystem::path d =
            std::filesystem::path(tmp && *tmp ? tmp : "/tmp") / ("rvp-fuzz-" + std::to_string(::getpid()));
        std::filesystem::create_directories(d);
        std::error_code ignored;
        std::filesystem::create_directory_symlink(std::filesystem::path(RVP_SOURCE_DIR) / "scenarios" / "worlds",
                                                  d / "worlds", ignored);
        return d;
    }();
    return dir;
}

}  // namespace

std::string input_file(const std::uint8_t* data, std::size_t size, const std::string& name) {
    const std::filesystem::path path = folder() / name;
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    out.close();
    // A harness whose input never reached the loader would fuzz nothing: stop instead.
    if (!out) throw std::runtime_error("fuzz harness: cannot write " + path.string());
    return path.string();
}

}  // namespace rvp::fuzz
