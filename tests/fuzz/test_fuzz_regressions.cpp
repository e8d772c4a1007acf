// Every input the fuzzers (tests/fuzz, scripts/fuzz) found crashing, hanging or exhausting memory,
// kept in tests/fuzz/regressions/<loader>/, run through the real loader with gcc: each must now be
// refused with an InputError that names the file.
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/input_error.h"
#include "rtl/stereo/ref/calibration.h"

namespace {

std::vector<std::string> regressions(const std::string& loader) {
    std::vector<std::string> files;
    for (const auto& entry :
         std::filesystem::directory_iterator(std::string(RVP_SOURCE_DIR) + "/tests/fuzz/regressions/" + loader))
        files.push_back(entry.path().string());
    return files;
}

TEST(FuzzRegressions, CalibrationFilesAreInputErrors) {
    const std::vector<std::string> files = regressions("calibration");
    ASSERT_FALSE(files.empty());
    for (const std::string& file : files) {
        try {
            (void)rvp::stereo::read_stereo_calibration({file});
            ADD_FAILURE() << file << " accepted";
        } catch (const rvp::InputError& e) {
            EXPECT_EQ(std::string(e.what()).rfind(file + ":", 0), 0u) << e.what();  // FILE: or FILE:LINE:COL:
        }
    }
}

}  // namespace
