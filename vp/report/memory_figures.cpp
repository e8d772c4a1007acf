#include "vp/report/memory_figures.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

#include <fmt/core.h>

#include "core/number_format.h"
#include "vp/report/html_report.h"

namespace rvp::report {

namespace {

using Json = nlohmann::ordered_json;

const Json& member(const Json& object, const char* key) {
    static const Json empty = Json::object();
    if (!object.is_object()) return empty;
    const auto it = object.find(key);
    return it == object.end() ? empty : *it;
}

double number(const Json& object, const char* key) {
    const Json& v = member(object, key);
    return v.is_number() ? v.get<double>() : 0.0;
}

// One initiator's reads or writes as ddr2.initiators gives them.
struct Stream {
    std::string initiator, command;
    double requests = 0, bytes = 0, bandwidth_MBps = 0, busy_s = 0, busy_bandwidth_MBps = 0;
    std::vector<std::pair<std::string, double>> latency_ns;  // min, mean, p50, p95, p99, max
    std::vector<std::pair<std::string, double>> wait_ns;     // mean per request, by part
};

const char* const kLatencyFigures[] = {"min", "mean", "p50", "p95", "p99", "max"};

std::vector<Stream> streams_of(const Json& metrics) {
    std::vector<Stream> out;
    const Json& initiators = member(member(metrics, "ddr2"), "initiators");
    if (!initiators.is_object()) return out;
    for (const auto& [name, figures] : initiators.items())
        for (const char* command : {"read", "write"}) {
            const Json& d = member(figures, command);
            Stream s;
            s.initiator = name;
            s.command = command;
            s.requests = number(d, "requests");
            s.bytes = number(figures, command == std::string("read") ? "read_bytes" : "written_bytes");
            s.bandwidth_MBps = number(d, "bandwidth_MBps");
            s.busy_s = number(d, "busy_s");
            s.busy_bandwidth_MBps = number(d, "busy_bandwidth_MBps");
            for (const char* f : kLatencyFigures) s.latency_ns.emplace_back(f, number(member(d, "latency_ns"), f));
            for (const auto& [part, value] : member(d, "mean_wait_ns").items())
                s.wait_ns.emplace_back(part, value.is_number() ? value.get<double>() : 0.0);
            out.push_back(std::move(s));
        }
    return out;
}

// A core's activity object as <core>.activity gives it.
struct Activity {
    std::string core;
    double run_s = 0, busy_s = 0, idle_s = 0;
    std::vector<std::pair<std::string, double>> stalls;  // reason (without _s), seconds
};

std::vector<Activity> activities_of(const Json& metrics) {
    std::vector<Activity> out;
    if (!metrics.is_object()) return out;
    for (const auto& [core, figures] : metrics.items()) {
        const Json& a = member(figures, "activity");
        if (!a.is_object() || a.empty()) continue;
        Activity activity;
        activity.core = core;
        activity.run_s = number(a, "run_s");
        activity.busy_s = number(a, "busy_s");
        activity.idle_s = number(a, "idle_s");
        for (const auto& [reason, value] : member(a, "stalled").items()) {
            std::string name = reason.size() > 2 ? reason.substr(0, reason.size() - 2) : reason;
            std::replace(name.begin(), name.end(), '_', ' ');
            activity.stalls.emplace_back(name, value.is_number() ? value.get<double>() : 0.0);
        }
        out.push_back(std::move(activity));
    }
    return out;
}

// "queue_wait" -> "queue", "fifo_full_wait" -> "fifo full".
std::string wait_label(std::string part) {
    const std::string tail = "_wait";
    if (part.size() > tail.size() && part.compare(part.size() - tail.size(), tail.size(), tail) == 0)
        part.resize(part.size() - tail.size());
    std::replace(part.begin(), part.end(), '_', ' ');
    return part;
}

std::string percent(double share) { return fmt::format("{:.2f} %", 100 * share); }

// Wide tables keep each figure on one line and scroll sideways instead of wrapping.
constexpr const char* kWide = "<div style=\"overflow-x:auto;white-space:nowrap\">";

const char* colour(std::size_t i) {
    static const char* palette[] = {"#4e79a7", "#f28e2b", "#e15759", "#76b7b2", "#59a14f",
                                    "#edc948", "#b07aa1", "#ff9da7", "#9c755f", "#bab0ac"};
    return palette[i % (sizeof palette / sizeof palette[0])];
}

// About `ticks` divisions at 1, 2 or 5 times a power of ten.
double tick_step(double span, int ticks) {
    if (!(span > 0)) return 1;
    const double raw = span / ticks, power = std::pow(10.0, std::floor(std::log10(raw)));
    for (const double m : {1.0, 2.0, 5.0})
        if (raw <= m * power) return m * power;
    return 10 * power;
}

struct BarRow {
    std::string label;
    std::vector<double> values;  // one per part
};

// Horizontal stacked bars (one row each) with an axis in `unit`; every segment has a <title> and
// data-part, every row its total as text of class "total".
std::string stacked_bars(const std::string& id, const std::string& caption, const std::vector<std::string>& parts,
                         const std::vector<BarRow>& rows, const std::string& unit, double scale_to_unit) {
    double longest = 0;
    for (const BarRow& r : rows) {
        double sum = 0;
        for (const double v : r.values) sum += std::max(0.0, v);
        longest = std::max(longest, sum);
    }
    const double step = tick_step(longest, 5);
    const double axis_end = longest > 0 ? std::ceil(longest / step - 1e-9) * step : 1.0;
    const int label_w = 150, plot_w = 600, row_h = 16, gap = 4, top = 22, right = 100;
    const int height = top + static_cast<int>(rows.size()) * (row_h + gap) + gap, width = label_w + plot_w + right;
    const double scale = plot_w / axis_end;
    std::string out = "<figure class=\"chart\" id=\"" + html_escape(id) + "\">\n<figcaption>" + html_escape(caption) +
                      "</figcaption>\n";
    out += fmt::format("<svg class=\"bars\" width=\"{}\" height=\"{}\" viewBox=\"0 0 {} {}\" role=\"img\">\n", width,
                       height, width, height);
    for (double t = 0; t <= axis_end * (1 + 1e-9); t += step) {
        const double x = label_w + t * scale;
        out += fmt::format("<line class=\"grid\" x1=\"{:.2f}\" y1=\"{}\" x2=\"{:.2f}\" y2=\"{}\"/>", x, top - 4, x,
                           height);
        out += fmt::format("<text class=\"tick\" x=\"{:.2f}\" y=\"{}\">{}</text>\n", x, top - 8,
                           html_escape(format_si(t * scale_to_unit, unit)));
    }
    for (std::size_t r = 0; r < rows.size(); ++r) {
        const int y = top + gap + static_cast<int>(r) * (row_h + gap);
        out += fmt::format("<text class=\"rowlabel\" x=\"{}\" y=\"{}\">{}</text>", label_w - 6, y + row_h - 4,
                           html_escape(rows[r].label));
        double x = label_w, sum = 0;
        for (std::size_t p = 0; p < parts.size() && p < rows[r].values.size(); ++p) {
            const double v = std::max(0.0, rows[r].values[p]);
            sum += v;
            if (v == 0) continue;
            out += fmt::format(
                "<rect class=\"seg\" data-part=\"{}\" x=\"{:.3f}\" y=\"{}\" width=\"{:.3f}\" height=\"{}\" "
                "fill=\"{}\"><title>{} {}: {}</title></rect>",
                html_escape(parts[p]), x, y, v * scale, row_h, colour(p), html_escape(rows[r].label),
                html_escape(parts[p]), html_escape(format_si(v * scale_to_unit, unit)));
            x += v * scale;
        }
        out += fmt::format("<text class=\"total\" x=\"{:.2f}\" y=\"{}\">{}</text>\n", x + 4, y + row_h - 4,
                           html_escape(format_si(sum * scale_to_unit, unit)));
    }
    out += "</svg>\n<div class=\"legend\">";
    for (std::size_t p = 0; p < parts.size(); ++p)
        if (std::any_of(rows.begin(), rows.end(),
                        [p](const BarRow& r) { return p < r.values.size() && r.values[p] > 0; }))
            out += fmt::format("<span><i style=\"background:{}\"></i>{}</span>", colour(p), html_escape(parts[p]));
    return out + "</div>\n</figure>\n";
}

std::string td(const std::string& s) { return "<td>" + html_escape(s) + "</td>"; }
std::string td_num(const std::string& s) { return "<td class=\"num\">" + html_escape(s) + "</td>"; }

std::string initiators_html(const Json& metrics) {
    const std::vector<Stream> streams = streams_of(metrics);
    if (streams.empty()) return "";
    // Wait parts that are zero in every stream are left out of the table and named below it.
    std::vector<std::string> parts;
    std::vector<bool> any;
    for (const Stream& s : streams)
        for (std::size_t i = 0; i < s.wait_ns.size(); ++i) {
            if (parts.size() <= i) {
                parts.push_back(s.wait_ns[i].first);
                any.push_back(false);
            }
            any[i] = any[i] || (s.requests > 0 && s.wait_ns[i].second != 0);
        }
    std::string out =
        "<section id=\"memory\">\n<h2>DDR2 per initiator</h2>\n"
        "<p class=\"note\">Each initiator's reads and writes as the controller served them (ddr2.initiators in "
        "report.json). Bandwidth: bytes over the run, and over the time the stream had a request in the memory "
        "(busy). Latency: from reaching the controller port to the last data beat (writes too, though posted "
        "writes do not hold their initiator); percentiles from a log histogram, at most " +
        html_escape(percent(number(member(metrics, "ddr2"), "latency_percentile_resolution"))) +
        " below the true value. Waits: the latency's parts, mean per request.</p>\n";
    if (member(member(metrics, "ddr2"), "model") == "functional")
        out +=
            "<p class=\"note\">ddr2.model is functional: every access takes the configured ddr2.latency (all of it "
            "transfer), and the CPU reaches the memory through DMI, which no counter sees.</p>\n";
    out += std::string(kWide) +
           "<table class=\"records\" id=\"ddr2-initiators\">\n<tr><th>initiator</th><th>command</th><th>requests</th>"
           "<th>bytes</th><th>bandwidth</th><th>busy</th><th>busy bandwidth</th>";
    for (const char* f : kLatencyFigures) out += "<th>latency " + std::string(f) + "</th>";
    for (std::size_t i = 0; i < parts.size(); ++i)
        if (any[i]) out += "<th>" + html_escape(wait_label(parts[i])) + "</th>";
    out += "</tr>\n";
    std::vector<BarRow> bars;
    for (const Stream& s : streams) {
        if (s.command == "read") bars.push_back({s.initiator, {}});
        bars.back().values.push_back(s.bandwidth_MBps);
        if (s.requests == 0) continue;
        out += "<tr>" + td(s.initiator) + td(s.command) +
               td_num(fmt::format("{}", static_cast<std::uint64_t>(s.requests))) + td_num(format_si(s.bytes, "B")) +
               td_num(format_si(s.bandwidth_MBps * 1e6, "B/s")) + td_num(format_si(s.busy_s, "s")) +
               td_num(format_si(s.busy_bandwidth_MBps * 1e6, "B/s"));
        for (const auto& [figure, ns] : s.latency_ns) out += td_num(format_si(ns * 1e-9, "s"));
        for (std::size_t i = 0; i < s.wait_ns.size(); ++i)
            if (i < any.size() && any[i]) out += td_num(format_si(s.wait_ns[i].second * 1e-9, "s"));
        out += "</tr>\n";
    }
    out += "</table></div>\n";
    std::string zero;
    for (std::size_t i = 0; i < parts.size(); ++i)
        if (!any[i]) zero += (zero.empty() ? "" : ", ") + wait_label(parts[i]);
    if (!zero.empty())
        out += "<p class=\"note\">Waits zero for every initiator (not shown): " + html_escape(zero) + ".</p>\n";
    out += stacked_bars("ddr2-initiator-bandwidth", "Bandwidth over the run per initiator", {"read", "write"}, bars,
                        "B/s", 1e6);
    return out + "</section>\n";
}

std::string cores_html(const Json& metrics) {
    const std::vector<Activity> cores = activities_of(metrics);
    if (cores.empty()) return "";
    std::vector<std::string> parts{"busy"};
    for (const Activity& a : cores)
        for (const auto& [reason, s] : a.stalls)
            if (std::find(parts.begin(), parts.end(), "stalled: " + reason) == parts.end())
                parts.push_back("stalled: " + reason);
    parts.push_back("idle");
    std::string out =
        "<section id=\"cores\">\n<h2>Core activity</h2>\n"
        "<p class=\"note\">Busy: the core working on a job; stalled: a job waiting (Harris: for DDR2, by the "
        "reason of the awaited access; EKF: for its store); idle: no job, or a finished job the firmware has not "
        "collected. Shares of the simulated run (&lt;core&gt;.activity in report.json).</p>\n";
    out += std::string(kWide) +
           "<table class=\"records\" id=\"core-activity-table\">\n<tr><th>core</th><th>busy</th><th>stalled</th>"
           "<th>stalled by reason</th><th>idle</th></tr>\n";
    std::vector<BarRow> bars;
    for (const Activity& a : cores) {
        BarRow row{a.core, std::vector<double>(parts.size(), 0.0)};
        row.values.front() = a.busy_s;
        row.values.back() = a.idle_s;
        for (const auto& [reason, s] : a.stalls)
            row.values[static_cast<std::size_t>(std::find(parts.begin(), parts.end(), "stalled: " + reason) -
                                                parts.begin())] = s;
        const auto time_and_share = [&](double v) {
            return format_si(v, "s") + " (" + percent(a.run_s > 0 ? v / a.run_s : 0.0) + ")";
        };
        double stalled = 0;
        std::string reasons;
        for (const auto& [reason, s] : a.stalls) {
            stalled += s;
            if (s > 0) reasons += (reasons.empty() ? "" : ", ") + reason + " " + time_and_share(s);
        }
        out += "<tr>" + td(a.core) + td_num(time_and_share(a.busy_s)) + td_num(time_and_share(stalled)) +
               td(reasons.empty() ? "none" : reasons) + td_num(time_and_share(a.idle_s)) + "</tr>\n";
        bars.push_back(std::move(row));
    }
    out += "</table></div>\n";
    out += stacked_bars("core-activity", "Where each core's time went", parts, bars, "s", 1.0);
    return out + "</section>\n";
}

}  // namespace

std::string memory_figures_html(const Json& metrics) { return initiators_html(metrics) + cores_html(metrics); }

std::string memory_figures_text(const Json& metrics) {
    std::string out;
    bool heading = false;
    for (const Stream& s : streams_of(metrics)) {
        if (s.requests == 0) continue;
        if (!heading) {
            out += "DDR2 per initiator: bytes, bandwidth over the run, latency p50 / p99 / max, largest mean wait\n";
            heading = true;
        }
        std::pair<std::string, double> largest{"", 0.0};
        for (const auto& w : s.wait_ns)
            if (w.second > largest.second) largest = w;
        const auto latency = [&](const char* figure) {
            for (const auto& [f, ns] : s.latency_ns)
                if (f == figure) return format_si(ns * 1e-9, "s");
            return std::string();
        };
        out += fmt::format("  {:<13} {:<5} {:>9} {:>11}  latency {} / {} / {}  ({} {})\n", s.initiator, s.command,
                           format_si(s.bytes, "B"), format_si(s.bandwidth_MBps * 1e6, "B/s"), latency("p50"),
                           latency("p99"), latency("max"), wait_label(largest.first),
                           format_si(largest.second * 1e-9, "s"));
    }
    for (const Activity& a : activities_of(metrics)) {
        if (!(a.run_s > 0) || a.idle_s >= a.run_s) continue;  // a core that never ran says nothing
        double stalled = 0;
        std::string reasons;
        for (const auto& [reason, s] : a.stalls) {
            stalled += s;
            if (s > 0) reasons += (reasons.empty() ? "" : ", ") + reason + " " + percent(s / a.run_s);
        }
        out += fmt::format("{} activity: busy {}, stalled {}{}, idle {} of {}\n", a.core, percent(a.busy_s / a.run_s),
                           percent(stalled / a.run_s), reasons.empty() ? "" : " (" + reasons + ")",
                           percent(a.idle_s / a.run_s), format_si(a.run_s, "s"));
    }
    return out;
}

}  // namespace rvp::report
