// sc_spawn of the extra DMA readers needs the dynamic-process API.
#define SC_INCLUDE_DYNAMIC_PROCESSES
#include "models/harris/harris_core.h"

#include <algorithm>
#include <chrono>
#include <ctime>
#include <cstring>

#include <fmt/core.h>

#include "core/input_error.h"
#include "core/log.h"
#include "models/common/core_activity.h"
#include "models/ddr2/ddr2_access_info.h"

namespace rvp {

namespace {
#define RVP_REGS_FILE "models/harris/harris_regs.def"
#include "models/common/register_fields.inc"
#undef RVP_REGS_FILE

// Clocks per batch: SystemC time advances once per batch, and write bursts are issued at batch ends.
// 512 clocks is 1.6 % of a 640-pixel line's worth of error on when a write goes out, at most.
constexpr std::uint64_t kBatchCycles = 512;

sc_core::sc_time period_of(double hz) { return sc_core::sc_time(1.0 / hz, sc_core::SC_SEC); }

constexpr DmaKeyNames kDmaKeys{"dma_burst", "dma_outstanding", "dma_read_ahead", "dma_write_queue"};

// The limits must make a DMA engine the model can run: whole 64-bit beats per burst, and room in the
// read-ahead for every read in flight.
DmaSettings checked_dma_settings(const config::Section& cfg) {
    DmaSettings s = dma_settings(cfg, kDmaKeys, HarrisCore::kDmaPipelined, HarrisCore::kDmaSimple);
    const DmaPort::Limits& l = s.limits;
    if (l.burst_bytes % 8 != 0)
        throw InputError(s.burst, fmt::format("{} is {} B: a burst is whole beats of the 64-bit DDR2 rank, a "
                                              "multiple of 8 B",
                                              s.burst_name, l.burst_bytes));
    if (l.queue_bytes < std::uint64_t{l.outstanding} * l.burst_bytes)
        throw InputError(s.queue,
                         fmt::format("{} is {} B but {} = {} reads of {} B ({}) need {} B of read-ahead to land in; "
                                     "allowed: at least outstanding x burst",
                                     s.queue_name, l.queue_bytes, s.outstanding_name, l.outstanding, l.burst_bytes,
                                     s.burst_name, std::uint64_t{l.outstanding} * l.burst_bytes));
    return s;
}
}  // namespace

config::ModelSpec HarrisCore::config_spec() {
    using config::Kind;
    config::ModelSpec spec = harris::harris_config_spec();
    spec.keys.push_back(dma_preset_key("64 B bursts, 1 read in flight, 4 KiB read-ahead, writes posted unlimited",
                                       "64 B bursts, 1 read in flight, 64 B read-ahead, 1 write in flight"));
    spec.keys.push_back({kDmaKeys.burst,
                         Kind::Size,
                         "64B",
                         "8B",
                         "4KiB",
                         {},
                         "bytes per DMA transaction, a multiple of 8 (64 B = one BL8 burst of the 64-bit rank); "
                         "default: from harris.dma"});
    spec.keys.push_back({kDmaKeys.outstanding,
                         Kind::Integer,
                         "1",
                         "1",
                         std::to_string(kMaxOutstanding),
                         {},
                         "read transactions the read DMA keeps in flight (data used in address order); "
                         "default: from harris.dma"});
    spec.keys.push_back({kDmaKeys.queue,
                         Kind::Size,
                         "4KiB",
                         "8B",
                         "1MiB",
                         {},
                         "read-ahead: input bytes the read DMA may fetch ahead of the pipeline (in flight "
                         "or arrived, not yet consumed), at least outstanding x burst; default: from harris.dma"});
    // The store, map and corner-list writes share it.
    spec.keys.push_back(dma_write_queue_key(kDmaKeys.write_queue, "unlimited", "1"));
    return spec;
}

const char* ddr2_wait_reason_name(Ddr2WaitReason reason) {
    switch (reason) {
    case Ddr2WaitReason::Arbitration: return "arbitration";
    case Ddr2WaitReason::Refresh: return "refresh";
    case Ddr2WaitReason::RowMiss: return "row_miss";
    case Ddr2WaitReason::FrontEnd: return "front_end";
    case Ddr2WaitReason::FifoFull: return "fifo_full";
    case Ddr2WaitReason::Turnaround: return "turnaround";
    case Ddr2WaitReason::Access: return "access";
    }
    return "?";
}

namespace {
// Every wait reason's name after `prefix`, its words joined by `join` ("row_miss" -> "row miss").
std::array<std::string, kDdr2WaitReasons> wait_reason_names(const char* prefix, char join) {
    std::array<std::string, kDdr2WaitReasons> names;
    for (std::size_t i = 0; i < kDdr2WaitReasons; ++i) {
        std::string name = ddr2_wait_reason_name(static_cast<Ddr2WaitReason>(i));
        std::replace(name.begin(), name.end(), '_', join);
        names[i] = prefix + name;
    }
    return names;
}
}  // namespace

nlohmann::ordered_json HarrisRun::to_json() const {
    auto s = [](const sc_core::sc_time& t) { return t.to_seconds(); };
    nlohmann::ordered_json waits;
    for (std::size_t i = 0; i < kDdr2WaitReasons; ++i)
        waits[ddr2_wait_reason_name(static_cast<Ddr2WaitReason>(i))] = s(ddr2_wait[i]);
    return {{"frame_addr", fmt::format("0x{:08x}", frame_addr)},
            {"width", width},
            {"height", height},
            {"start_s", s(start)},
            {"done_s", s(done)},
            {"cycles", cycles},
            {"stall_cycles", stall_cycles},
            {"pixels_per_clock", cycles ? static_cast<double>(pixels) / static_cast<double>(cycles) : 0.0},
            {"corners", corners},
            {"stage1_s", s(stage1)},
            {"intermediate_store_s", s(intermediate_store)},
            {"stage2_s", s(stage2)},
            {"nms_s", s(nms)},
            {"result_write_s", s(result_write)},
            {"ddr2_wait_s", waits},
            {"interrupt_to_firmware_s",
             acknowledged_yet ? nlohmann::ordered_json(s(interrupt_to_firmware())) : nlohmann::ordered_json(nullptr)}};
}

const std::vector<RegisterSpec>& HarrisCore::register_table() {
#define RVP_REGS_FILE "models/harris/harris_regs.def"
    static const std::vector<RegisterSpec> table = {
#include "models/common/register_specs.inc"
    };
#undef RVP_REGS_FILE
    return table;
}

HarrisCore::HarrisCore(sc_core::sc_module_name name, const config::Section& cfg, RunControl& run,
                       const MemoryWindow& ddr2)
    : RegisterDevice(name, register_table()),
      dma_settings_(checked_dma_settings(cfg)),
      dma("dma", this->name(), ddr2, dma_settings_.limits),
      run_(run),
      backend_kind_(cfg.choice(harris::kBackends, "model")),
      backend_origin_(cfg.origin("model")),
      min_corners_(harris::min_corners_from(cfg)),
      store_onchip_(cfg.choice(harris::kStoreLocations, "store") == harris::StoreLocation::OnChip),
      stage1_period_(period_of(cfg.frequency_hz("stage1_clock"))),
      stage2_period_(period_of(cfg.frequency_hz("stage2_clock"))) {
    if (store_onchip_ && cfg.frequency_hz("stage1_clock") != cfg.frequency_hz("stage2_clock"))
        throw InputError(cfg.origin("store"),
                         fmt::format("harris.store = onchip feeds stage 2 straight from stage 1, so both run on "
                                     "one clock: harris.stage1_clock ({} MHz) must equal harris.stage2_clock "
                                     "({} MHz), or use harris.store = ddr2",
                                     cfg.frequency_hz("stage1_clock") / 1e6, cfg.frequency_hz("stage2_clock") / 1e6));
    // rtl/harris/README.md "Threshold modes on the SoC": what firmware would need to run the others.
    const harris::ThresholdMode mode = cfg.choice(harris::kThresholdModes, "threshold_mode");
    if (mode != harris::ThresholdMode::Absolute)
        throw InputError(cfg.origin("threshold_mode"),
                         fmt::format("harris.threshold_mode = {}: the SoC's core compares R with its one THRESHOLD "
                                     "register and no firmware sets it per frame, so robot-vp run allows only "
                                     "absolute (robot-vp replay runs relative and count)",
                                     harris::kThresholdModes.name(mode)));
    backend_ = backend_kind_ == harris::Backend::Tlm ? harris::make_tlm_backend() : harris::make_rtl_backend();

    // CTRL starts a run and STATUS writes acknowledge it: writes a debugger must not trigger.
    registers.on_read(
        CTRL, [this] { return irq_enable_ ? CTRL_IRQ_ENABLE : 0u; }, RegisterBank::side_effect_free);
    registers.on_write(CTRL, [this](std::uint32_t v) { control_write(v); });
    registers.on_read(
        STATUS,
        [this] {
            return (busy_ ? STATUS_BUSY : 0u) | (done_ ? STATUS_DONE : 0u) | (error_ ? STATUS_ERROR : 0u) |
                   (overflow_ ? STATUS_OVERFLOW : 0u);
        },
        RegisterBank::side_effect_free);
    registers.on_write(STATUS, [this](std::uint32_t v) { status_write(v); });
    // The scenario's threshold and window are what the firmware finds until it writes its own.
    registers.set_reset(THRESHOLD, static_cast<std::uint32_t>(cfg.integer("threshold")));
    registers.set_reset(NMS_WINDOW, static_cast<std::uint32_t>(cfg.integer("nms_window")));

    SC_THREAD(sequencer);
    SC_THREAD(read_dma);
    for (unsigned i = 1; i < dma.limits().outstanding; ++i)
        sc_core::sc_spawn([this] { read_dma(); }, ("read_dma" + std::to_string(i)).c_str());
}

void HarrisCore::control_write(std::uint32_t value) {
    irq_enable_ = (value & CTRL_IRQ_ENABLE) != 0;
    update_irq();
    if (!(value & CTRL_START)) return;
    if (busy_) {
        log::warning(name(), "CTRL.START written while a run is in progress: ignored");
        return;
    }
    busy_ = true;
    done_ = error_ = overflow_ = false;
    update_irq();
    // The run starts at the CPU's local time of the write, which may be ahead of SystemC time;
    // after a reset, once the abandoned run's DMA traffic has drained.
    if (draining_)
        restart_ = true;
    else
        start_event_.notify(access_time() - sc_core::sc_time_stamp());
}

void HarrisCore::reset_state() {
    // A run in progress is abandoned: its passes finish their DMA traffic, then its results are
    // dropped (no registers, no DONE, no run record).
    irq_enable_ = busy_ = done_ = error_ = overflow_ = restart_ = false;
    ++epoch_;
    update_irq();
}

void HarrisCore::status_write(std::uint32_t value) {
    if ((value & STATUS_DONE) && done_) {
        done_ = false;
        if (!runs_.empty() && !runs_.back().acknowledged_yet) {
            runs_.back().acknowledged = access_time();
            runs_.back().acknowledged_yet = true;
            if (tracer_)
                tracer_->span(trace_acks_, "interrupt_to_firmware", runs_.back().done, runs_.back().acknowledged)
                    .arg("run", runs_.size() - 1);
        }
    }
    if (value & STATUS_ERROR) error_ = false;
    update_irq();
}

void HarrisCore::update_irq() {
    if (irq) irq(irq_enable_ && (done_ || error_));
}

bool HarrisCore::refuse(const std::string& why) {
    log::warning(name(), "run refused: " + why);
    if (tracer_) tracer_->instant(trace_runs_, "refused", sc_core::sc_time_stamp()).arg("why", why);
    ++runs_refused_;
    busy_ = false;
    error_ = true;
    update_irq();
    return false;
}

bool HarrisCore::check_buffers(const std::vector<Buffer>& buffers) {
    for (const Buffer& b : buffers) {
        if (dma.check(b.source, b.source.value, b.bytes)) continue;
        registers.value(ERROR_ADDR) = static_cast<std::uint32_t>(b.source.value);
        error_ = true;
        busy_ = false;
        update_irq();
        run_.fail(StopKind::BusError, dma.fault().message);
        return false;
    }
    return true;
}

sc_core::sc_time HarrisCore::clock_ceil(const sc_core::sc_time& t, const sc_core::sc_time& period) const {
    const sc_dt::uint64 p = period.value();
    const sc_dt::uint64 cycles = (t.value() + p - 1) / p;
    return sc_core::sc_time::from_value(cycles * p);
}

bool HarrisCore::transfer(tlm::tlm_command command, const DmaPort::Source& source, std::uint64_t address,
                          std::uint8_t* data, unsigned length, std::array<sc_core::sc_time, kDdr2WaitReasons>* split) {
    Ddr2AccessInfo info;
    const sc_core::sc_time before = sc_core::sc_time_stamp();
    sc_core::sc_time delay = sc_core::SC_ZERO_TIME;
    const DmaPort::Result result = dma.transfer(command, source, address, data, length, delay, info);
    // Reads wait for their data. Writes are posted into the DMA's write buffer: only the time the
    // memory itself blocked the call (a full controller queue) holds the pipeline up.
    if (command == tlm::TLM_READ_COMMAND && delay != sc_core::SC_ZERO_TIME) wait(delay);
    if (result.kind == DmaPort::Result::Dropped) return false;
    if (!result) {
        error_ = true;
        registers.value(ERROR_ADDR) = static_cast<std::uint32_t>(address);
        run_.fail(StopKind::BusError, dma.fault().message);
        return false;
    }
    if (split) {
        // Where the DDR2 says the time went; a memory that does not say (the functional model, or a
        // target that is not DDR2) is all access time.
        auto& parts = *split;
        parts.fill(sc_core::SC_ZERO_TIME);
        const sc_core::sc_time elapsed = sc_core::sc_time_stamp() - before;
        if (info.timed && !info.posted) {
            auto part = [&parts](Ddr2WaitReason reason) -> sc_core::sc_time& {
                return parts[static_cast<std::size_t>(reason)];
            };
            part(Ddr2WaitReason::Arbitration) = info.port_wait + info.queue_wait;
            part(Ddr2WaitReason::Refresh) = info.refresh_wait;
            part(Ddr2WaitReason::RowMiss) = info.bank_wait;
            part(Ddr2WaitReason::FrontEnd) = info.front_end;
            part(Ddr2WaitReason::FifoFull) = info.fifo_full_wait;
            part(Ddr2WaitReason::Turnaround) = info.turnaround_wait;
            part(Ddr2WaitReason::Access) = info.transfer;
        } else if (info.timed) {
            parts[static_cast<std::size_t>(Ddr2WaitReason::Arbitration)] = elapsed;  // a full port queue
        } else {
            parts[static_cast<std::size_t>(Ddr2WaitReason::Access)] = elapsed;
        }
    }
    return true;
}

bool HarrisCore::peek(const DmaPort::Source& source, std::vector<std::uint8_t>& bytes) {
    if (dma.debug(tlm::TLM_READ_COMMAND, source, source.value, bytes.data(), static_cast<unsigned>(bytes.size())))
        return true;
    run_.fail(StopKind::BusError, dma.fault().message);
    return false;
}

void HarrisCore::read_dma() {
    while (true) {
        while (!reading_ || read_issued_ >= input_.size()) wait(read_start_);
        // Room in the read-ahead: bytes fetched or in flight that the pipeline has not consumed.
        if (read_issued_ - input_consumed_ >= dma.limits().queue_bytes) {
            wait(input_consumed_event_);
            continue;
        }
        const std::size_t pos = read_issued_;
        const unsigned n = dma.burst_at(pos, input_.size());
        read_issued_ += n;
        if (trace_read_ahead_) trace_read_ahead_.sample(sc_core::sc_time_stamp(), read_issued_ - input_consumed_);
        BurstWait burst{pos + n, {}};
        max_reads_in_flight_ = std::max(max_reads_in_flight_, ++reads_in_flight_);
        const bool ok = transfer(tlm::TLM_READ_COMMAND, input_source_, input_source_.value + pos, input_.data() + pos,
                                 n, &burst.split);
        --reads_in_flight_;
        if (!ok) return;
        ++bursts_read_;
        // In address order: a burst that overtook an earlier one waits for it before the pipeline sees it.
        bursts_done_[pos / dma.limits().burst_bytes] = burst;
        while (bursts_arrived_ < bursts_done_.size() && bursts_done_[bursts_arrived_]) {
            burst_waits_.push_back(*bursts_done_[bursts_arrived_]);
            input_arrived_ = bursts_done_[bursts_arrived_]->end_byte;
            bursts_done_[bursts_arrived_++].reset();
        }
        input_arrived_event_.notify();
    }
}

sc_core::sc_time HarrisCore::write_out(std::vector<std::uint8_t>& bytes, std::size_t& written,
                                       const DmaPort::Source& base, bool flush) {
    const sc_core::sc_time before = sc_core::sc_time_stamp();
    while (dma.whole_burst_at(written, bytes.size()) || (flush && written < bytes.size())) {
        const unsigned n = dma.burst_at(written, bytes.size());
        if (!transfer(tlm::TLM_WRITE_COMMAND, base, base.value + written, bytes.data() + written, n, nullptr)) break;
        if (trace_write_queue_) trace_write_queue_.sample(sc_core::sc_time_stamp(), dma.writes_in_flight());
        ++bursts_written_;
        written += n;
    }
    return sc_core::sc_time_stamp() - before;
}

void HarrisCore::run_pass(harris::Pass pass, const DmaPort::Source& input, sc_core::sc_time period, const Job& job,
                          HarrisRun& record) {
    using harris::Pass;
    harris::PassSetup setup;
    setup.pass = pass;
    setup.width = job.width;
    setup.height = job.height;
    setup.params = job.params;
    const std::size_t word_bytes = harris::input_word_bytes(pass);
    const std::size_t words = static_cast<std::size_t>(job.width) * static_cast<std::size_t>(job.height);

    const sc_core::sc_time pass_start = sc_core::sc_time_stamp();
    HarrisRun before;
    if (tracer_) before = record;

    input_.assign(words * word_bytes, 0);
    input_arrived_ = input_consumed_ = read_issued_ = bursts_arrived_ = 0;
    bursts_done_.assign((input_.size() + dma.limits().burst_bytes - 1) / dma.limits().burst_bytes, std::nullopt);
    burst_waits_.clear();
    input_source_ = input;
    if (backend_->reads_input_up_front()) {
        std::vector<std::uint8_t> whole(input_.size());
        if (!peek(input, whole)) return;
        backend_->start(setup, whole);
    } else {
        backend_->start(setup, input_);
    }
    reading_ = true;
    read_start_.notify();

    const std::size_t corner_cap = static_cast<std::size_t>(job.corner_max) * harris::kCornerBytes;
    harris::PassOutputs out;
    std::size_t store_written = 0, map_written = 0, corners_written = 0;
    std::uint64_t busy_cycles = 0, stall_cycles = 0;

    auto issue_writes = [&](bool flush) {
        sc_core::sc_time blocked;
        if (pass == Pass::Stage1) blocked += write_out(out.store, store_written, {"STORE_ADDR", job.store}, flush);
        if (job.map)
            blocked += write_out(out.map, map_written, {"MAP_ADDR", job.map}, flush);
        else
            out.map.clear();                                                  // MAP_ADDR = 0: the map is not written
        if (out.corners.size() > corner_cap) out.corners.resize(corner_cap);  // the rest are only counted
        blocked += write_out(out.corners, corners_written, {"CORNER_ADDR", job.corners}, flush);
        return blocked;
    };
    // While a write waits for room in a full controller queue the pipeline stands still: a stall, to
    // the next clock edge, charged as arbitration (the controller is serving someone else or behind).
    auto charge_write_block = [&](const sc_core::sc_time& blocked) {
        if (blocked == sc_core::SC_ZERO_TIME) return;
        const sc_core::sc_time stalled = clock_ceil(blocked, period);
        wait(stalled - blocked);
        if (trace_stalls_) trace_stall(sc_core::sc_time_stamp() - stalled, sc_core::sc_time_stamp(), {}, true);
        stall_cycles += static_cast<std::uint64_t>(stalled / period);
        record.ddr2_wait[static_cast<std::size_t>(Ddr2WaitReason::Arbitration)] += stalled;
    };

    while (!run_.stopped()) {
        const std::size_t available = std::min(words, input_arrived_ / word_bytes);
        if (wave_) {
            // This batch's first rising edge is one period from now; runs outside the window dump nothing.
            const bool run_in = runs_.size() >= wave_->first && runs_.size() <= wave_->last;
            const std::uint64_t from = wave_->by_run ? (run_in ? 0 : 1) : wave_->first;
            const std::uint64_t to = wave_->by_run ? (run_in ? UINT64_MAX : 0) : wave_->last;
            const auto ps = [](const sc_core::sc_time& t) {
                return t.value() / sc_core::sc_time(1, sc_core::SC_PS).value();
            };
            backend_->wave_window(ps(sc_core::sc_time_stamp() + period), ps(period), from, to);
        }
        const sc_core::sc_time first_edge = sc_core::sc_time_stamp() + period;
        const harris::BatchResult batch = backend_->run(kBatchCycles, available, out);
        if (wave_) count_wave_edges(first_edge, period, batch.cycles);
        busy_cycles += batch.cycles;
        if (batch.cycles) wait(period * static_cast<double>(batch.cycles));
        input_consumed_ = available * word_bytes;
        if (trace_read_ahead_) trace_read_ahead_.sample(sc_core::sc_time_stamp(), read_issued_ - input_consumed_);
        while (!burst_waits_.empty() && burst_waits_.front().end_byte <= input_consumed_) burst_waits_.pop_front();
        input_consumed_event_.notify();
        charge_write_block(issue_writes(false));
        if (batch.done) break;
        if (!batch.starved || available < std::min(words, input_arrived_ / word_bytes)) continue;
        // The next word has not arrived: the pipeline stands still until it does, to the next clock edge.
        const sc_core::sc_time stall_start = sc_core::sc_time_stamp();
        while (input_arrived_ / word_bytes <= available && !run_.stopped()) wait(input_arrived_event_);
        const sc_core::sc_time stalled = clock_ceil(sc_core::sc_time_stamp() - stall_start, period);
        wait(stall_start + stalled - sc_core::sc_time_stamp());
        stall_cycles += static_cast<std::uint64_t>(stalled / period);
        // Charge the stall to the reasons the awaited burst was late for, in proportion.
        const BurstWait& awaited = burst_waits_.front();
        sc_core::sc_time total;
        for (const auto& t : awaited.split) total += t;
        sc_core::sc_time charged;
        for (std::size_t i = 0; i + 1 < kDdr2WaitReasons; ++i) {
            const sc_core::sc_time part =
                total == sc_core::SC_ZERO_TIME ? sc_core::SC_ZERO_TIME : stalled * (awaited.split[i] / total);
            record.ddr2_wait[i] += part;
            charged += part;
        }
        record.ddr2_wait[kDdr2WaitReasons - 1] += stalled - charged;
        if (trace_stalls_) trace_stall(stall_start, stall_start + stalled, awaited.split, false);
    }
    reading_ = false;
    record.cycles += busy_cycles + stall_cycles;
    record.stall_cycles += stall_cycles;
    record.pixels += words;
    record.corners += out.corner_count;

    // The formula's milestones split the busy clocks; the backend's own count closes the last stage,
    // so the stages sum to what was simulated even if a backend disagreed with the formula.
    harris::PassMilestones m = harris::pass_milestones(setup);
    m.done = busy_cycles;
    m.last_response = std::min(m.last_response, m.done);
    m.last_store_word = std::min(m.last_store_word, m.last_response ? m.last_response : m.done);
    auto at = [&](std::uint64_t cycles) { return period * static_cast<double>(cycles); };
    switch (pass) {
    case Pass::Fused:
        record.stage1 += at(m.last_store_word);
        record.stage2 += at(m.last_response - m.last_store_word);
        record.nms += at(m.done - m.last_response);
        break;
    case Pass::Stage1: record.stage1 += at(m.done); break;
    case Pass::Stage2:
        record.stage2 += at(m.last_response);
        record.nms += at(m.done - m.last_response);
        break;
    }
    // What is still in the write buffers drains after the pipeline is done: for stage 1 that is the
    // intermediate store's tail, after the last pass it is the result write.
    const sc_core::sc_time drain_start = sc_core::sc_time_stamp();
    issue_writes(true);
    (pass == Pass::Stage1 ? record.intermediate_store : record.result_write) += sc_core::sc_time_stamp() - drain_start;
    if (tracer_) trace_pass(pass, before, record, pass_start, drain_start);
}

void HarrisCore::trace_pass(harris::Pass pass, const HarrisRun& before, const HarrisRun& after,
                            const sc_core::sc_time& pass_start, const sc_core::sc_time& drain_start) {
    // The pipeline's stages and its DDR2 stalls interleave clock by clock; the trace lays the pass's
    // busy stages end to end from the pass's start, then its stall time by reason (the individual
    // stalls are on the "ddr2 stalls" track at transaction level), so the spans fill the pass exactly
    // and each lasts what the report's breakdown says. The drain after the pipeline is at its own time.
    sc_core::sc_time at = pass_start;
    auto add = [&](const char* name, const sc_core::sc_time& length) {
        if (length == sc_core::SC_ZERO_TIME) return;
        trace_stages_.push_back({name, at, at + length});
        at += length;
    };
    add("stage1", after.stage1 - before.stage1);
    add("stage2", after.stage2 - before.stage2);
    add("nms", after.nms - before.nms);
    static const auto kWaitNames = wait_reason_names("ddr2_wait_", '_');
    for (std::size_t i = 0; i < kDdr2WaitReasons; ++i)
        add(kWaitNames[i].c_str(), after.ddr2_wait[i] - before.ddr2_wait[i]);
    at = drain_start;
    if (pass == harris::Pass::Stage1)
        add("intermediate_store", after.intermediate_store - before.intermediate_store);
    else
        add("result_write", after.result_write - before.result_write);
}

void HarrisCore::trace_stall(const sc_core::sc_time& start, const sc_core::sc_time& end,
                             const std::array<sc_core::sc_time, kDdr2WaitReasons>& split, bool write_queue_full) {
    if (write_queue_full) {
        tracer_->span(trace_stalls_track_, "stall: write queue full", start, end);
        return;
    }
    // Named after the largest part of the awaited read's latency (the stall is charged in proportion).
    std::size_t largest = kDdr2WaitReasons - 1;
    for (std::size_t i = 0; i < kDdr2WaitReasons; ++i)
        if (split[i] > split[largest]) largest = i;
    static const auto kNames = wait_reason_names("stall: ", ' ');
    tracer_->span(trace_stalls_track_, kNames[largest].c_str(), start, end);
}

void HarrisCore::count_wave_edges(const sc_core::sc_time& first_edge, const sc_core::sc_time& period,
                                  std::uint64_t cycles) {
    if (cycles == 0) return;
    if (wave_->by_run) {
        if (runs_.size() >= wave_->first && runs_.size() <= wave_->last) wave_edges_ += cycles;
        return;
    }
    // The edges first_edge + i * period, i < cycles, that lie in [first, last] ps.
    const std::uint64_t ps = sc_core::sc_time(1, sc_core::SC_PS).value();
    const std::uint64_t start = first_edge.value() / ps, step = period.value() / ps;
    const std::uint64_t end = start + (cycles - 1) * step;
    if (end < wave_->first || start > wave_->last || step == 0) return;
    const std::uint64_t lo = wave_->first > start ? (wave_->first - start + step - 1) / step : 0;
    const std::uint64_t hi = std::min(cycles - 1, (wave_->last - start) / step);
    if (hi >= lo) wave_edges_ += hi - lo + 1;
}

void HarrisCore::record_wave(const std::string& fst_path, const WaveWindow& window) {
    if (backend_kind_ != harris::Backend::Rtl)
        throw InputError(backend_origin_, "--wave harris records the Verilated core's signals, but harris.model is '" +
                                              std::string(harris::kBackends.name(backend_kind_)) +
                                              "' (no signals); set harris.model: rtl");
    backend_ = harris::make_rtl_backend(fst_path);
    wave_ = window;
}

void HarrisCore::set_tracer(trace::Tracer* tracer) {
    tracer_ = tracer;
    trace_stalls_ = tracer_ && tracer_->at(trace::Level::Transaction);
    if (!tracer_) return;
    trace_runs_ = tracer_->track(basename(), "runs");
    trace_acks_ = tracer_->track(basename(), "interrupt to firmware");
    if (trace_stalls_) trace_stalls_track_ = tracer_->track(basename(), "ddr2 stalls");
    if (!trace_stalls_) return;
    // The DMA's buffers over time (a counter sample where they change). The read-ahead changes with
    // every burst (75 k samples per run with a one-burst read-ahead): command level only.
    if (dma.limits().write_queue != DmaPort::kUnlimitedWrites)  // unlimited: completions are not tracked
        trace_write_queue_ = trace::LevelCounter(*tracer_, trace_runs_, "write queue", "writes");
    if (tracer_->at(trace::Level::Command))
        trace_read_ahead_ = trace::LevelCounter(*tracer_, trace_runs_, "read-ahead", "bytes");
}

void HarrisCore::sequencer() {
    while (true) {
        if (!restart_) wait(start_event_);
        restart_ = false;
        const std::uint64_t epoch = epoch_;
        HarrisRun record;
        record.start = sc_core::sc_time_stamp();
        Job job;
        job.width = record.width = static_cast<int>(registers.value(FRAME_SIZE) & 0xffff);
        job.height = record.height = static_cast<int>(registers.value(FRAME_SIZE) >> 16);
        job.frame = record.frame_addr = registers.value(FRAME_ADDR);
        job.store = registers.value(STORE_ADDR);
        job.map = registers.value(MAP_ADDR);
        job.corners = registers.value(CORNER_ADDR);
        job.corner_max = registers.value(CORNER_MAX);
        job.params.threshold = registers.value(THRESHOLD);
        job.params.nms_window = static_cast<int>(registers.value(NMS_WINDOW));
        if (job.width < 1 || job.width > harris::kMaxFrameWidth || job.height < 1 ||
            job.height > harris::kMaxFrameHeight) {
            refuse(fmt::format("FRAME_SIZE {} x {} outside 1..{} x 1..{}", job.width, job.height,
                               harris::kMaxFrameWidth, harris::kMaxFrameHeight));
            continue;
        }
        try {
            harris::validate(job.params);  // the reference's own ranges for THRESHOLD and NMS_WINDOW
        } catch (const InputError& e) {
            refuse(e.what());
            continue;
        }
        const std::uint64_t pixels = static_cast<std::uint64_t>(job.width) * static_cast<std::uint64_t>(job.height);
        std::vector<Buffer> buffers = {{{"FRAME_ADDR", job.frame}, pixels * harris::kPixelBytes}};
        if (!store_onchip_) buffers.push_back({{"STORE_ADDR", job.store}, pixels * harris::kStoreWordBytes});
        if (job.map) buffers.push_back({{"MAP_ADDR", job.map}, pixels * harris::kMapWordBytes});
        if (job.corner_max)
            buffers.push_back({{"CORNER_ADDR", job.corners}, std::uint64_t{job.corner_max} * harris::kCornerBytes});
        if (!check_buffers(buffers)) continue;
        const auto host_start = std::chrono::steady_clock::now();
        const std::clock_t host_cpu_start = std::clock();

        draining_ = true;
        if (store_onchip_) {
            run_pass(harris::Pass::Fused, {"FRAME_ADDR", job.frame}, stage1_period_, job, record);
        } else {
            run_pass(harris::Pass::Stage1, {"FRAME_ADDR", job.frame}, stage1_period_, job, record);
            if (!run_.stopped()) run_pass(harris::Pass::Stage2, {"STORE_ADDR", job.store}, stage2_period_, job, record);
        }
        draining_ = false;
        host_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - host_start).count();
        host_cpu_seconds_ += static_cast<double>(std::clock() - host_cpu_start) / CLOCKS_PER_SEC;
        if (run_.stopped() || epoch != epoch_) {
            trace_stages_.clear();
            continue;
        }
        record.done = sc_core::sc_time_stamp();
        registers.value(CORNER_COUNT) = static_cast<std::uint32_t>(record.corners);
        registers.value(CYCLES) = static_cast<std::uint32_t>(record.cycles);
        registers.value(STALL_CYCLES) = static_cast<std::uint32_t>(record.stall_cycles);
        overflow_ = record.corners > job.corner_max;
        runs_.push_back(record);
        if (tracer_) {
            tracer_->span(trace_runs_, "run", record.start, record.done)
                .arg("run", runs_.size() - 1)
                .arg_hex("frame_addr", record.frame_addr)
                .arg("cycles", record.cycles)
                .arg("stall_cycles", record.stall_cycles)
                .arg("corners", record.corners);
            for (const StageSpan& stage : trace_stages_) tracer_->span(trace_runs_, stage.name, stage.start, stage.end);
            trace_stages_.clear();
        }
        busy_ = false;
        done_ = true;
        update_irq();
    }
}

