#include "vp/run/run_estimate.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include <fmt/format.h>

namespace rvp::run {

namespace {

// Measured speeds: the one place they live (vp/run/README.md says how they were measured). Host CPU
// seconds (user + sys, /usr/bin/time) of `robot-vp run --quiet` at commit 18f4ef3 on the project's
// 2-core build machine, which was shared with other builds: CPU time, not wall time, is the figure
// that does not depend on the load. Per simulated second of the scenario's kind of firmware.
constexpr const char* kMeasuredAt = "18f4ef3";

struct CoreSpeed {
    const char* firmware;  // the scenario's firmware (its file name without extension)
    const char* scenario;  // what was run
    double startup_s;      // CPU s before simulated time advances (the SoC, the world, the firmware)
    // CPU s per simulated s after that, for harris.model x ekf.model (tlm x tlm, rtl x tlm, ...).
    double tlm_tlm, rtl_tlm, tlm_rtl, rtl_rtl;
    double harris_runs_per_s;  // the firmware's Harris runs per simulated second
};
constexpr CoreSpeed kCoreSpeeds[] = {
    // door_approach for 3 s (3 keyframes, 6 Harris runs, the EKF on each keyframe), start-up from
    // a 1 ms run: (2.95 - 0.92) / 3, (3.95 - 0.92) / 3, (3.10 - 0.92) / 3, (4.18 - 0.92) / 3.
    {"slam", "door_approach.yaml --set time_limit=3s", 0.92, 0.68, 1.01, 0.73, 1.09, 2.0},
    // corner_budget to its exit (0.220 s simulated, 6 Harris runs, no EKF): (1.72 - 0.88) / 0.220,
    // (2.64 - 0.88) / 0.220.
    {"corner_budget", "corner_budget.yaml", 0.88, 3.8, 8.0, 3.8, 8.0, 27.3},
};
const CoreSpeed& slam_speed() { return kCoreSpeeds[0]; }

// A trace's bytes per simulated second and its CPU time per simulated second over the run without
// it (frame level is small and within noise: not listed). door_approach with TLM cores: 0.5 s at
// transaction level (72.6 MB, 1.67 s CPU against 1.57 s untraced), 0.2 s at command level
// (139 MB, 1.90 s against 1.32 s).
struct TraceSpeed {
    trace::Level level;
    double bytes_per_s, cpu_factor;
};
constexpr TraceSpeed kTraceSpeeds[] = {
    {trace::Level::Transaction, 145e6, 1.15},
    {trace::Level::Command, 695e6, 2.45},
};

// The Harris waveform: FST bytes and CPU seconds per Harris run of a 640 x 480 frame
// (corner_budget --wave harris:0, one run dumped: 259 MB, 43.3 s CPU against 2.64 s without).
constexpr double kWaveBytesPerRun = 259e6, kWaveCpuPerRun = 40.6;

double cpu_per_simulated_s(const CoreSpeed& row, bool harris_rtl, bool ekf_rtl) {
    if (harris_rtl) return ekf_rtl ? row.rtl_rtl : row.rtl_tlm;
    return ekf_rtl ? row.tlm_rtl : row.tlm_tlm;
}

}  // namespace

std::string format_duration(double seconds) {
    const long s = std::lround(std::max(0.0, seconds));
    if (seconds < 10) return fmt::format("{:.1f} s", std::max(0.0, seconds));
    if (s < 60) return fmt::format("{} s", s);
    if (s < 3600) return fmt::format("{} min {:02} s", s / 60, s % 60);
    return fmt::format("{} h {:02} min", s / 3600, (s % 3600) / 60);
}

std::string format_bytes(double bytes) {
    if (bytes >= 1e9) return fmt::format("{:.1f} GB", bytes / 1e9);
    if (bytes >= 1e6) return fmt::format("{:.0f} MB", bytes / 1e6);
    return fmt::format("{:.0f} kB", bytes / 1e3);
}

RunEstimate estimate_run(const Scenario& scenario, const config::Settings& settings, const Options& options) {
    RunEstimate e;
    e.simulated_s = static_cast<double>(scenario.time_limit_ps) * 1e-12;
    const std::string firmware = std::filesystem::path(scenario.firmware).stem().string();
    const CoreSpeed* row = &slam_speed();  // another firmware: as the SLAM firmware, the slowest measured
    for (const CoreSpeed& r : kCoreSpeeds)
        if (firmware == r.firmware) row = &r;
    const bool harris_rtl = settings.section("harris").string("model") == "rtl";
    const bool ekf_rtl = settings.section("ekf").string("model") == "rtl";
    // Named when they cost time here (corner_budget's firmware never starts the EKF).
    if (harris_rtl && row->rtl_tlm != row->tlm_tlm) e.causes.emplace_back("RTL Harris");
    if (ekf_rtl && row->tlm_rtl != row->tlm_tlm) e.causes.emplace_back("RTL EKF");
    double per_simulated_s = cpu_per_simulated_s(*row, harris_rtl, ekf_rtl);
    e.basis = fmt::format("{} ({} at {})", row->scenario,
                          row->firmware == firmware ? "this firmware" : "the SLAM firmware", kMeasuredAt);

    if (!options.trace_file.empty())
        for (const TraceSpeed& t : kTraceSpeeds)
            if (t.level == options.trace_level) {
                e.trace_bytes = static_cast<std::uint64_t>(t.bytes_per_s * e.simulated_s);
                per_simulated_s *= t.cpu_factor;
                e.causes.push_back(std::string("a ") + trace::level_name(t.level) + "-level trace");
            }

    e.cpu_s = row->startup_s + e.simulated_s * per_simulated_s;
    if (options.wave) {
        const HarrisCore::WaveWindow& w = *options.wave;
        const double all_runs = row->harris_runs_per_s * e.simulated_s;
        double runs = all_runs;
        if (w.by_run && w.last != UINT64_MAX) {
            runs = std::clamp(std::min(static_cast<double>(w.last) + 1.0, all_runs) - static_cast<double>(w.first), 0.0,
                              all_runs);
        } else if (!w.by_run) {
            const double window_s = (std::min(static_cast<double>(w.last) * 1e-12, e.simulated_s) -
                                     std::min(static_cast<double>(w.first) * 1e-12, e.simulated_s));
            runs = std::max(0.0, window_s) * row->harris_runs_per_s;
        } else {
            e.causes.emplace_back("--wave without a window");
        }
        e.wave_bytes = static_cast<std::uint64_t>(runs * kWaveBytesPerRun);
        e.cpu_s += runs * kWaveCpuPerRun;
    }
    return e;
}

std::string RunEstimate::describe() const {
    std::string why;
    for (std::size_t i = 0; i < causes.size(); ++i)
        why += (i == 0 ? "" : i + 1 == causes.size() ? " and " : ", ") + causes[i];
    std::string text = fmt::format(
        "this run will take about {} of CPU time (= wall time on an unloaded core; "
        "{}{:g} s simulated at most)",
        format_duration(cpu_s), why.empty() ? "" : why + " over ", simulated_s);
    if (trace_bytes + wave_bytes > 0) {
        std::string files;
        if (trace_bytes) files += "trace " + format_bytes(static_cast<double>(trace_bytes));
        if (wave_bytes)
            files +=
                std::string(files.empty() ? "" : ", ") + "harris.fst " + format_bytes(static_cast<double>(wave_bytes));
        text +=
            fmt::format(" and write about {} ({})", format_bytes(static_cast<double>(trace_bytes + wave_bytes)), files);
    }
    return text + "; measured speeds: " + basis;
}

}  // namespace rvp::run
