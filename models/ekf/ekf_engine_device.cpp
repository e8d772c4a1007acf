#include "models/ekf/ekf_engine_device.h"

#include <algorithm>
#include <chrono>
#include <cstring>

#include <fmt/core.h>

#include "core/input_error.h"
#include "core/log.h"
#include "models/common/core_activity.h"
#include "models/common/tlm_memory.h"

namespace rvp {

namespace {
#define RVP_REGS_FILE "models/ekf/ekf_regs.def"
#include "models/common/register_fields.inc"
#undef RVP_REGS_FILE

constexpr const char* kOpNames[] = {"predict", "add_landmark", "update", "associate"};
constexpr std::uint32_t kOpCount = 4;
constexpr std::uint32_t kOpAssociate = 3;
constexpr std::uint64_t kRamb36Bits = 32768;  // data bits of one Virtex-5 RAMB36 (1K x 32)

std::uint64_t store_bytes(std::uint32_t capacity) { return 4ull * ekf::store_words(capacity); }
std::uint32_t capacity_for(std::uint32_t landmarks) { return 3 + 3 * landmarks; }
bool inside(std::uint64_t address, std::uint64_t bytes, std::uint64_t base, std::uint64_t size) {
    return address >= base && address - base <= size && bytes <= size - (address - base);
}
}  // namespace

nlohmann::ordered_json EkfOperation::to_json() const {
    return {{"op", op < kOpCount ? kOpNames[op] : "?"},
            {"n", n},
            {"slot", slot},
            {"start_s", start.to_seconds()},
            {"done_s", done.to_seconds()},
            {"cycles", cycles},
            {"stall_cycles", stall_cycles}};
}

namespace {
// The line size is the design's (the write combining and the read-ahead share the 64-byte line), so
// only the fetchers and the buffer are keys.
constexpr DmaKeyNames kDmaKeys{nullptr, "dma_outstanding", "dma_read_ahead", "dma_write_queue"};

DmaSettings checked_dma_settings(const config::Section& cfg) {
    using ekf::Ddr2StorePort;
    DmaSettings s = dma_settings(cfg, kDmaKeys, Ddr2StorePort::kDmaPipelined, Ddr2StorePort::kDmaSimple);
    const DmaPort::Limits& l = s.limits;
    if (l.queue_bytes % Ddr2StorePort::kLineBytes != 0)
        throw InputError(s.queue, fmt::format("{} is {} B: the read-ahead buffer holds whole {}-byte lines",
                                              s.queue_name, l.queue_bytes, Ddr2StorePort::kLineBytes));
    if (l.queue_bytes < std::uint64_t{l.outstanding} * Ddr2StorePort::kLineBytes)
        throw InputError(s.queue,
                         fmt::format("{} is {} B but {} = {} line reads need {} B to land in; allowed: at least "
                                     "outstanding x 64 B",
                                     s.queue_name, l.queue_bytes, s.outstanding_name, l.outstanding,
                                     std::uint64_t{l.outstanding} * Ddr2StorePort::kLineBytes));
    return s;
}
}  // namespace

config::ModelSpec EkfEngine::config_spec() {
    using config::Kind;
    config::ModelSpec spec = ekf::ekf_config_spec();
    spec.keys.push_back(dma_preset_key("4 line reads in flight, 2 KiB read-ahead, writes posted unlimited",
                                       "1 line read in flight, 64 B read-ahead, 1 write in flight"));
    spec.keys.push_back({kDmaKeys.outstanding,
                         Kind::Integer,
                         "4",
                         "1",
                         std::to_string(ekf::Ddr2StorePort::kMaxOutstanding),
                         {},
                         "64-byte line reads of the DDR2 store kept in flight (ekf.sigma = ddr2); default: from "
                         "ekf.dma"});
    spec.keys.push_back({kDmaKeys.queue,
                         Kind::Size,
                         "2KiB",
                         "64B",
                         "64KiB",
                         {},
                         "read-ahead buffer of the DDR2 store in bytes, whole 64-byte lines, at least outstanding "
                         "x 64 B (ekf.sigma = ddr2); default: from ekf.dma"});
    // The store's write-combined line writes (ekf.sigma = ddr2).
    spec.keys.push_back(dma_write_queue_key(kDmaKeys.write_queue, "unlimited", "1"));
    return spec;
}

const std::vector<RegisterSpec>& EkfEngine::register_table() {
#define RVP_REGS_FILE "models/ekf/ekf_regs.def"
    static const std::vector<RegisterSpec> table = {
#include "models/common/register_specs.inc"
    };
#undef RVP_REGS_FILE
    return table;
}

EkfEngine::EkfEngine(sc_core::sc_module_name name, const config::Section& cfg, RunControl& run,
                     const MemoryWindow& ddr2, std::uint64_t bram_base, std::uint64_t bram_size)
    : RegisterDevice(name, register_table()),
      dma_settings_(checked_dma_settings(cfg)),
      dma("dma", this->name(), ddr2, dma_settings_.limits),
      bram("bram"),
      run_(run),
      backend_kind_(cfg.choice(ekf::kEngineModels, "model")),
      sigma_in_bram_(cfg.choice(ekf::kStateStores, "sigma") == ekf::StateStore::Bram),
      max_landmarks_(static_cast<std::uint32_t>(cfg.integer("max_landmarks"))),
      period_(1.0 / cfg.frequency_hz("clock"), sc_core::SC_SEC),
      bram_base_(bram_base),
      bram_words_(static_cast<std::size_t>(bram_size / 4), 0) {
    const std::uint32_t capacity = capacity_for(max_landmarks_);
    if (sigma_in_bram_ && store_bytes(capacity) > bram_size) {
        std::uint32_t fits = 0;
        while (store_bytes(capacity_for(fits + 1)) <= bram_size) ++fits;
        throw InputError(fmt::format(
            "{}: ekf.max_landmarks = {} with ekf.sigma = bram ({}) needs a state store of {} bytes ({} rows: "
            "the mean and the packed upper triangle of Sigma), but the on-chip window EKF_BRAM holds {} bytes; "
            "the largest ekf.max_landmarks that fits is {}, or set ekf.sigma = ddr2",
            cfg.origin("max_landmarks").where(), max_landmarks_, cfg.origin("sigma").where(), store_bytes(capacity),
            capacity, bram_size, fits));
    }

    link_.port = &dma;
    link_.run = &run_;
    if (sigma_in_bram_) {
        port_ = std::make_unique<ekf::BramStorePort>(bram_words_);
        backend_ = backend_kind_ == ekf::EngineModel::Tlm ? ekf::make_tlm_bram_backend(bram_words_, run_)
                                                          : ekf::make_rtl_backend(*port_, run_);
    } else {
        auto ddr2_port = std::make_unique<ekf::Ddr2StorePort>(link_, basename());
        backend_ = backend_kind_ == ekf::EngineModel::Tlm ? ekf::make_tlm_ddr2_backend(*ddr2_port, link_, run_)
                                                          : ekf::make_rtl_backend(*ddr2_port, run_);
        port_ = std::move(ddr2_port);
    }

    // CTRL starts an operation and STATUS writes acknowledge it: writes a debugger must not trigger.
    registers.on_read(
        CTRL, [this] { return irq_enable_ ? CTRL_IRQ_ENABLE : 0u; }, RegisterBank::side_effect_free);
    registers.on_write(CTRL, [this](std::uint32_t v) { control_write(v); });
    registers.on_read(
        STATUS,
        [this] { return (busy_ ? STATUS_BUSY : 0u) | (done_ ? STATUS_DONE : 0u) | (error_ ? STATUS_ERROR : 0u); },
        RegisterBank::side_effect_free);
    registers.on_write(STATUS, [this](std::uint32_t v) { status_write(v); });
    registers.on_write(ASSOC_LOAD, [this](std::uint32_t v) { load_association_row(v); });
    // The firmware finds the scenario's store layout until it writes its own.
    registers.set_reset(CAPACITY, capacity);

    bram.register_b_transport(this, &EkfEngine::bram_b_transport);
    bram.register_get_direct_mem_ptr(this, &EkfEngine::bram_get_dmi);
    bram.register_transport_dbg(this, &EkfEngine::bram_debug);
    SC_THREAD(sequencer);
}

EkfEngine::~EkfEngine() = default;

// --- registers -------------------------------------------------------------------------------------

void EkfEngine::control_write(std::uint32_t value) {
    irq_enable_ = (value & CTRL_IRQ_ENABLE) != 0;
    update_irq();
    if (!(value & CTRL_START)) return;
    if (busy_) {
        log::warning(name(), "CTRL.START written while an operation is in progress: ignored");
        return;
    }
    busy_ = true;
    done_ = error_ = false;
    update_irq();
    // The operation starts at the CPU's local time of the write, which may be ahead of SystemC time;
    // after a reset, once the abandoned operation's store traffic has drained.
    if (draining_)
        restart_ = true;
    else
        start_event_.notify(access_time() - sc_core::sc_time_stamp());
}

void EkfEngine::reset_state() {
    // An operation in progress is abandoned: the engine finishes its store traffic, then its results
    // are dropped (no registers, no DONE, no operation record).
    irq_enable_ = busy_ = done_ = error_ = restart_ = false;
    ++epoch_;
    update_irq();
}

void EkfEngine::status_write(std::uint32_t value) {
    if (value & STATUS_DONE) done_ = false;
    if (value & STATUS_ERROR) error_ = false;
    update_irq();
}

void EkfEngine::update_irq() {
    if (irq) irq(irq_enable_ && (done_ || error_));
}

void EkfEngine::refuse(const std::string& why) {
    log::warning(name(), "operation refused: " + why);
    ++refused_;
    busy_ = false;
    error_ = true;
    update_irq();
}

ekf::EngineCommand EkfEngine::latch_command() {
    ekf::EngineCommand cmd;
    cmd.op = static_cast<ekf::EngineOp>(registers.value(OP));
    cmd.capacity = registers.value(CAPACITY);
    cmd.size = registers.value(SIZE);
    cmd.slot = registers.value(SLOT);
    for (std::uint32_t r = 0; r < 3; ++r) {
        for (std::uint32_t c = 0; c < 6; ++c) cmd.m[r][c] = registers.value(M00 + 4 * (6 * r + c));
        for (std::uint32_t c = 0; c < 3; ++c) cmd.psi_inv[r][c] = registers.value(PSI_INV00 + 4 * (3 * r + c));
        cmd.nu[r] = registers.value(NU0 + 4 * r);
    }
    return cmd;
}

void EkfEngine::load_association_row(std::uint32_t value) {
    registers.value(ASSOC_LOAD) = value;
    const std::uint32_t row = value & ASSOC_LOAD_ROW;
    if (row >= ekf::kAssocMaxLandmarks) {
        log::warning(name(), fmt::format("ASSOC_LOAD row {} is outside the unit's {} table rows: ignored", row,
                                         ekf::kAssocMaxLandmarks));
        return;
    }
    ekf::AssocRow& r = assoc_table_[row];
    for (std::uint32_t k = 0; k < 3; ++k) {
        for (std::uint32_t c = 0; c < 6; ++c) r.h[k][c] = registers.value(M00 + 4 * (6 * k + c));
        r.nu[k] = registers.value(NU0 + 4 * k);
    }
    r.skip = (value & ASSOC_LOAD_SKIP) != 0;
}

bool EkfEngine::run_association(const ekf::EngineCommand& engine_cmd, std::uint64_t store_address, EkfOperation& record,
                                ekf::AssocResult& result) {
    ekf::AssocCommand cmd;
    cmd.capacity = engine_cmd.capacity;
    cmd.size = engine_cmd.size;
    for (std::uint32_t k = 0; k < 3; ++k) cmd.q[k] = registers.value(ASSOC_Q0 + 4 * k);
    if (const std::string why = ekf::assoc_refusal(cmd); !why.empty()) {
        refuse("ASSOCIATE: " + why);
        return false;
    }
    cmd.rows.assign(assoc_table_.begin(), assoc_table_.begin() + (cmd.size - 3) / 3);
    const ekf::EkfBackend::Outcome outcome = backend_->associate(cmd, store_address, period_, result);
    record.cycles = outcome.cycles;
    record.stall_cycles = outcome.stall_cycles;
    return true;
}

void EkfEngine::publish_association(const ekf::AssocResult& result) {
    registers.value(ASSOC_BEST) = result.best_slot;
    registers.value(ASSOC_BEST_PI) = result.best_pi;
    registers.value(ASSOC_SECOND) = result.second_slot;
    registers.value(ASSOC_SECOND_PI) = result.second_pi;
    for (std::uint32_t k = 0; k < 3; ++k)
        for (std::uint32_t b = 0; b < 3; ++b)
            registers.value(ASSOC_PSI_INV00 + 4 * (3 * k + b)) = result.best_psi_inv[k][b];
}

// --- operations ------------------------------------------------------------------------------------

void EkfEngine::sequencer() {
    while (true) {
        if (!restart_) wait(start_event_);
        restart_ = false;
        const std::uint64_t epoch = epoch_;
        // Registers are read once, at START: writes during the operation apply to the next one.
        const ekf::EngineCommand cmd = latch_command();
        const std::uint32_t state_addr = registers.value(STATE_ADDR);
        const bool associate = static_cast<std::uint32_t>(cmd.op) == kOpAssociate;
        if (const std::string why = ekf::refusal(cmd); !why.empty() && !associate) {
            refuse(why);
            continue;
        }
        const std::uint64_t bytes = store_bytes(cmd.capacity);
        const bool placed =
            state_addr % 4 == 0 && (sigma_in_bram_ ? inside(state_addr, bytes, bram_base_, bram_words_.size() * 4ull)
                                                   : dma.window().contains(state_addr, bytes));
        if (!placed) {
            registers.value(ERROR_ADDR) = state_addr;
            refuse(
                fmt::format("STATE_ADDR 0x{:08x} with CAPACITY {} ({} bytes) is {}outside {} [0x{:08x}, 0x{:08x}) "
                            "(ekf.sigma = {})",
                            state_addr, cmd.capacity, bytes, state_addr % 4 ? "not 4-byte aligned or " : "",
                            sigma_in_bram_ ? "EKF_BRAM" : "DDR2", sigma_in_bram_ ? bram_base_ : dma.window().cpu_base,
                            sigma_in_bram_ ? bram_base_ + bram_words_.size() * 4ull : dma.window().end(),
                            sigma_in_bram_ ? "bram" : "ddr2"));
            continue;
        }
        EkfOperation record;
        record.op = static_cast<std::uint32_t>(cmd.op);
        record.n = cmd.size;
        record.slot = cmd.slot;
        record.start = sc_core::sc_time_stamp();
        const auto host_start = std::chrono::steady_clock::now();
        // BRAM: the port addresses the window by byte offset; DDR2: CPU-view addresses.
        const std::uint64_t store_address = sigma_in_bram_ ? state_addr - bram_base_ : state_addr;
        link_.state_addr = state_addr;
        draining_ = true;
        ekf::AssocResult association;
        if (associate) {
            if (!run_association(cmd, store_address, record, association)) {
                draining_ = false;
                continue;
            }
        } else {
            const ekf::EkfBackend::Outcome outcome = backend_->run(cmd, store_address, period_);
            record.cycles = outcome.cycles;
            record.stall_cycles = outcome.stall_cycles;
        }
        draining_ = false;
        host_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - host_start).count();
        if (run_.stopped() || epoch != epoch_) continue;
        if (associate) publish_association(association);  // an abandoned one leaves the registers
        record.done = sc_core::sc_time_stamp();
        registers.value(CYCLES) = static_cast<std::uint32_t>(std::min<std::uint64_t>(record.cycles, 0xffffffffu));
        registers.value(STALL_CYCLES) =
            static_cast<std::uint32_t>(std::min<std::uint64_t>(record.stall_cycles, 0xffffffffu));
        operations_.push_back(record);
        if (tracer_)
            tracer_->span(trace_track_, record.op < kOpCount ? kOpNames[record.op] : "?", record.start, record.done)
                .arg("n", record.n)
                .arg("slot", record.slot)
                .arg("cycles", record.cycles)
                .arg("stall_cycles", record.stall_cycles);
        busy_ = false;
        done_ = true;
        update_irq();
    }
}

