// What `robot-vp --version` prints: the project version and the git commit the binary was built
// from. build_*() are generated at build time (cmake/version_stamp.cmake); version_text() reads them.
#pragma once

#include <string>

namespace rvp::cli {

const char* build_version();      // the CMake project version, e.g. "0.1"
const char* build_commit();       // 12 hex digits, "-dirty" with uncommitted changes; "unknown" outside git
const char* build_commit_date();  // the commit's date (YYYY-MM-DD), "" when unknown

// "robot-vp 0.1 (commit 18f4ef3a9b2c, 2026-12-22)".
std::string version_text();

}  // namespace rvp::cli
