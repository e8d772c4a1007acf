// `robot-vp diff A B`: what differs between two runs' report.json (of `run` or `replay`): the
// configuration keys (and seed, firmware, time limit), the verdict, and the metrics, each with its
// relative change, grouped by model. The host section (wall time, speed, the command line) is left
// out: it differs between any two runs.
#pragma once

#include <string>

namespace CLI {
class App;
}

namespace rvp::cli {

struct DiffOptions {
    std::string a, b;       // report.json files, or run folders holding one
    std::string tolerance;  // relative: "0.01" or "1%"; empty: 0 (any change counts)
    bool all = false;       // every differing metric, not the largest few of each model
};

// Registers `diff` on `app`; returns the subcommand (true when the user chose it).
CLI::App* add_diff_command(CLI::App& app, DiffOptions& options);
// Exit code: 0 when no metric moves by more than the tolerance, 1 when one does, 2 for bad input.
int diff_reports(const DiffOptions& options);

}  // namespace rvp::cli
