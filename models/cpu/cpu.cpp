#include "models/cpu/cpu.h"

#include <algorithm>
#include <cinttypes>
#include <climits>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <sstream>

#include "core/log.h"
#include "models/common/debug_access_time.h"
#include "models/cpu/fpu32.h"

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__,
              "DMI accesses copy target bytes as host integers: the host must be little-endian like RISC-V");

namespace rvp {

using rv::DecodedInsn;
using rv::Op;

namespace {

constexpr std::uint32_t kMipMask = (1u << 3) | (1u << 7) | (1u << 11);  // MSIP, MTIP, MEIP
constexpr std::uint32_t kSign = 0x80000000u;

// CSR numbers.
enum Csr : std::uint16_t {
    kFflags = 0x001,
    kFrm = 0x002,
    kFcsr = 0x003,
    kMstatus = 0x300,
    kMisaCsr = 0x301,
    kMie = 0x304,
    kMtvec = 0x305,
    kMstatush = 0x310,
    kMscratch = 0x340,
    kMepc = 0x341,
    kMcause = 0x342,
    kMtval = 0x343,
    kMip = 0x344,
    kMcycle = 0xB00,
    kMinstret = 0xB02,
    kMcycleh = 0xB80,
    kMinstreth = 0xB82,
    kCycle = 0xC00,
    kInstret = 0xC02,
    kCycleh = 0xC80,
    kInstreth = 0xC82,
    kMvendorid = 0xF11,
    kMarchid = 0xF12,
    kMimpid = 0xF13,
    kMhartid = 0xF14,
    kMconfigptr = 0xF15,
};

bool is_zero_counter(std::uint16_t n) {
    return (n >= 0xB03 && n <= 0xB1F) || (n >= 0xB83 && n <= 0xB9F) ||  // mhpmcounter3..31(h)
           (n >= 0xC03 && n <= 0xC1F) || (n >= 0xC83 && n <= 0xC9F) ||  // hpmcounter3..31(h)
           (n >= 0x323 && n <= 0x33F);                                  // mhpmevent3..31
}

std::string hex32(std::uint32_t v) {
    char buf[16];
    std::snprintf(buf, sizeof buf, "0x%08" PRIx32, v);
    return buf;
}

// Which CPI key an operation's cycles come from.
enum class CpiClass { Alu, Load, Store, Branch, Jump, Mul, Div, Csr, System, Fence, Fpu, Fmove, Fdiv, Fsqrt, Fma };

CpiClass cpi_class(Op op) {
    switch (op) {
    case Op::LB:
    case Op::LH:
    case Op::LW:
    case Op::LBU:
    case Op::LHU:
    case Op::FLW: return CpiClass::Load;
    case Op::SB:
    case Op::SH:
    case Op::SW:
    case Op::FSW: return CpiClass::Store;
    case Op::BEQ:
    case Op::BNE:
    case Op::BLT:
    case Op::BGE:
    case Op::BLTU:
    case Op::BGEU: return CpiClass::Branch;
    case Op::JAL:
    case Op::JALR:
    case Op::MRET: return CpiClass::Jump;
    case Op::MUL:
    case Op::MULH:
    case Op::MULHSU:
    case Op::MULHU: return CpiClass::Mul;
    case Op::DIV:
    case Op::DIVU:
    case Op::REM:
    case Op::REMU: return CpiClass::Div;
    case Op::CSRRW:
    case Op::CSRRS:
    case Op::CSRRC:
    case Op::CSRRWI:
    case Op::CSRRSI:
    case Op::CSRRCI: return CpiClass::Csr;
    case Op::ECALL:
    case Op::EBREAK:
    case Op::WFI:
    case Op::Illegal: return CpiClass::System;
    case Op::FENCE:
    case Op::FENCE_I: return CpiClass::Fence;
    case Op::FADD:
    case Op::FSUB:
    case Op::FMUL:
    case Op::FCVT_W_S:
    case Op::FCVT_WU_S:
    case Op::FCVT_S_W:
    case Op::FCVT_S_WU: return CpiClass::Fpu;
    case Op::FSGNJ:
    case Op::FSGNJN:
    case Op::FSGNJX:
    case Op::FMIN:
    case Op::FMAX:
    case Op::FMV_X_W:
    case Op::FMV_W_X:
    case Op::FEQ:
    case Op::FLT:
    case Op::FLE:
    case Op::FCLASS: return CpiClass::Fmove;
    case Op::FDIV: return CpiClass::Fdiv;
    case Op::FSQRT: return CpiClass::Fsqrt;
    case Op::FMADD:
    case Op::FMSUB:
    case Op::FNMSUB:
    case Op::FNMADD: return CpiClass::Fma;
    default: return CpiClass::Alu;
    }
}

config::KeySpec cpi_key(const char* name, const char* default_cycles, const char* doc) {
    return {name, config::Kind::Integer, default_cycles, "1", "255", {}, doc};
}

enum class Fetch { Instruction, Line };
constexpr auto kFetchModes = config::choices<Fetch>({{"instruction", Fetch::Instruction}, {"line", Fetch::Line}});
// MicroBlaze V's instruction cache lines: 4, 8 or 16 words (UG1629, "Instruction Cache").
constexpr auto kLineSizes = config::choices<std::uint32_t>({{"16", 16}, {"32", 32}, {"64", 64}});

// Whether two fetch lines (a multiple of 8 bytes) hold the same bytes: inline, as it runs per fill.
bool same_line(const std::uint8_t* a, const std::uint8_t* b, std::uint32_t bytes) {
    std::uint64_t differ = 0;
    for (std::uint32_t i = 0; i < bytes; i += 8) {
        std::uint64_t x, y;
        std::memcpy(&x, a + i, 8);
        std::memcpy(&y, b + i, 8);
        differ |= x ^ y;
    }
    return differ == 0;
}

// Operations after which a block ends: they change the pc other than by falling through, or
// machine state that decides what runs next (CSRs, traps, wfi, fence.i).
bool ends_block(Op op) {
    switch (op) {
    case Op::JAL:
    case Op::JALR:
    case Op::BEQ:
    case Op::BNE:
    case Op::BLT:
    case Op::BGE:
    case Op::BLTU:
    case Op::BGEU:
    case Op::FENCE_I:
    case Op::ECALL:
    case Op::EBREAK:
    case Op::MRET:
    case Op::WFI:
    case Op::CSRRW:
    case Op::CSRRS:
    case Op::CSRRC:
    case Op::CSRRWI:
    case Op::CSRRSI:
    case Op::CSRRCI:
    case Op::Illegal:
    case Op::Undecoded:
    case Op::Count: return true;
    default: return false;
    }
}

}  // namespace

const char* trap_cause_name(std::uint32_t mcause) {
    switch (mcause) {
    case cause::kInstructionMisaligned: return "instruction address misaligned";
    case cause::kInstructionAccessFault: return "instruction access fault";
    case cause::kIllegalInstruction: return "illegal instruction";
    case cause::kBreakpoint: return "breakpoint";
    case cause::kLoadMisaligned: return "load address misaligned";
    case cause::kLoadAccessFault: return "load access fault";
    case cause::kStoreMisaligned: return "store address misaligned";
    case cause::kStoreAccessFault: return "store access fault";
    case cause::kEcallFromM: return "environment call from M-mode";
    case cause::kMachineSoftwareInterrupt: return "machine software interrupt";
    case cause::kMachineTimerInterrupt: return "machine timer interrupt";
    case cause::kMachineExternalInterrupt: return "machine external interrupt";
    default: return "unknown cause";
    }
}

const char* abi_name(unsigned i) {
    static constexpr const char* names[32] = {"zero", "ra", "sp", "gp", "tp",  "t0",  "t1", "t2", "s0", "s1", "a0",
                                              "a1",   "a2", "a3", "a4", "a5",  "a6",  "a7", "s2", "s3", "s4", "s5",
                                              "s6",   "s7", "s8", "s9", "s10", "s11", "t3", "t4", "t5", "t6"};
    return i < 32 ? names[i] : "?";
}

const char* fp_abi_name(unsigned i) {
    static constexpr const char* names[32] = {"ft0", "ft1", "ft2",  "ft3",  "ft4", "ft5", "ft6",  "ft7",
                                              "fs0", "fs1", "fa0",  "fa1",  "fa2", "fa3", "fa4",  "fa5",
                                              "fa6", "fa7", "fs2",  "fs3",  "fs4", "fs5", "fs6",  "fs7",
                                              "fs8", "fs9", "fs10", "fs11", "ft8", "ft9", "ft10", "ft11"};
    return i < 32 ? names[i] : "?";
}

// ---------------------------------------------------------------------------------------------------
// Configuration and construction

config::ModelSpec Cpu::config_spec() {
    using config::Kind;
    config::ModelSpec spec;
    spec.name = "cpu";
    spec.doc = "RV32IMFC soft processor (MicroBlaze V class): instruction-set simulator, TLM-2.0 LT initiator";
    spec.keys = {
        {"clock",
         Kind::Frequency,
         "100MHz",
         "1MHz",
         "1GHz",
         {},
         "CPU clock (ML501 system clock); cycles convert to time with it"},
        {"quantum",
         Kind::Time,
         "10us",
         "1ns",
         "100ms",
         {},
         "TLM global quantum: how far the CPU may run ahead of SystemC time"},
        {"trace_busy_window",
         Kind::Time,
         "1ms",
         "1us",
         "1s",
         {},
         "window of the timeline trace's `busy share` counter (--trace): the share of each window the CPU "
         "executed rather than slept in WFI"},
        {"dmi", Kind::Boolean, "true", "", "", {}, "use direct memory interface pointers where a target grants them"},
        {"fetch", Kind::Choice, "instruction", "", "", kFetchModes.names(),
         "code outside zero-latency DMI memory: one bus read per instruction, or an aligned line per read "
         "held in a one-line buffer (as an instruction cache's line fill)"},
        {"fetch_line_bytes", Kind::Choice, "32", "", "", kLineSizes.names(),
         "bytes of one line fill with fetch = line (4, 8 or 16 words, as MicroBlaze V's cache lines)"},
        {"fetch_line_beat_cycles",
         Kind::Integer,
         "1",
         "0",
         "255",
         {},
         "cycles a line fill costs per 32-bit word after the first, on top of the bus's delay for the fill "
         "(an AXI4 burst: one beat per clock)"},
        cpi_key("cpi_alu", "1", "cycles of integer ALU, shift, lui/auipc and fence-free system-less instructions"),
        cpi_key("cpi_load", "1", "cycles of a load (lb..lw, flw) before bus wait states"),
        cpi_key("cpi_store", "1", "cycles of a store (sb..sw, fsw) before bus wait states"),
        cpi_key("cpi_branch", "1", "cycles of a conditional branch that is not taken"),
        cpi_key("cpi_branch_taken", "3", "cycles of a conditional branch that is taken (pipeline refill)"),
        cpi_key("cpi_jump", "3", "cycles of jal, jalr and mret"),
        cpi_key("cpi_mul", "1", "cycles of mul, mulh, mulhsu, mulhu"),
        cpi_key("cpi_div", "34", "cycles of div, divu, rem, remu"),
        cpi_key("cpi_csr", "1", "cycles of a CSR instruction"),
        cpi_key("cpi_system", "5", "cycles of ecall, ebreak, wfi and an illegal instruction"),
        cpi_key("cpi_fence", "2", "cycles of fence and fence.i"),
        cpi_key("cpi_fpu", "4", "cycles of fadd, fsub, fmul and the fcvt conversions"),
        cpi_key("cpi_fmove", "1", "cycles of fsgnj*, fmin/fmax, fmv, compares and fclass"),
        cpi_key("cpi_fdiv", "28", "cycles of fdiv.s"),
        cpi_key("cpi_fsqrt", "27", "cycles of fsqrt.s"),
        cpi_key("cpi_fma", "8", "cycles of fmadd/fmsub/fnmsub/fnmadd.s"),
        cpi_key("cpi_trap", "3", "extra cycles to enter a trap handler (pipeline flush)"),
    };
    return spec;
}

Cpu::Cpu(sc_core::sc_module_name name, const config::Section& cfg, RunControl& run)
    : sc_module(name), bus("bus"), run_(run) {
    simcontext_ = sc_core::sc_get_curr_simcontext();
    units_per_ps_ = static_cast<std::uint64_t>(sc_core::sc_time(1, sc_core::SC_PS).value());
    if (units_per_ps_ == 0) {
        throw std::runtime_error(std::string(this->name()) + ": the SystemC time resolution must be 1 ps or finer");
    }
    const double hz = cfg.frequency_hz("clock");
    // Internally time is kept in SystemC resolution ticks: no unit conversion on the hot paths.
    const auto period_ps = std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::llround(1e12 / hz)));
    period_ticks_ = period_ps * units_per_ps_;
    quantum_ticks_ = static_cast<std::uint64_t>(cfg.time_ps("quantum")) * units_per_ps_;
    trace_busy_window_ =
        sc_core::sc_time::from_value(static_cast<sc_dt::uint64>(cfg.time_ps("trace_busy_window")) * units_per_ps_);
    period_time_ = time_from_ticks(period_ticks_);
    for (unsigned i = 0; i < kPeriodMultiples; ++i) period_multiples_[i] = time_from_ticks(period_ticks_ * i);
    dmi_enabled_ = cfg.boolean("dmi");
    fetch_by_line_ = cfg.choice(kFetchModes, "fetch") == Fetch::Line;
    line_bytes_ = cfg.choice(kLineSizes, "fetch_line_bytes");
    line_fill_extra_cycles_ = static_cast<std::uint32_t>(cfg.integer("fetch_line_beat_cycles")) * (line_bytes_ / 4 - 1);
    tlm::tlm_global_quantum::instance().set(time_from_ticks(quantum_ticks_));

    auto cycles_of = [&](const char* key) {
        return static_cast<std::uint8_t>(std::clamp<std::int64_t>(cfg.integer(key), 1, 255));
    };
    const std::uint8_t by_class[] = {cycles_of("cpi_alu"),    cycles_of("cpi_load"),  cycles_of("cpi_store"),
                                     cycles_of("cpi_branch"), cycles_of("cpi_jump"),  cycles_of("cpi_mul"),
                                     cycles_of("cpi_div"),    cycles_of("cpi_csr"),   cycles_of("cpi_system"),
                                     cycles_of("cpi_fence"),  cycles_of("cpi_fpu"),   cycles_of("cpi_fmove"),
                                     cycles_of("cpi_fdiv"),   cycles_of("cpi_fsqrt"), cycles_of("cpi_fma")};
    for (int op = 0; op < static_cast<int>(Op::Count); ++op) {
        cpi_[op] = by_class[static_cast<int>(cpi_class(static_cast<Op>(op)))];
    }
    const std::uint32_t taken = cycles_of("cpi_branch_taken");
    const std::uint32_t not_taken = cpi_[static_cast<int>(Op::BEQ)];
    branch_taken_extra_ = taken > not_taken ? taken - not_taken : 0;
    trap_cycles_ = cycles_of("cpi_trap");

    pages_.assign(std::size_t(1) << (32 - kPageShift), nullptr);
    code_flag_.assign(std::size_t(1) << (32 - kPageShift), 0);
    dmi_asked_read_.assign(std::size_t(1) << (32 - kPageShift), false);
    dmi_asked_write_.assign(std::size_t(1) << (32 - kPageShift), false);

    bus.register_invalidate_direct_mem_ptr(this, &Cpu::invalidate_direct_mem_ptr);
    SC_HAS_PROCESS(Cpu);
    SC_THREAD(thread);
}

