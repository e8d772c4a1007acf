// robot-vp: the command line of the virtual prototype.
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <new>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <systemc>

#include "vp/calibrate/calibrate_command.h"
#include "vp/cli/commands.h"
#include "vp/cli/ddr2_trace.h"
#include "vp/cli/new_firmware.h"
#include "vp/cli/exit_codes.h"
#include "vp/cli/report_diff.h"
#include "vp/cli/test_runner.h"
#include "vp/cli/version.h"

namespace {

const char* exit_codes =
    "Exit codes:\n"
    "  0  the run ended as expected (firmware exit, or a trap the scenario expects) and all expectations\n"
    "     hold (check/list: input is valid)\n"
    "  1  an expectation failed (a firmware exit code other than 0 fails unless one names run.exit_code),\n"
    "     or a --wave window in which the Harris core was never clocked\n"
    "  2  bad input: scenario, option, ELF, image, calibration, trace or replay file, unwritable --out\n"
    "     (the message names file and line)\n"
    "  3  run error: unexpected firmware trap, fatal bus error, time limit reached, an output that\n"
    "     cannot be written, SIGINT/SIGTERM (report marked interrupted)\n";

}  // namespace

// Our own main() (it takes precedence over libsystemc's) so the SystemC banner can be switched off
// before the kernel prints it; then SystemC runs sc_main as usual.
int main(int argc, char* argv[]) {
    setenv("SYSTEMC_DISABLE_COPYRIGHT_MESSAGE", "1", 1);
    return sc_core::sc_elab_and_sim(argc, argv);
}

