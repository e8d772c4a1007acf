// The soft processor: an RV32IMFC + Zicsr + Zifencei instruction-set simulator, machine mode only,
// as a TLM-2.0 loosely-timed initiator (DMI where granted, b_transport otherwise, a quantum keeper).
// See models/cpu/README.md for what is modelled, the timing model and the configuration keys.
#pragma once

#include <cstdint>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <systemc>
#include <tlm>
#include <tlm_utils/simple_initiator_socket.h>
#include <tlm_utils/tlm_quantumkeeper.h>

#include "core/run_control.h"
#include "models/cpu/debug.h"
#include "models/cpu/decode.h"
#include "core/config.h"
#include "core/tracer.h"

namespace rvp {

// mcause exception codes (interrupts have bit 31 set on top of the interrupt number).
namespace cause {
constexpr std::uint32_t kInstructionMisaligned = 0;
constexpr std::uint32_t kInstructionAccessFault = 1;
constexpr std::uint32_t kIllegalInstruction = 2;
constexpr std::uint32_t kBreakpoint = 3;
constexpr std::uint32_t kLoadMisaligned = 4;
constexpr std::uint32_t kLoadAccessFault = 5;
constexpr std::uint32_t kStoreMisaligned = 6;
constexpr std::uint32_t kStoreAccessFault = 7;
constexpr std::uint32_t kEcallFromM = 11;
constexpr std::uint32_t kInterrupt = 0x80000000u;
constexpr std::uint32_t kMachineSoftwareInterrupt = kInterrupt | 3;
constexpr std::uint32_t kMachineTimerInterrupt = kInterrupt | 7;
constexpr std::uint32_t kMachineExternalInterrupt = kInterrupt | 11;
}  // namespace cause

// The name of an mcause value, e.g. "illegal instruction", "machine timer interrupt".
const char* trap_cause_name(std::uint32_t mcause);
// ABI name of integer register i ("zero", "ra", ...) and FP register i ("ft0", ...).
const char* abi_name(unsigned i);
const char* fp_abi_name(unsigned i);

class Cpu : public sc_core::sc_module, public DebugTarget {
public:
    static config::ModelSpec config_spec();

    // mtvec after reset; a trap taken while mtvec still holds it is reported as unhandled.
    static constexpr std::uint32_t kMtvecReset = 0;
    static constexpr std::uint32_t kMisa = 0x40001124u;  // MXL=32, I M F C

    Cpu(sc_core::sc_module_name name, const config::Section& cfg, RunControl& run);
    ~Cpu() override;

    tlm_utils::simple_initiator_socket<Cpu> bus;  // fetch, loads and stores; DMI

    // Level interrupt lines into mip: 3 = MSIP, 7 = MTIP, 11 = MEIP. Any SystemC process may call it.
    void set_irq(unsigned mip_bit, bool level);
    // Before sc_start: pc = ELF entry, all registers 0, CSRs at their reset values.
    void reset(std::uint32_t pc);
    // GDB stub; nullptr = none (the fast path without debug checks).
    void attach_debugger(Debugger* debugger);
    // Timeline trace (frame level): busy and WFI spans, taken interrupts; nullptr = off. Before sc_start.
    void set_tracer(trace::Tracer* tracer);

    nlohmann::ordered_json metrics() const;
    // The unhandled-trap report (empty when none happened), as printed to stderr.
    const std::string& trap_report() const { return trap_report_; }

    // Architectural state, for the platform's report and for tests.
    std::uint32_t pc() const { return pc_; }
    std::uint32_t x(unsigned i) const { return i < 32 ? x_[i] : 0; }
    std::uint32_t f(unsigned i) const { return i < 32 ? f_[i] : 0; }
    std::uint64_t instructions() const { return instret_; }
    std::uint64_t cycles() const;
    // The CPU's local time: SystemC time plus what the current quantum has run ahead of it.
    sc_core::sc_time local_time() const;
    // Side-effect-free CSR read; false for a CSR that does not exist.
    bool read_csr(std::uint16_t number, std::uint32_t& value) const;

    // DebugTarget
    bool read_register(unsigned regno, std::uint32_t& value) override;
    bool write_register(unsigned regno, std::uint32_t value) override;
    bool read_memory(std::uint32_t address, std::uint8_t* data, std::size_t length) override;
    bool write_memory(std::uint32_t address, const std::uint8_t* data, std::size_t length) override;
    bool insert_breakpoint(BreakpointKind kind, std::uint32_t address, std::uint32_t length) override;
    bool remove_breakpoint(BreakpointKind kind, std::uint32_t address, std::uint32_t length) override;

private:
    static constexpr unsigned kPageShift = 12;
    static constexpr std::uint32_t kPageBytes = 1u << kPageShift;
    static constexpr unsigned kMaxBlockInstructions = 64;  // bounds a block's cycles (uint16 below)

