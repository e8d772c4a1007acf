// `robot-vp test [FILE|DIR]...`: runs many scenarios, each as a child `robot-vp run` (SystemC
// elaborates one platform per process), up to -j at once; one line per scenario, a summary, and
// optionally JUnit XML (--junit) and TAP 13 (--tap) for CI.
//
// A DIR is searched recursively for *.yaml and *.yml files; of those, a file whose top level is a
// mapping with a `firmware` key is a scenario. World files and replay scenarios (no `firmware`) are
// skipped and listed as such; a file that cannot be read or is not YAML is an error, not a skip, so
// a broken scenario never goes unnoticed. A FILE named on the command line is always run.
#pragma once

#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace rvp::cli {

struct TestOptions {
    std::vector<std::string> paths;
    int jobs = 1;
    std::vector<std::string> sets;  // passed to every run
    bool tlm_check = false;         // passed to every run
    double timeout_s = 0;           // wall seconds a run may take (0: no limit)
    std::string junit;              // JUnit XML file; empty: none
    bool tap = false;               // TAP 13 on stdout (the per-scenario lines go to stderr)
};

// Registers `test` on `app`; returns the subcommand (true when the user chose it).
CLI::App* add_test_command(CLI::App& app, TestOptions& options);
// Exit code: 0 when every scenario passed, 1 when one did not, 2 for bad input to `test` itself,
// 3 when the JUnit file cannot be written.
int run_tests(const TestOptions& options);

}  // namespace rvp::cli
