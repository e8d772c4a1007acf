#include "vp/cli/version.h"

namespace rvp::cli {

std::string version_text() {
    std::string text = std::string("robot-vp ") + build_version() + " (commit " + build_commit();
    if (*build_commit_date()) text += std::string(", ") + build_commit_date();
    return text + ")";
}

}  // namespace rvp::cli