Cpu::~Cpu() = default;

void Cpu::reset(std::uint32_t pc) {
    std::fill(std::begin(x_), std::end(x_), 0u);
    std::fill(std::begin(f_), std::end(f_), 0u);
    pc_ = pc & ~1u;
    mstatus_mie_ = mstatus_mpie_ = false;
    mie_ = mscratch_ = mepc_ = mcause_ = mtval_ = 0;
    mip_ &= kMipMask;  // interrupt lines keep their level: they are wires, not state
    mtvec_ = kMtvecReset;
    fflags_ = frm_ = 0;
    mcycle_adjust_ = minstret_adjust_ = 0;
    in_wfi_ = stopped_ = false;
    trap_report_.clear();
}

void Cpu::attach_debugger(Debugger* debugger) { debugger_ = debugger; }

void Cpu::set_tracer(trace::Tracer* tracer) {
    tracer_ = tracer;
    if (!tracer_) return;
    trace_track_ = tracer_->track(basename(), "busy / wfi");
    trace_since_ = sc_core::sc_time_stamp();
    trace_busy_share_ = trace::WindowShare(*tracer_, trace_track_, "busy", "share", trace_busy_window_);
    tracer_->at_finish([this](const sc_core::sc_time& end) {
        tracer_->span(trace_track_, trace_in_wfi_ ? "wfi" : "busy", trace_since_, end);
        trace_busy_share_.add(trace_since_, end, !trace_in_wfi_);
        trace_busy_share_.finish(end);
    });
}

// ---------------------------------------------------------------------------------------------------
// Time

std::uint64_t Cpu::now_ticks() const {
    // The simulation context's inline accessor: no out-of-line call on every bus access.
    return static_cast<std::uint64_t>(simcontext_->time_stamp().value());
}

sc_core::sc_time Cpu::time_from_ticks(std::uint64_t ticks) const { return sc_core::sc_time::from_value(ticks); }

std::uint64_t Cpu::raw_cycles() const { return sync_base_ticks_ / period_ticks_ + local_cycles_; }

std::uint64_t Cpu::cycles() const { return raw_cycles(); }

sc_core::sc_time Cpu::local_time() const {
    // Inside WFI the kernel time runs on from the last sync while the local cycle count stands.
    return time_from_ticks(std::max(sync_base_ticks_ + local_cycles_ * period_ticks_, now_ticks()));
}

std::uint32_t Cpu::cycles_from_time(const sc_core::sc_time& t) const {
    const auto ticks = static_cast<std::uint64_t>(t.value());
    return static_cast<std::uint32_t>((ticks + period_ticks_ - 1) / period_ticks_);
}

void Cpu::start_quantum(std::uint64_t base_ticks) {
    sync_base_ticks_ = base_ticks;
    local_cycles_ = 0;
    delay_cache_cycles_ = 0;
    delay_cache_time_ = sc_core::SC_ZERO_TIME;
    const std::uint64_t quantum =
        static_cast<std::uint64_t>(tlm::tlm_global_quantum::instance().compute_local_quantum().value());
    budget_end_ = std::max<std::uint64_t>(1, quantum / period_ticks_);
}

void Cpu::sync() {
    const std::uint64_t target = sync_base_ticks_ + local_cycles_ * period_ticks_;
    const std::uint64_t now = now_ticks();
    if (target > now) {
        quantum_keeper_.set(time_from_ticks(target - now));
        quantum_keeper_.sync();
    } else {
        quantum_keeper_.reset();
    }
    start_quantum(std::max(target, now_ticks()));  // target keeps the cycle count exact across syncs
    if (debugger_ && debugger_->interrupt_requested()) debug_halt({HaltReason::Interrupted, pc_, {}});
}

void Cpu::wait_for_interrupt() {
    sync();
    const std::uint64_t start = now_ticks();
    if (tracer_) {
        tracer_->span(trace_track_, "busy", trace_since_, time_from_ticks(start));
        trace_busy_share_.add(trace_since_, time_from_ticks(start), true);
        trace_since_ = time_from_ticks(start);
        trace_in_wfi_ = true;
    }
    while ((mip_ & mie_) == 0 && !stopped_ && !run_.stopped()) {
        if (debugger_) {
            // Keep Ctrl-C working while the firmware sleeps.
            sc_core::wait(time_from_ticks(std::max<std::uint64_t>(quantum_ticks_, period_ticks_)), irq_event_);
            if (debugger_ && debugger_->interrupt_requested()) {
                debug_halt({HaltReason::Interrupted, pc_, {}});
                break;
            }
        } else {
            sc_core::wait(irq_event_);
        }
    }
    wfi_ticks_ += now_ticks() - start;
    start_quantum(now_ticks());
    in_wfi_ = false;
    if (tracer_ && !run_.stopped()) {
        tracer_->span(trace_track_, "wfi", trace_since_, time_from_ticks(now_ticks()));
        trace_busy_share_.add(trace_since_, time_from_ticks(now_ticks()), false);
        trace_since_ = time_from_ticks(now_ticks());
        trace_in_wfi_ = false;
    }
}

