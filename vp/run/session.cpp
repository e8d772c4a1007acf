#include "vp/run/session.h"

#include <chrono>
#include <csignal>
#include <cstdio>
#include <system_error>

#include <fmt/format.h>
#include <systemc>

#include "core/input_file.h"
#include "core/log.h"
#include "vp/cli/trace_attach.h"
#include "vp/host_bridge/xbee_firmware_link.h"
#include "vp/run/gdb_monitor.h"
#include "vp/run/source_line.h"
#include "vp/slam/slam_link.h"

namespace rvp::run {

namespace fs = std::filesystem;

namespace {

// Why harris.fst is empty, with the runs' times so the next window can be chosen.
std::string empty_wave_message(const std::string& spec, const std::vector<HarrisRun>& runs) {
    std::string where = "the core did not run at all";
    if (!runs.empty()) {
        const auto ms = [](const sc_core::sc_time& t) { return fmt::format("{:.3f} ms", t.to_seconds() * 1e3); };
        where = fmt::format("the core ran {} time{} (runs 0 to {}), from {} (run 0 starts) to {} (run {} ends)",
                            runs.size(), runs.size() == 1 ? "" : "s", runs.size() - 1, ms(runs.front().start),
                            ms(runs.back().done), runs.size() - 1);
    }
    return "--wave " + spec + ": the Harris core was never clocked in that window, so harris.fst holds no cycle; " +
           where;
}

// "main+0x1c": the ELF symbol whose bytes hold `pc` (a sized function or object), else the nearest
// label at or below it; "" when the ELF has no symbols there.
std::string symbol_at(const ElfSymbolTable& symbols, std::uint32_t pc) {
    const std::pair<const std::string, ElfSymbol>* best = nullptr;
    for (const auto& entry : symbols.all()) {
        const ElfSymbol& s = entry.second;
        if (s.address > pc) continue;
        const bool inside = s.size > 0 && pc - s.address < s.size;
        const bool best_inside = best && best->second.size > 0 && pc - best->second.address < best->second.size;
        if (!best || (inside && !best_inside) || (inside == best_inside && s.address > best->second.address))
            best = &entry;
    }
    if (!best) return "";
    const std::uint32_t offset = pc - best->second.address;
    char text[24];
    std::snprintf(text, sizeof text, "+0x%x", offset);
    return best->first + (offset ? text : "");
}

// The report's `run` section: how the run ended (the trap's details are added apart).
nlohmann::ordered_json run_section(StopKind stop, std::int32_t exit_code, double simulated_s,
                                   const std::string& message) {
    return {{"stop", stop_kind_name(stop)},
            {"exit_code",
             stop == StopKind::FirmwareExit ? nlohmann::ordered_json(exit_code) : nlohmann::ordered_json(nullptr)},
            {"simulated_time_s", simulated_s},
            {"message", message},
            {"warnings", log::warning_counts()}};
}

// `elf`: the firmware's bytes, for the source line of the trap's pc ("" when unknown).
nlohmann::ordered_json trap_json(const TrapInfo& trap, const Soc& soc, const std::string& elf) {
    char hex[3][16];
    std::snprintf(hex[0], sizeof hex[0], "0x%08x", trap.mcause);
    std::snprintf(hex[1], sizeof hex[1], "0x%08x", trap.mtval);
    std::snprintf(hex[2], sizeof hex[2], "0x%08x", trap.pc);
    return {{"mcause", trap.mcause},
            {"cause", trap_cause_name(trap.mcause)},
            {"mtval", trap.mtval},
            {"pc", trap.pc},
            {"hex", {{"mcause", hex[0]}, {"mtval", hex[1]}, {"pc", hex[2]}}},
            {"symbol", symbol_at(soc.firmware_symbols(), trap.pc)},
            {"source", elf.empty() ? std::string() : source_line_at(elf, trap.pc)},
            {"report", soc.cpu.trap_report()}};
}

// The signal that asked the run to stop (0: none). A handler may only set a flag; the watch below
// turns it into a stop of the run.
volatile std::sig_atomic_t g_stop_signal = 0;

extern "C" void request_stop(int signal) {
    g_stop_signal = signal;
    // A second Ctrl-C ends the process at once, should the run not reach its next check.
    std::signal(signal, SIG_DFL);
}

}  // namespace

// Looks at the flag every kPeriod of simulated time, a few CPU quanta: the simulation stops within
// one period (wall time: the time the platform takes to simulate it) and the report is written.
// It only reads the flag, so it changes nothing the models do.
class InterruptWatch : public sc_core::sc_module {
public:
    SC_HAS_PROCESS(InterruptWatch);
    InterruptWatch(sc_core::sc_module_name name, RunControl& control) : sc_module(name), control_(control) {
        SC_METHOD(look);
    }

private:
    static constexpr double kPeriodUs = 10;
    void look() {
        if (const int signal = g_stop_signal) {
            control_.fail(StopKind::Interrupted,
                          std::string("interrupted by ") + (signal == SIGINT ? "SIGINT" : "SIGTERM"));
            return;
        }
        next_trigger(kPeriodUs, sc_core::SC_US);
    }
    RunControl& control_;
};

void stop_on_signals() {
    std::signal(SIGINT, request_stop);
    std::signal(SIGTERM, request_stop);
}

FirmwareLinkRegistry builtin_firmware_links() {
    FirmwareLinkRegistry links;
    slam::register_firmware_link(links);
    register_xbee_firmware_link(links);
    return links;
}

Session::Session(const config::Settings& settings, const Scenario& scenario, Options options,
                 const FirmwareLinkRegistry& links)
    : settings_(settings), scenario_(scenario), options_(std::move(options)) {
    // Models that write files (the DVI frames) put them next to the report.
    control_.set_output_dir(options_.out_dir.string());
    soc_ = std::make_unique<Soc>("soc", settings_, control_, scenario_.scene, scenario_.seed, options_.tlm_check);
    interrupt_watch_ = std::make_unique<InterruptWatch>("interrupt_watch", control_);
    soc_->load_firmware(scenario_.firmware_path);
    const LinkContext run = context();
    for (auto& link : links.make_all())
        if (link->applies(run)) links_.push_back(std::move(link));
    for (auto& link : links_) link->before_run(run);
    if (options_.wave) {
        std::error_code ignored;
        fs::create_directories(options_.out_dir, ignored);
        soc_->harris.record_wave((options_.out_dir / "harris.fst").string(), *options_.wave);
    }
    if (!options_.trace_file.empty()) {
        // Like the output directory, the trace's directory is made if missing (a failure shows when
        // the file is opened).
        std::error_code ignored;
        const fs::path trace_path(options_.trace_file);
        if (trace_path.has_parent_path()) fs::create_directories(trace_path.parent_path(), ignored);
        tracer_ = std::make_unique<trace::Tracer>(options_.trace_file, options_.trace_level);
        cli::attach_tracer(*soc_, *tracer_);
    }
}

Session::~Session() = default;

LinkContext Session::context() const { return LinkContext{*soc_, settings_, scenario_, options_.out_dir}; }

void Session::attach_debugger(int port) {
    gdb_ = std::make_unique<GdbServer>(port, soc_->cpu);
    add_monitor_commands(*gdb_, *soc_, tracer_.get());
    gdb_->wait_for_client();
    soc_->cpu.attach_debugger(gdb_.get());
}

void Session::run(bool sliced, const Progress& progress) {
    const auto wall_start = std::chrono::steady_clock::now();
    auto wall_seconds = [&] {
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
    };
    const sc_core::sc_time limit = sc_core::sc_time::from_value(static_cast<sc_dt::uint64>(scenario_.time_limit_ps));
    try {
        const sc_core::sc_time slice = limit / 100;
        while (!control_.stopped() && sc_core::sc_time_stamp() < limit) {
            const sc_core::sc_time left = limit - sc_core::sc_time_stamp();
            sc_core::sc_start(sliced && left > slice ? slice : left);
            progress(sc_core::sc_time_stamp().to_seconds(), wall_seconds());
            if (sc_core::sc_get_status() != sc_core::SC_PAUSED) break;
        }
    } catch (const sc_core::sc_report& e) {
        // A model's exception (an output that cannot be written) reaches here wrapped by the kernel as
        // "(E549) uncaught exception: <what>" with the kernel's file and line; the report keeps <what>.
        std::string message = e.get_msg();
        const std::string wrapper = "uncaught exception: ";
        if (message.rfind(wrapper, 0) == 0) message.erase(0, wrapper.size());
        control_.fail(StopKind::Error,
                      message + (e.get_process_name() ? std::string(" (in ") + e.get_process_name() + ")" : ""));
    } catch (const std::exception& e) {
        control_.fail(StopKind::Error, e.what());
    }
    if (!control_.stopped())
        control_.fail(StopKind::TimeLimit,
                      "time limit of " + config::format_time_ps(scenario_.time_limit_ps) + " reached");
    if (gdb_) gdb_->finished(control_.kind() == StopKind::FirmwareExit ? control_.exit_code() : -1);
    wall_s_ = wall_seconds();
}

report::RunRecord Session::finish() {
    report::RunRecord r;
    r.stop = control_.kind();
    r.firmware_exit_code = control_.exit_code();
    r.message = control_.message();
    r.wall_s = wall_s_;
    r.simulated_s = control_.end_time().to_seconds();
    soc_->xbee_host.finish_record();
    if (tracer_) {
        tracer_->finish(control_.end_time());
        r.trace = report::TraceFile{tracer_->path(), tracer_->level(), tracer_->events(), tracer_->bytes()};
    }

    r.metrics = soc_->metrics();
    const CornerLatencyReport corner_latency = soc_->corner_latency();
    if (!soc_->harris.runs().empty()) r.metrics["corner_latency"] = corner_latency.to_json();
    std::error_code ec;
    fs::create_directories(options_.out_dir, ec);
    const LinkContext run = context();
    std::string link_tables;
    for (auto& link : links_) link_tables += link->after_run(run, r.simulated_s, r.metrics);
    // A link's table (the SLAM timeline) says more than the per-frame corner latency.
    r.console_table = !link_tables.empty()             ? link_tables
                      : !corner_latency.frames.empty() ? corner_latency.table()
                                                       : std::string();
    r.metrics["run"] = run_section(r.stop, r.firmware_exit_code, r.simulated_s, r.message);
    if (r.stop == StopKind::Trap) {
        std::string elf;
        try {
            elf = read_input_file(scenario_.firmware_path, input_limit::kElf, "firmware");
        } catch (const InputError&) {
            // Read once already to load it; should it be gone now, the trap report has no source line.
        }
        nlohmann::ordered_json trap = trap_json(control_.trap_info(), *soc_, elf);
        // Where the firmware was, on the run's summary line too.
        const std::string symbol = trap["symbol"], source = trap["source"];
        if (!symbol.empty()) r.message += " in " + symbol;
        if (!source.empty()) r.message += " at " + source;
        r.metrics["run"]["message"] = r.message;
        r.metrics["run"]["trap"] = std::move(trap);
    }
    std::vector<Expectation> expect = scenario_.expect;
    if (r.stop == StopKind::FirmwareExit && !names_exit_code(scenario_))
        expect.push_back(implicit_exit_code_expectation());
    r.end_expected = expects_end(scenario_, r.stop);
    r.expectations = evaluate_all(expect, r.metrics, r.failed_expectations);
    r.warnings = soc_->harris.low_corner_warnings();
    if (options_.wave) {
        r.wave =
            report::WaveFile{(options_.out_dir / "harris.fst").string(), options_.wave_spec, soc_->harris.wave_edges()};
        if (r.wave->clock_edges == 0) r.warnings.push_back(empty_wave_message(options_.wave_spec, soc_->harris.runs()));
    }
    r.host_models = {{"harris", soc_->harris.host_metrics()}, {"ekf", soc_->ekf.host_metrics()}};
    r.tlm_check = soc_->tlm_check();
    return r;
}

namespace {

MetricCatalogue catalogue_of(const Soc& soc, const std::vector<std::unique_ptr<FirmwareLink>>& links) {
    MetricCatalogue catalogue;
    catalogue.names = soc.metrics();
    catalogue.names["run"] = run_section(StopKind::FirmwareExit, 0, 0, "");
    catalogue.names["run"]["trap"] = trap_json(TrapInfo{}, soc, "");
    catalogue.open = {"run.warnings", "corner_latency"};
    for (const auto& link : links)
        for (const std::string& section : link->metric_sections()) catalogue.open.push_back(section);
    return catalogue;
}

}  // namespace

MetricCatalogue Session::metric_catalogue() const { return catalogue_of(*soc_, links_); }

MetricCatalogue platform_metric_catalogue(const config::Settings& settings) {
    RunControl control;
    const Soc soc("soc", settings, control, nullptr, 1, false);
    return catalogue_of(soc, builtin_firmware_links().make_all());
}

}  // namespace rvp::run
