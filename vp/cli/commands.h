// The robot-vp subcommands; each returns the process exit code (see --help).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "vp/replay/replay.h"

namespace rvp::cli {

enum ExitCode { Pass = 0, ExpectationFailed = 1, BadInput = 2, SimulationError = 3 };

struct RunOptions {
    std::string file;
    std::vector<std::string> sets;
    std::string seed;  // --seed as given; empty: the scenario's seed
    std::string out_dir;
    int gdb_port = 0;  // 0: no debugger
    bool quiet = false;
    bool show_config = false;
    bool estimate = false;              // print how long the run would take and what it would write, then exit
    std::string trace_file;             // empty: no timeline trace
    std::string trace_level = "frame";  // frame | transaction | command
    std::string wave;                   // "harris[:from..to]"; empty: no waveform
    bool tlm_check = false;             // TLM-2.0 protocol checkers on every binding (also RVP_TLM_CHECK=1)
    // argv as given, kept in report.json ("command_line")
    std::vector<std::string> command_line;
};

int run(const RunOptions& options);
int replay(const replay::Options& options);
int check(const std::vector<std::string>& files);
int list(const std::string& model);
// The metric catalogue: every metric a run's report holds, with its unit.
int list_metrics();

// Where program names in `firmware:` are looked up after the scenario's folder (NAME.elf, build/NAME.elf):
// $ROBOT_VP_FIRMWARE_DIR, else the build tree's.
std::string firmware_dir();

}  // namespace rvp::cli
