// report.html: a self-contained page (inline CSS and SVG, no scripts, no external files) that shows
// one run's report.json to people: scenario, effective config, expectations, latency charts, DDR2 and
// CPU figures, and links to the other files of the run.
#pragma once

#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

namespace rvp {

// Renders `report` (the object robot-vp writes to report.json) into the file `path`. Files next to
// `path` (trace.json, waveforms, images) are linked; the SLAM top view named by metrics.slam.plot is
// embedded. Throws OutputError naming `path` when the file cannot be written. Missing or oddly typed
// parts of `report` leave their section out or say so; they never throw.
void write_html_report(const std::string& path, const nlohmann::ordered_json& report);

// The page itself; `run_dir` is the folder whose files the page links (empty: link nothing) and
// `page_name` the page's own file name there (not linked).
std::string render_html_report(const nlohmann::ordered_json& report, const std::string& run_dir,
                               const std::string& page_name = "report.html");

// The reports' shared CSS (without the <style> element): run and replay pages look alike.
const char* report_style_sheet();

// Text for HTML element content and attribute values: & < > " ' replaced by entities.
std::string html_escape(std::string_view text);

// RFC 4648 base64 with padding, for data: URIs.
std::string base64_encode(std::string_view bytes);

}  // namespace rvp