void EkfEngine::set_tracer(trace::Tracer* tracer) {
    tracer_ = tracer;
    if (tracer_) trace_track_ = tracer_->track(basename(), "operations");
}

// --- EKF_BRAM window -------------------------------------------------------------------------------

void EkfEngine::bram_b_transport(tlm::tlm_generic_payload& trans, sc_core::sc_time&) {
    // The memory targets' one rule (models/memory/README.md), like the CPU's own BRAM.
    const tlm::tlm_response_status status = check_memory_access(trans, bram_size());
    if (status != tlm::TLM_OK_RESPONSE || trans.get_command() == tlm::TLM_IGNORE_COMMAND) {
        trans.set_response_status(status);
        return;
    }
    copy_memory_data(trans, bram_data() + trans.get_address());
    // Block RAM on the CPU's side answers with zero wait states, like the CPU's own BRAM.
    trans.set_dmi_allowed(true);
    trans.set_response_status(tlm::TLM_OK_RESPONSE);
}

bool EkfEngine::bram_get_dmi(tlm::tlm_generic_payload&, tlm::tlm_dmi& dmi) {
    dmi.set_dmi_ptr(bram_data());
    dmi.set_start_address(0);
    dmi.set_end_address(bram_size() - 1);
    dmi.set_granted_access(tlm::tlm_dmi::DMI_ACCESS_READ_WRITE);
    dmi.set_read_latency(sc_core::SC_ZERO_TIME);
    dmi.set_write_latency(sc_core::SC_ZERO_TIME);
    return true;
}

