#include "vp/report/html_report.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <vector>

#include <fmt/core.h>

#include "core/number_format.h"
#include "core/output_file.h"
#include "vp/report/memory_figures.h"

namespace rvp {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

std::string html_escape(std::string_view text) {
    std::string out;
    out.reserve(text.size());
    for (const char c : text) {
        switch (c) {
        case '&': out += "&amp;"; break;
        case '<': out += "&lt;"; break;
        case '>': out += "&gt;"; break;
        case '"': out += "&quot;"; break;
        case '\'': out += "&#39;"; break;
        default: out += c;
        }
    }
    return out;
}

std::string base64_encode(std::string_view bytes) {
    static const char alphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    out.reserve((bytes.size() + 2) / 3 * 4);
    std::size_t i = 0;
    for (; i + 2 < bytes.size(); i += 3) {
        const std::uint32_t v = static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[i])) << 16 |
                                static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[i + 1])) << 8 |
                                static_cast<unsigned char>(bytes[i + 2]);
        out += alphabet[v >> 18 & 63];
        out += alphabet[v >> 12 & 63];
        out += alphabet[v >> 6 & 63];
        out += alphabet[v & 63];
    }
    const std::size_t rest = bytes.size() - i;
    if (rest > 0) {
        std::uint32_t v = static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[i])) << 16;
        if (rest == 2) v |= static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[i + 1])) << 8;
        out += alphabet[v >> 18 & 63];
        out += alphabet[v >> 12 & 63];
        out += rest == 2 ? alphabet[v >> 6 & 63] : '=';
        out += '=';
    }
    return out;
}