void Cpu::set_irq(unsigned mip_bit, bool level) {
    if (mip_bit >= 32 || ((1u << mip_bit) & kMipMask) == 0) {
        log::warning(name(), "set_irq: mip bit " + std::to_string(mip_bit) +
                                 " is not an interrupt line (allowed: 3 MSIP, 7 MTIP, 11 MEIP); ignored");
        return;
    }
    const std::uint32_t before = mip_;
    if (level)
        mip_ |= 1u << mip_bit;
    else
        mip_ &= ~(1u << mip_bit);
    if (mip_ != before) {
        stop_at_ = 0;  // leave the execution loop at the next instruction boundary
        if (sc_core::sc_is_running()) irq_event_.notify(sc_core::SC_ZERO_TIME);
    }
}

// ---------------------------------------------------------------------------------------------------
// CSRs

std::uint32_t Cpu::mstatus() const {
    // MPP is hard-wired to M (3); FS is hard-wired to Dirty (3), so SD (bit 31) reads 1.
    return (mstatus_mie_ ? 1u << 3 : 0u) | (mstatus_mpie_ ? 1u << 7 : 0u) | (3u << 11) | (3u << 13) | kSign;
}

bool Cpu::read_csr(std::uint16_t n, std::uint32_t& v) const {
    const std::uint64_t cyc = raw_cycles() + static_cast<std::uint64_t>(mcycle_adjust_);
    const std::uint64_t ins = instret_ + static_cast<std::uint64_t>(minstret_adjust_);
    switch (n) {
    case kFflags: v = fflags_; return true;
    case kFrm: v = frm_; return true;
    case kFcsr: v = (std::uint32_t(frm_) << 5) | fflags_; return true;
    case kMstatus: v = mstatus(); return true;
    case kMisaCsr: v = kMisa; return true;
    case kMie: v = mie_; return true;
    case kMtvec: v = mtvec_; return true;
    case kMstatush: v = 0; return true;
    case kMscratch: v = mscratch_; return true;
    case kMepc: v = mepc_; return true;
    case kMcause: v = mcause_; return true;
    case kMtval: v = mtval_; return true;
    case kMip: v = mip_; return true;
    case kMcycle:
    case kCycle: v = static_cast<std::uint32_t>(cyc); return true;
    case kMcycleh:
    case kCycleh: v = static_cast<std::uint32_t>(cyc >> 32); return true;
    case kMinstret:
    case kInstret: v = static_cast<std::uint32_t>(ins); return true;
    case kMinstreth:
    case kInstreth: v = static_cast<std::uint32_t>(ins >> 32); return true;
    case kMvendorid:
    case kMarchid:
    case kMimpid:
    case kMhartid:
    case kMconfigptr: v = 0; return true;
    default:
        if (is_zero_counter(n)) {
            v = 0;
            return true;
        }
        return false;
    }
}

bool Cpu::write_csr(std::uint16_t n, std::uint32_t v) {
    if ((n >> 10) == 3) return false;  // CSR numbers 0xC00-0xFFF are read-only
    const std::uint64_t cyc = raw_cycles() + static_cast<std::uint64_t>(mcycle_adjust_);
    const std::uint64_t ins = instret_ + static_cast<std::uint64_t>(minstret_adjust_);
    switch (n) {
    case kFflags: fflags_ = v & 0x1F; return true;
    case kFrm: frm_ = v & 7; return true;
    case kFcsr:
        fflags_ = v & 0x1F;
        frm_ = (v >> 5) & 7;
        return true;
    case kMstatus:
        mstatus_mie_ = (v >> 3) & 1;
        mstatus_mpie_ = (v >> 7) & 1;
        stop_at_ = 0;  // an interrupt may have become deliverable
        return true;
    case kMisaCsr: return true;   // WARL: the extension set is fixed
    case kMstatush: return true;  // all fields are zero (little-endian, no S/U)
    case kMie:
        mie_ = v & kMipMask;
        stop_at_ = 0;
        return true;
    case kMtvec: mtvec_ = v & ~2u; return true;  // modes 0 (direct) and 1 (vectored) only
    case kMscratch: mscratch_ = v; return true;
    case kMepc: mepc_ = v & ~1u; return true;  // IALIGN = 16 with C
    case kMcause: mcause_ = v; return true;
    case kMtval: mtval_ = v; return true;
    case kMip: return true;  // MSIP/MTIP/MEIP follow the CLINT and PLIC lines: read-only here
    case kMcycle: mcycle_adjust_ += static_cast<std::int64_t>(((cyc & ~0xFFFFFFFFull) | v) - cyc); return true;
    case kMcycleh:
        mcycle_adjust_ += static_cast<std::int64_t>(((cyc & 0xFFFFFFFFull) | (std::uint64_t(v) << 32)) - cyc);
        return true;
    case kMinstret:
        // The writing instruction itself retires afterwards and is counted on top.
        minstret_adjust_ += static_cast<std::int64_t>(((ins & ~0xFFFFFFFFull) | v) - ins) - 1;
        return true;
    case kMinstreth:
        minstret_adjust_ += static_cast<std::int64_t>(((ins & 0xFFFFFFFFull) | (std::uint64_t(v) << 32)) - ins) - 1;
        return true;
    default: return is_zero_counter(n);  // hard-wired zero counters ignore writes
    }
}

// ---------------------------------------------------------------------------------------------------
// Traps

void Cpu::raise(std::uint32_t mcause, std::uint32_t mtval) { take_trap(mcause, mtval); }

void Cpu::take_trap(std::uint32_t mcause, std::uint32_t mtval) {
    if (mtvec_ == kMtvecReset) {
        unhandled_trap(mcause, mtval);
        return;
    }
    mepc_ = pc_;
    mcause_ = mcause;
    mtval_ = mtval;
    mstatus_mpie_ = mstatus_mie_;
    mstatus_mie_ = false;
    const std::uint32_t base = mtvec_ & ~3u;
    const bool vectored = (mtvec_ & 3u) == 1u && (mcause & cause::kInterrupt) != 0;
    pc_ = vectored ? base + 4 * (mcause & 0x7FFFFFFFu) : base;
    local_cycles_ += trap_cycles_;
    if (mcause & cause::kInterrupt)
        ++interrupts_;
    else
        ++traps_;
}

void Cpu::unhandled_trap(std::uint32_t mcause, std::uint32_t mtval) {
    std::ostringstream out;
    char line[160];
    std::snprintf(line, sizeof line, "unhandled trap: %s (mcause %" PRIu32 " = 0x%08" PRIx32 ")\n",
                  trap_cause_name(mcause), mcause & 0x7FFFFFFFu, mcause);
    out << line;
    std::string insn = "(not fetched)";
    if (current_ && current_->op != Op::Undecoded && !(mcause & cause::kInterrupt) &&
        mcause != cause::kInstructionAccessFault) {
        char buf[48];
        if (current_->length == 2)
            std::snprintf(buf, sizeof buf, "0x%04" PRIx32 " (16-bit)", current_->raw & 0xFFFFu);
        else
            std::snprintf(buf, sizeof buf, "0x%08" PRIx32, current_->raw);
        insn = buf;
    }
    std::snprintf(line, sizeof line, "  pc 0x%08" PRIx32 "  instruction %s  mtval 0x%08" PRIx32 "\n", pc_, insn.c_str(),
                  mtval);
    out << line;
    std::snprintf(line, sizeof line,
                  "  mtvec 0x%08" PRIx32 " (reset value: no trap handler installed)  mstatus 0x%08" PRIx32
                  "  mie 0x%08" PRIx32 "  mip 0x%08" PRIx32 "\n",
                  mtvec_, mstatus(), mie_, mip_);
    out << line;
    std::snprintf(line, sizeof line, "  instructions %" PRIu64 "  cycles %" PRIu64 "  time %s\n", instret_,
                  raw_cycles(), sc_core::sc_time_stamp().to_string().c_str());
    out << line;
    out << "  integer registers:\n";
    for (unsigned i = 0; i < 32; ++i) {
        std::snprintf(line, sizeof line, "%s x%-2u %-4s 0x%08" PRIx32, (i % 4 == 0) ? "   " : "  ", i, abi_name(i),
                      x_[i]);
        out << line << ((i % 4 == 3) ? "\n" : "");
    }
    std::snprintf(line, sizeof line, "  floating-point registers (fcsr 0x%08" PRIx32 "):\n",
                  (std::uint32_t(frm_) << 5) | fflags_);
    out << line;
    for (unsigned i = 0; i < 32; ++i) {
        std::snprintf(line, sizeof line, "%s f%-2u %-4s 0x%08" PRIx32, (i % 4 == 0) ? "   " : "  ", i, fp_abi_name(i),
                      f_[i]);
        out << line << ((i % 4 == 3) ? "\n" : "");
    }
    trap_report_ = out.str();
    if (log::console()) {  // --quiet: the report keeps it (run.trap.report)
        log::before_terminal_output();
        std::fputs(trap_report_.c_str(), stderr);
        std::fflush(stderr);
        log::after_terminal_output();
    }

    char summary[200];
    std::snprintf(summary, sizeof summary,
                  "unhandled trap: %s at pc 0x%08" PRIx32 " (mcause 0x%08" PRIx32 ", mtval 0x%08" PRIx32 ")",
                  trap_cause_name(mcause), pc_, mcause, mtval);
    if (debugger_) debug_halt({HaltReason::Trap, pc_, {}});
    run_.trap({mcause, mtval, pc_}, summary);
    stopped_ = true;
    stop_at_ = 0;
}

void Cpu::take_interrupt() {
    // Standard priority: external > software > timer.
    const std::uint32_t pending = mip_ & mie_;
    std::uint32_t mcause;
    if (pending & (1u << 11))
        mcause = cause::kMachineExternalInterrupt;
    else if (pending & (1u << 3))
        mcause = cause::kMachineSoftwareInterrupt;
    else
        mcause = cause::kMachineTimerInterrupt;
    current_ = nullptr;
    take_trap(mcause, 0);
    if (tracer_ && !stopped_)  // at the CPU's own time, which runs ahead of SystemC's
        tracer_
            ->instant(trace_track_, trap_cause_name(mcause),
                      time_from_ticks(sync_base_ticks_ + local_cycles_ * period_ticks_))
            .arg_hex("mcause", mcause)
            .arg_hex("mepc", mepc_);
}

// ---------------------------------------------------------------------------------------------------
// Memory: DMI windows, b_transport, pre-decode cache

