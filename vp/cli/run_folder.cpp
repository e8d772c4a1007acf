#include "vp/cli/run_folder.h"

#include "core/sha256.h"

namespace rvp::cli {

std::string configuration_fingerprint(const Scenario& scenario, const config::Settings& settings) {
    nlohmann::ordered_json effective = {{"seed", scenario.seed},
                                        {"firmware", scenario.firmware},
                                        {"time_limit", config::format_time_ps(scenario.time_limit_ps)},
                                        {"config", settings_json(settings)}};
    const std::string text = effective.dump();
    // 32 bits: a collision needs tens of thousands of variants of one scenario.
    return sha256_hex(text.data(), text.size()).substr(0, 8);
}

std::filesystem::path default_run_folder(const Scenario& scenario, const config::Settings& settings, bool overridden) {
    const std::filesystem::path base = std::filesystem::path("out") / scenario.name;
    if (!overridden) return base;
    return base.string() + "--" + configuration_fingerprint(scenario, settings);
}

}  // namespace rvp::cli
