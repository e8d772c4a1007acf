#include "models/simctl/simctl.h"

#include <algorithm>
#include <cstdio>
#include <map>

#include <fmt/format.h>

#include "core/log.h"

namespace rvp {

config::ModelSpec SimCtl::config_spec() {
    using config::Kind;
    return {"simctl",
            "Simulation control device: exit code, putchar console, phase markers",
            {{"echo",
              Kind::Boolean,
              "true",
              "",
              "",
              {},
              "Copy PUTCHAR output to the VP's standard output (it always goes into the report)"}}};
}

const std::vector<RegisterSpec>& SimCtl::register_table() {
#define RVP_REGS_FILE "models/simctl/simctl_regs.def"
    static const std::vector<RegisterSpec> table = {
#include "models/common/register_specs.inc"
    };
#undef RVP_REGS_FILE
    return table;
}

SimCtl::SimCtl(sc_core::sc_module_name name, const config::Section& cfg, RunControl& run)
    : RegisterDevice(name, register_table()), run_(run), echo_(cfg.boolean("echo")) {
    // The writes end the run, print or mark a phase: not for a debugger to trigger.
    registers.on_write(EXIT,
                       [this](std::uint32_t v) { run_.firmware_exit(static_cast<std::int32_t>(v), access_time()); });
    registers.on_write(PUTCHAR, [this](std::uint32_t v) {
        const char c = static_cast<char>(v & 0xFF);
        console_ += c;
        if (echo_ && log::console()) {
            // A line goes out at its newline (stdout is line-buffered on a terminal): the progress
            // line steps aside for it.
            if (c == '\n') log::before_terminal_output();
            std::fputc(c, stdout);
            if (c == '\n') {
                std::fflush(stdout);
                log::after_terminal_output();
            }
        }
    });
    registers.on_write(MARK, [this](std::uint32_t v) {
        marks_.emplace_back(access_time(), v);
        if (tracer_) tracer_->instant(trace_marks_, "MARK", access_time()).arg("phase", v);
        start_phase(access_time(), v ? "phase " + std::to_string(v) : std::string());
    });
    registers.on_write(PHASE, [this](std::uint32_t address) {
        std::string name = address ? phase_name_at(address) : std::string();
        if (tracer_) tracer_->instant(trace_marks_, "PHASE", access_time()).arg("name", name);
        start_phase(access_time(), std::move(name));
    });
    registers.on_read(
        TIME_LO,
        [this] {
            latched_ns_ = now_ns();
            return static_cast<std::uint32_t>(latched_ns_);
        },
        [this] { return static_cast<std::uint32_t>(now_ns()); });
    registers.on_read(
        TIME_HI, [this] { return static_cast<std::uint32_t>(latched_ns_ >> 32); }, RegisterBank::side_effect_free);
}

std::uint64_t SimCtl::now_ns() const { return static_cast<std::uint64_t>(access_time().to_seconds() * 1e9 + 0.5); }

void SimCtl::reset_state() { latched_ns_ = 0; }

void SimCtl::set_tracer(trace::Tracer* tracer) {
    tracer_ = tracer;
    if (!tracer_) return;
    trace_phases_ = tracer_->track("firmware", "phases");
    trace_marks_ = tracer_->track("firmware", "marks");
    tracer_->at_finish([this](const sc_core::sc_time& end) {
        if (phase_open_) tracer_->span(trace_phases_, open_phase_.name, open_phase_.start, end);
    });
}

std::string SimCtl::phase_name_at(std::uint32_t address) {
    // A name that cannot be read is a firmware bug the run survives: the phase is named by its address.
    std::string name;
    const char* problem = "has no NUL within 64 bytes";
    for (std::size_t i = 0; i <= kMaxPhaseName; ++i) {
        char c = 0;
        if (!read_memory || !read_memory(address + i, &c, 1)) {
            problem = "is not in memory";
            break;
        }
        if (c == '\0') {
            if (!name.empty()) return name;
            problem = "is empty";
            break;
        }
        name += c;
    }
    const std::string fallback = fmt::format("phase @0x{:08x}", address);
    log::warning(basename(), fmt::format("PHASE name at 0x{:08x} {}; named \"{}\"", address, problem, fallback));
    return fallback;
}

void SimCtl::start_phase(const sc_core::sc_time& at, std::string name) {
    end_phase(at);
    if (name.empty()) return;
    open_phase_ = {std::move(name), at, at};
    phase_open_ = true;
}

void SimCtl::end_phase(const sc_core::sc_time& at) {
    if (!phase_open_) return;
    open_phase_.end = at;
    if (tracer_) tracer_->span(trace_phases_, open_phase_.name, open_phase_.start, at);
    phases_.push_back(std::move(open_phase_));
    phase_open_ = false;
}

std::vector<SimCtl::Phase> SimCtl::phases() const {
    std::vector<Phase> all = phases_;
    if (phase_open_) all.push_back({open_phase_.name, open_phase_.start, sc_core::sc_time_stamp()});
    return all;
}

nlohmann::ordered_json SimCtl::metrics() const {
    // Per phase name, in the order the names first appear: how often and how long.
    struct Totals {
        std::size_t order = 0;
        std::uint64_t count = 0;
        double total_s = 0, max_s = 0;
    };
    std::map<std::string, Totals> by_name;
    for (const Phase& p : phases()) {
        Totals& t = by_name.try_emplace(p.name, Totals{by_name.size()}).first->second;
        const double s = (p.end - p.start).to_seconds();
        ++t.count;
        t.total_s += s;
        t.max_s = std::max(t.max_s, s);
    }
    std::vector<std::pair<std::string, Totals>> ordered(by_name.begin(), by_name.end());
    std::sort(ordered.begin(), ordered.end(),
              [](const auto& a, const auto& b) { return a.second.order < b.second.order; });
    nlohmann::ordered_json phases = nlohmann::ordered_json::array();
    for (const auto& [name, t] : ordered)
        phases.push_back({{"name", name},
                          {"count", t.count},
                          {"total_s", t.total_s},
                          {"mean_s", t.total_s / static_cast<double>(t.count)},
                          {"max_s", t.max_s}});
    return {{"console_text", console_}, {"marks", marks_.size()}, {"phases", phases}};
}

}  // namespace rvp
