#include "vp/report/run_report.h"

#include <cstdarg>
#include <cstdio>
#include <vector>

#include <fmt/core.h>

#include "core/number_format.h"
#include "core/output_file.h"
#include "vp/report/html_report.h"
#include "vp/report/memory_figures.h"

namespace rvp::report {

namespace {

// printf formatting into a string: the terminal text keeps the exact formats it always had.
std::string printf_text(const char* format, ...) __attribute__((format(printf, 1, 2)));
std::string printf_text(const char* format, ...) {
    va_list args;
    va_start(args, format);
    va_list again;
    va_copy(again, args);
    const int n = std::vsnprintf(nullptr, 0, format, args);
    va_end(args);
    std::vector<char> text(static_cast<std::size_t>(n) + 1);
    std::vsnprintf(text.data(), text.size(), format, again);
    va_end(again);
    return std::string(text.data(), static_cast<std::size_t>(n));
}

std::uint64_t instructions(const RunRecord& run) {
    const auto cpu = run.metrics.find("cpu");
    return cpu != run.metrics.end() && cpu->is_object() ? cpu->value("instructions", std::uint64_t{0}) : 0;
}

double mips(const RunRecord& run) {
    return run.wall_s > 0 ? static_cast<double>(instructions(run)) / run.wall_s / 1e6 : 0.0;
}

const char* verdict_name(Verdict v) {
    switch (v) {
    case Verdict::Pass: return "pass";
    case Verdict::Fail: return "fail";
    case Verdict::Error: return "error";
    case Verdict::Interrupted: return "interrupted";
    }
    return "error";
}

}  // namespace

std::string expectation_value_text(const nlohmann::ordered_json& value) {
    return value.is_number_float() ? format_number(value.get<double>()) : value.dump();
}

Verdict verdict_of(const RunRecord& run) {
    if (run.stop == StopKind::Interrupted) return Verdict::Interrupted;
    if (run.stop != StopKind::FirmwareExit && !run.end_expected) return Verdict::Error;
    return run.failed_expectations ? Verdict::Fail : Verdict::Pass;
}

nlohmann::ordered_json run_report(const Scenario& scenario, const config::Settings& settings, const RunRecord& run,
                                  int exit_code) {
    nlohmann::ordered_json report;
    report["scenario"] = {{"name", scenario.name},
                          {"file", scenario.file},
                          {"description", scenario.description},
                          {"seed", scenario.seed},
                          {"firmware", scenario.firmware},
                          {"time_limit", config::format_time_ps(scenario.time_limit_ps)}};
    if (scenario.scene)
        for (const world::DistortionRefit& r : scenario.scene->rig.refits)
            report["scenario"]["calibration_refit"].push_back({{"camera", r.camera},
                                                               {"file", r.file},
                                                               {"coefficients", r.coefficients},
                                                               {"max_error_px", r.max_error_px},
                                                               {"rms_error_px", r.rms_error_px},
                                                               {"grid_points", r.grid_points},
                                                               {"unreachable_points", r.unreachable_points}});
    report["config"] = settings_json(settings);
    report["metrics"] = run.metrics;
    report["expectations"] = run.expectations;
    report["warnings"] = run.warnings;
    // Outside metrics, so runs with and without the checkers compare metric for metric.
    if (!run.tlm_check.is_null()) report["tlm_check"] = run.tlm_check;
    if (run.trace)
        report["trace"] = {{"file", run.trace->file},
                           {"level", trace::level_name(run.trace->level)},
                           {"events", run.trace->events},
                           {"bytes", run.trace->bytes}};
    if (run.wave)
        report["wave"] = {{"file", run.wave->file},
                          {"core", "harris"},
                          {"window", run.wave->window},
                          {"clock_edges", run.wave->clock_edges}};
    report["verdict"] = verdict_name(verdict_of(run));
    report["exit_code"] = exit_code;
    // Host figures vary from run to run; everything above this section is a function of the
    // scenario and seed alone.
    nlohmann::ordered_json host = {{"wall_time_s", run.wall_s},
                                   {"speed_ratio", run.wall_s > 0 ? run.simulated_s / run.wall_s : 0.0},
                                   {"mips", mips(run)}};
    for (const auto& model : run.host_models.items()) host[model.key()] = model.value();
    report["host"] = host;
    return report;
}

void write_run_report(const std::filesystem::path& dir, const nlohmann::ordered_json& report) {
    write_output_file((dir / "report.json").string(), report.dump(2) + "\n", "report");
    write_html_report((dir / "report.html").string(), report);
}

std::string run_summary(const Scenario& scenario, const RunRecord& run, const std::string& report_path, bool quiet) {
    std::string out;
    if (!quiet) {
        out += run.console_table;
        out += memory_figures_text(run.metrics);
        constexpr std::size_t kShown = 10;  // report.json lists them all
        for (std::size_t i = 0; i < run.warnings.size() && i < kShown; ++i)
            out += "robot-vp: warning: " + run.warnings[i] + "\n";
        if (run.warnings.size() > kShown)
            out += printf_text("robot-vp: warning: ... and %zu more (report.json \"warnings\")\n",
                               run.warnings.size() - kShown);
    }
    for (const auto& e : run.expectations) {
        const bool pass = e["verdict"] == "pass";
        if (quiet && pass) continue;
        out += printf_text("  %s  %s (value: %s)\n", pass ? "PASS" : "FAIL",
                           e["expectation"].get<std::string>().c_str(), expectation_value_text(e["value"]).c_str());
    }
    const std::string ending = run.stop == StopKind::FirmwareExit
                                   ? fmt::format("firmware exit {}", run.firmware_exit_code)
                                   : fmt::format("{}: {}", stop_kind_name(run.stop), run.message);
    const std::size_t total = run.expectations.size();
    const std::string held =
        total ? fmt::format("{}/{} expectations hold", total - static_cast<std::size_t>(run.failed_expectations), total)
              : std::string("no expectations");
    const std::string warnings = run.warnings.empty() ? "" : fmt::format("; {} warnings", run.warnings.size());
    out += fmt::format("robot-vp: {}: {} after {} simulated ({} wall, {} MIPS); {}{}; report {}\n", scenario.name,
                       ending, format_seconds(run.simulated_s), format_seconds(run.wall_s), format_number(mips(run)),
                       held, warnings, report_path);
    return out;
}

}  // namespace rvp::report
