#include "vp/report/replay_html_report.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

#include <fmt/core.h>

#include "core/number_format.h"
#include "core/output_file.h"
#include "vp/report/html_report.h"

namespace rvp {

namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

// Overlays embedded in the page, spread over the sequence: each is a full stereo pair as PNG
// (about 0.5 MB), so a long sequence embeds a sample and links every frame's file.
constexpr std::size_t kEmbeddedOverlays = 6;

const Json& at(const Json& object, const char* key) {
    static const Json none;
    if (!object.is_object()) return none;
    const auto it = object.find(key);
    return it == object.end() ? none : *it;
}

std::string num(const Json& v) { return v.is_number() ? format_number(v.get<double>()) : ""; }
std::string mm(const Json& v) { return v.is_number() ? format_si(v.get<double>() * 1e-3, "m") : ""; }
std::string td(const std::string& s) { return "<td class=\"num\">" + html_escape(s) + "</td>"; }

// "25 / 25.9 / 26" from a {min, mean, max} summary.
std::string range(const Json& summary, std::string (*format)(const Json&)) {
    if (!summary.is_object()) return "";
    return format(at(summary, "min")) + " / " + format(at(summary, "mean")) + " / " + format(at(summary, "max"));
}

std::string summary_section(const Json& report) {
    const Json& m = at(at(report, "metrics"), "replay");
    std::string out = "<section id=\"summary\">\n<h2>Summary</h2>\n<table class=\"kv\">\n";
    auto row = [&out](const std::string& name, const std::string& value) {
        if (!value.empty()) out += "<tr><th>" + html_escape(name) + "</th><td>" + html_escape(value) + "</td></tr>\n";
    };
    const Json& source = at(report, "source");
    row("source", at(source, "path").is_string() ? at(source, "path").get<std::string>() : "");
    row("frames", num(at(m, "frames")));
    row("corners left (min / mean / max)", range(at(m, "corners_left"), num));
    row("corners right (min / mean / max)", range(at(m, "corners_right"), num));
    row("matched (min / mean / max)", range(at(m, "matched"), num));
    row("triangulated (min / mean / max)", range(at(m, "triangulated"), num));
    row("landmarks at the end", num(at(m, "landmarks")));
    row("frames below harris.min_corners", num(at(m, "frames_below_min_corners")));
    if (at(m, "designed_corners_visible").is_number())
        row("designed corners found / visible",
            num(at(m, "designed_corners_found")) + " / " + num(at(m, "designed_corners_visible")));
    row("designed corner error (min / mean / max)", range(at(m, "designed_corner_error_mm"), mm));
    row("pose error (min / mean / max)", range(at(m, "pose_error_mm"), mm));
    row("final pose error", mm(at(m, "final_pose_error_mm")));
    if (!at(m, "pose_error_mm").is_object() && !at(m, "designed_corners_visible").is_number())
        out += "</table>\n<p class=\"note\">The source has no ground truth (a directory of images): no errors.</p>\n";
    else
        out += "</table>\n";
    return out + "</section>\n";
}

std::string expectations_section(const Json& report) {
    const Json& list = at(report, "expectations");
    std::string out = "<section id=\"expectations\">\n<h2>Expectations</h2>\n";
    if (!list.is_array() || list.empty())
        return out +
               "<p class=\"note\">None asked for (a directory source has none; a scenario may list them "
               "under expect:).</p>\n</section>\n";
    std::size_t passed = 0;
    for (const Json& e : list) passed += at(e, "verdict") == "pass";
    out += fmt::format("<p>{} of {} hold.</p>\n<table class=\"records\">\n", passed, list.size());
    out += "<tr><th>verdict</th><th>expectation</th><th>value</th></tr>\n";
    for (const Json& e : list) {
        const bool pass = at(e, "verdict") == "pass";
        const Json& value = at(e, "value");
        out += std::string("<tr class=\"") + (pass ? "pass" : "fail") + "\"><td>" + (pass ? "pass" : "fail") +
               "</td><td>" +
               html_escape(at(e, "expectation").is_string() ? at(e, "expectation").get<std::string>() : "") + "</td>" +
               td(value.is_number() ? format_number(value.get<double>()) : value.dump()) + "</tr>\n";
    }
    return out + "</table>\n</section>\n";
}

// Mean of `key` over the objects of `list`, or null when there are none.
Json mean_of(const Json& list, const char* key) {
    if (!list.is_array() || list.empty()) return nullptr;
    double sum = 0;
    for (const Json& item : list) sum += at(item, key).is_number() ? at(item, key).get<double>() : 0.0;
    return sum / static_cast<double>(list.size());
}

// Corners, matches and triangulated points of every frame as lines over the frame number.
std::string counts_chart(const Json& frames) {
    const int width = 760, height = 200, left = 40, bottom = 24, top = 10;
    double highest = 1;
    for (const Json& f : frames)
        for (const char* key : {"corners_left", "corners_right", "matched", "triangulated"})
            if (at(f, key).is_number()) highest = std::max(highest, at(f, key).get<double>());
    const double n = std::max<double>(1, static_cast<double>(frames.size()) - 1);
    auto x = [&](std::size_t i) { return left + (width - left - 10) * static_cast<double>(i) / n; };
    auto y = [&](double v) { return height - bottom - (height - bottom - top) * v / highest; };
    std::string out = fmt::format(
        "<figure class=\"chart\" id=\"replay-counts\"><figcaption>Per-frame counts</figcaption>\n"
        "<svg width=\"{}\" height=\"{}\" viewBox=\"0 0 {} {}\" role=\"img\">\n",
        width, height, width, height);
    for (const double v : {0.0, highest / 2, highest})
        out += fmt::format(
            "<line class=\"grid\" x1=\"{}\" y1=\"{:.1f}\" x2=\"{}\" y2=\"{:.1f}\"/><text class=\"tick\" "
            "x=\"{}\" y=\"{:.1f}\">{}</text>\n",
            left, y(v), width - 10, y(v), left - 18, y(v) + 4, html_escape(format_number(v)));
    const std::size_t label_every = std::max<std::size_t>(1, frames.size() / 10);
    for (std::size_t i = 0; i < frames.size(); i += label_every)
        out += fmt::format("<text class=\"tick\" x=\"{:.1f}\" y=\"{}\">{}</text>", x(i), height - 6, i);
    const std::pair<const char*, const char*> series[] = {{"corners_left", "corners left"},
                                                          {"corners_right", "corners right"},
                                                          {"matched", "matched"},
                                                          {"triangulated", "triangulated"}};
    static const char* colours[] = {"#4e79a7", "#76b7b2", "#f28e2b", "#e15759"};
    std::string legend;
    for (std::size_t s = 0; s < 4; ++s) {
        std::string points;
        for (std::size_t i = 0; i < frames.size(); ++i)
            if (at(frames[i], series[s].first).is_number())
                points += fmt::format("{:.1f},{:.1f} ", x(i), y(at(frames[i], series[s].first).get<double>()));
        out += fmt::format(
            "<polyline fill=\"none\" stroke=\"{}\" stroke-width=\"1.5\" points=\"{}\"><title>{}</title>"
            "</polyline>\n",
            colours[s], points, series[s].second);
        legend += fmt::format("<span><i style=\"background:{}\"></i>{}</span>", colours[s], series[s].second);
    }
    return out + "</svg>\n<div class=\"legend\">" + legend + " (x: frame, from 0)</div></figure>\n";
}

std::string frames_section(const Json& frames) {
    if (!frames.is_array() || frames.empty()) return "";
    const bool truth = at(frames[0], "pose_error_mm").is_number();
    std::string out = "<section id=\"frames\">\n<h2>Frames</h2>\n" + counts_chart(frames);
    out +=
        "<table class=\"records\" id=\"replay-frames\">\n<tr><th>frame</th><th>corners left</th><th>corners "
        "right</th><th>matched</th><th>mean disparity (px)</th><th>mean match probability</th><th>triangulated"
        "</th><th>dropped</th><th>landmarks</th>";
    if (truth) out += "<th>pose error</th><th>designed corners found</th><th>their mean error</th>";
    out += "</tr>\n";
    for (const Json& f : frames) {
        out += "<tr>" + td(num(at(f, "frame"))) + td(num(at(f, "corners_left"))) + td(num(at(f, "corners_right"))) +
               td(num(at(f, "matched"))) + td(num(mean_of(at(f, "matches"), "disparity"))) +
               td(num(mean_of(at(f, "matches"), "probability"))) + td(num(at(f, "triangulated"))) +
               td(num(at(f, "dropped_before_triangulation"))) + td(num(at(f, "landmarks")));
        if (truth) {
            const Json& found = at(f, "designed_corners");
            out += td(mm(at(f, "pose_error_mm"))) + td(found.is_array() ? format_count(found.size()) : "") +
                   td(mm(mean_of(found, "error_mm")));
        }
        out += "</tr>\n";
    }
    return out + "</table>\n</section>\n";
}

std::string png_data_uri(const fs::path& file) {
    std::ifstream in(file, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (bytes.size() < 8 || bytes.compare(0, 8, "\x89PNG\r\n\x1a\n") != 0) return "";
    return "data:image/png;base64," + base64_encode(bytes);
}

std::string overlays_section(const Json& frames, const std::string& run_dir) {
    if (run_dir.empty() || !frames.is_array()) return "";
    std::vector<std::pair<std::size_t, std::string>> files;
    for (std::size_t i = 0; i < frames.size(); ++i)
        if (at(frames[i], "overlay").is_string()) files.emplace_back(i, at(frames[i], "overlay").get<std::string>());
    if (files.empty()) return "";
    std::string out =
        "<section id=\"overlays\">\n<h2>Overlays</h2>\n<p class=\"note\">Left image: corners (green), "
        "matches (yellow lines to the right image's corner), the map's landmarks projected back (red "
        "crosses); right image: its corners (cyan).</p>\n";
    const std::size_t step = std::max<std::size_t>(1, (files.size() + kEmbeddedOverlays - 1) / kEmbeddedOverlays);
    out += "<div class=\"overlays\">\n";
    for (std::size_t k = 0; k < files.size(); k += step) {
        const std::string uri = png_data_uri(fs::path(run_dir) / files[k].second);
        if (uri.empty()) continue;
        out += fmt::format(
            "<figure class=\"overlay\"><figcaption>frame {}</figcaption><img class=\"plot\" "
            "alt=\"overlay of frame {}\" src=\"{}\"></figure>\n",
            files[k].first, files[k].first, uri);
    }
    out += "</div>\n<p>Every frame's overlay: ";
    for (const auto& [frame, file] : files)
        out += "<a href=\"" + html_escape(file) + "\">" + std::to_string(frame) + "</a> ";
    return out + "</p>\n</section>\n";
}

}  // namespace

std::string render_replay_html_report(const Json& report, const std::string& run_dir) {
    const Json& source = at(report, "source");
    const std::string name = at(source, "name").is_string() ? at(source, "name").get<std::string>() : "";
    const std::string verdict = at(report, "verdict").is_string() ? at(report, "verdict").get<std::string>() : "";
    std::string page = "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
    // The run report's policy: nothing is fetched, images are data: URIs, links only navigate.
    page +=
        "<meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'; style-src 'unsafe-inline'; "
        "img-src data:\">\n";
    page += "<title>robot-vp replay: " + html_escape(name) + "</title>\n<style>\n" + report_style_sheet() +
            ".overlays{display:flex;flex-wrap:wrap;gap:1em}figure.overlay "
            "img.plot{max-width:600px}\n</style>\n</head>\n<body>\n<header>\n<h1>robot-vp replay: " +
            html_escape(name) + "</h1>\n";
    if (!verdict.empty())
        page += "<p>Verdict <span class=\"verdict " + std::string(verdict == "pass" ? "pass" : "fail") +
                "\" id=\"verdict\">" + html_escape(verdict) +
                "</span> The reference pipeline (Harris, matching, "
                "triangulation, EKF) over the sequence, no SoC.</p>\n";
    page +=
        "<nav><a href=\"#summary\">summary</a><a href=\"#expectations\">expectations</a><a href=\"#frames\">frames"
        "</a><a href=\"#overlays\">overlays</a></nav>\n</header>\n<main>\n";
    page += summary_section(report) + expectations_section(report) + frames_section(at(report, "frames")) +
            overlays_section(at(report, "frames"), run_dir);
    const Json& warnings = at(report, "warnings");
    if (warnings.is_array() && !warnings.empty()) {
        page += "<section id=\"warnings\">\n<h2>Warnings</h2>\n<ul class=\"warnings\">\n";
        for (const Json& w : warnings)
            page += "<li>" + html_escape(w.is_string() ? w.get<std::string>() : w.dump()) + "</li>\n";
        page += "</ul>\n</section>\n";
    }
    return page + "</main>\n</body>\n</html>\n";
}

void write_replay_html_report(const std::string& path, const Json& report) {
    const fs::path file(path);
    const std::string dir = file.has_parent_path() ? file.parent_path().string() : std::string(".");
    write_output_file(path, render_replay_html_report(report, dir), "replay HTML report");
}

}  // namespace rvp
