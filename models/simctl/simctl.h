// Simulation control: the firmware ends the run by writing its exit code, prints without UART
// timing through PUTCHAR, marks its phases by number (MARK) or by name (PHASE) and reads simulated
// time (TIME_LO/HI).
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "models/common/register_device.h"
#include "core/run_control.h"
#include "core/config.h"
#include "core/tracer.h"

namespace rvp {

class SimCtl : public RegisterDevice {
public:
    static config::ModelSpec config_spec();  // model "simctl"
    static const std::vector<RegisterSpec>& register_table();
    // Register offsets, from the same table.
#define RVP_REGS_FILE "models/simctl/simctl_regs.def"
#include "models/common/register_offsets.inc"
#undef RVP_REGS_FILE

    SimCtl(sc_core::sc_module_name name, const config::Section& cfg, RunControl& run);

    // Reads firmware memory for PHASE names (the platform's debug view of BRAM and DDR2): false
    // when [address, address + bytes) is not memory. Unset: names are not readable.
    std::function<bool(std::uint64_t address, void* out, std::size_t bytes)> read_memory;
    static constexpr std::size_t kMaxPhaseName = 63;  // characters, the NUL not counted

    // A firmware phase: from the MARK or PHASE write that started it to the next one (or the run's
    // end). MARK v names it "phase v".
    struct Phase {
        std::string name;
        sc_core::sc_time start, end;
    };

    const std::string& console_text() const { return console_; }
    // (time, phase id) pairs in the order the firmware wrote them (MARK only).
    const std::vector<std::pair<sc_core::sc_time, std::uint32_t>>& marks() const { return marks_; }
    // The phases in time order; one still open is closed at the current time.
    std::vector<Phase> phases() const;
    nlohmann::ordered_json metrics() const;
    // Timeline trace (frame level): every MARK and PHASE write as an instant, and the phases as
    // spans (MARK v or PHASE starts one and ends the one before; MARK 0 and PHASE 0 only end it).
    // nullptr = off. Before sc_start.
    void set_tracer(trace::Tracer* tracer);

private:
    void reset_state() override;
    std::uint64_t now_ns() const;
    // Ends the open phase at `at` and starts `name` (none when empty).
    void start_phase(const sc_core::sc_time& at, std::string name);
    void end_phase(const sc_core::sc_time& at);
    std::string phase_name_at(std::uint32_t address);

    RunControl& run_;
    bool echo_;
    std::string console_;
    std::vector<std::pair<sc_core::sc_time, std::uint32_t>> marks_;
    std::uint64_t latched_ns_ = 0;

    std::vector<Phase> phases_;  // ended ones
    bool phase_open_ = false;
    Phase open_phase_;

    trace::Tracer* tracer_ = nullptr;
    trace::Track trace_marks_, trace_phases_;
};

}  // namespace rvp