nlohmann::ordered_json HarrisCore::host_metrics() const {
    std::uint64_t cycles = 0;
    for (const HarrisRun& r : runs_) cycles += r.cycles;
    return {{"wall_s", host_seconds_},
            {"cycles", cycles},
            {"cycles_per_s", host_seconds_ > 0 ? static_cast<double>(cycles) / host_seconds_ : 0.0},
            // The process's CPU time over the same spans: what the figures are on a shared machine,
            // where wall time also counts other processes. Both include everything the simulation
            // runs while the core is busy (cameras, DDR2, CPU), not only the core model.
            {"cpu_s", host_cpu_seconds_},
            {"cycles_per_cpu_s", host_cpu_seconds_ > 0 ? static_cast<double>(cycles) / host_cpu_seconds_ : 0.0}};
}

std::vector<std::string> HarrisCore::low_corner_warnings() const {
    std::vector<std::string> warnings;
    for (std::size_t i = 0; i < runs_.size(); ++i)
        if (runs_[i].corners < static_cast<std::uint64_t>(min_corners_))
            warnings.push_back(
                fmt::format("Harris run {} (frame at 0x{:08x}, started at {:.6f} s): {} corners, fewer "
                            "than harris.min_corners = {}",
                            i, runs_[i].frame_addr, runs_[i].start.to_seconds(), runs_[i].corners, min_corners_));
    return warnings;
}

