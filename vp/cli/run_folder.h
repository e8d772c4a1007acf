// Where `robot-vp run` writes when no --out names a folder: out/<name> for the scenario as written,
// out/<name>--<8 hex digits> for a run whose --set or --seed change it, so a variant never
// overwrites the baseline's report. The digits are the start of the SHA-256 of the effective
// configuration (every key, seed, firmware, time limit): the same variant, however its --set are
// written or ordered, lands in the same folder, and a different one in another.
#pragma once

#include <filesystem>
#include <string>

#include "core/config.h"
#include "vp/scenario/scenario.h"

namespace rvp::cli {

// The settings' fingerprint: 8 lower-case hex digits.
std::string configuration_fingerprint(const Scenario& scenario, const config::Settings& settings);

// out/<name>, or out/<name>--<fingerprint> when `overridden` (the run has --set or --seed).
std::filesystem::path default_run_folder(const Scenario& scenario, const config::Settings& settings, bool overridden);

}  // namespace rvp::cli