bool Cpu::bus_transport(tlm::tlm_command command, std::uint32_t address, std::uint8_t* data, unsigned length) {
    trans_.set_command(command);
    trans_.set_address(address);
    trans_.set_data_ptr(data);
    trans_.set_data_length(length);
    trans_.set_streaming_width(length);
    trans_.set_byte_enable_ptr(nullptr);
    trans_.set_byte_enable_length(0);
    trans_.set_dmi_allowed(false);
    trans_.set_response_status(tlm::TLM_INCOMPLETE_RESPONSE);
    const std::uint64_t local_abs = sync_base_ticks_ + local_cycles_ * period_ticks_;
    const std::uint64_t now = now_ticks();
    // The LT delay argument is the CPU's lead over SystemC time. The usual case (no target waited
    // since the last sync) is built with inline sc_time arithmetic, exact below 2^53 ticks.
    sc_core::sc_time delay = sc_core::SC_ZERO_TIME;
    if (local_abs > now) {
        if (now == sync_base_ticks_) {
            // local_cycles_ grows by a few cycles between accesses: step the cached offset with
            // integer sc_time additions instead of a double multiplication per access.
            const std::uint64_t step = local_cycles_ - delay_cache_cycles_;
            if (local_cycles_ >= delay_cache_cycles_ && step < kPeriodMultiples) {
                delay_cache_time_ += period_multiples_[step];
            } else {
                delay_cache_time_ = period_time_ * static_cast<double>(local_cycles_);
            }
            delay_cache_cycles_ = local_cycles_;
            delay = delay_cache_time_;
        } else {
            delay = time_from_ticks(local_abs - now);
        }
    }
    bus->b_transport(trans_, delay);
    ++bus_transactions_;
    // Targets annotate (or wait); the CPU stalls for whole cycles until the access completes.
    const std::uint64_t done_abs = now_ticks() + static_cast<std::uint64_t>(delay.value());
    if (done_abs > local_abs) {
        const std::uint64_t stall = (done_abs - local_abs + period_ticks_ - 1) / period_ticks_;
        local_cycles_ += stall;
        stall_cycles_ += stall;
    }
    if (run_.stopped()) stop_at_ = 0;  // e.g. the firmware wrote its exit code
    if (trans_.is_dmi_allowed() && dmi_enabled_) request_dmi(address, length, command == tlm::TLM_WRITE_COMMAND);
    return trans_.is_response_ok();
}

const Cpu::DmiRegion* Cpu::find_dmi(std::uint32_t address, unsigned length, bool write) {
    const std::uint64_t last = std::uint64_t(address) + length - 1;
    for (const DmiRegion& r : dmi_regions_) {
        if (address >= r.start && last <= r.end && (write ? r.writable : r.readable)) return &r;
    }
    return nullptr;
}

const Cpu::DmiRegion* Cpu::request_dmi(std::uint32_t address, unsigned length, bool write) {
    if (!dmi_enabled_) return nullptr;
    auto& asked = write ? dmi_asked_write_ : dmi_asked_read_;
    const std::size_t page = address >> kPageShift;
    if (asked[page]) return nullptr;
    asked[page] = true;
    auto& denied = write ? dmi_denied_write_ : dmi_denied_read_;
    for (const DmiRange& d : denied)
        if (address >= d.start && address <= d.end) return nullptr;
    tlm::tlm_generic_payload request;
    request.set_command(write ? tlm::TLM_WRITE_COMMAND : tlm::TLM_READ_COMMAND);
    request.set_address(address);
    tlm::tlm_dmi dmi;
    ++dmi_requests_;
    if (!bus->get_direct_mem_ptr(request, dmi)) {
        // A denial names the range it holds for (IEEE 1666-2011 11.2.5): not asked again anywhere
        // in it until an invalidation covers part of it. A range without the address is malformed
        // and only this address's page stays marked.
        ++dmi_denials_;
        if (address >= dmi.get_start_address() && address <= dmi.get_end_address())
            denied.push_back({dmi.get_start_address(), dmi.get_end_address()});
        return nullptr;
    }
    if (dmi.get_dmi_ptr() == nullptr) return nullptr;
    if (address < dmi.get_start_address() || address > dmi.get_end_address()) return nullptr;  // malformed grant
    DmiRegion region;
    region.start = dmi.get_start_address();
    region.end = std::min<std::uint64_t>(dmi.get_end_address(), 0xFFFFFFFFull);
    region.ptr = dmi.get_dmi_ptr();
    region.readable = dmi.is_read_allowed();
    region.writable = dmi.is_write_allowed();
    region.read_latency = cycles_from_time(dmi.get_read_latency());
    region.write_latency = cycles_from_time(dmi.get_write_latency());
    // A new grant replaces any cached region it overlaps.
    dmi_regions_.erase(
        std::remove_if(dmi_regions_.begin(), dmi_regions_.end(),
                       [&](const DmiRegion& r) { return r.start <= region.end && region.start <= r.end; }),
        dmi_regions_.end());
    dmi_regions_.push_back(region);
    read_window_ = write_window_ = Window{};
    ++dmi_grants_;
    return find_dmi(address, length, write);
}

void Cpu::invalidate_direct_mem_ptr(sc_dt::uint64 start, sc_dt::uint64 end) {
    ++dmi_invalidations_;
    dmi_regions_.erase(std::remove_if(dmi_regions_.begin(), dmi_regions_.end(),
                                      [&](const DmiRegion& r) { return r.start <= end && start <= r.end; }),
                       dmi_regions_.end());
    read_window_ = write_window_ = Window{};
    // The target may grant now where it denied before.
    for (auto* denied : {&dmi_denied_read_, &dmi_denied_write_})
        denied->erase(std::remove_if(denied->begin(), denied->end(),
                                     [&](const DmiRange& d) { return d.start <= end && start <= d.end; }),
                      denied->end());
    const std::uint64_t first_page = std::min<std::uint64_t>(start, 0xFFFFFFFFull) >> kPageShift;
    const std::uint64_t last_page = std::min<std::uint64_t>(end, 0xFFFFFFFFull) >> kPageShift;
    for (std::uint64_t p = first_page; p <= last_page && start <= 0xFFFFFFFFull; ++p) {
        dmi_asked_read_[p] = dmi_asked_write_[p] = false;
    }
    // Decoded code from the region may no longer match memory: forget it and re-check its backing.
    for (auto& page : page_store_) {
        const std::uint64_t page_last = std::uint64_t(page->base) + kPageBytes - 1;
        if (page->base <= end && start <= page_last) {
            page->trusted = page->trust_checked = false;
            page->host = nullptr;
            std::memset(static_cast<void*>(page->slots), 0, sizeof page->slots);
            retire_blocks(*page);
        }
    }
    stop_at_ = 0;  // the executing block may be among them
}

Cpu::CodePage& Cpu::new_code_page(std::uint32_t address) {
    const std::size_t index = address >> kPageShift;
    page_store_.push_back(std::make_unique<CodePage>());
    CodePage* page = page_store_.back().get();
    page->base = static_cast<std::uint32_t>(index << kPageShift);
    pages_[index] = page;
    return *page;
}

inline Cpu::CodePage& Cpu::code_page(std::uint32_t address) {
    CodePage* page = pages_[address >> kPageShift];
    return page ? *page : new_code_page(address);
}

void Cpu::retire_blocks(CodePage& page) {
    if (page.blocks.empty()) return;
    for (auto& block : page.blocks) {
        page.block_at[(block->pc - page.base) >> 1] = nullptr;
        retired_blocks_.push_back(std::move(block));  // the executor may be inside one of them
    }
    page.blocks.clear();
    ++code_generation_;  // links may point at them
    stop_at_ = 0;        // leave the executing block at the next instruction boundary
}

void Cpu::invalidate_code(std::uint32_t address, std::uint32_t length) {
    // Slots whose instruction overlaps [address, address+length): a 32-bit instruction may start
    // one halfword before the range, possibly on the previous page. A block holds copies of its
    // slots, so the blocks of a page lose their validity with any of its decoded slots.
    const std::uint64_t first = address >= 2 ? address - 2u : 0u;
    const std::uint64_t last = std::uint64_t(address) + length - 1;
    for (std::uint64_t a = first & ~1ull; a <= last && a <= 0xFFFFFFFFull; a += 2) {
        CodePage* page = pages_[a >> kPageShift];
        if (!page) continue;
        rv::DecodedInsn& slot = page->slots[(a & (kPageBytes - 1)) >> 1];
        if (slot.op == Op::Undecoded) continue;
        slot.op = Op::Undecoded;
        retire_blocks(*page);
    }
    if (line_valid_ && address < std::uint64_t(line_base_) + line_bytes_ && line_base_ <= last) {
        line_valid_ = false;
        stop_at_ = 0;  // a block from the line leaves it: the next instruction fills the line again
    }
}

void Cpu::flush_code() {
    ++code_flushes_;
    for (auto& page : page_store_) {
        std::memset(static_cast<void*>(page->slots), 0, sizeof page->slots);
        retire_blocks(*page);
    }
    line_valid_ = false;  // fence.i clears the instruction cache (UG1629)
}

bool Cpu::fetch_bytes(std::uint32_t address, std::uint8_t* data, unsigned length) {
    if (!dmi_enabled_) return bus_transport(tlm::TLM_READ_COMMAND, address, data, length);
    if (const DmiRegion* r = find_dmi(address, length, false)) {
        std::memcpy(data, r->ptr + (address - r->start), length);
        local_cycles_ += r->read_latency;
        return true;
    }
    if (const DmiRegion* r = request_dmi(address, length, false)) {
        std::memcpy(data, r->ptr + (address - r->start), length);
        local_cycles_ += r->read_latency;
        return true;
    }
    return bus_transport(tlm::TLM_READ_COMMAND, address, data, length);
}

bool Cpu::fetch_fault(std::uint32_t pc, std::uint32_t address) {
    log::warning("cpu", "instruction fetch error at " + hex32(address) + " (pc " + hex32(pc) + ")");
    current_ = nullptr;
    raise(cause::kInstructionAccessFault, address);
    return false;
}

