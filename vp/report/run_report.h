// report.json of `robot-vp run`: the scenario, the effective configuration, every metric, the
// expectations, the trace and waveform written, the verdict, and the host figures; and the text the
// terminal shows when the run ends. The session collects a RunRecord; this file only presents it.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/run_control.h"
#include "core/config.h"
#include "vp/scenario/scenario.h"
#include "core/tracer.h"

namespace rvp::report {

// The timeline trace a run wrote (--trace).
struct TraceFile {
    std::string file;
    trace::Level level = trace::Level::Frame;
    std::uint64_t events = 0;
    std::uint64_t bytes = 0;
};

// The waveform a run wrote (--wave).
struct WaveFile {
    std::string file;
    std::string window;             // --wave as given
    std::uint64_t clock_edges = 0;  // the core's clock edges in the window (0: the file holds no cycle)
};

// A finished run, as the session saw it.
struct RunRecord {
    StopKind stop = StopKind::Running;
    std::int32_t firmware_exit_code = 0;  // the firmware's code when stop is FirmwareExit
    std::string message;                  // why it stopped
    double simulated_s = 0;
    double wall_s = 0;
    nlohmann::ordered_json metrics;       // every model's and firmware link's, and `run`
    nlohmann::ordered_json expectations;  // as evaluate_all lists them
    int failed_expectations = 0;
    bool end_expected = false;          // the scenario expects the run to end as it did (expects_end)
    std::string console_table;          // shown before the expectations (empty: none)
    std::vector<std::string> warnings;  // what the results suggest checking (a model's own limits)
    std::optional<TraceFile> trace;
    std::optional<WaveFile> wave;
    nlohmann::ordered_json tlm_check;    // the protocol checkers' counts; null when they were off
    nlohmann::ordered_json host_models;  // models' host-side figures by model name (vary run to run)
};

enum class Verdict { Pass, Fail, Error, Interrupted };
// Error: the run did not end with a firmware exit, nor with a trap the scenario expects; Fail: an
// expectation does not hold (a firmware exit other than 0 is one, unless the scenario names
// run.exit_code); Interrupted: SIGINT or SIGTERM stopped it.
Verdict verdict_of(const RunRecord& run);

// The report object; `exit_code` is what the process returns for this run.
nlohmann::ordered_json run_report(const Scenario& scenario, const config::Settings& settings, const RunRecord& run,
                                  int exit_code);

// Writes DIR/report.json, then DIR/report.html (after the trace and the plot it links are written),
// each whole or not at all. Throws OutputError naming the file that cannot be written and why.
void write_run_report(const std::filesystem::path& dir, const nlohmann::ordered_json& report);

// What the terminal shows after the run: the table and every expectation, or with `quiet` only the
// failing expectations; always the summary line naming `report_path`.
std::string run_summary(const Scenario& scenario, const RunRecord& run, const std::string& report_path, bool quiet);

// An expectation's value for the terminal: integers, strings and objects exact (they are compared
// exactly), other numbers in engineering notation (core/number_format.h).
std::string expectation_value_text(const nlohmann::ordered_json& value);

}  // namespace rvp::report
