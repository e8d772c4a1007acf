// What each DDR2 initiator got from the memory and where each hardware core's time went, from the
// report.json metrics (ddr2.initiators, <core>.activity): report.html's sections "memory" and
// "cores", and the terminal summary's lines. vp/report/README.md describes the figures.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

namespace rvp::report {

// report.html: the per-initiator table and stacked bandwidth bars (id "ddr2-initiator-bandwidth"),
// and the per-core activity table and bars (id "core-activity"). Empty when the metrics have none.
std::string memory_figures_html(const nlohmann::ordered_json& metrics);

// The terminal: one line per initiator and command with traffic, one line per core with runs.
std::string memory_figures_text(const nlohmann::ordered_json& metrics);

}  // namespace rvp::report