bool Cpu::fill_slot(CodePage& page, std::uint32_t pc, DecodedInsn& slot) {
    std::uint32_t raw = 0;
    const std::uint32_t offset = pc - page.base;
    if (page.trusted && offset + 4 <= kPageBytes) {
        std::memcpy(&raw, page.host + offset, 4);
    } else {
        std::uint8_t bytes[4] = {};
        if (page.trusted) {
            std::memcpy(bytes, page.host + offset, 2);
        } else if (!fetch_bytes(pc, bytes, 2)) {
            return fetch_fault(pc, pc);
        }
        if (rv::is_32bit(bytes[0]) && !fetch_bytes(pc + 2, bytes + 2, 2)) {
            return fetch_fault(pc, pc + 2);
        }
        std::memcpy(&raw, bytes, 4);
    }
    if (!rv::is_32bit(raw)) raw &= 0xFFFFu;
    slot = rv::decode(raw);
    slot.cycles = cpi_[static_cast<int>(slot.op)];
    if (page.trusted) {
        code_flag_[page.base >> kPageShift] = 1;
        if (offset + 4 > kPageBytes && page.base + kPageBytes != 0)
            code_flag_[(page.base + kPageBytes) >> kPageShift] = 1;
    }
    return true;
}

void Cpu::check_trust(CodePage& page) {
    page.trust_checked = true;
    const DmiRegion* r = find_dmi(page.base, kPageBytes, false);
    if (!r) r = request_dmi(page.base, kPageBytes, false);
    // Only zero-latency code memory is trusted: otherwise every fetch must pay its latency.
    page.trusted = r != nullptr && r->read_latency == 0;
    page.host = page.trusted ? r->ptr + (page.base - r->start) : nullptr;
}

Cpu::Block* Cpu::find_block(std::uint32_t pc, const void* const* handlers) {
    CodePage& page = code_page(pc);
    if (!page.trust_checked) check_trust(page);
    return page.trusted ? translate(page, pc, handlers, page.host, kPageBytes) : nullptr;
}

Cpu::Block* Cpu::line_block(std::uint32_t pc, const void* const* handlers) {
    CodePage& page = code_page(pc);
    if (page.trusted || !line_valid_ || pc - line_base_ >= line_bytes_) return nullptr;
    Block* block = page.block_at[(pc - page.base) >> 1];
    if (block) return block;
    return translate(page, pc, handlers, page.line_copy.get(), line_base_ + line_bytes_ - page.base);
}

Cpu::Block* Cpu::translate(CodePage& page, std::uint32_t pc, const void* const* handlers, const std::uint8_t* bytes,
                           std::uint32_t end) {
    auto block = std::make_unique<Block>();
    block->pc = pc;
    std::uint32_t address = pc;
    std::uint32_t cycles = 0;
    bool closed = false;  // its last instruction ends it
    while (block->insns.size() < kMaxBlockInstructions) {
        const std::uint32_t offset = address - page.base;
        if (offset + 2 > end) break;
        // An instruction that runs past the end (into the next page or line) is fetched on its own.
        if (rv::is_32bit(bytes[offset]) && offset + 4 > end) break;
        std::uint32_t raw = 0;
        std::memcpy(&raw, bytes + offset, rv::is_32bit(bytes[offset]) ? 4 : 2);
        DecodedInsn& slot = page.slots[offset >> 1];
        if (slot.op == Op::Undecoded || slot.raw != raw) {
            slot = rv::decode(raw);
            slot.cycles = cpi_[static_cast<int>(slot.op)];
        }
        cycles += slot.cycles;
        BlockInsn insn;
        insn.handler = handlers[static_cast<int>(slot.op)];
        insn.d = slot;
        insn.pc = address;
        insn.cycles_through = static_cast<std::uint16_t>(cycles);
        insn.index = static_cast<std::uint8_t>(block->insns.size());
        block->insns.push_back(insn);
        address += slot.length;
        if (ends_block(slot.op)) {
            closed = true;
            break;
        }
    }
    if (block->insns.empty()) return nullptr;
    code_flag_[page.base >> kPageShift] = 1;  // stores into its code retire its blocks
    block->check_cycles = cycles - block->insns.back().d.cycles;
    if (!closed) {
        BlockInsn end_marker;
        end_marker.handler = handlers[static_cast<int>(Op::Count)];
        end_marker.pc = address;
        end_marker.cycles_through = static_cast<std::uint16_t>(cycles);
        end_marker.index = static_cast<std::uint8_t>(block->insns.size());
        block->insns.push_back(end_marker);
    }
    page.block_at[(pc - page.base) >> 1] = block.get();
    page.blocks.push_back(std::move(block));
    return page.blocks.back().get();
}

inline bool Cpu::fetch_by_instruction(std::uint32_t pc, std::uint32_t& raw) {
    std::uint8_t bytes[4] = {};
    unsigned got = 0;
    if (fetch_bytes(pc, bytes, 4)) {
        got = 4;
    } else if (fetch_bytes(pc, bytes, 2)) {  // the 4-byte read may run off the end of a region
        got = 2;
        if (rv::is_32bit(bytes[0])) {
            return fetch_fault(pc, pc + 2);
        }
    } else {
        return fetch_fault(pc, pc);
    }
    std::memcpy(&raw, bytes, 4);
    if (!rv::is_32bit(raw) || got == 2) raw &= 0xFFFFu;
    return true;
}

bool Cpu::line_halfword(std::uint32_t address, std::uint16_t& half) {
    if (!line_valid_ || address - line_base_ >= line_bytes_) {
        const std::uint32_t base = address & ~(line_bytes_ - 1);
        if (!fetch_bytes(base, line_, line_bytes_)) return false;
        local_cycles_ += line_fill_extra_cycles_;
        line_base_ = base;
        line_valid_ = true;
        code_flag_[base >> kPageShift] = 1;  // the CPU's own stores into the line drop it
        // Blocks translated from this line are valid while the line reads the same.
        CodePage& page = code_page(base);
        if (!page.line_copy) page.line_copy = std::make_unique<std::uint8_t[]>(kPageBytes);
        std::uint8_t* copy = page.line_copy.get() + (base - page.base);
        if (!same_line(copy, line_, line_bytes_)) {
            retire_blocks(page);
            std::memcpy(copy, line_, line_bytes_);
        }
    }
    std::memcpy(&half, line_ + (address - line_base_), 2);
    return true;
}

bool Cpu::fetch_by_line(std::uint32_t pc, std::uint32_t& raw) {
    std::uint16_t low = 0, high = 0;
    if (!line_halfword(pc, low) || (rv::is_32bit(low) && !line_halfword(pc + 2, high))) {
        // A line that cannot be read whole (it runs into unmapped space): this instruction alone,
        // so that a fault names exactly the address of its own missing bytes.
        line_valid_ = false;
        return fetch_by_instruction(pc, raw);
    }
    raw = rv::is_32bit(low) ? (std::uint32_t(high) << 16) | low : low;
    return true;
}

const DecodedInsn* Cpu::fetch_slow(std::uint32_t pc) {
    CodePage& page = code_page(pc);
    if (!page.trust_checked) check_trust(page);
    DecodedInsn& slot = page.slots[(pc - page.base) >> 1];
    if (page.trusted) {
        if (slot.op == Op::Undecoded && !fill_slot(page, pc, slot)) return nullptr;
        return &slot;
    }
    // Untrusted memory: fetch every time (its timing and its contents), reuse the decode if unchanged.
    std::uint32_t raw = 0;
    if (!(fetch_by_line_ ? fetch_by_line(pc, raw) : fetch_by_instruction(pc, raw))) return nullptr;
    if (slot.op == Op::Undecoded || slot.raw != raw) {
        slot = rv::decode(raw);
        slot.cycles = cpi_[static_cast<int>(slot.op)];
    }
    return &slot;
}

template <unsigned N>
bool Cpu::load_checked(std::uint32_t address, std::uint32_t& value) {
    if (address & (N - 1)) {
        raise(cause::kLoadMisaligned, address);
        return false;
    }
    if (!watchpoints_.empty()) check_watch(address, N, false);
    return load_slow(address, N, value);
}

bool Cpu::load_slow(std::uint32_t address, unsigned length, std::uint32_t& value) {
    const DmiRegion* r = nullptr;
    if (dmi_enabled_ && !(r = find_dmi(address, length, false))) r = request_dmi(address, length, false);
    if (r) {
        // While watchpoints are set every access comes here, where they are checked.
        if (watchpoints_.empty()) read_window_ = {r->start, r->end, r->ptr, r->read_latency};
        value = 0;
        std::memcpy(&value, r->ptr + (address - r->start), length);
        local_cycles_ += r->read_latency;
        return true;
    }
    std::uint8_t bytes[4] = {};
    if (!bus_transport(tlm::TLM_READ_COMMAND, address, bytes, length)) {
        log::warning("cpu",
                     "load error at " + hex32(address) + " (pc " + hex32(pc_) + "): " + trans_.get_response_string());
        raise(cause::kLoadAccessFault, address);
        return false;
    }
    value = 0;
    std::memcpy(&value, bytes, length);
    return true;
}

template <unsigned N>
bool Cpu::store_checked(std::uint32_t address, std::uint32_t value) {
    if (address & (N - 1)) {
        raise(cause::kStoreMisaligned, address);
        return false;
    }
    if (!watchpoints_.empty()) check_watch(address, N, true);
    return store_slow(address, N, value);
}

bool Cpu::store_slow(std::uint32_t address, unsigned length, std::uint32_t value) {
    const DmiRegion* r = nullptr;
    if (dmi_enabled_ && !(r = find_dmi(address, length, true))) r = request_dmi(address, length, true);
    if (r) {
        if (watchpoints_.empty()) write_window_ = {r->start, r->end, r->ptr, r->write_latency};
        std::memcpy(r->ptr + (address - r->start), &value, length);
        local_cycles_ += r->write_latency;
    } else {
        std::uint8_t bytes[4];
        std::memcpy(bytes, &value, 4);
        if (!bus_transport(tlm::TLM_WRITE_COMMAND, address, bytes, length)) {
            log::warning("cpu", "store error at " + hex32(address) + " (pc " + hex32(pc_) +
                                    "): " + trans_.get_response_string());
            raise(cause::kStoreAccessFault, address);
            return false;
        }
    }
    if (code_flag_[address >> kPageShift]) invalidate_code(address, length);
    return true;
}

void Cpu::check_watch(std::uint32_t address, unsigned length, bool write) {
    for (const Watchpoint& w : watchpoints_) {
        const bool kind_matches = w.kind == BreakpointKind::AccessWatch ||
                                  (write ? w.kind == BreakpointKind::WriteWatch : w.kind == BreakpointKind::ReadWatch);
        const std::uint64_t w_last = std::uint64_t(w.address) + std::max<std::uint32_t>(w.length, 1) - 1;
        if (kind_matches && address <= w_last && w.address <= std::uint64_t(address) + length - 1) {
            watch_hit_ = true;
            watch_event_ = {HaltReason::Watchpoint, address, w.kind};
            return;
        }
    }
}

