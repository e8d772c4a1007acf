#include "vp/cli/exit_codes.h"

#include <string>
#include <utility>

#include <CLI/CLI.hpp>

namespace rvp::cli {

const char* const kRunExitCodes =
    "Exit codes:\n"
    "  0  the run ended as expected (firmware exit, or a trap the scenario expects) and all expectations\n"
    "     hold\n"
    "  1  an expectation failed (a firmware exit code other than 0 fails unless one names run.exit_code),\n"
    "     or a --wave window in which the core was never clocked\n"
    "  2  bad input: scenario, option, ELF, image, calibration or replay file, unwritable --out\n"
    "     (the message names file and line)\n"
    "  3  run error: unexpected firmware trap, fatal bus error, time limit reached, an output that\n"
    "     cannot be written, SIGINT/SIGTERM (report marked interrupted)\n";

namespace {

const char* const kDdr2TraceExitCodes =
    "Exit codes:\n"
    "  0  the trace ran\n"
    "  2  bad input: trace line, --set key or value, trace file\n"
    "  3  an output (--json, --commands, --accesses) cannot be written\n";

// Subcommand path ("ddr2 trace") and its list.
const std::pair<const char*, const char*> kLists[] = {
    {"run", kRunExitCodes},
    {"replay",
     "Exit codes:\n"
     "  0  the replay ran and all expectations hold\n"
     "  1  an expectation failed\n"
     "  2  bad input: source, scenario, --set, image, calibration file, unwritable --out\n"
     "  3  an output (report.json, CSV, overlays) cannot be written\n"},
    {"check",
     "Exit codes:\n"
     "  0  every file is a scenario `run` would start\n"
     "  2  at least one is not (each message names file, line and column)\n"},
    {"list",
     "Exit codes:\n"
     "  0  listed\n"
     "  2  unknown model (the message lists the models)\n"},
    {"ddr2", kDdr2TraceExitCodes},
    {"ddr2 trace", kDdr2TraceExitCodes},
    {"calibrate",
     "Exit codes:\n"
     "  0  the calibration file is written\n"
     "  2  bad input: folder, options, too few usable pairs, an output that cannot be written\n"},
    {"test",
     "Exit codes:\n"
     "  0  every scenario passed (its run exited 0)\n"
     "  1  at least one did not: an expectation failed (run exit 1), or its run reported bad input\n"
     "     (2), a run error (3), a time-out or a crash; each line says which\n"
     "  2  bad input to `test` itself: a missing path, no scenario found, two scenarios with one name,\n"
     "     a bad option, an unwritable --junit file\n"
     "  3  the --junit file cannot be written after the runs\n"},
    {"diff",
     "Exit codes:\n"
     "  0  no metric moves by more than --tolerance\n"
     "  1  at least one does (or is in one report only, or is a text or flag that changed)\n"
     "  2  bad input: a file that cannot be read, is not JSON (FILE:LINE:COL) or is not a report;\n"
     "     a bad --tolerance\n"},
    {"new-firmware",
     "Exit codes:\n"
     "  0  the skeleton is written\n"
     "  2  bad input: a NAME that is not a C identifier or is a build word, a file that exists (never\n"
     "     overwritten), no source tree for an in-tree program\n"
     "  3  a file cannot be written (the message says why)\n"},
};

}  // namespace

void describe_exit_codes(CLI::App& app) {
    app.footer(app.get_footer() + "Each subcommand's --help lists the codes it returns.\n");
    for (const auto& [path, text] : kLists) {
        CLI::App* command = &app;
        const std::string spec = path;
        std::size_t start = 0;
        while (command && start <= spec.size()) {
            const std::size_t space = spec.find(' ', start);
            const std::string name = spec.substr(start, space == std::string::npos ? std::string::npos : space - start);
            CLI::App* next = nullptr;
            for (CLI::App* sub : command->get_subcommands([](const CLI::App*) { return true; }))
                if (sub->get_name() == name) next = sub;
            command = next;
            if (space == std::string::npos) break;
            start = space + 1;
        }
        if (command) command->footer(text);
    }
}

}  // namespace rvp::cli
