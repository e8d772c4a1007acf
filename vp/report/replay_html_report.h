// report.html of `robot-vp replay`: the reference pipeline's run over a frame sequence, for people.
// Self-contained like the run report (inline CSS and SVG, no scripts, overlays as data: URIs).
#pragma once

#include <string>

#include <nlohmann/json.hpp>

namespace rvp {

// The page for `report` (what replay writes to report.json); `run_dir` is the folder the overlay
// PNGs are under (empty: none embedded or linked). Missing parts leave their section out.
std::string render_replay_html_report(const nlohmann::ordered_json& report, const std::string& run_dir);

// Writes the page to `path` (whole or not at all); throws OutputError naming `path`.
void write_replay_html_report(const std::string& path, const nlohmann::ordered_json& report);

}  // namespace rvp