// ---------------------------------------------------------------------------------------------------
// Execution

void Cpu::thread() {
    quantum_keeper_.reset();
    start_quantum(now_ticks());
    if (debugger_) {
        debug_halt({HaltReason::Attached, pc_, {}});
    }
    while (!stopped_ && !run_.stopped()) {
        if (local_cycles_ >= budget_end_) {
            sync();
            if (stopped_ || run_.stopped()) break;
        }
        if (in_wfi_) {
            wait_for_interrupt();
            if (stopped_ || run_.stopped()) break;
        }
        if (interrupt_ready()) {
            take_interrupt();
            if (stopped_) break;
        }
        stop_at_ = budget_end_;
        execute();
    }
    // Bring SystemC time up to the CPU's own so the report's time covers the last instructions.
    const std::uint64_t target = sync_base_ticks_ + local_cycles_ * period_ticks_;
    if (target > now_ticks() && !run_.stopped()) sc_core::wait(time_from_ticks(target - now_ticks()));
}

// The executor runs instructions while local cycles < stop_at_, exactly as if it checked before
// every instruction: a cached block runs whole only when it cannot reach stop_at_ before its last
// instruction; after anything that adds cycles or calls out (a bus access, a latency, a stall, a
// code or DMI invalidation, all of which may move stop_at_) it checks again and leaves the block
// at the next instruction boundary when the rest no longer fits. Instructions outside the block
// cache (code without zero-latency DMI, a 32-bit instruction across a page end, the last few
// instructions before stop_at_, and all of them while a debugger is attached) run one at a time
// through the same handlers. Within a block the cycle and retired counts live in locals: the
// members are brought up to date (RVP_SYNC) before anything that can look at them.
//
// A block's last instruction goes on through the block's link for that exit (taken or falling
// through): the next block without a lookup, as long as no block was retired since the link was
// made (code_generation_) and the next block fits; else through the lookup, which sets the link.
//
// Locals: `cycles` = local cycles at the start of the running block plus its stalls so far (an
// instruction's own count is cycles + bi->cycles_through); `retired` = instructions retired before
// the block (bi->index more before bi); `links` = the running block's links.

// Resolves an instruction's rm field; false for reserved modes (including a reserved frm).
#define RVP_ROUNDING(out)                                                         \
    const unsigned out##_field = bi->d.rm == rv::kRoundDynamic ? frm_ : bi->d.rm; \
    if (out##_field > 4) goto illegal_instruction;                                \
    const auto out = static_cast<fpu::Rounding>(out##_field)

#define RVP_NEXT goto*(++bi)->handler
// Members up to date for instruction bi, its own cycles charged, not yet retired.
#define RVP_SYNC() \
    (local_cycles_ = cycles + bi->cycles_through, instret_ = retired + bi->index, pc_ = bi->pc, current_ = &bi->d)
// bi retires and execution goes on at next_pc, looked up.
#define RVP_END_BLOCK(next_pc)        \
    {                                 \
        cycles += bi->cycles_through; \
        retired += bi->index + 1u;    \
        pc = (next_pc);               \
        goto after_instruction;       \
    }
// bi, the block's last instruction, retires and execution goes on at next_pc through link `slot`.
#define RVP_EXIT(next_pc, slot)       \
    {                                 \
        cycles += bi->cycles_through; \
        retired += bi->index + 1u;    \
        pc = (next_pc);               \
        exit_link = &links[slot];     \
        goto chain;                   \
    }
// bi took a trap instead of retiring (the members hold the handler's pc and the trap's cycles).
#define RVP_TRAPPED             \
    {                           \
        cycles = local_cycles_; \
        retired = instret_;     \
        pc = pc_;               \
        goto after_instruction; \
    }
// bi is done (its cycles may have grown): on in this block while the rest still fits.
#define RVP_CONTINUE()                                 \
    {                                                  \
        if (cycles + block_check < stop_at_) RVP_NEXT; \
        RVP_END_BLOCK(bi->pc + bi->d.length);          \
    }
// After RVP_SYNC and an out-of-line call that completed.
#define RVP_RESUME()                                 \
    {                                                \
        cycles = local_cycles_ - bi->cycles_through; \
        RVP_CONTINUE();                              \
    }
#define RVP_RD x[bi->d.rd]
#define RVP_RS1 x[bi->d.rs1]
#define RVP_RS2 x[bi->d.rs2]
#define RVP_IMM static_cast<std::uint32_t>(bi->d.imm)
#define RVP_FD f[bi->d.rd]
#define RVP_FS1 f[bi->d.rs1]
#define RVP_FS2 f[bi->d.rs2]
#define RVP_FS3 f[bi->d.rs3]

void Cpu::execute() {
    // One label per operation, in enum order, and the end marker of a block (Op::Count).
    static const void* const handlers[] = {
#define RVP_HANDLER(op, name) &&op_##op,
        RVP_RV_OPERATIONS(RVP_HANDLER)
#undef RVP_HANDLER
            && block_end,
    };
    static_assert(sizeof handlers / sizeof handlers[0] == static_cast<std::size_t>(Op::Count) + 1,
                  "one handler per operation and the end marker");

    std::uint32_t* const x = x_;
    std::uint32_t* const f = f_;
    const bool debugging = debugger_ != nullptr;
    std::uint32_t pc = pc_;
    std::uint64_t cycles = local_cycles_;
    std::uint64_t retired = instret_;
    std::uint64_t block_check = 0;  // the running block's check_cycles
    const BlockInsn* bi = nullptr;
    BlockLink* links = nullptr;
    BlockLink* exit_link = nullptr;  // the link the last block left by, to be set by the lookup
    BlockInsn single[2];             // an instruction run on its own, and its end marker
    BlockLink single_links[2];       // never set: nothing chains from a lone instruction
    single[1].handler = &&single_end;
    single[1].index = 1;

dispatch:
    if (cycles >= stop_at_) goto leave;
    if (!debugging) {
        const CodePage* page = pages_[pc >> kPageShift];
        Block* block = nullptr;  // only trusted pages have blocks: others are not looked into
        if (page && page->trusted) block = page->block_at[(pc & (kPageBytes - 1)) >> 1];
        if (!block && (!page || page->trusted || !page->trust_checked)) block = find_block(pc, handlers);
        if (block) {
            if (exit_link && links != single_links) *exit_link = {pc, code_generation_, block};
            exit_link = nullptr;
            if (cycles + block->check_cycles < stop_at_) {
                block_check = block->check_cycles;
                links = block->links;
                bi = block->insns.data();
                goto * bi->handler;
            }
        } else if (page && !page->trusted && fetch_by_line_ && line_valid_ && pc - line_base_ < line_bytes_) {
            // Fetching from the line buffer costs nothing and changes nothing: the line's block
            // (valid while the line reads the same) runs without going through the fetch.
            Block* from_line = page->block_at[(pc & (kPageBytes - 1)) >> 1];
            if (from_line && cycles + from_line->check_cycles < stop_at_) {
                exit_link = nullptr;
                block_check = from_line->check_cycles;
                links = from_line->links;
                bi = from_line->insns.data();
                goto * bi->handler;
            }
        }
    }
    exit_link = nullptr;
    {
        local_cycles_ = cycles;
        instret_ = retired;
        pc_ = pc;
        const DecodedInsn* d = fetch_slow(pc);  // may stall on the bus
        if (!d) RVP_TRAPPED;
        cycles = local_cycles_;
        if (debugging) {
            if (debugger_ && !breakpoints_.empty() && breakpoints_.count(pc) &&
                !(skip_breakpoint_ && skip_breakpoint_pc_ == pc)) {
                debug_halt({HaltReason::Breakpoint, pc, {}});
                pc = pc_;  // the client may have changed pc or detached
                goto dispatch;
            }
            skip_breakpoint_ = false;
        } else if (fetch_by_line_) {
            // The line buffer holds the instruction (the fetch above filled it if needed): a block
            // from the line runs while the line stays; it is never a link target, as entering it
            // must go through that fetch.
            Block* block = line_block(pc, handlers);
            if (block && cycles + block->check_cycles < stop_at_) {
                block_check = block->check_cycles;
                links = block->links;
                bi = block->insns.data();
                goto * bi->handler;
            }
        }
        single[0].handler = handlers[static_cast<int>(d->op)];
        single[0].d = *d;
        single[0].pc = pc;
        single[0].cycles_through = d->cycles;
        single[1].pc = pc + d->length;
        single[1].cycles_through = d->cycles;
        block_check = 0;
        links = single_links;
        bi = single;
        goto * bi->handler;
    }

chain:
    if (exit_link->pc == pc && exit_link->generation == code_generation_) {
        Block* next = exit_link->block;
        if (cycles + next->check_cycles < stop_at_) {
            exit_link = nullptr;
            block_check = next->check_cycles;
            links = next->links;
            bi = next->insns.data();
            goto * bi->handler;
        }
    }
    goto after_instruction;

after_instruction:
    if (debugging) {
        local_cycles_ = cycles;
        instret_ = retired;
        pc_ = pc;
        debug_after_step();
        pc = pc_;
    }
    goto dispatch;

leave:
    local_cycles_ = cycles;
    instret_ = retired;
    pc_ = pc;
    current_ = nullptr;
    retired_blocks_.clear();  // no block is executing now
    return;

block_end:
    cycles += bi->cycles_through;
    retired += bi->index;
    pc = bi->pc;
    exit_link = &links[1];
    goto chain;

single_end:  // after a lone instruction that fell through
    cycles += bi->cycles_through;
    retired += 1;
    pc = bi->pc;
    goto after_instruction;

op_LUI:
    RVP_RD = RVP_IMM;
    RVP_NEXT;
op_AUIPC:
    RVP_RD = bi->pc + RVP_IMM;
    RVP_NEXT;
op_JAL:
    RVP_RD = bi->pc + bi->d.length;
    RVP_EXIT(bi->pc + RVP_IMM, 0);
op_JALR : {
    const std::uint32_t target = (RVP_RS1 + RVP_IMM) & ~1u;  // before rd is written: rd may be rs1
    RVP_RD = bi->pc + bi->d.length;
    RVP_EXIT(target, 0);  // the link holds the target seen last
}
#define RVP_BRANCH(OP, COND)           \
    op_##OP : if (COND) {              \
        cycles += branch_taken_extra_; \
        RVP_EXIT(bi->pc + RVP_IMM, 0); \
    }                                  \
    RVP_EXIT(bi->pc + bi->d.length, 1);
    RVP_BRANCH(BEQ, RVP_RS1 == RVP_RS2)
    RVP_BRANCH(BNE, RVP_RS1 != RVP_RS2)
    RVP_BRANCH(BLT, static_cast<std::int32_t>(RVP_RS1) < static_cast<std::int32_t>(RVP_RS2))
    RVP_BRANCH(BGE, static_cast<std::int32_t>(RVP_RS1) >= static_cast<std::int32_t>(RVP_RS2))
    RVP_BRANCH(BLTU, RVP_RS1 < RVP_RS2)
    RVP_BRANCH(BGEU, RVP_RS1 >= RVP_RS2)
#undef RVP_BRANCH

// Loads and stores: an aligned access inside the DMI window used last runs inline; anything else
// (misaligned, another region, b_transport, watchpoints) goes out of line with the members synced.
#define RVP_LOAD(OP, N, TYPE, DEST)                                                \
    op_##OP : {                                                                    \
        const std::uint32_t address = RVP_RS1 + RVP_IMM;                           \
        if ((address & (N - 1)) == 0 && address >= read_window_.start &&           \
            std::uint64_t(address) + (N - 1) <= read_window_.end) {                \
            TYPE v;                                                                \
            std::memcpy(&v, read_window_.ptr + (address - read_window_.start), N); \
            DEST = static_cast<std::uint32_t>(v);                                  \
            if (read_window_.latency == 0) RVP_NEXT;                               \
            cycles += read_window_.latency;                                        \
            RVP_CONTINUE();                                                        \
        }                                                                          \
        std::uint32_t v;                                                           \
        RVP_SYNC();                                                                \
        if (!load_checked<N>(address, v)) RVP_TRAPPED;                             \
        DEST = static_cast<std::uint32_t>(static_cast<TYPE>(v));                   \
        RVP_RESUME();                                                              \
    }
    RVP_LOAD(LB, 1, std::int8_t, RVP_RD)
    RVP_LOAD(LH, 2, std::int16_t, RVP_RD)
    RVP_LOAD(LW, 4, std::uint32_t, RVP_RD)
    RVP_LOAD(LBU, 1, std::uint8_t, RVP_RD)
    RVP_LOAD(LHU, 2, std::uint16_t, RVP_RD)
    RVP_LOAD(FLW, 4, std::uint32_t, RVP_FD)
#undef RVP_LOAD
#define RVP_STORE(OP, N, VALUE)                                                          \
    op_##OP : {                                                                          \
        const std::uint32_t address = RVP_RS1 + RVP_IMM;                                 \
        const std::uint32_t value = VALUE;                                               \
        if ((address & (N - 1)) == 0 && address >= write_window_.start &&                \
            std::uint64_t(address) + (N - 1) <= write_window_.end) {                     \
            std::memcpy(write_window_.ptr + (address - write_window_.start), &value, N); \
            const bool code = code_flag_[address >> kPageShift] != 0;                    \
            if (write_window_.latency == 0 && !code) RVP_NEXT;                           \
            cycles += write_window_.latency;                                             \
            if (code) {                                                                  \
                RVP_SYNC();                                                              \
                invalidate_code(address, N);                                             \
            }                                                                            \
            RVP_CONTINUE();                                                              \
        }                                                                                \
        RVP_SYNC();                                                                      \
        if (!store_checked<N>(address, value)) RVP_TRAPPED;                              \
        RVP_RESUME();                                                                    \
    }
    RVP_STORE(SB, 1, RVP_RS2)
    RVP_STORE(SH, 2, RVP_RS2)
    RVP_STORE(SW, 4, RVP_RS2)
    RVP_STORE(FSW, 4, RVP_FS2)
