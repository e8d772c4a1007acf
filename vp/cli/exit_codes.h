// The exit codes each subcommand returns, as the footer of its --help (`robot-vp run --help`).
#pragma once

namespace CLI {
class App;
}

namespace rvp::cli {

// The top-level list: what `run` returns, the codes every other subcommand shares the meaning of.
extern const char* const kRunExitCodes;

// Sets the footer of every subcommand of `app` it knows (run, replay, check, list, ddr2 trace,
// calibrate, test, diff) to that subcommand's own list; others keep theirs.
void describe_exit_codes(CLI::App& app);

}  // namespace rvp::cli