int sc_main(int argc, char* argv[]) {
    // sc_stop() is how every run ends; its "stopped by user" note is noise.
    sc_core::sc_report_handler::set_actions("/OSCI/SystemC", sc_core::SC_INFO, sc_core::SC_DO_NOTHING);

    CLI::App app{"robot-vp: a SystemC/TLM-2.0 virtual prototype of the stereo-vision SLAM robot SoC"};
    app.footer(exit_codes);
    app.require_subcommand(1);
    app.set_version_flag("--version", rvp::cli::version_text(), "Print the version and the commit built from");

    rvp::cli::RunOptions run;
    run.command_line.assign(argv, argv + argc);
    auto* run_cmd = app.add_subcommand("run", "Run a scenario file and write DIR/report.json");
    run_cmd->add_option("file", run.file, "Scenario file (YAML)")->required();
    run_cmd->add_option("--set", run.sets, "Override a key: MODEL.KEY=VALUE (or seed=, time_limit=, firmware=)")
        ->expected(1)
        ->take_all();
    run_cmd->add_option("--seed", run.seed, "Override the scenario's seed (0 .. 18446744073709551615)");
    run_cmd->add_option("--out", run.out_dir, "Output directory (default out/<scenario name>)");
    run_cmd->add_option("--gdb", run.gdb_port, "Wait for gdb on TCP 127.0.0.1:PORT before running")
        ->check(CLI::Range(1, 65535));
    run_cmd->add_flag("--quiet", run.quiet,
                      "Print only the verdict line and the failing expectations (no progress, console, warnings or "
                      "trap report; the report keeps them)");
    run_cmd->add_flag("--show-config", run.show_config,
                      "Print the effective configuration (defaults, file, --set) and exit");
    run_cmd->add_flag("--estimate", run.estimate,
                      "Print roughly how long the run will take and how much it will write (from the scenario's "
                      "time limit and the measured speeds in vp/run/run_estimate.cpp), then exit without running");
    run_cmd->add_flag("--tlm-check", run.tlm_check,
                      "Check every TLM-2.0 call against the IEEE 1666-2011 rules (also RVP_TLM_CHECK=1); "
                      "a violation is a simulation error");
    auto* trace_opt = run_cmd->add_option(
        "--trace", run.trace_file, "Write a timeline trace (Chrome/Perfetto JSON, opens in ui.perfetto.dev) to FILE");
    run_cmd->add_option("--wave", run.wave,
                        "Write an FST waveform (GTKWave) of the Verilated Harris core to OUT/harris.fst: "
                        "'harris' (every run), 'harris:N' or 'harris:N..M' (the core's runs N to M, from 0), or "
                        "'harris:10ms..12ms' (a window of simulated time)");
    run_cmd
        ->add_option("--trace-level", run.trace_level,
                     "What --trace records: frame (default), transaction (+ DDR2 transactions, Harris stalls) "
                     "or command (+ DDR2 commands, capture bursts, camera lines)")
        ->needs(trace_opt);

    rvp::replay::Options replay;
    auto* replay_cmd = app.add_subcommand(
        "replay", "Run the reference pipeline (Harris, matching, triangulation, EKF) on a frame sequence, no SoC");
    replay_cmd->add_option("source", replay.source, "A scenario with a world, or a directory of left*/right* images")
        ->required();
    replay_cmd->add_option("--set", replay.sets, "Override a key: MODEL.KEY=VALUE")->expected(1)->take_all();
    replay_cmd
        ->add_option("--calibration", replay.calibration,
                     "Calibration file(s) for a directory source (OpenCV YAML/XML: M1 D1 M2 D2 R T)")
        ->expected(1)
        ->take_all();
    replay_cmd->add_option("--out", replay.out_dir, "Output directory (default out/<name>)");
    // A callback, not a negated flag: CLI11 would print the negation's "{false}" in the help.
    replay_cmd->add_flag_callback(
        "--no-overlays", [&replay] { replay.overlays = false; }, "Do not write the per-frame overlay PNGs");
    replay_cmd->add_flag("--csv", replay.csv,
                         "Also write the per-frame tables as CSV files in the output directory: frames, corners, "
                         "matches, points and dropped (.csv), the same values as report.json");

    std::vector<std::string> check_files;
    auto* check_cmd = app.add_subcommand("check", "Validate scenario files without running them");
    check_cmd->add_option("files", check_files, "Scenario files")->required();

    std::string list_model;
    auto* list_cmd = app.add_subcommand("list", "List every configurable key (type, unit, default, range, doc)");
    list_cmd->add_option("model", list_model, "Only this model's keys");
    bool list_metrics = false;
    list_cmd->add_flag("--metrics", list_metrics,
                       "List the metrics a run reports (what expectations name), with units");

    rvp::cli::Ddr2TraceOptions ddr2_trace;
    auto* ddr2_trace_cmd = rvp::cli::add_ddr2_trace_command(app, ddr2_trace);

    rvp::calibrate::CommandOptions calibrate;
    auto* calibrate_cmd = rvp::calibrate::add_calibrate_command(app, calibrate);

    rvp::cli::TestOptions test;
    auto* test_cmd = rvp::cli::add_test_command(app, test);
    rvp::cli::DiffOptions diff;
    auto* diff_cmd = rvp::cli::add_diff_command(app, diff);
    rvp::cli::NewFirmwareOptions new_firmware;
    auto* new_firmware_cmd = rvp::cli::add_new_firmware_command(app, new_firmware);
    rvp::cli::describe_exit_codes(app);

    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForVersion& e) {
        return app.exit(e);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        app.exit(e);
        return 2;
    }

    // Every bad input is an InputError the commands answer themselves; anything else reaching here
    // is a robot-vp bug, reported as such rather than as SystemC's bare "uncaught exception".
    try {
        if (*run_cmd) return rvp::cli::run(run);
        if (*replay_cmd) return rvp::cli::replay(replay);
        if (*check_cmd) return rvp::cli::check(check_files);
        if (*list_cmd) return list_metrics ? rvp::cli::list_metrics() : rvp::cli::list(list_model);
        if (*ddr2_trace_cmd) return rvp::cli::ddr2_trace(ddr2_trace);
        if (*calibrate_cmd) return rvp::calibrate::run_calibrate_command(calibrate);
        if (*test_cmd) return rvp::cli::run_tests(test);
        if (*diff_cmd) return rvp::cli::diff_reports(diff);
        if (*new_firmware_cmd) return rvp::cli::new_firmware(new_firmware);
    } catch (const std::bad_alloc&) {
        std::fprintf(stderr, "robot-vp: error: out of memory\n");
        return rvp::cli::SimulationError;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "robot-vp: internal error (please report it): %s\n", e.what());
        return rvp::cli::SimulationError;
    }
    return 2;
}