#undef RVP_STORE

op_ADDI:
    RVP_RD = RVP_RS1 + RVP_IMM;
    RVP_NEXT;
op_SLTI:
    RVP_RD = static_cast<std::int32_t>(RVP_RS1) < bi->d.imm;
    RVP_NEXT;
op_SLTIU:
    RVP_RD = RVP_RS1 < RVP_IMM;
    RVP_NEXT;
op_XORI:
    RVP_RD = RVP_RS1 ^ RVP_IMM;
    RVP_NEXT;
op_ORI:
    RVP_RD = RVP_RS1 | RVP_IMM;
    RVP_NEXT;
op_ANDI:
    RVP_RD = RVP_RS1 & RVP_IMM;
    RVP_NEXT;
op_SLLI:
    RVP_RD = RVP_RS1 << RVP_IMM;
    RVP_NEXT;
op_SRLI:
    RVP_RD = RVP_RS1 >> RVP_IMM;
    RVP_NEXT;
op_SRAI:
    RVP_RD = static_cast<std::uint32_t>(static_cast<std::int32_t>(RVP_RS1) >> RVP_IMM);
    RVP_NEXT;
op_ADD:
    RVP_RD = RVP_RS1 + RVP_RS2;
    RVP_NEXT;
op_SUB:
    RVP_RD = RVP_RS1 - RVP_RS2;
    RVP_NEXT;
op_SLL:
    RVP_RD = RVP_RS1 << (RVP_RS2 & 31);
    RVP_NEXT;
op_SLT:
    RVP_RD = static_cast<std::int32_t>(RVP_RS1) < static_cast<std::int32_t>(RVP_RS2);
    RVP_NEXT;
op_SLTU:
    RVP_RD = RVP_RS1 < RVP_RS2;
    RVP_NEXT;
op_XOR:
    RVP_RD = RVP_RS1 ^ RVP_RS2;
    RVP_NEXT;
op_SRL:
    RVP_RD = RVP_RS1 >> (RVP_RS2 & 31);
    RVP_NEXT;
op_SRA:
    RVP_RD = static_cast<std::uint32_t>(static_cast<std::int32_t>(RVP_RS1) >> (RVP_RS2 & 31));
    RVP_NEXT;
op_OR:
    RVP_RD = RVP_RS1 | RVP_RS2;
    RVP_NEXT;
op_AND:
    RVP_RD = RVP_RS1 & RVP_RS2;
    RVP_NEXT;
op_MUL:
    RVP_RD = RVP_RS1 * RVP_RS2;
    RVP_NEXT;
op_MULH:
    RVP_RD = static_cast<std::uint32_t>(
        (std::int64_t(static_cast<std::int32_t>(RVP_RS1)) * std::int64_t(static_cast<std::int32_t>(RVP_RS2))) >> 32);
    RVP_NEXT;
op_MULHSU:
    RVP_RD =
        static_cast<std::uint32_t>((std::int64_t(static_cast<std::int32_t>(RVP_RS1)) * std::int64_t(RVP_RS2)) >> 32);
    RVP_NEXT;
op_MULHU:
    RVP_RD = static_cast<std::uint32_t>((std::uint64_t(RVP_RS1) * RVP_RS2) >> 32);
    RVP_NEXT;
op_DIV : {
    const std::uint32_t a = RVP_RS1, b = RVP_RS2;
    if (b == 0)
        RVP_RD = 0xFFFFFFFFu;
    else if (a == kSign && b == 0xFFFFFFFFu)
        RVP_RD = kSign;
    else
        RVP_RD = static_cast<std::uint32_t>(static_cast<std::int32_t>(a) / static_cast<std::int32_t>(b));
    RVP_NEXT;
}
op_DIVU : {
    const std::uint32_t a = RVP_RS1, b = RVP_RS2;
    RVP_RD = b == 0 ? 0xFFFFFFFFu : a / b;
    RVP_NEXT;
}
op_REM : {
    const std::uint32_t a = RVP_RS1, b = RVP_RS2;
    if (b == 0)
        RVP_RD = a;
    else if (a == kSign && b == 0xFFFFFFFFu)
        RVP_RD = 0;
    else
        RVP_RD = static_cast<std::uint32_t>(static_cast<std::int32_t>(a) % static_cast<std::int32_t>(b));
    RVP_NEXT;
}
op_REMU : {
    const std::uint32_t a = RVP_RS1, b = RVP_RS2;
    RVP_RD = b == 0 ? a : a % b;
    RVP_NEXT;
}
op_FENCE:
    RVP_NEXT;
op_FENCE_I:
    flush_code();
    RVP_EXIT(bi->pc + bi->d.length, 1);
op_ECALL:
    RVP_SYNC();
    raise(cause::kEcallFromM, 0);
    RVP_TRAPPED;
op_EBREAK:
    RVP_SYNC();
    raise(cause::kBreakpoint, bi->pc);
    RVP_TRAPPED;
op_MRET : {
    const std::uint32_t target = mepc_;
    mstatus_mie_ = mstatus_mpie_;
    mstatus_mpie_ = true;
    stop_at_ = 0;  // interrupts may be enabled again
    RVP_EXIT(target, 0);
}
op_WFI:
    if ((mip_ & mie_) == 0) {
        in_wfi_ = true;
        stop_at_ = 0;
    }
    RVP_EXIT(bi->pc + bi->d.length, 1);