    // One instruction of a translated block: its decode plus what the executor needs to run it
    // without looking anything up (direct threading: `handler` is the executor's label for it).
    struct BlockInsn {
        const void* handler = nullptr;
        rv::DecodedInsn d;
        std::uint32_t pc = 0;
        std::uint16_t cycles_through = 0;  // base cycles of the block's instructions up to and including it
        std::uint8_t index = 0;            // instructions before it in the block
    };
    struct Block;
    // Where a block went last by one of its exits: valid while code_generation_ is unchanged.
    struct BlockLink {
        std::uint32_t pc = 0;
        std::uint64_t generation = 0;  // 0: never valid
        Block* block = nullptr;
    };
    // A straight run of pre-decoded instructions in one page, up to and including the first that
    // changes control flow or machine state (branch, jump, CSR, system, fence.i), else closed by an
    // end marker. Only pages in zero-latency DMI memory have blocks.
    struct Block {
        std::uint32_t pc = 0;
        std::uint32_t check_cycles = 0;  // base cycles before its last instruction
        std::vector<BlockInsn> insns;
        BlockLink links[2];  // taken branch or jump; falling through
    };
    // Pre-decoded instructions of one 4 KiB page, one slot per halfword, and the page's blocks.
    struct CodePage {
        std::uint32_t base = 0;
        bool trusted = false;  // backed by DMI: slots stay valid until a store/fence.i/invalidation
        bool trust_checked = false;
        const std::uint8_t* host = nullptr;  // DMI pointer to the page's first byte when trusted
        rv::DecodedInsn slots[kPageBytes / 2];
        Block* block_at[kPageBytes / 2] = {};  // the block starting at each halfword, if any
        std::vector<std::unique_ptr<Block>> blocks;
        // Not trusted, fetch = line: the bytes the line fills read last, which its blocks decode.
        std::unique_ptr<std::uint8_t[]> line_copy;
    };
    struct DmiRegion {
        std::uint64_t start = 0, end = 0;  // inclusive, as tlm_dmi gives them
        std::uint8_t* ptr = nullptr;       // host address of `start`
        bool readable = false, writable = false;
        std::uint32_t read_latency = 0, write_latency = 0;  // cycles per access
    };
    // The DMI region used last for one kind of access (empty: start > end).
    struct Window {
        std::uint64_t start = 1, end = 0;
        std::uint8_t* ptr = nullptr;
        std::uint32_t latency = 0;
    };
    struct Watchpoint {
        BreakpointKind kind;
        std::uint32_t address, length;
    };

    void thread();
    void execute();
    Block* find_block(std::uint32_t pc, const void* const* handlers);
    Block* line_block(std::uint32_t pc, const void* const* handlers);
    Block* translate(CodePage& page, std::uint32_t pc, const void* const* handlers, const std::uint8_t* bytes,
                     std::uint32_t end);
    void retire_blocks(CodePage& page);
    void check_trust(CodePage& page);
    const rv::DecodedInsn* fetch_slow(std::uint32_t pc);
    bool fetch_by_instruction(std::uint32_t pc, std::uint32_t& raw);
    bool fetch_fault(std::uint32_t pc, std::uint32_t address);  // logs, raises; false
    bool fetch_by_line(std::uint32_t pc, std::uint32_t& raw);
    bool line_halfword(std::uint32_t address, std::uint16_t& half);
    bool fill_slot(CodePage& page, std::uint32_t pc, rv::DecodedInsn& slot);
    bool fetch_bytes(std::uint32_t address, std::uint8_t* data, unsigned length);
    CodePage& code_page(std::uint32_t address);
    CodePage& new_code_page(std::uint32_t address);

    template <unsigned N>
    bool load_checked(std::uint32_t address, std::uint32_t& value);
    template <unsigned N>
    bool store_checked(std::uint32_t address, std::uint32_t value);
    bool load_slow(std::uint32_t address, unsigned length, std::uint32_t& value);
    bool store_slow(std::uint32_t address, unsigned length, std::uint32_t value);
    bool bus_transport(tlm::tlm_command command, std::uint32_t address, std::uint8_t* data, unsigned length);
    const DmiRegion* find_dmi(std::uint32_t address, unsigned length, bool write);
    const DmiRegion* request_dmi(std::uint32_t address, unsigned length, bool write);
    void invalidate_direct_mem_ptr(sc_dt::uint64 start, sc_dt::uint64 end);
    void invalidate_code(std::uint32_t address, std::uint32_t length);
    void flush_code();
    void check_watch(std::uint32_t address, unsigned length, bool write);

    void raise(std::uint32_t mcause, std::uint32_t mtval);
    void take_trap(std::uint32_t mcause, std::uint32_t mtval);
    void unhandled_trap(std::uint32_t mcause, std::uint32_t mtval);
    bool write_csr(std::uint16_t number, std::uint32_t value);
    std::uint32_t mstatus() const;
    bool interrupt_ready() const { return mstatus_mie_ && (mip_ & mie_) != 0; }
    void take_interrupt();
    void sync();
    void start_quantum(std::uint64_t base_ticks);
    void wait_for_interrupt();
    void debug_halt(const HaltEvent& event);
    void debug_after_step();