namespace {

const Json& empty_object() {
    static const Json empty = Json::object();
    return empty;
}

// Member `key` of `object` if both exist, else an empty object: sections test for what they need.
const Json& member(const Json& object, const char* key) {
    if (!object.is_object()) return empty_object();
    const auto it = object.find(key);
    return it == object.end() ? empty_object() : *it;
}

bool has_number(const Json& object, const char* key) { return member(object, key).is_number(); }

double number(const Json& object, const char* key, double fallback = 0.0) {
    const Json& v = member(object, key);
    return v.is_number() ? v.get<double>() : fallback;
}

std::string text(const Json& object, const char* key) {
    const Json& v = member(object, key);
    if (v.is_string()) return v.get<std::string>();
    if (v.is_object() && v.empty()) return "";
    return v.dump();
}

bool ends_with(std::string_view s, std::string_view tail) {
    return s.size() >= tail.size() && s.substr(s.size() - tail.size()) == tail;
}

// A figure in the unit its key names (report.json's convention: duration_s, rate_Hz, error_mm,
// bytes_read), in engineering notation (core/number_format.h); keys without a unit as plain numbers.
std::string format_figure(double v, std::string_view key) {
    if (ends_with(key, "_s")) return format_seconds(v);
    if (ends_with(key, "_ms")) return format_seconds(v * 1e-3);
    if (ends_with(key, "_us")) return format_seconds(v * 1e-6);
    if (ends_with(key, "_ns")) return format_seconds(v * 1e-9);
    if (ends_with(key, "_ps")) return format_seconds(v * 1e-12);
    if (ends_with(key, "_hz") || ends_with(key, "_Hz")) return format_hertz(v);
    if (ends_with(key, "_mm")) return format_si(v * 1e-3, "m");
    if (ends_with(key, "bytes") || key.rfind("bytes_", 0) == 0) return format_bytes(v);  // bytes_read
    if (ends_with(key, "_fraction")) return format_percent(v);
    // Degrees stay degrees to a thousandth (a prefix on an angle reads oddly).
    if (ends_with(key, "_deg")) return fmt::format("{:.3f}\u00b0", v);
    return format_number(v);
}

// A number written with an exponent ("5e-07", a configuration key's value) as the same number in
// plain decimals ("0.0000005"): the digits are moved, not recomputed, so the value stays exact.
// Other text is returned as it is.
std::string plain_decimal(const std::string& text) {
    std::size_t i = 0;
    std::string sign, digits;
    if (i < text.size() && (text[i] == '-' || text[i] == '+')) sign = text[i] == '-' ? "-" : "", ++i;
    long point = -1;  // digits before the decimal point
    for (; i < text.size() && (std::isdigit(static_cast<unsigned char>(text[i])) || text[i] == '.'); ++i) {
        if (text[i] == '.') {
            if (point >= 0) return text;
            point = static_cast<long>(digits.size());
        } else {
            digits += text[i];
        }
    }
    if (digits.empty() || i >= text.size() || (text[i] != 'e' && text[i] != 'E')) return text;
    const std::string exponent = text.substr(i + 1);
    const std::size_t first_digit = !exponent.empty() && (exponent[0] == '+' || exponent[0] == '-') ? 1 : 0;
    if (exponent.size() == first_digit || exponent.size() - first_digit > 3 ||
        exponent.find_first_not_of("0123456789", first_digit) != std::string::npos)
        return text;
    if (point < 0) point = static_cast<long>(digits.size());
    point += std::stol(exponent);
    if (point <= 0) digits.insert(0, static_cast<std::size_t>(-point) + 1, '0'), point = 1;
    if (point > static_cast<long>(digits.size())) digits.append(static_cast<std::size_t>(point) - digits.size(), '0');
    std::string whole = digits.substr(0, static_cast<std::size_t>(point)), fraction = digits.substr(point);
    whole.erase(0, std::min(whole.find_first_not_of('0'), whole.size() - 1));
    while (!fraction.empty() && fraction.back() == '0') fraction.pop_back();
    return sign + whole + (fraction.empty() ? "" : "." + fraction);
}

// A JSON value as a reader wants it: strings bare (exponents written out), numbers as
// format_figure makes them for `key`.
std::string format_value(const Json& v, std::string_view key = {}) {
    if (v.is_string()) return plain_decimal(v.get<std::string>());
    if (v.is_number()) return format_figure(v.get<double>(), key);
    if (v.is_boolean() || v.is_null()) return v.dump();
    if (v.is_array()) {
        bool scalars = v.size() <= 8;
        for (const Json& e : v) scalars = scalars && !e.is_structured();
        if (!scalars) return fmt::format("[{} entries]", v.size());
        std::string out = "[";
        for (std::size_t i = 0; i < v.size(); ++i) out += (i ? ", " : "") + format_value(v[i], key);
        return out + "]";
    }
    return v.dump();
}

std::string cell(const std::string& s) { return "<td>" + html_escape(s) + "</td>"; }
std::string num_cell(const std::string& s) { return "<td class=\"num\">" + html_escape(s) + "</td>"; }

// Colours that stay apart for up to 16 stacked stages (then they repeat).
const char* stage_colour(std::size_t i) {
    static const char* palette[] = {"#4e79a7", "#f28e2b", "#e15759", "#76b7b2", "#59a14f", "#edc948",
                                    "#b07aa1", "#ff9da7", "#9c755f", "#bab0ac", "#393b79", "#8c6d31",
                                    "#17becf", "#bcbd22", "#637939", "#d6616b"};
    return palette[i % (sizeof palette / sizeof palette[0])];
}

// The step of about `ticks` axis divisions at 1, 2 or 5 times a power of ten.
double nice_step(double span, int ticks) {
    if (!(span > 0)) return 1;
    const double raw = span / ticks;
    const double power = std::pow(10.0, std::floor(std::log10(raw)));
    for (const double m : {1.0, 2.0, 5.0, 10.0})
        if (raw <= m * power) return m * power;
    return 10 * power;
}

struct Bar {
    std::string label;
    std::vector<double> values;  // seconds, one per stage
};

std::string stage_label(const std::string& key) { return ends_with(key, "_s") ? key.substr(0, key.size() - 2) : key; }

// Horizontal stacked bars in inline SVG, one bar per row, one segment per stage; every segment has
// a <title> so a hover shows its stage and duration without scripts. Stages zero in every row are
// left out and named under the chart.
// `first_colour` is the colour index of stages[0], so a stage keeps its colour in a chart of fewer stages.
std::string stacked_bar_chart(const std::string& id, const std::string& caption, const std::vector<std::string>& stages,
                              const std::vector<Bar>& bars, std::size_t first_colour = 0) {
    std::vector<std::size_t> shown;
    std::vector<std::string> all_zero;
    for (std::size_t s = 0; s < stages.size(); ++s) {
        bool any = false;
        for (const Bar& b : bars) any = any || (s < b.values.size() && b.values[s] != 0);
        if (any)
            shown.push_back(s);
        else
            all_zero.push_back(stage_label(stages[s]));
    }
    double longest = 0;
    for (const Bar& b : bars) {
        double sum = 0;
        for (const std::size_t s : shown) sum += std::max(0.0, b.values[s]);
        longest = std::max(longest, sum);
    }
    const double step = nice_step(longest, 6);
    const double axis_end = longest > 0 ? std::ceil(longest / step - 1e-9) * step : 1.0;
    const int label_w = 150, plot_w = 640, row_h = 16, gap = 4, top = 22, right = 80;
    const int height = top + static_cast<int>(bars.size()) * (row_h + gap) + gap;
    const int width = label_w + plot_w + right;
    const double scale = plot_w / axis_end;

    std::string out = "<figure class=\"chart\" id=\"" + html_escape(id) + "\">\n";
    out += "<figcaption>" + html_escape(caption) + "</figcaption>\n";
    out += fmt::format("<svg class=\"bars\" width=\"{}\" height=\"{}\" viewBox=\"0 0 {} {}\" role=\"img\">\n", width,
                       height, width, height);
    for (double t = 0; t <= axis_end * (1 + 1e-9); t += step) {
        const double x = label_w + t * scale;
        out += fmt::format("<line class=\"grid\" x1=\"{:.2f}\" y1=\"{}\" x2=\"{:.2f}\" y2=\"{}\"/>", x, top - 4, x,
                           height);
        out += fmt::format("<text class=\"tick\" x=\"{:.2f}\" y=\"{}\">{}</text>\n", x, top - 8,
                           html_escape(format_seconds(t)));
    }
    for (std::size_t r = 0; r < bars.size(); ++r) {
        const Bar& b = bars[r];
        const int y = top + gap + static_cast<int>(r) * (row_h + gap);
        out += fmt::format("<text class=\"rowlabel\" x=\"{}\" y=\"{}\">{}</text>", label_w - 6, y + row_h - 4,
                           html_escape(b.label));
        double x = label_w, sum = 0;
        for (const std::size_t s : shown) {
            const double v = std::max(0.0, b.values[s]);
            sum += v;
            if (v == 0) continue;
            out += fmt::format(
                "<rect class=\"seg\" data-stage=\"{}\" x=\"{:.3f}\" y=\"{}\" width=\"{:.3f}\" "
                "height=\"{}\" fill=\"{}\"><title>{}: {} = {}</title></rect>",
                html_escape(stage_label(stages[s])), x, y, v * scale, row_h, stage_colour(first_colour + s),
                html_escape(b.label), html_escape(stage_label(stages[s])), html_escape(format_seconds(v)));
            x += v * scale;
        }
        out += fmt::format("<text class=\"total\" x=\"{:.2f}\" y=\"{}\">{}</text>\n", x + 4, y + row_h - 4,
                           html_escape(format_seconds(sum)));
    }
    out += "</svg>\n<div class=\"legend\">";
    for (const std::size_t s : shown)
        out += fmt::format("<span><i style=\"background:{}\"></i>{}</span>", stage_colour(first_colour + s),
                           html_escape(stage_label(stages[s])));
    out += "</div>\n";
    if (!all_zero.empty()) {
        std::string names;
        for (const auto& n : all_zero) names += (names.empty() ? "" : ", ") + n;
        out += "<p class=\"note\">Zero in every row (not drawn): " + html_escape(names) + ".</p>\n";
    }
    return out + "</figure>\n";
}

// One 100 % bar split into named shares (CPU busy/WFI, DDR2 row hits/misses).
std::string share_bar(const std::string& id, const std::vector<std::pair<std::string, double>>& parts) {
    double total = 0;
    for (const auto& p : parts) total += std::max(0.0, p.second);
    if (!(total > 0)) return "";
    const int width = 640, height = 22;
    std::string out = fmt::format(
        "<svg class=\"share\" id=\"{}\" width=\"{}\" height=\"{}\" viewBox=\"0 0 {} {}\" "
        "role=\"img\">",
        html_escape(id), width, height, width, height);
    double x = 0;
    for (std::size_t i = 0; i < parts.size(); ++i) {
        const double w = std::max(0.0, parts[i].second) / total * width;
        if (w <= 0) continue;
        out += fmt::format(
            "<rect class=\"seg\" x=\"{:.3f}\" y=\"0\" width=\"{:.3f}\" height=\"{}\" fill=\"{}\">"
            "<title>{}: {}</title></rect>",
            x, w, height, stage_colour(i), html_escape(parts[i].first),
            format_percent(std::max(0.0, parts[i].second) / total));
        x += w;
    }
    out += "</svg><div class=\"legend\">";
    for (std::size_t i = 0; i < parts.size(); ++i)
        out += fmt::format("<span><i style=\"background:{}\"></i>{} {}</span>", stage_colour(i),
                           html_escape(parts[i].first), format_percent(std::max(0.0, parts[i].second) / total));
    return out + "</div>\n";
}

// The scalar members of `object` as a two-column table; nested objects flatten to a.b keys.
void flatten(const Json& object, const std::string& prefix, std::vector<std::pair<std::string, std::string>>& rows) {
    for (const auto& [key, value] : object.items()) {
        const std::string name = prefix.empty() ? key : prefix + "." + key;
        if (value.is_object())
            flatten(value, name, rows);
        else
            rows.emplace_back(name, format_value(value, key));
    }
}

std::string key_value_table(const Json& object, const std::string& css_class = "kv") {
    std::vector<std::pair<std::string, std::string>> rows;
    if (object.is_object()) flatten(object, "", rows);
    if (rows.empty()) return "<p class=\"note\">(none)</p>\n";
    std::string out = "<table class=\"" + css_class + "\">\n";
    for (const auto& [k, v] : rows) out += "<tr><th>" + html_escape(k) + "</th>" + cell(v) + "</tr>\n";
    return out + "</table>\n";
}

// An array of objects as a table whose columns are the scalar members of the first row.
std::string records_table(const Json& records, std::size_t max_rows = 500) {
    if (!records.is_array() || records.empty() || !records[0].is_object()) return "";
    std::vector<std::string> columns;
    for (const auto& [key, value] : records[0].items())
        if (!value.is_structured()) columns.push_back(key);
    std::string out = "<table class=\"records\">\n<tr>";
    for (const auto& c : columns) out += "<th>" + html_escape(c) + "</th>";
    out += "</tr>\n";
    const std::size_t n = std::min(records.size(), max_rows);
    for (std::size_t i = 0; i < n; ++i) {
        out += "<tr>";
        for (const auto& c : columns) {
            const Json& v = member(records[i], c.c_str());
            out += v.is_number() ? num_cell(format_value(v, c)) : cell(format_value(v, c));
        }
        out += "</tr>\n";
    }
    out += "</table>\n";
    if (records.size() > n)
        out += fmt::format("<p class=\"note\">First {} of {} rows; all are in report.json.</p>\n", n, records.size());
    return out;
}

std::string section_start(const char* id, const std::string& title) {
    return fmt::format("<section id=\"{}\">\n<h2>{}</h2>\n", id, html_escape(title));
}

std::string scenario_section(const Json& report) {
    const Json& scenario = member(report, "scenario");
    const Json& run = member(member(report, "metrics"), "run");
    std::string out = section_start("scenario", "Scenario");
    out += "<table class=\"kv\">\n";
    for (const char* key : {"name", "file", "description", "seed", "firmware", "time_limit"})
        if (scenario.contains(key))
            out += "<tr><th>" + std::string(key) + "</th>" + cell(text(scenario, key)) + "</tr>\n";
    if (report.contains("verdict")) out += "<tr><th>verdict</th>" + cell(text(report, "verdict")) + "</tr>\n";
    if (report.contains("exit_code")) out += "<tr><th>exit code</th>" + cell(text(report, "exit_code")) + "</tr>\n";
    if (run.contains("stop")) out += "<tr><th>stop</th>" + cell(text(run, "stop")) + "</tr>\n";
    if (has_number(run, "simulated_time_s"))
        out += "<tr><th>simulated time</th>" + cell(format_seconds(number(run, "simulated_time_s"))) + "</tr>\n";
    if (!text(run, "message").empty()) out += "<tr><th>message</th>" + cell(text(run, "message")) + "</tr>\n";
    return out + "</table>\n</section>\n";
}

std::string expectations_section(const Json& report) {
    const Json& list = member(report, "expectations");
    std::string out = section_start("expectations", "Expectations");
    const Json& warnings = member(report, "warnings");
    if (warnings.is_array() && !warnings.empty()) {
        out += "<ul class=\"warnings\">\n";
        for (const Json& w : warnings)
            out += "<li>warning: " + html_escape(w.is_string() ? w.get<std::string>() : w.dump()) + "</li>\n";
        out += "</ul>\n";
    }
    if (!list.is_array() || list.empty())
        return out + "<p class=\"note\">The scenario states no expectations.</p>\n</section>\n";
    std::size_t passed = 0;
    for (const Json& e : list) passed += text(e, "verdict") == "pass";
    out += fmt::format("<p>{} of {} hold.</p>\n", passed, list.size());
    out += "<table class=\"records\">\n<tr><th>verdict</th><th>expectation</th><th>value</th><th>where</th></tr>\n";
    for (const Json& e : list) {
        const std::string verdict = text(e, "verdict");
        out += "<tr class=\"" + std::string(verdict == "pass" ? "pass" : "fail") + "\">" + cell(verdict) +
               cell(text(e, "expectation")) + cell(format_value(member(e, "value"))) + cell(text(e, "where")) +
               "</tr>\n";
    }
    return out + "</table>\n</section>\n";
}

std::string config_section(const Json& report) {
    const Json& config = member(report, "config");
    if (!config.is_object()) return "";
    std::string out = section_start("config", "Effective configuration");
    out += "<p class=\"note\">Every key after defaults, the scenario file and --set.</p>\n<div class=\"models\">\n";
    for (const auto& [model, keys] : config.items()) {
        out += "<div class=\"model\"><h3>" + html_escape(model) + "</h3>\n";
        out += keys.is_object() && !keys.empty() ? key_value_table(keys) : "<p class=\"note\">(no keys)</p>\n";
        out += "</div>\n";
    }
    return out + "</div>\n</section>\n";
}

std::string frame_label(const Json& row) {
    std::string camera = text(row, "camera");
    if (camera.rfind("cam_", 0) == 0) camera = camera.substr(4);
    // The camera's frame number and, when known, the receiver's capture number the firmware prints.
    const std::string capture = has_number(row, "capture") ? ", capture " + text(row, "capture") : "";
    return camera + " frame " + text(row, "frame") + capture;
}

std::string corner_latency_section(const Json& metrics) {
    const Json& latency = member(metrics, "corner_latency");
    const Json& frames = member(latency, "frames");
    if (!frames.is_array() || frames.empty() || !frames[0].is_object()) return "";
    // Every per-frame duration but the two sums is a stage; their order is report.json's.
    std::vector<std::string> stages;
    for (const auto& [key, value] : frames[0].items())
        if (value.is_number() && ends_with(key, "_s") && key != "core_s" && key != "total_s") stages.push_back(key);
    std::vector<Bar> bars, after_readout;
    std::vector<std::string> later_stages(stages.begin() + (stages.size() && stages[0] == "readout_s"), stages.end());
    for (const Json& row : frames) {
        Bar b{frame_label(row), {}};
        for (const auto& s : stages) b.values.push_back(number(row, s.c_str()));
        bars.push_back(b);
        Bar later{b.label, {}};
        for (const auto& s : later_stages) later.values.push_back(number(row, s.c_str()));
        after_readout.push_back(later);
    }
    std::string out = section_start("corner-latency", "Corner latency per frame");
    out += "<p>From the frame's VSYNC to the firmware taking its corners. ";
    out += fmt::format(
        "Frames captured {}, dropped {}, without a Harris run {}, reported {}; the stages' sum differs "
        "from the total by at most {}.</p>\n",
        text(latency, "frames_captured"), text(latency, "frames_dropped"), text(latency, "frames_without_run"),
        text(latency, "frames_reported"), format_seconds(number(latency, "breakdown_error_s")));
    out += stacked_bar_chart("corner-latency-chart", "Stages of each frame's corner latency", stages, bars);
    if (later_stages.size() != stages.size())
        out +=
            stacked_bar_chart("corner-latency-after-readout",
                              "The same without the sensor's readout (what the capture path, DDR2 and the cores add)",
                              later_stages, after_readout, stages.size() - later_stages.size());
    // The numbers behind the chart, in microseconds for easy comparison.
    out +=
        "<details><summary>Per-frame table (\u00b5s)</summary>\n<table class=\"records\">\n<tr><th>camera, frame, "
        "capture</th>";
    for (const auto& s : stages) out += "<th>" + html_escape(stage_label(s)) + "</th>";
    out +=
        "<th>core</th><th>total</th><th>corners</th><th>cycles</th><th>pixels/clock</th><th>image "
        "pixels/clock</th></tr>\n";
    auto us = [](double s) { return fmt::format("{:.3f}", s * 1e6); };
    for (const Json& row : frames) {
        out += "<tr>" + cell(frame_label(row));
        for (const auto& s : stages) out += num_cell(us(number(row, s.c_str())));
        out += num_cell(us(number(row, "core_s"))) + num_cell(us(number(row, "total_s"))) +
               num_cell(text(row, "corners")) + num_cell(text(row, "cycles")) +
               num_cell(format_value(member(row, "pixels_per_clock"))) +
               num_cell(format_value(member(row, "image_pixels_per_clock"))) + "</tr>\n";
    }
    const Json& mean = member(latency, "mean");
    if (mean.is_object()) {
        out += "<tr class=\"mean\"><th>mean</th>";
        for (const auto& s : stages) out += num_cell(us(number(mean, s.c_str())));
        out += num_cell(us(number(mean, "core_s"))) + num_cell(us(number(mean, "total_s"))) + "<td></td><td></td>" +
               num_cell(format_value(member(mean, "pixels_per_clock"))) +
               num_cell(format_value(member(mean, "image_pixels_per_clock"))) + "</tr>\n";
    }
    out += "</table>\n</details>\n";
    const Json& pairs = member(latency, "stereo_pairs");
    if (pairs.is_array() && !pairs.empty())
        out += fmt::format(
            "<p>Stereo corner rate the core sustains (one core, both images of a pair in turn, the cameras' own "
            "rate aside): {} pairs/s, mean over {} pair{}.</p>\n",
            format_value(member(latency, "mean_stereo_corner_rate_Hz")), pairs.size(), pairs.size() == 1 ? "" : "s");
    return out + "</section>\n";
}

// Where the SLAM top view is: as written, else beside the report (a report moved with its folder).
std::string find_plot(const std::string& plot, const std::string& run_dir) {
    std::error_code ec;
    if (fs::is_regular_file(plot, ec)) return plot;
    if (!run_dir.empty()) {
        const fs::path beside = fs::path(run_dir) / fs::path(plot).filename();
        if (fs::is_regular_file(beside, ec)) return beside.string();
    }
    return "";
}

std::string embedded_image(const std::string& file, const std::string& alt) {
    std::ifstream in(file, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (!in.good() && !in.eof()) return "";
    // Only PNG is embedded: its signature is checked so the data URI's type is true.
    if (bytes.size() < 8 || bytes.compare(0, 8, "\x89PNG\r\n\x1a\n") != 0) return "";
    return "<img class=\"plot\" alt=\"" + html_escape(alt) + "\" src=\"data:image/png;base64," + base64_encode(bytes) +
           "\">";
}

// The firmware's named phases of each keyframe (timeline[k].phases, from simctl PHASE), one column
// per name in the first keyframe's order.
std::string keyframe_phases_table(const Json& timeline) {
    const auto named = [](const Json& k) { return member(k, "phases").is_object() && !member(k, "phases").empty(); };
    if (!timeline.is_array() || timeline.empty() || !named(timeline[0])) return "";
    std::vector<std::string> names;
    for (const auto& [name, seconds] : member(timeline[0], "phases").items()) names.push_back(name);
    std::string out =
        "<table class=\"records\" id=\"slam-phases\">\n<caption>Firmware phases per keyframe</caption>\n"
        "<tr><th>keyframe</th>";
    for (const auto& n : names) out += "<th>" + html_escape(n) + "</th>";
    out += "</tr>\n";
    for (const Json& k : timeline) {
        const Json& phases = member(k, "phases");
        out += "<tr>" + num_cell(text(k, "keyframe"));
        for (const auto& n : names)
            out += num_cell(has_number(phases, n.c_str()) ? format_seconds(number(phases, n.c_str())) : "");
        out += "</tr>\n";
    }
    return out + "</table>\n";
}

std::string slam_section(const Json& metrics, const std::string& run_dir) {
    const Json& slam = member(metrics, "slam");
    if (!slam.is_object() || slam.empty()) return "";
    std::string out = section_start("slam", "SLAM");
    std::vector<std::pair<std::string, std::string>> scalars;
    std::string statistics;
    for (const auto& [key, value] : slam.items()) {
        if (value.is_object() && value.contains("mean") && value.contains("count")) {
            statistics += "<tr><th>" + html_escape(key) + "</th>";
            for (const char* s : {"min", "mean", "median", "max", "count"})
                statistics += num_cell(format_value(member(value, s), std::string(s) == "count" ? "" : key));
            statistics += "</tr>\n";
        } else if (!value.is_structured() && key != "plot") {
            scalars.emplace_back(key, format_value(value, key));
        }
    }
    out += "<div class=\"models\"><div class=\"model\"><table class=\"kv\">\n";
    for (const auto& [k, v] : scalars) out += "<tr><th>" + html_escape(k) + "</th>" + cell(v) + "</tr>\n";
    out += "</table></div>\n";
    if (!statistics.empty())
        out +=
            "<div class=\"model\"><table class=\"records\">\n<tr><th></th><th>min</th><th>mean</th><th>median</th>"
            "<th>max</th><th>count</th></tr>\n" +
            statistics + "</table></div>\n";
    out += "</div>\n";
    const Json& warnings = member(slam, "warnings");
    if (warnings.is_array() && !warnings.empty()) {
        out += "<ul class=\"warnings\">";
        for (const Json& w : warnings)
            out += "<li>" + html_escape(w.is_string() ? w.get<std::string>() : w.dump()) + "</li>";
        out += "</ul>\n";
    }

    const Json& timeline = member(slam, "timeline");
    std::string chart;
    if (timeline.is_array() && !timeline.empty()) {
        std::vector<std::string> stages;
        for (const char* s : {"capture_s", "harris_s", "match_s", "triangulate_s", "predict_s", "update_s"})
            if (has_number(timeline[0], s)) stages.push_back(s);
        std::vector<Bar> bars;
        for (const Json& k : timeline) {
            Bar b{"keyframe " + text(k, "keyframe") + " (frame " + text(k, "camera_frame") + ")", {}};
            for (const auto& s : stages) b.values.push_back(number(k, s.c_str()));
            bars.push_back(b);
        }
        chart = stacked_bar_chart("slam-timeline", "Keyframe timeline: from the left frame's VSYNC to the EKF update",
                                  stages, bars);
    }
    std::string image;
    const std::string plot = text(slam, "plot");
    if (!plot.empty()) {
        const std::string found = find_plot(plot, run_dir);
        image = found.empty() ? "" : embedded_image(found, "top view: estimated and true path and landmarks");
        if (image.empty()) image = "<p class=\"note\">Top view " + html_escape(plot) + " is not readable as a PNG.</p>";
    }
    out += "<div class=\"side\">" + chart +
           (image.empty() ? ""
                          : "<figure class=\"topview\" id=\"slam-top-view\">"
                            "<figcaption>Top view</figcaption>" +
                                image + "</figure>") +
           "</div>\n";
    if (timeline.is_array() && !timeline.empty())
        out += "<details><summary>Timeline table</summary>\n" + records_table(timeline) + "</details>\n";
    out += keyframe_phases_table(timeline);
    return out + "</section>\n";
}

std::string ddr2_section(const Json& metrics) {
    const Json& ddr2 = member(metrics, "ddr2");
    if (!ddr2.is_object() || ddr2.empty()) return "";
    std::string out = section_start("ddr2", "DDR2");
    Json scalars = Json::object();
    for (const auto& [key, value] : ddr2.items())
        if (!value.is_structured()) scalars[key] = value;
    out += key_value_table(scalars);
    if (has_number(ddr2, "bursts") && number(ddr2, "bursts") > 0)
        out += "<h3>Row buffer outcome of the bursts</h3>\n" +
               share_bar("ddr2-rows", {{"row hits", number(ddr2, "row_hits")},
                                       {"row misses", number(ddr2, "row_misses")},
                                       {"row conflicts", number(ddr2, "row_conflicts")}});
    if (member(ddr2, "ports").is_array() && !member(ddr2, "ports").empty())
        out += "<h3>Ports</h3>\n" + records_table(member(ddr2, "ports"));
    return out + "</section>\n";
}

std::string cpu_section(const Json& metrics) {
    const Json& cpu = member(metrics, "cpu");
    if (!cpu.is_object() || cpu.empty()) return "";
    std::string out = section_start("cpu", "CPU");
    const double simulated = number(member(metrics, "run"), "simulated_time_s");
    if (has_number(cpu, "wfi_time_s") && simulated > 0) {
        // WFI is the time the core slept waiting for an interrupt; the rest of the run it executed.
        const double wfi = std::min(number(cpu, "wfi_time_s"), simulated);
        out += fmt::format("<p>Busy {} and waiting for interrupts (WFI) {} of {} simulated.</p>\n",
                           format_seconds(simulated - wfi), format_seconds(wfi), format_seconds(simulated));
        out += share_bar("cpu-share", {{"busy", simulated - wfi}, {"WFI", wfi}});
    }
    if (has_number(cpu, "cpi") && has_number(cpu, "busy_cpi"))
        out += "<p id=\"cpu-cpi\">Cycles per instruction: " + html_escape(format_number(number(cpu, "busy_cpi"))) +
               " busy (cycles outside WFI), " + html_escape(format_number(number(cpu, "cpi"))) +
               " over the whole run.</p>\n";
    Json scalars = Json::object();
    for (const auto& [key, value] : cpu.items())
        if (!value.is_structured()) scalars[key] = value;
    return out + key_value_table(scalars) + "</section>\n";
}

std::string all_metrics_section(const Json& metrics) {
    if (!metrics.is_object() || metrics.empty()) return "";
    std::string out = section_start("metrics", "All metrics");
    out += "<p class=\"note\">Each model's figures as in report.json (lists shown as tables).</p>\n";
    for (const auto& [device, values] : metrics.items()) {
        out += "<details><summary>" + html_escape(device) + "</summary>\n";
        if (!values.is_object()) {
            out += "<p>" + html_escape(format_value(values, device)) + "</p>\n</details>\n";
            continue;
        }
        out += key_value_table(values);
        for (const auto& [key, value] : values.items())
            if (value.is_array() && !value.empty() && value[0].is_object())
                out += "<h4>" + html_escape(device + "." + key) + "</h4>\n" + records_table(value);
        out += "</details>\n";
    }
    return out + "</section>\n";
}

std::string host_section(const Json& report) {
    const Json& host = member(report, "host");
    if (!host.is_object() || host.empty()) return "";
    return section_start("host", "Host") +
           "<p class=\"note\">Wall-clock figures of the machine that ran the simulation; they vary from run to "
           "run.</p>\n" +
           key_value_table(host) + "</section>\n";
}

// Percent-encodes a file name for an href (then safe to put in an attribute as is).
std::string url_encode(const std::string& name) {
    std::string out;
    for (const char c : name) {
        const unsigned char u = static_cast<unsigned char>(c);
        if (std::isalnum(u) || c == '-' || c == '_' || c == '.' || c == '~')
            out += c;
        else
            out += fmt::format("%{:02X}", u);
    }
    return out;
}

std::string file_kind(const fs::path& p) {
    const std::string name = p.filename().string(), ext = p.extension().string();
    if (name == "report.json") return "report (JSON)";
    if (name.find("trace") != std::string::npos && ext == ".json")
        return "trace (open in ui.perfetto.dev or chrome://tracing)";
    if (ext == ".fst" || ext == ".vcd") return "waveform (GTKWave)";
    if (ext == ".png" || ext == ".ppm" || ext == ".pgm" || ext == ".bmp" || ext == ".svg") return "image";
    if (ext == ".csv") return "table (CSV)";
    if (ext == ".json") return "JSON";
    if (ext == ".txt" || ext == ".log") return "text";
    return "";
}

// Why consecutive DVI PNGs can be equal: the scan-out repeats a framebuffer the firmware did not
// redraw (ch7301c counts them), and why the first one may come late (black frames are not written).
std::string dvi_note(const Json& metrics) {
    const Json& chip = member(metrics, "ch7301c");
    if (number(chip, "frames_written") <= 0) return "";
    std::string out;
    if (number(chip, "unchanged_files") > 0)
        out += fmt::format(
            "{} of the {} DVI PNGs equal the one before: the framebuffer did not change in between (the firmware "
            "draws less often than ch7301c.every samples the scan-out). ",
            text(chip, "unchanged_files"), text(chip, "frames_written"));
    if (number(chip, "blank_frames_skipped") > 0)
        out += fmt::format("The first {} sampled frame(s) were all black (nothing drawn yet) and are not written.",
                           text(chip, "blank_frames_skipped"));
    return out.empty() ? "" : "<p class=\"note\" id=\"dvi-note\">" + html_escape(out) + "</p>\n";
}

std::string files_section(const std::string& run_dir, const std::string& self, const Json& metrics) {
    if (run_dir.empty()) return "";
    std::vector<fs::path> files;
    std::error_code ec;
    for (fs::directory_iterator it(run_dir, ec), end; !ec && it != end; it.increment(ec)) {
        const fs::path p = it->path();
        std::error_code type_ec;
        if (!it->is_regular_file(type_ec) || p.filename() == self || file_kind(p).empty()) continue;
        files.push_back(p);
    }
    std::sort(files.begin(), files.end());
    std::string out = section_start("files", "Files of this run") + dvi_note(metrics);
    if (files.empty()) return out + "<p class=\"note\">No other files next to this report.</p>\n</section>\n";
    out += "<table class=\"records\">\n<tr><th>file</th><th>what</th><th>size</th></tr>\n";
    for (const fs::path& p : files) {
        std::error_code size_ec;
        const auto size = fs::file_size(p, size_ec);
        const std::string name = p.filename().string();
        out += "<tr><td><a href=\"" + url_encode(name) + "\">" + html_escape(name) + "</a></td>" + cell(file_kind(p)) +
               num_cell(size_ec ? "?" : format_bytes(static_cast<double>(size))) + "</tr>\n";
    }
    return out + "</table>\n</section>\n";
}

}  // namespace

const char* report_style_sheet() {
    return R"(body{font-family:system-ui,sans-serif;margin:1.5em auto;max-width:1250px;color:#222;padding:0 1em}
h1{font-size:1.5em;margin-bottom:.2em}h2{border-bottom:1px solid #ccc;padding-bottom:.2em;margin-top:1.6em}
h3{font-size:1em;margin:.8em 0 .3em}nav a{margin-right:.8em}
table{border-collapse:collapse;font-size:.85em;margin:.3em 0}th,td{padding:2px 8px;border-bottom:1px solid #eee;
text-align:left;vertical-align:top}td.num{text-align:right;font-variant-numeric:tabular-nums}
table.kv th{font-weight:normal;color:#555}tr.pass td:first-child{color:#1a7f37;font-weight:bold}
tr.fail td:first-child{color:#c62828;font-weight:bold}tr.mean{border-top:2px solid #999}
.verdict{display:inline-block;padding:2px 10px;border-radius:4px;color:#fff;font-weight:bold}
.verdict.pass{background:#1a7f37}.verdict.fail{background:#c62828}.verdict.error{background:#6a1b9a}
.models{display:flex;flex-wrap:wrap;gap:1em}.model{flex:0 0 auto}.note{color:#666;font-size:.85em}
.side{display:flex;flex-wrap:wrap;gap:1.5em;align-items:flex-start}
figure{margin:.6em 0}figcaption{font-weight:bold;font-size:.9em;margin-bottom:.3em}
svg text{font-size:11px;fill:#333}svg text.rowlabel{text-anchor:end}svg text.tick{text-anchor:middle;fill:#777}
svg line.grid{stroke:#ddd}svg rect.seg{stroke:#fff;stroke-width:.5}
.legend{font-size:.8em;margin:.3em 0}.legend span{margin-right:1em;white-space:nowrap}
.legend i{display:inline-block;width:10px;height:10px;margin-right:4px}
img.plot{max-width:560px;border:1px solid #ddd}ul.warnings{color:#b45309}
details{margin:.3em 0}summary{cursor:pointer}
)";
}

std::string render_html_report(const Json& report, const std::string& run_dir, const std::string& page_name) {
    const Json& metrics = member(report, "metrics");
    const std::string name = text(member(report, "scenario"), "name");
    const std::string verdict = text(report, "verdict");
    std::string body;
    body += scenario_section(report);
    body += expectations_section(report);
    body += corner_latency_section(metrics);
    body += slam_section(metrics, run_dir);
    body += ddr2_section(metrics);
    body += report::memory_figures_html(metrics);
    body += cpu_section(metrics);
    body += files_section(run_dir, page_name, metrics);
    body += config_section(report);
    body += all_metrics_section(metrics);
    body += host_section(report);

    std::string nav;
    for (const auto& [id, title] :
         std::vector<std::pair<std::string, std::string>>{{"scenario", "scenario"},
                                                          {"expectations", "expectations"},
                                                          {"corner-latency", "corner latency"},
                                                          {"slam", "SLAM"},
                                                          {"ddr2", "DDR2"},
                                                          {"memory", "DDR2 per initiator"},
                                                          {"cores", "cores"},
                                                          {"cpu", "CPU"},
                                                          {"files", "files"},
                                                          {"config", "config"},
                                                          {"metrics", "all metrics"},
                                                          {"host", "host"}})
        if (body.find("<section id=\"" + id + "\">") != std::string::npos)
            nav += "<a href=\"#" + id + "\">" + html_escape(title) + "</a>";

    std::string page = "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
    // The policy makes the page provably self-contained: any fetch (script, style sheet, image that is
    // not a data: URI) is blocked and shows as a console error, which the tests look for.
    page +=
        "<meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'; style-src 'unsafe-inline'; "
        "img-src data:\">\n";
    page += "<title>robot-vp report: " + html_escape(name) + "</title>\n<style>\n" + report_style_sheet() +
            "</style>\n</head>\n";
    page += "<body>\n<header>\n<h1>robot-vp run report: " + html_escape(name) + "</h1>\n";
    if (!verdict.empty()) {
        const std::string css = verdict == "pass" ? "pass" : verdict == "fail" ? "fail" : "error";
        page += "<p>Verdict <span class=\"verdict " + css + "\" id=\"verdict\">" + html_escape(verdict) + "</span> " +
                html_escape(text(member(report, "scenario"), "description")) + "</p>\n";
    }
    page += "<nav>" + nav + "</nav>\n</header>\n<main>\n" + body + "</main>\n</body>\n</html>\n";
    return page;
}

void write_html_report(const std::string& path, const Json& report) {
    const fs::path file(path);
    const std::string run_dir = file.has_parent_path() ? file.parent_path().string() : std::string(".");
    const std::string page = render_html_report(report, run_dir, file.filename().string());
    write_output_file(path, page, "HTML report");
}

}  // namespace rvp