unsigned EkfEngine::bram_debug(tlm::tlm_generic_payload& trans) {
    const std::uint64_t address = trans.get_address();
    if (address >= bram_size()) return 0;
    const auto length = static_cast<unsigned>(std::min<std::uint64_t>(trans.get_data_length(), bram_size() - address));
    if (trans.is_read())
        std::memcpy(trans.get_data_ptr(), bram_data() + address, length);
    else if (trans.is_write())
        std::memcpy(bram_data() + address, trans.get_data_ptr(), length);
    else
        return 0;  // TLM_IGNORE_COMMAND moves no byte
    return length;
}

// --- metrics ---------------------------------------------------------------------------------------

nlohmann::ordered_json EkfEngine::host_metrics() const {
    std::uint64_t cycles = 0;
    for (const EkfOperation& o : operations_) cycles += o.cycles;
    return {{"wall_s", host_seconds_},
            {"cycles", cycles},
            {"cycles_per_s", host_seconds_ > 0 ? static_cast<double>(cycles) / host_seconds_ : 0.0}};
}

nlohmann::ordered_json EkfEngine::metrics() const {
    struct SizeStats {
        std::uint64_t operations = 0, cycles = 0, min = ~0ull, max = 0;
    };
    struct OpStats {
        std::uint64_t operations = 0, cycles = 0, stall_cycles = 0;
        sc_core::sc_time time;
        std::map<std::uint32_t, SizeStats> by_size;
    };
    OpStats per_op[kOpCount];
    sc_core::sc_time busy;
    for (const EkfOperation& o : operations_) {
        OpStats& s = per_op[o.op];
        ++s.operations;
        s.cycles += o.cycles;
        s.stall_cycles += o.stall_cycles;
        s.time += o.done - o.start;
        busy += o.done - o.start;
        SizeStats& z = s.by_size[o.n];
        ++z.operations;
        z.cycles += o.cycles;
        z.min = std::min(z.min, o.cycles);
        z.max = std::max(z.max, o.cycles);
    }
    nlohmann::ordered_json ops, by_size;
    for (std::size_t i = 0; i < kOpCount; ++i) {
        const OpStats& s = per_op[i];
        // The association unit's entry only when it ran (reports of the thesis SoC stay as they were).
        if (i == kOpAssociate && s.operations == 0) continue;
        ops[kOpNames[i]] = {{"operations", s.operations},
                            {"cycles", s.cycles},
                            {"stall_cycles", s.stall_cycles},
                            {"time_s", s.time.to_seconds()}};
        nlohmann::ordered_json table = nlohmann::ordered_json::array();
        for (const auto& [n, z] : s.by_size)
            table.push_back({{"n", n},
                             {"operations", z.operations},
                             {"cycles_mean", static_cast<double>(z.cycles) / static_cast<double>(z.operations)},
                             {"cycles_min", z.min},
                             {"cycles_max", z.max}});
        by_size[kOpNames[i]] = table;
    }
    const std::uint32_t capacity = capacity_for(max_landmarks_);
    nlohmann::ordered_json out = {
        {"model", ekf::kEngineModels.name(backend_kind_)},
        {"engine", backend_->name()},
        {"sigma", ekf::kStateStores.name(sigma_in_bram_ ? ekf::StateStore::Bram : ekf::StateStore::Ddr2)},
        {"clock_hz", 1.0 / period_.to_seconds()},
        {"max_landmarks", max_landmarks_},
        {"store_bytes", store_bytes(capacity)},
        {"operations", operations_.size()},
        {"operations_refused", refused_},
        {"per_op", ops},
        {"busy_s", busy.to_seconds()},
        {"cycles_by_size", by_size},
        {"forwarded_reads", port_->forwarded_reads}};
    // The engine stalls only for its store (the DDR2 lines or the block RAM port).
    CoreActivity activity;
    sc_core::sc_time stalled;
    for (const EkfOperation& o : operations_)
        stalled += std::min(period_ * static_cast<double>(o.stall_cycles), o.done - o.start);
    activity.busy = busy - stalled;
    activity.stalls = {{"store", stalled}};
    out["activity"] = activity.to_json(run_.end_time());
    if (sigma_in_bram_) {
        out["ramb36_needed"] = (store_bytes(capacity) * 8 + kRamb36Bits - 1) / kRamb36Bits;
    } else {
        out["lines_read"] = link_.lines_read;
        out["bursts_written"] = link_.bursts_written;
        out["out_of_order_reads"] = static_cast<const ekf::Ddr2StorePort&>(*port_).out_of_order_reads;
        out["dma"] = dma_metrics(dma_settings_, &dma);
    }
    return out;
}

}  // namespace rvp
