#include "vp/cli/report_diff.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <map>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include "core/input_error.h"
#include "core/input_file.h"
#include "vp/cli/commands.h"

namespace rvp::cli {

namespace {

using Json = nlohmann::ordered_json;

// The largest report.json read: the biggest real ones (replays of many pairs) are about 2 MiB.
constexpr std::uint64_t kReportBytes = 256 * input_limit::kMiB;
// Differing metrics shown per model, the largest changes first (--all shows every one).
constexpr std::size_t kShownPerModel = 20;
// Values longer than this (a UART transcript) are cut in the listing.
constexpr std::size_t kShownValueChars = 48;

void print_error(const std::string& message) { std::fprintf(stderr, "robot-vp: error: %s\n", message.c_str()); }

// FILE:LINE:COL of byte `offset` (1-based, as nlohmann's parse_error gives the last byte read).
std::string position(const std::string& file, const std::string& text, std::size_t offset) {
    const std::size_t end = std::min(offset > 0 ? offset - 1 : 0, text.size());
    std::size_t line = 1, line_start = 0;
    for (std::size_t i = 0; i < end; ++i)
        if (text[i] == '\n') ++line, line_start = i + 1;
    return fmt::format("{}:{}:{}", file, line, end - line_start + 1);
}

struct Report {
    std::string file;
    Json json;
};

Report load_report(const std::string& path) {
    std::error_code ec;
    const std::string file =
        std::filesystem::is_directory(path, ec) ? (std::filesystem::path(path) / "report.json").string() : path;
    const std::string text = read_input_file(file, kReportBytes, "report");
    Report report{file, {}};
    try {
        report.json = Json::parse(text);
    } catch (const Json::parse_error& e) {
        // nlohmann's text: "[json.exception.parse_error.101] parse error at line 1, column 2: <why>".
        std::string why = e.what();
        if (const std::size_t at = why.find("column "); at != std::string::npos)
            if (const std::size_t colon = why.find(": ", at); colon != std::string::npos) why = why.substr(colon + 2);
        throw InputError(position(file, text, e.byte) + ": not valid JSON: " + why);
    }
    if (!report.json.is_object() || !report.json.contains("metrics") || !report.json["metrics"].is_object())
        throw InputError(file + ":1:1: not a robot-vp report (it has no \"metrics\" object)");
    return report;
}

// Path -> leaf value, in the report's order; lists are indexed from 0 (harris.run_records.3.cycles),
// as expectations and `list --metrics` name them.
using Flat = std::vector<std::pair<std::string, Json>>;
void flatten(const Json& value, const std::string& path, Flat& out) {
    if (value.is_object() && !value.empty()) {
        for (const auto& item : value.items())
            flatten(item.value(), path.empty() ? item.key() : path + "." + item.key(), out);
    } else if (value.is_array() && !value.empty()) {
        for (std::size_t i = 0; i < value.size(); ++i) flatten(value[i], path + "." + std::to_string(i), out);
    } else {
        out.emplace_back(path, value);
    }
}

// A metric's value for the listing; `quote_text`: strings in quotes (a metric's text, not a key's value).
std::string shown(const Json& value, bool quote_text) {
    std::string text;
    if (value.is_number_float())
        text = fmt::format("{:.6g}", value.get<double>());
    else if (value.is_string())
        text = value.get<std::string>();
    else
        text = value.dump();
    if (text.size() > kShownValueChars) text = text.substr(0, kShownValueChars - 3) + "...";
    return value.is_string() && quote_text ? "\"" + text + "\"" : text;
}

struct Change {
    std::string name;
    std::string model;
    std::string text;      // "A -> B", or "only in A: x"
    std::string relative;  // "+5.3%", "changed", "new"
    double magnitude = 0;  // |relative change|; infinite for a text, a flag or a missing side
    bool beyond = false;   // moves by more than the tolerance
};

// The entries of `a` and `b` that differ, in a's order then b's.
std::vector<Change> compare(const Flat& a, const Flat& b, double tolerance, bool quote_text) {
    const auto show = [quote_text](const Json& value) { return shown(value, quote_text); };
    std::map<std::string, const Json*> in_b;
    for (const auto& [name, value] : b) in_b[name] = &value;
    std::map<std::string, bool> in_a;
    const double inf = std::numeric_limits<double>::infinity();
    std::vector<Change> changes;
    const auto model_of = [](const std::string& name) { return name.substr(0, name.find('.')); };
    for (const auto& [name, value] : a) {
        in_a[name] = true;
        const auto other = in_b.find(name);
        if (other == in_b.end()) {
            changes.push_back({name, model_of(name), "only in A: " + show(value), "gone", inf, true});
            continue;
        }
        const Json& v = *other->second;
        const bool numbers = value.is_number() && v.is_number();
        if (numbers ? value.get<double>() == v.get<double>() : value == v) continue;
        Change c{name, model_of(name), show(value) + " -> " + show(v), "changed", inf, true};
        if (numbers) {
            const double x = value.get<double>(), y = v.get<double>();
            c.magnitude = x != 0 ? std::fabs((y - x) / x) : inf;
            c.relative = x != 0 ? fmt::format("{:+.3g}%", 100 * (y - x) / std::fabs(x)) : "from 0";
            c.beyond = c.magnitude > tolerance;
        }
        changes.push_back(c);
    }
    for (const auto& [name, value] : b)
        if (!in_a.count(name)) changes.push_back({name, model_of(name), "only in B: " + show(value), "new", inf, true});
    return changes;
}

double parse_tolerance(const std::string& text) {
    if (text.empty()) return 0;
    const bool percent = text.back() == '%';
    const std::string number = percent ? text.substr(0, text.size() - 1) : text;
    char* end = nullptr;
    const double value = number.empty() ? NAN : std::strtod(number.c_str(), &end);
    if (number.empty() || end != number.c_str() + number.size() || !std::isfinite(value) || value < 0)
        throw InputError("--tolerance '" + text +
                         "': not a relative tolerance; allowed: a fraction (0.01) or a percentage (1%), 0 or more");
    return percent ? value / 100 : value;
}

// Configuration keys (model.key) and the scenario's seed, firmware and time limit.
Flat configuration(const Json& report) {
    Flat flat;
    if (report.contains("scenario") && report["scenario"].is_object())
        for (const char* key : {"seed", "firmware", "time_limit"})
            if (report["scenario"].contains(key)) flat.emplace_back(key, report["scenario"][key]);
    if (report.contains("config")) flatten(report["config"], "", flat);
    return flat;
}

std::string label(const Report& r) {
    const Json& s = r.json.contains("scenario") ? r.json["scenario"] : r.json.value("source", Json::object());
    return s.is_object() && s.contains("name") && s["name"].is_string()
               ? r.file + " (" + s["name"].get<std::string>() + ")"
               : r.file;
}

}  // namespace

CLI::App* add_diff_command(CLI::App& app, DiffOptions& options) {
    auto* cmd =
        app.add_subcommand("diff",
                           "Compare two runs' report.json: the metrics that differ (relative change, by model) and the "
                           "configuration keys that differ");
    cmd->add_option("a", options.a, "The first report.json (or the run folder holding it)")->required();
    cmd->add_option("b", options.b, "The second report.json (or the run folder holding it)")->required();
    cmd->add_option("--tolerance", options.tolerance,
                    "Relative change a metric may make without failing: a fraction (0.01) or a percentage (1%); "
                    "default 0");
    cmd->add_flag("--all", options.all, "List every differing metric (default: the 20 largest changes per model)");
    return cmd;
}

int diff_reports(const DiffOptions& options) {
    Report a, b;
    double tolerance = 0;
    try {
        tolerance = parse_tolerance(options.tolerance);
        a = load_report(options.a);
        b = load_report(options.b);
    } catch (const InputError& e) {
        print_error(e.what());
        return BadInput;
    }
    std::printf("robot-vp diff: A %s\n               B %s\n", label(a).c_str(), label(b).c_str());

    const std::vector<Change> config = compare(configuration(a.json), configuration(b.json), 0, false);
    if (config.empty()) {
        std::printf("configuration: the same\n");
    } else {
        std::printf("configuration: %zu key%s differ%s\n", config.size(), config.size() == 1 ? "" : "s",
                    config.size() == 1 ? "s" : "");
        for (const Change& c : config) std::printf("  %-36s %s\n", c.name.c_str(), c.text.c_str());
    }
    const std::string verdict_a = a.json.value("verdict", ""), verdict_b = b.json.value("verdict", "");
    if (verdict_a != verdict_b) std::printf("verdict: %s -> %s\n", verdict_a.c_str(), verdict_b.c_str());

    Flat metrics_a, metrics_b;
    flatten(a.json["metrics"], "", metrics_a);
    flatten(b.json["metrics"], "", metrics_b);
    const std::vector<Change> changes = compare(metrics_a, metrics_b, tolerance, true);
    const std::size_t beyond = std::count_if(changes.begin(), changes.end(), [](const Change& c) { return c.beyond; });
    const std::string tolerance_text = fmt::format("{:g}%", 100 * tolerance);
    if (changes.empty()) {
        std::printf("metrics: all %zu the same\n", metrics_a.size());
        return Pass;
    }
    std::printf("metrics: %zu of %zu differ, %zu by more than the tolerance (%s; marked !)\n", changes.size(),
                std::max(metrics_a.size(), metrics_b.size()), beyond, tolerance_text.c_str());
    // By model in the order they first differ; within one, the largest changes first.
    std::vector<std::string> models;
    for (const Change& c : changes)
        if (std::find(models.begin(), models.end(), c.model) == models.end()) models.push_back(c.model);
    for (const std::string& model : models) {
        std::vector<Change> group;
        for (const Change& c : changes)
            if (c.model == model) group.push_back(c);
        std::stable_sort(group.begin(), group.end(),
                         [](const Change& x, const Change& y) { return x.magnitude > y.magnitude; });
        std::printf("  %s (%zu):\n", model.c_str(), group.size());
        const std::size_t shown_count = options.all ? group.size() : std::min(group.size(), kShownPerModel);
        for (std::size_t i = 0; i < shown_count; ++i)
            std::printf("  %s %-40s %-9s %s\n", group[i].beyond ? "!" : " ", group[i].name.c_str(),
                        group[i].relative.c_str(), group[i].text.c_str());
        if (shown_count < group.size())
            std::printf("    ... and %zu more in %s (--all lists them)\n", group.size() - shown_count, model.c_str());
    }
    return beyond ? ExpectationFailed : Pass;
}

}  // namespace rvp::cli