op_CSRRW:
op_CSRRS:
op_CSRRC:
op_CSRRWI:
op_CSRRSI:
op_CSRRCI : {
    RVP_SYNC();  // mcycle and minstret read the members
    const Op op = bi->d.op;
    const auto number = static_cast<std::uint16_t>(bi->d.imm);
    const std::uint32_t source = op >= Op::CSRRWI ? bi->d.rs1 : RVP_RS1;
    const bool is_write = op == Op::CSRRW || op == Op::CSRRWI;
    std::uint32_t old;
    if (!read_csr(number, old)) goto illegal_instruction;
    if (is_write || bi->d.rs1 != 0) {  // csrrs/csrrc with x0 (or uimm 0) do not write
        std::uint32_t value = source;
        if (op == Op::CSRRS || op == Op::CSRRSI)
            value = old | source;
        else if (op == Op::CSRRC || op == Op::CSRRCI)
            value = old & ~source;
        if (!write_csr(number, value)) goto illegal_instruction;
    }
    RVP_RD = old;
    RVP_EXIT(bi->pc + bi->d.length, 1);
}
op_FMADD : {
    RVP_ROUNDING(rm);
    RVP_FD = fpu::fma(RVP_FS1, RVP_FS2, RVP_FS3, rm, fflags_);
    RVP_NEXT;
}
op_FMSUB : {
    RVP_ROUNDING(rm);
    RVP_FD = fpu::fma(RVP_FS1, RVP_FS2, RVP_FS3 ^ kSign, rm, fflags_);
    RVP_NEXT;
}
op_FNMSUB : {
    RVP_ROUNDING(rm);
    RVP_FD = fpu::fma(RVP_FS1 ^ kSign, RVP_FS2, RVP_FS3, rm, fflags_);
    RVP_NEXT;
}
op_FNMADD : {
    RVP_ROUNDING(rm);
    RVP_FD = fpu::fma(RVP_FS1 ^ kSign, RVP_FS2, RVP_FS3 ^ kSign, rm, fflags_);
    RVP_NEXT;
}
op_FADD : {
    RVP_ROUNDING(rm);
    RVP_FD = fpu::add(RVP_FS1, RVP_FS2, rm, fflags_);
    RVP_NEXT;
}
op_FSUB : {
    RVP_ROUNDING(rm);
    RVP_FD = fpu::sub(RVP_FS1, RVP_FS2, rm, fflags_);
    RVP_NEXT;
}
op_FMUL : {
    RVP_ROUNDING(rm);
    RVP_FD = fpu::mul(RVP_FS1, RVP_FS2, rm, fflags_);
    RVP_NEXT;
}
op_FDIV : {
    RVP_ROUNDING(rm);
    RVP_FD = fpu::div(RVP_FS1, RVP_FS2, rm, fflags_);
    RVP_NEXT;
}
op_FSQRT : {
    RVP_ROUNDING(rm);
    RVP_FD = fpu::sqrt(RVP_FS1, rm, fflags_);
    RVP_NEXT;
}
op_FSGNJ:
    RVP_FD = (RVP_FS1 & ~kSign) | (RVP_FS2 & kSign);
    RVP_NEXT;
op_FSGNJN:
    RVP_FD = (RVP_FS1 & ~kSign) | (~RVP_FS2 & kSign);
    RVP_NEXT;
op_FSGNJX:
    RVP_FD = RVP_FS1 ^ (RVP_FS2 & kSign);
    RVP_NEXT;
op_FMIN:
    RVP_FD = fpu::min(RVP_FS1, RVP_FS2, fflags_);
    RVP_NEXT;
op_FMAX:
    RVP_FD = fpu::max(RVP_FS1, RVP_FS2, fflags_);
    RVP_NEXT;
op_FCVT_W_S : {
    RVP_ROUNDING(rm);
    RVP_RD = static_cast<std::uint32_t>(fpu::to_int32(RVP_FS1, rm, fflags_));
    RVP_NEXT;
}
op_FCVT_WU_S : {
    RVP_ROUNDING(rm);
    RVP_RD = fpu::to_uint32(RVP_FS1, rm, fflags_);
    RVP_NEXT;
}
op_FMV_X_W:
    RVP_RD = RVP_FS1;
    RVP_NEXT;
op_FEQ:
    RVP_RD = fpu::eq(RVP_FS1, RVP_FS2, fflags_);
    RVP_NEXT;
op_FLT:
    RVP_RD = fpu::lt(RVP_FS1, RVP_FS2, fflags_);
    RVP_NEXT;
op_FLE:
    RVP_RD = fpu::le(RVP_FS1, RVP_FS2, fflags_);
    RVP_NEXT;
op_FCLASS:
    RVP_RD = fpu::classify(RVP_FS1);
    RVP_NEXT;
op_FCVT_S_W : {
    RVP_ROUNDING(rm);
    RVP_FD = fpu::from_int32(static_cast<std::int32_t>(RVP_RS1), rm, fflags_);
    RVP_NEXT;
}
op_FCVT_S_WU : {
    RVP_ROUNDING(rm);
    RVP_FD = fpu::from_uint32(RVP_RS1, rm, fflags_);
    RVP_NEXT;
}
op_FMV_W_X:
    RVP_FD = RVP_RS1;
    RVP_NEXT;
op_Undecoded:
op_Illegal:
illegal_instruction:
    RVP_SYNC();
    raise(cause::kIllegalInstruction, bi->d.raw);
    RVP_TRAPPED;
}
#undef RVP_ROUNDING
#undef RVP_NEXT
#undef RVP_SYNC
#undef RVP_END_BLOCK
#undef RVP_EXIT
#undef RVP_TRAPPED
#undef RVP_CONTINUE
#undef RVP_RESUME
#undef RVP_RD
#undef RVP_RS1
#undef RVP_RS2
#undef RVP_IMM
#undef RVP_FD
#undef RVP_FS1
#undef RVP_FS2
#undef RVP_FS3

// ---------------------------------------------------------------------------------------------------
// Debugging

void Cpu::debug_after_step() {
    if (!debugger_ || stopped_) return;
    if (watch_hit_) {
        watch_hit_ = false;
        debug_halt(watch_event_);
    } else if (stepping_) {
        debug_halt({HaltReason::Step, pc_, {}});
    }
}

void Cpu::debug_halt(const HaltEvent& event) {
    if (!debugger_) return;
    const ResumeAction action = debugger_->halted(event);
    switch (action) {
    case ResumeAction::Continue: stepping_ = false; break;
    case ResumeAction::Step: stepping_ = true; break;
    case ResumeAction::Detach:
        debugger_ = nullptr;
        stepping_ = false;
        breakpoints_.clear();
        watchpoints_.clear();
        break;
    case ResumeAction::Kill:
        run_.fail(StopKind::Error, "the debugger killed the run");
        stopped_ = true;
        break;
    }
    skip_breakpoint_ = true;  // resuming on a breakpoint executes that instruction first
    skip_breakpoint_pc_ = pc_;
    stop_at_ = 0;  // re-evaluate the loop (debugger or not, pending interrupts)
}

bool Cpu::read_register(unsigned regno, std::uint32_t& value) {
    if (regno < 32) {
        value = x_[regno];
        return true;
    }
    if (regno == 32) {
        value = pc_;
        return true;
    }
    if (regno >= 33 && regno < 65) {
        value = f_[regno - 33];
        return true;
    }
    if (regno >= 65 && regno < 65 + 4096) return read_csr(static_cast<std::uint16_t>(regno - 65), value);
    return false;
}

bool Cpu::write_register(unsigned regno, std::uint32_t value) {
    if (regno == 0) return true;  // x0 stays zero
    if (regno < 32) {
        x_[regno] = value;
        return true;
    }
    if (regno == 32) {
        pc_ = value & ~1u;
        return true;
    }
    if (regno >= 33 && regno < 65) {
        f_[regno - 33] = value;
        return true;
    }
    if (regno >= 65 && regno < 65 + 4096) {
        std::uint32_t old;
        const auto number = static_cast<std::uint16_t>(regno - 65);
        return read_csr(number, old) && write_csr(number, value);
    }
    return false;
}

bool Cpu::read_memory(std::uint32_t address, std::uint8_t* data, std::size_t length) {
    tlm::tlm_generic_payload t;
    t.set_command(tlm::TLM_READ_COMMAND);
    t.set_address(address);
    t.set_data_ptr(data);
    t.set_data_length(static_cast<unsigned>(length));
    t.set_streaming_width(static_cast<unsigned>(length));
    DebugAccessTime at(local_time() - sc_core::sc_time_stamp());
    t.set_extension(&at);
    const bool ok = bus->transport_dbg(t) == length;
    t.clear_extension(&at);
    return ok;
}

bool Cpu::write_memory(std::uint32_t address, const std::uint8_t* data, std::size_t length) {
    std::vector<std::uint8_t> copy(data, data + length);
    tlm::tlm_generic_payload t;
    t.set_command(tlm::TLM_WRITE_COMMAND);
    t.set_address(address);
    t.set_data_ptr(copy.data());
    t.set_data_length(static_cast<unsigned>(length));
    t.set_streaming_width(static_cast<unsigned>(length));
    DebugAccessTime at(local_time() - sc_core::sc_time_stamp());
    t.set_extension(&at);
    const bool ok = bus->transport_dbg(t) == length;
    t.clear_extension(&at);
    if (length > 0) invalidate_code(address, static_cast<std::uint32_t>(length));
    return ok;
}

bool Cpu::insert_breakpoint(BreakpointKind kind, std::uint32_t address, std::uint32_t length) {
    if (kind == BreakpointKind::Software || kind == BreakpointKind::Hardware) {
        breakpoints_.insert(address);
    } else {
        watchpoints_.push_back({kind, address, length});
        read_window_ = write_window_ = Window{};  // accesses go the checked way while watchpoints exist
    }
    stop_at_ = 0;
    return true;
}

bool Cpu::remove_breakpoint(BreakpointKind kind, std::uint32_t address, std::uint32_t length) {
    if (kind == BreakpointKind::Software || kind == BreakpointKind::Hardware) {
        return breakpoints_.erase(address) > 0;
    }
    const auto it = std::find_if(watchpoints_.begin(), watchpoints_.end(), [&](const Watchpoint& w) {
        return w.kind == kind && w.address == address && w.length == length;
    });
    if (it == watchpoints_.end()) return false;
    watchpoints_.erase(it);
    return true;
}

// ---------------------------------------------------------------------------------------------------
// Metrics

nlohmann::ordered_json Cpu::metrics() const {
    nlohmann::ordered_json m;
    const std::uint64_t cycles = raw_cycles();
    m["instructions"] = instret_;
    m["cycles"] = cycles;
    m["cpi"] = instret_ ? static_cast<double>(cycles) / static_cast<double>(instret_) : 0.0;
    // CPI of the cycles the core executed: a firmware that sleeps in WFI most of the run has a total
    // CPI far above what its code costs.
    const std::uint64_t wfi_cycles = std::min(cycles, wfi_ticks_ / period_ticks_);
    m["busy_cpi"] = instret_ ? static_cast<double>(cycles - wfi_cycles) / static_cast<double>(instret_) : 0.0;
    m["wfi_cycles"] = wfi_cycles;
    m["wfi_time_s"] = static_cast<double>(wfi_ticks_) / static_cast<double>(units_per_ps_) * 1e-12;
    m["traps"] = traps_;
    m["interrupts"] = interrupts_;
    m["bus_transactions"] = bus_transactions_;
    m["stall_cycles"] = stall_cycles_;
    m["dmi_grants"] = dmi_grants_;
    m["dmi_invalidations"] = dmi_invalidations_;
    m["dmi_requests"] = dmi_requests_;
    m["dmi_denials"] = dmi_denials_;
    m["code_cache_flushes"] = code_flushes_;
    m["pc"] = hex32(pc_);
    return m;
}

}  // namespace rvp
