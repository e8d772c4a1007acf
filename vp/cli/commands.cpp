#include "vp/cli/commands.h"

#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>

#include <fmt/format.h>

#include "core/input_error.h"
#include "core/log.h"
#include "core/output_file.h"
#include "rtl/stereo/ref/stereo_keys.h"
#include "vp/cli/run_folder.h"
#include "vp/platform/soc.h"
#include "vp/report/run_report.h"
#include "vp/run/run_estimate.h"
#include "vp/run/session.h"
#include "vp/scenario/scenario.h"
#include "vp/slam/slam_link.h"

#ifndef RVP_DEFAULT_FIRMWARE_DIR
#define RVP_DEFAULT_FIRMWARE_DIR "firmware"
#endif

namespace rvp::cli {

namespace fs = std::filesystem;

std::string firmware_dir() {
    if (const char* dir = std::getenv("ROBOT_VP_FIRMWARE_DIR")) return dir;
    return RVP_DEFAULT_FIRMWARE_DIR;
}

namespace {

// Every key robot-vp knows: the SoC's models and the reference pipeline's stages.
config::Registry platform_registry() {
    config::Registry registry;
    Soc::declare(registry);
    registry.add(stereo::stereo_config_spec());
    registry.add(slam::slam_config_spec());
    return registry;
}

void print_error(const std::string& message) { std::fprintf(stderr, "robot-vp: error: %s\n", message.c_str()); }

// A report's warnings on stderr: the first few in full, then how many more report.json lists.
void print_warnings(const nlohmann::ordered_json& warnings) {
    constexpr std::size_t kShown = 10;
    std::fflush(stdout);  // after the summary line it follows
    for (std::size_t i = 0; i < warnings.size() && i < kShown; ++i)
        std::fprintf(stderr, "robot-vp: warning: %s\n", warnings[i].get<std::string>().c_str());
    if (warnings.size() > kShown)
        std::fprintf(stderr, "robot-vp: warning: ... and %zu more (report.json \"warnings\")\n",
                     warnings.size() - kShown);
}

constexpr const char* kWaveForms =
    "harris, harris:N, harris:N..M (runs of the core, from 0), harris:T1..T2 "
    "(simulated time with a unit, e.g. 10ms..12.5ms)";

// `--wave harris[:from..to]`. Bounds without a unit count the core's runs, with one they are times.
HarrisCore::WaveWindow parse_wave(const std::string& spec) {
    const std::size_t colon = spec.find(':');
    const std::string core = spec.substr(0, colon);
    if (core != "harris")
        throw InputError("--wave '" + spec + "': '" + core +
                         "' has no waveform build; the core with one is harris (allowed: " + kWaveForms + ")");
    HarrisCore::WaveWindow window;
    if (colon == std::string::npos) return window;
    const std::string range = spec.substr(colon + 1);
    const std::size_t dots = range.find("..");
    const std::string a = range.substr(0, dots), b = dots == std::string::npos ? a : range.substr(dots + 2);
    const auto is_count = [](const std::string& t) {
        return !t.empty() && t.find_first_not_of("0123456789") == std::string::npos;
    };
    const auto bad = [&](const std::string& why) {
        return InputError("--wave '" + spec + "': " + why + " (allowed: " + kWaveForms + ")");
    };
    if (is_count(a) && is_count(b)) {
        try {
            window.first = std::stoull(a);
            window.last = std::stoull(b);
        } catch (const std::out_of_range&) {
            throw bad("run number '" + range + "' is too large (at most 18446744073709551615)");
        }
    } else {
        window.by_run = false;
        try {
            const std::int64_t from = config::parse_time_ps(a), to = config::parse_time_ps(b);
            if (from < 0 || to < 0) throw bad("times must not be negative");
            window.first = static_cast<std::uint64_t>(from);
            window.last = static_cast<std::uint64_t>(to);
        } catch (const std::invalid_argument&) {
            throw bad("'" + range + "' is neither a run range nor a time range");
        } catch (const std::out_of_range&) {
            throw bad("time '" + range + "' is out of range");
        }
    }
    if (window.first > window.last) throw bad("the window ends before it starts");
    return window;
}

void show_config(const Scenario& s, const config::Settings& settings) {
    std::printf("# effective configuration of %s (value  # where it came from)\n", s.file.c_str());
    std::printf("name: %s\nseed: %llu\nfirmware: %s\ntime_limit: %s\n", s.name.c_str(),
                static_cast<unsigned long long>(s.seed), s.firmware.c_str(),
                config::format_time_ps(s.time_limit_ps).c_str());
    for (const auto& model : settings.registry().models()) {
        if (model.keys.empty()) continue;
        std::printf("%s:\n", model.name.c_str());
        for (const auto& key : model.keys) {
            const config::Setting& v = settings.at(model.name, key.name);
            const std::string value = config::format_value(key, v.value);
            const bool quote = key.kind == config::Kind::String;
            std::printf("  %s: %s%s%s  # %s\n", key.name.c_str(), quote ? "\"" : "", value.c_str(), quote ? "\"" : "",
                        v.origin.where().c_str());
        }
    }
}

// One progress line on a terminal (stderr), redrawn in place; console output steps around it
// (log::set_progress_line). The ETA is to the time limit at the speed so far ("<=": the firmware
// may end the run sooner).
class Progress {
public:
    Progress(bool enabled, double limit_s) : enabled_(enabled), limit_s_(limit_s) {}
    void show(double simulated_s, double wall_s) {
        if (!enabled_) return;
        const double speed = wall_s > 0 ? simulated_s / wall_s : 0.0;
        // Under 80 columns: a wrapped line could not be redrawn in place.
        const std::string eta = speed > 0 && limit_s_ > simulated_s
                                    ? "  ETA <= " + run::format_duration((limit_s_ - simulated_s) / speed)
                                    : "";
        log::set_progress_line(fmt::format("  simulated {:.3f} s of {:g} s  wall {:.1f} s  speed {:.3g}x{}",
                                           simulated_s, limit_s_, wall_s, speed, eta));
    }
    void clear() {
        if (enabled_) log::set_progress_line("");
    }

private:
    bool enabled_;
    double limit_s_;
};

}  // namespace

int run(const RunOptions& options) {
    const config::Registry registry = platform_registry();
    config::Settings settings(registry);
    Scenario scenario;
    try {
        scenario = load_scenario(options.file, settings, options.sets, firmware_dir());
    } catch (const InputError& e) {
        print_error(e.what());
        return BadInput;
    }
    if (scenario.scene && !options.quiet)
        for (const auto& refit : scenario.scene->rig.refits) std::printf("robot-vp: %s\n", refit.describe().c_str());
    try {
        if (!options.seed.empty()) scenario.seed = parse_seed(options.seed, config::Origin{"--seed", 0, 0});
    } catch (const InputError& e) {
        print_error(e.what());
        return BadInput;
    }
    if (scenario.firmware.empty()) {
        print_error(scenario.file +
                    ":1:1: missing required key 'firmware' (robot-vp run needs a firmware; "
                    "robot-vp replay runs the reference pipeline without one)");
        return BadInput;
    }
    std::optional<trace::Level> trace_level = trace::parse_level(options.trace_level);
    if (!trace_level) {
        print_error("--trace-level '" + options.trace_level +
                    "' is not a trace level; allowed: " + trace::kLevelChoices);
        return BadInput;
    }
    run::Options session_options;
    try {
        if (!options.wave.empty()) session_options.wave = parse_wave(options.wave);
    } catch (const InputError& e) {
        print_error(e.what());
        return BadInput;
    }
    if (options.show_config) {
        show_config(scenario, settings);
        return Pass;
    }
    session_options.trace_file = options.trace_file;
    session_options.trace_level = *trace_level;
    session_options.wave_spec = options.wave;
    // Said before a long run starts (RTL cores on a long scenario, a waveform or a detailed trace).
    const run::RunEstimate estimate = run::estimate_run(scenario, settings, session_options);
    if (options.estimate) {
        std::printf("robot-vp: %s: %s\n", scenario.name.c_str(), estimate.describe().c_str());
        return Pass;
    }
    if (!options.quiet && estimate.worth_saying())
        std::fprintf(stderr, "robot-vp: %s: %s\n", scenario.name.c_str(), estimate.describe().c_str());
    session_options.out_dir =
        options.out_dir.empty() ? default_run_folder(scenario, settings, !options.sets.empty() || !options.seed.empty())
                                : fs::path(options.out_dir);
    // Before the run, so a folder that cannot take the report costs no simulation.
    if (const std::string problem = output_directory_problem(session_options.out_dir.string()); !problem.empty()) {
        print_error((options.out_dir.empty() ? "output folder " : "--out ") + session_options.out_dir.string() +
                    ": cannot write the run's files there: " + problem);
        return BadInput;
    }
    // From here on the run writes a report, also when it is interrupted.
    run::stop_on_signals();
    // A report left from an earlier run must not pass for this run's should this one die.
    for (const char* stale : {"report.json", "report.html"}) {
        std::error_code ignored;
        fs::remove(session_options.out_dir / stale, ignored);
    }
    // An environment switch nobody can see must not mean "off" by mistake: only 0, 1 or unset.
    const char* env_check = std::getenv("RVP_TLM_CHECK");
    if (env_check && *env_check && std::string(env_check) != "0" && std::string(env_check) != "1") {
        print_error(std::string("environment variable RVP_TLM_CHECK is '") + env_check +
                    "'; allowed values: 0 (off), 1 (TLM-2.0 checkers on every binding)");
        return BadInput;
    }
    session_options.tlm_check = options.tlm_check || (env_check && std::string(env_check) == "1");
    // --quiet: the verdict line and the failing expectations only (and errors); the report keeps the rest.
    if (options.quiet) {
        log::set_level(log::Level::Error);
        log::set_console(false);
    }

    std::unique_ptr<run::Session> session;
    try {
        session = std::make_unique<run::Session>(settings, scenario, session_options);
    } catch (const InputError& e) {
        print_error(e.what());
        return BadInput;
    }
    if (options.gdb_port > 0) {
        try {
            session->attach_debugger(options.gdb_port);
        } catch (const std::exception& e) {
            print_error(std::string("gdb: ") + e.what());
            return BadInput;
        }
    }

    const bool on_terminal = !options.quiet && isatty(STDERR_FILENO);
    Progress progress(on_terminal, static_cast<double>(scenario.time_limit_ps) * 1e-12);
    session->run(on_terminal, [&progress](double simulated_s, double wall_s) { progress.show(simulated_s, wall_s); });
    progress.clear();

    report::RunRecord record;
    try {
        record = session->finish();
    } catch (const InputError& e) {
        print_error(e.what());
        return BadInput;
    } catch (const OutputError& e) {
        print_error(e.what());
        return SimulationError;
    }
    const report::Verdict verdict = report::verdict_of(record);
    int code = verdict == report::Verdict::Error || verdict == report::Verdict::Interrupted ? SimulationError
               : verdict == report::Verdict::Fail                                           ? ExpectationFailed
                                                                                            : Pass;
    // A waveform asked for and not written is a failed run, not a silent empty file.
    const bool empty_wave = record.wave && record.wave->clock_edges == 0;
    if (empty_wave && code == Pass) code = ExpectationFailed;
    try {
        nlohmann::ordered_json report = report::run_report(scenario, settings, record, code);
        // In the host section: it differs between runs of the same scenario and seed, as wall time does.
        std::error_code no_cwd;
        report["host"]["command_line"] = {{"argv", options.command_line}, {"cwd", fs::current_path(no_cwd).string()}};
        report::write_run_report(session->out_dir(), report);
    } catch (const OutputError& e) {
        print_error(e.what());
        return SimulationError;
    }

    std::fflush(stdout);
    std::fputs(
        report::run_summary(scenario, record, (session->out_dir() / "report.json").string(), options.quiet).c_str(),
        stdout);
    std::fflush(stdout);
    if (empty_wave) print_error(record.warnings.back());
    return code;
}

int replay(const replay::Options& options) {
    const config::Registry registry = platform_registry();
    try {
        const replay::Result r = replay::run(options, registry);
        std::fputs(replay::summary(r).c_str(), stdout);
        print_warnings(r.report["warnings"]);
        return r.failed_expectations ? ExpectationFailed : Pass;
    } catch (const InputError& e) {
        print_error(e.what());
    } catch (const OutputError& e) {
        print_error(e.what());
        return SimulationError;
    }
    return BadInput;
}

namespace {

// `check` builds what `run` builds before simulating, but opens no pseudo-terminal or port and
// writes no record: those belong to a run. A replay file is still read.
void without_host_endpoints(config::Settings& settings) {
    const config::Origin origin{"check", 0, 0};
    const std::string mode = settings.section("xbee_host").string("mode");
    bool live = mode == "pty" || mode == "tcp" || (mode == "auto" && settings.section("xbee_host").boolean("enable"));
    if (!settings.section("xbee_host").string("record").empty()) {
        settings.set("xbee_host", "record", "", origin);
        if (mode == "file" && settings.section("xbee_host").string("replay").empty()) live = true;
    }
    if (live) settings.set("xbee_host", "mode", "none", origin);
}

// One file: 0 when `run` would start it, else 2 with the reason printed.
int check_file(const config::Registry& registry, const std::string& file) {
    config::Settings settings(registry);
    try {
        const Scenario s = load_scenario(file, settings, {}, firmware_dir());
        // The SoC with its images and worlds, the ELF, the firmware links' parameters: `check`
        // passes nothing `run` refuses. A scenario without firmware is one for `replay`.
        if (!s.firmware.empty()) {
            without_host_endpoints(settings);
            const run::Session session(settings, s, run::Options{});
            check_expectations(s.expect, session.metric_catalogue());
        }
        std::printf("%s: ok (%s, %zu expectations)\n", file.c_str(), s.name.c_str(), s.expect.size());
        if (s.scene)
            for (const auto& refit : s.scene->rig.refits) std::printf("  %s\n", refit.describe().c_str());
        return Pass;
    } catch (const InputError& e) {
        print_error(e.what());
    }
    return BadInput;
}

}  // namespace

int check(const std::vector<std::string>& files) {
    const config::Registry registry = platform_registry();
    int bad = 0;
    for (const auto& f : files) {
        // Each SoC in a process of its own: SystemC keeps a module's processes and names until the
        // process ends, so a second SoC in the same one would collide with the first.
        std::fflush(stdout);
        std::fflush(stderr);
        const pid_t child = ::fork();
        if (child == 0) {
            const int code = check_file(registry, f);
            std::fflush(stdout);
            std::fflush(stderr);
            ::_exit(code);
        }
        int status = 0;
        if (child < 0 || ::waitpid(child, &status, 0) != child) {
            print_error(f + ": cannot check: " + std::strerror(errno));
            ++bad;
        } else if (!WIFEXITED(status) || WEXITSTATUS(status) != Pass) {
            if (WIFSIGNALED(status))
                print_error(f + ": checking it ended with signal " + std::to_string(WTERMSIG(status)) +
                            " (a robot-vp bug; please report it)");
            ++bad;
        }
    }
    return bad ? BadInput : Pass;
}

int list_metrics() {
    const config::Registry registry = platform_registry();
    const config::Settings settings(registry);
    const MetricCatalogue catalogue = run::platform_metric_catalogue(settings);
    std::printf(
        "# The metrics of a run's report (report.json \"metrics\"), as expectations name them. Units by\n"
        "# name: _s seconds, _hz hertz, _bytes bytes (an expected value may use any unit of those); other\n"
        "# metrics are counts or carry their unit in their name (_ns, _mm), compared as plain numbers.\n"
        "# .N: a list, indexed from 0. Sections marked * are written after the run; any name within them is "
        "accepted.\n");
    for (const std::string& name : metric_names(catalogue)) {
        const Expectation::Unit unit = metric_unit(name);
        std::printf("%s%s\n", name.c_str(),
                    unit == Expectation::Unit::Time        ? "  [s]"
                    : unit == Expectation::Unit::Frequency ? "  [Hz]"
                    : unit == Expectation::Unit::Size      ? "  [bytes]"
                                                           : "");
    }
    for (const std::string& section : catalogue.open) std::printf("%s.*\n", section.c_str());
    return Pass;
}

int list(const std::string& model) {
    const config::Registry registry = platform_registry();
    if (!model.empty() && !registry.model(model)) {
        std::string allowed;
        for (const auto& n : config::nearest(model, registry.model_names()))
            allowed += (allowed.empty() ? "" : ", ") + n;
        print_error("unknown model '" + model + "'; allowed: " + allowed);
        return BadInput;
    }
    for (const auto& m : registry.models()) {
        if (!model.empty() && m.name != model) continue;
        std::printf("%s: %s\n", m.name.c_str(), m.doc.c_str());
        for (const auto& k : m.keys) {
            std::string range;
            if (k.kind == config::Kind::Choice) {
                for (const auto& c : k.choices) range += (range.empty() ? "" : " | ") + c;
            } else if (!k.min_text.empty() || !k.max_text.empty()) {
                range =
                    (k.min_text.empty() ? "-inf" : k.min_text) + " .. " + (k.max_text.empty() ? "+inf" : k.max_text);
            }
            std::printf("  %s.%s  %s%s%s  default %s%s\n      %s\n", m.name.c_str(), k.name.c_str(),
                        config::kind_name(k.kind), *config::unit_hint(k.kind) ? " [" : "",
                        *config::unit_hint(k.kind) ? (std::string(config::unit_hint(k.kind)) + "]").c_str() : "",
                        k.required ? "(required)" : ("'" + k.default_text + "'").c_str(),
                        range.empty() ? "" : ("  range " + range).c_str(), k.doc.c_str());
        }
    }
    return Pass;
}

}  // namespace rvp::cli