    std::uint64_t now_ticks() const;
    sc_core::sc_time time_from_ticks(std::uint64_t ticks) const;
    std::uint64_t raw_cycles() const;
    std::uint32_t cycles_from_time(const sc_core::sc_time& t) const;

    RunControl& run_;
    Debugger* debugger_ = nullptr;

    // Architectural state. x_[32] absorbs writes to x0 (see rv::kSinkRegister).
    std::uint32_t x_[33] = {};
    std::uint32_t f_[32] = {};
    std::uint32_t pc_ = 0;
    bool mstatus_mie_ = false, mstatus_mpie_ = false;
    std::uint32_t mie_ = 0, mip_ = 0, mtvec_ = kMtvecReset, mscratch_ = 0, mepc_ = 0, mcause_ = 0, mtval_ = 0;
    std::uint8_t fflags_ = 0, frm_ = 0;
    std::int64_t mcycle_adjust_ = 0, minstret_adjust_ = 0;  // counter writes, relative to the true counts
    const rv::DecodedInsn* current_ = nullptr;              // the instruction executing (trap reports)

    // Configuration.
    std::uint64_t period_ticks_ = 10000;
    std::uint64_t quantum_ticks_ = 0;
    sc_core::sc_time period_time_;
    static constexpr unsigned kPeriodMultiples = 64;
    sc_core::sc_time period_multiples_[kPeriodMultiples];  // i clock periods
    std::uint64_t delay_cache_cycles_ = 0;                 // local_cycles_ that delay_cache_time_ is for
    sc_core::sc_time delay_cache_time_;
    bool dmi_enabled_ = true;
    std::uint8_t cpi_[static_cast<int>(rv::Op::Count)] = {};
    std::uint32_t branch_taken_extra_ = 0;
    std::uint32_t trap_cycles_ = 0;
    std::uint64_t units_per_ps_ = 1;
    sc_core::sc_simcontext* simcontext_ = nullptr;

    // Time: the CPU runs ahead of SystemC by local_cycles_ since sync_base_ticks_.
    tlm_utils::tlm_quantumkeeper quantum_keeper_;
    std::uint64_t sync_base_ticks_ = 0;
    std::uint64_t local_cycles_ = 0;
    std::uint64_t budget_end_ = 0;  // local cycle count at which the quantum is used up
    std::uint64_t stop_at_ = 0;     // execute() runs while local_cycles_ < stop_at_; 0 = look now
    bool in_wfi_ = false;
    bool stopped_ = false;
    sc_core::sc_event irq_event_;

    // Pre-decode and block cache, instruction fetch, DMI.
    std::vector<CodePage*> pages_;  // indexed by address >> kPageShift
    std::vector<std::unique_ptr<CodePage>> page_store_;
    std::vector<std::uint8_t> code_flag_;                 // page may hold code a store must invalidate
    std::vector<std::unique_ptr<Block>> retired_blocks_;  // invalidated, freed when execute() returns
    std::uint64_t code_generation_ = 1;                   // counts block retirements (BlockLink)
    bool fetch_by_line_ = false;                          // cpu.fetch = line
    std::uint32_t line_bytes_ = 32;
    std::uint32_t line_fill_extra_cycles_ = 0;  // the burst beats after the first word
    bool line_valid_ = false;
    std::uint32_t line_base_ = 0;
    std::uint8_t line_[64] = {};
    std::vector<DmiRegion> dmi_regions_;
    std::vector<bool> dmi_asked_read_, dmi_asked_write_;  // per page: asked once already
    struct DmiRange {
        std::uint64_t start, end;  // inclusive
    };
    std::vector<DmiRange> dmi_denied_read_, dmi_denied_write_;  // denials' ranges: not asked again
    Window read_window_, write_window_;
    tlm::tlm_generic_payload trans_;

    // Debugging.
    std::set<std::uint32_t> breakpoints_;
    std::vector<Watchpoint> watchpoints_;
    bool stepping_ = false;
    bool skip_breakpoint_ = false;
    std::uint32_t skip_breakpoint_pc_ = 0;
    bool watch_hit_ = false;
    HaltEvent watch_event_;

    // Metrics.
    std::uint64_t instret_ = 0;
    std::uint64_t traps_ = 0, interrupts_ = 0, bus_transactions_ = 0, stall_cycles_ = 0;
    std::uint64_t wfi_ticks_ = 0, code_flushes_ = 0, dmi_grants_ = 0, dmi_invalidations_ = 0;
    std::uint64_t dmi_requests_ = 0, dmi_denials_ = 0;  // get_direct_mem_ptr calls, and those denied
    std::string trap_report_;

    // Tracing (null: off). Busy runs from the last wake-up (or the start) to the next WFI.
    trace::Tracer* tracer_ = nullptr;
    trace::Track trace_track_;
    sc_core::sc_time trace_since_;  // start of the open busy or WFI span
    bool trace_in_wfi_ = false;
    sc_core::sc_time trace_busy_window_;   // cpu.trace_busy_window
    trace::WindowShare trace_busy_share_;  // busy share per window, on the same process
};

}  // namespace rvp
