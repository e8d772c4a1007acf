// How long a run will take and how much it will write, said before it starts: from the scenario's
// simulated time (its time limit) and the speeds measured on this project, which live in one table
// in run_estimate.cpp with the commit they were measured on (vp/run/README.md).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/config.h"
#include "vp/run/session.h"
#include "vp/scenario/scenario.h"

namespace rvp::run {

struct RunEstimate {
    double simulated_s = 0;  // the scenario's time limit: the firmware may end the run sooner
    double cpu_s = 0;        // host CPU seconds, = wall seconds on an unloaded core
    std::uint64_t trace_bytes = 0, wave_bytes = 0;
    std::string basis;                // which measured row the figures come from
    std::vector<std::string> causes;  // what makes it long: "RTL Harris", "a transaction-level trace", ...

    // Worth saying before the run: at least kLongRunS of CPU time or kLargeOutputBytes of output.
    static constexpr double kLongRunS = 30;
    static constexpr std::uint64_t kLargeOutputBytes = 100'000'000;
    bool worth_saying() const { return cpu_s >= kLongRunS || trace_bytes + wave_bytes >= kLargeOutputBytes; }
    // "this run will take about 5 min on an unloaded core (RTL Harris and RTL EKF over 56 s
    // simulated) and write about 4.2 GB (harris.fst 4.2 GB)".
    std::string describe() const;
};

// The estimate for `scenario` run with `settings` (harris.model, ekf.model) and `options` (trace
// level, waveform window).
RunEstimate estimate_run(const Scenario& scenario, const config::Settings& settings, const Options& options);

// "1 min 05 s", "12 s", "2 h 03 min"; "1.2 GB", "340 MB", "12 kB".
std::string format_duration(double seconds);
std::string format_bytes(double bytes);

}  // namespace rvp::run