nlohmann::ordered_json HarrisCore::metrics() const {
    nlohmann::ordered_json runs = nlohmann::ordered_json::array();
    for (const HarrisRun& r : runs_) runs.push_back(r.to_json());
    std::uint64_t cycles = 0, pixels = 0, below_min_corners = 0;
    // Finished runs only: their stages are the pipeline working, their DDR2 waits the stalls.
    CoreActivity activity;
    activity.stalls.resize(kDdr2WaitReasons);
    for (std::size_t i = 0; i < kDdr2WaitReasons; ++i)
        activity.stalls[i].first = ddr2_wait_reason_name(static_cast<Ddr2WaitReason>(i));
    for (const HarrisRun& r : runs_) {
        activity.busy += r.stage1 + r.intermediate_store + r.stage2 + r.nms + r.result_write;
        for (std::size_t i = 0; i < kDdr2WaitReasons; ++i) activity.stalls[i].second += r.ddr2_wait[i];
        cycles += r.cycles;
        pixels += r.pixels;
        below_min_corners += r.corners < static_cast<std::uint64_t>(min_corners_) ? 1 : 0;
    }
    return {{"model", harris::kBackends.name(backend_kind_)},
            {"backend", backend_->name()},
            {"store",
             harris::kStoreLocations.name(store_onchip_ ? harris::StoreLocation::OnChip : harris::StoreLocation::Ddr2)},
            {"runs", runs_.size()},
            {"runs_refused", runs_refused_},
            {"runs_below_min_corners", below_min_corners},
            {"cycles", cycles},
            {"pixels_per_clock", cycles ? static_cast<double>(pixels) / static_cast<double>(cycles) : 0.0},
            {"bursts_read", bursts_read_},
            {"bursts_written", bursts_written_},
            {"run_records", runs},
            {"dma", dma_metrics(dma_settings_, &dma)},
            {"max_reads_in_flight", max_reads_in_flight_},
            {"activity", activity.to_json(run_.end_time())}};
}

}  // namespace rvp
